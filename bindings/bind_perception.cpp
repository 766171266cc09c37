// Bindings of atstar/perception.hpp: arrays are viewed (no copy) and checked
// with the GIL held; the scan's points and the window are made with it released.

#include <atomic>
#include <optional>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "atstar/perception.hpp"

namespace atstar_bind {

namespace {

class PyPerception {
 public:
  explicit PyPerception(const atstar::PerceptionOptions& o) : perception_(o), cells_(o.window.cells) {}

  void carry(double dx, double dy, double dyaw, double dt) {
    BusyGuard guard(busy_, "this perception");
    perception_.carry(dx, dy, dyaw, dt);
  }

  py::array_t<double> old_points(double age) {
    BusyGuard guard(busy_, "this perception");
    buffer_.clear();
    perception_.old_points(age, buffer_);
    return pairs_array(buffer_);
  }

  py::tuple build(const py::array& points, std::optional<double> person_x, double person_y,
                  const py::array& person_points, const py::array& views) {
    BusyGuard guard(busy_, "this perception");
    std::size_t n = 0, nv = 0;
    const double* xy = f64_rows(points, 2, "points", n);
    const double* v = f64_rows(views, 5, "views", nv);  // (k, 5) rows of (x, y, yaw, fov_low, fov_high)
    views_.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) views_[i] = {v[5 * i], v[5 * i + 1], v[5 * i + 2], v[5 * i + 3], v[5 * i + 4]};
    const py::dtype dt = person_points.dtype();
    if (!(dt.kind() == 'i' && dt.itemsize() == 8) || person_points.ndim() != 1 ||
        !(person_points.flags() & py::array::c_style)) {
      throw py::type_error("person_points: expected a C-contiguous (k,) int64 array of point indices");
    }
    atstar::PersonView person;
    if (person_x) {
      person.x = *person_x;
      person.y = person_y;
      person.points = static_cast<const std::int64_t*>(person_points.data());
      person.count = static_cast<std::size_t>(person_points.shape(0));
    }
    py::array_t<bool> out = bool_grid(cells_, cells_);
    OutMap dst = out_view(out);
    double nearest;
    {
      py::gil_scoped_release release;
      nearest = perception_.build(xy, n, person_x ? &person : nullptr, views_.data(), nv, dst, buffer_);
    }
    return py::make_tuple(out, nearest, pairs_array(buffer_));
  }

  atstar::Perception& core() { return perception_; }

 private:
  atstar::Perception perception_;
  int cells_;
  std::vector<double> buffer_;
  std::vector<atstar::LaserView> views_;
  std::atomic<bool> busy_{false};
};

}  // namespace

void init_perception(py::module_& m) {
  m.def(
      "scan_points",
      [](const py::array& ranges, double angle_min, double angle_increment, double range_min, double range_max,
         double laser_x, double laser_y, double laser_yaw, const atstar::Footprint* footprint) {
        atstar::ScanView scan;
        scan.ranges = f64_rows(ranges, 0, "ranges", scan.count);
        scan.angle_min = angle_min;
        scan.angle_increment = angle_increment;
        scan.range_min = range_min;
        scan.range_max = range_max;
        const double pose[3] = {laser_x, laser_y, laser_yaw};
        std::vector<double> xy;
        std::vector<std::int64_t> beams;
        atstar::ScanTally t;
        {
          py::gil_scoped_release release;  // `ranges` is held by the caller; the footprint is immutable
          xy.reserve(2 * scan.count);
          beams.reserve(scan.count);
          t = atstar::scan_points(scan, pose, footprint, xy, beams);
        }
        return py::make_tuple(pairs_array(xy), vector_array(beams),
                              py::make_tuple(t.points, t.footprint, t.too_close, t.no_return, t.invalid));
      },
      py::arg("ranges"), py::arg("angle_min"), py::arg("angle_increment"), py::arg("range_min"), py::arg("range_max"),
      py::arg("laser_x"), py::arg("laser_y"), py::arg("laser_yaw"), py::arg("footprint") = py::none());

  py::class_<PyPerception>(m, "PerceptionCore")
      .def(py::init([](int cells, double cell, double inflation, double robot_radius, double memory,
                       double static_after, double person_clear_radius) {
             atstar::PerceptionOptions o;
             o.window.cells = cells;
             o.window.cell = cell;
             o.window.inflation = inflation;
             o.window.robot_radius = robot_radius;
             o.memory = memory;
             o.static_after = static_after;
             o.person_clear_radius = person_clear_radius;
             return new PyPerception(o);
           }),
           py::arg("cells"), py::arg("cell"), py::arg("inflation"), py::arg("robot_radius"), py::arg("memory"),
           py::arg("static_after"), py::arg("person_clear_radius"))
      .def("reset", [](PyPerception& self) { self.core().reset(); })
      .def("carry", &PyPerception::carry, py::arg("dx"), py::arg("dy"), py::arg("dyaw"), py::arg("dt"))
      .def("old_points", &PyPerception::old_points, py::arg("age"))
      .def("build", &PyPerception::build, py::arg("points"), py::arg("person_x"), py::arg("person_y"),
           py::arg("person_points"), py::arg("views"))
      .def_property_readonly("points", [](PyPerception& self) { return pairs_array(self.core().points()); })
      .def_property_readonly("ages", [](PyPerception& self) { return vector_array(self.core().ages()); })
      .def_property_readonly("person_flags",
                             [](PyPerception& self) { return flags_array(self.core().person_flags()); });
}

}  // namespace atstar_bind
