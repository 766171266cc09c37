// Bindings of atstar/raycast.hpp: arrays are viewed (no copy) and checked with
// the GIL held; the rays are cast with it released.

#include "arrays.hpp"
#include "atstar/raycast.hpp"

namespace atstar_bind {

namespace {

// The polygons' edge ends (a C-contiguous 1-D int32 array, increasing up to `segments` edges), checked.
const std::int32_t* polygon_ends_view(const py::array& polygon_ends, std::size_t segments, std::size_t& n) {
  const py::dtype dt = polygon_ends.dtype();
  if (!(dt.kind() == 'i' && dt.itemsize() == 4) || polygon_ends.ndim() != 1 ||
      !(polygon_ends.flags() & py::array::c_style)) {
    throw py::type_error("polygon_ends: expected a C-contiguous 1-D int32 array");
  }
  const auto* ends = static_cast<const std::int32_t*>(polygon_ends.data());
  n = static_cast<std::size_t>(polygon_ends.shape(0));
  for (std::size_t i = 0; i < n; ++i) {
    if (ends[i] < (i ? ends[i - 1] : 0) || static_cast<std::size_t>(ends[i]) > segments) {
      throw py::value_error("polygon_ends: expected increasing edge counts up to the number of segments");
    }
  }
  return ends;
}

}  // namespace

void init_raycast(py::module_& m) {
  m.def(
      "cast_rays",
      [](double ox, double oy, const py::array& angles, const py::array& segments, const py::array& circles,
         double max_range) {
        std::size_t n = 0, k = 0, c = 0;
        const double* a = f64_rows(angles, 0, "angles", n);
        const double* s = f64_rows(segments, 4, "segments", k);
        const double* d = f64_rows(circles, 3, "circles", c);
        py::array_t<double> out(static_cast<py::ssize_t>(n));
        double* dst = out.mutable_data();
        {
          py::gil_scoped_release release;
          atstar::cast_rays(ox, oy, a, n, s, k, d, c, max_range, dst);
        }
        return out;
      },
      py::arg("origin_x"), py::arg("origin_y"), py::arg("angles"), py::arg("segments"), py::arg("circles"),
      py::arg("max_range"));
  m.def(
      "visible_fraction",
      [](double ox, double oy, const py::array& bodies, const py::array& offsets, const py::array& segments,
         const py::array& circles, double max_range) {
        std::size_t n = 0, m = 0, k = 0, c = 0;
        const double* b = f64_rows(bodies, 3, "bodies", n);
        const double* o = f64_rows(offsets, 0, "offsets", m);
        const double* s = f64_rows(segments, 4, "segments", k);
        const double* d = f64_rows(circles, 3, "circles", c);
        py::array_t<double> out(static_cast<py::ssize_t>(n));
        double* dst = out.mutable_data();
        {
          py::gil_scoped_release release;
          atstar::visible_fraction(ox, oy, b, n, o, m, s, k, d, c, max_range, dst);
        }
        return out;
      },
      py::arg("origin_x"), py::arg("origin_y"), py::arg("bodies"), py::arg("offsets"), py::arg("segments"),
      py::arg("circles"), py::arg("max_range"));
  m.def(
      "cast_rays_grid",
      [](double ox, double oy, const py::array& angles, const py::array& obstacles, double resolution, double map_x,
         double map_y, double map_yaw, double max_range) {
        std::size_t n = 0;
        const double* a = f64_rows(angles, 0, "angles", n);
        const FreeMap grid = free_view(obstacles, "obstacles");
        const atstar::MapPose pose{resolution, map_x, map_y, map_yaw};
        py::array_t<double> out(static_cast<py::ssize_t>(n));
        double* dst = out.mutable_data();
        {
          py::gil_scoped_release release;
          atstar::cast_rays_grid(ox, oy, a, n, grid, pose, max_range, dst);
        }
        return out;
      },
      py::arg("origin_x"), py::arg("origin_y"), py::arg("angles"), py::arg("obstacles"), py::arg("resolution"),
      py::arg("map_x"), py::arg("map_y"), py::arg("map_yaw"), py::arg("max_range"));
  m.def(
      "signed_clearance",
      [](double x, double y, const py::array& segments, const py::array& polygon_ends, const py::array& circles) {
        std::size_t k = 0, c = 0;
        const double* seg = f64_rows(segments, 4, "segments", k);
        const double* d = f64_rows(circles, 3, "circles", c);
        std::size_t n = 0;
        const std::int32_t* ends = polygon_ends_view(polygon_ends, k, n);
        return atstar::signed_clearance(x, y, seg, ends, n, d, c);
      },
      py::arg("x"), py::arg("y"), py::arg("segments"), py::arg("polygon_ends"), py::arg("circles"));
  m.def(
      "swept_polygon_clearance",
      [](double x0, double y0, double x1, double y1, const py::array& segments, const py::array& polygon_ends) {
        std::size_t k = 0;
        const double* seg = f64_rows(segments, 4, "segments", k);
        std::size_t n = 0;
        const std::int32_t* ends = polygon_ends_view(polygon_ends, k, n);
        return atstar::swept_polygon_clearance(x0, y0, x1, y1, seg, ends, n);
      },
      py::arg("x0"), py::arg("y0"), py::arg("x1"), py::arg("y1"), py::arg("segments"), py::arg("polygon_ends"));
  m.def(
      "closest_approach",
      [](const py::array& robot, const py::array& bodies, const py::array& reach) {
        std::size_t points = 0, rows = 0, k = 0;
        const double* r = f64_rows(robot, 2, "robot", points);
        const double* b = f64_rows(bodies, 2, "bodies", rows);
        const double* e = f64_rows(reach, 0, "reach", k);
        if (points < 2) {
          throw py::value_error("robot: expected at least 2 points (one piece), got " + std::to_string(points));
        }
        const std::size_t pieces = points - 1;
        if (rows != points * k) {
          throw py::value_error("bodies: expected " + std::to_string(points) + " x " + std::to_string(k) +
                                " points (one per instant and body), got " + std::to_string(rows));
        }
        py::array_t<double> distance({static_cast<py::ssize_t>(pieces), static_cast<py::ssize_t>(k)});
        py::array_t<double> onset({static_cast<py::ssize_t>(pieces), static_cast<py::ssize_t>(k)});
        double* d = distance.mutable_data();
        double* o = onset.mutable_data();
        {
          py::gil_scoped_release release;  // the inputs are views the caller holds; the outputs are new
          atstar::closest_approach(r, pieces, b, k, e, d, o);
        }
        return py::make_tuple(distance, onset);
      },
      py::arg("robot"), py::arg("bodies"), py::arg("reach"));
  m.def(
      "grid_clearance",
      [](double x, double y, const py::array& obstacles, double resolution, double map_x, double map_y,
         double map_yaw, double reach) {
        const FreeMap grid = free_view(obstacles, "obstacles");
        const atstar::MapPose pose{resolution, map_x, map_y, map_yaw};
        return atstar::grid_clearance(x, y, grid, pose, reach);
      },
      py::arg("x"), py::arg("y"), py::arg("obstacles"), py::arg("resolution"), py::arg("map_x"), py::arg("map_y"),
      py::arg("map_yaw"), py::arg("reach"));
}

}  // namespace atstar_bind
