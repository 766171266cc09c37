// Bindings of the AT* building blocks and planners: goal.hpp, smoothing.hpp,
// los.hpp, planner.hpp and vfh.hpp. Arguments are checked and mapped with
// the GIL held; the planners run with it released.

#include <atomic>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "atstar/goal.hpp"
#include "atstar/los.hpp"
#include "atstar/planner.hpp"
#include "atstar/pulling.hpp"
#include "atstar/smoothing.hpp"
#include "atstar/vfh.hpp"

namespace atstar_bind {

namespace {

static_assert(sizeof(atstar::Point) == 2 * sizeof(double), "Point must be two packed doubles");

std::pair<const atstar::Point*, std::size_t> points_of(const py::array& a, const char* name) {
  const py::dtype dt = a.dtype();
  if (!(dt.kind() == 'f' && dt.itemsize() == 8) || a.ndim() != 2 || a.shape(1) != 2 ||
      !(a.flags() & py::array::c_style)) {
    throw py::type_error(std::string(name) + ": expected a C-contiguous (m, 2) float64 array of points");
  }
  return {static_cast<const atstar::Point*>(a.data()), static_cast<std::size_t>(a.shape(0))};
}

py::array_t<double> points_array(const std::vector<atstar::Point>& pts) {
  py::array_t<double> out({static_cast<py::ssize_t>(pts.size()), static_cast<py::ssize_t>(2)});
  if (!pts.empty()) std::memcpy(out.mutable_data(), pts.data(), pts.size() * sizeof(atstar::Point));
  return out;
}

void check_inside(const std::pair<const atstar::Cell*, std::size_t>& cells, const FreeMap& grid) {
  for (std::size_t i = 0; i < cells.second; ++i) {
    if (!atstar::in_bounds(cells.first[i], grid.rows(), grid.cols())) {
      throw py::index_error("path[" + std::to_string(i) + "] " + atstar::to_string(cells.first[i]) +
                            " is outside the grid of free");
    }
  }
}

py::object cell_or_none(const std::optional<atstar::Cell>& c) {
  if (!c) return py::none();
  return py::make_tuple(c->row, c->col);
}

py::object float_or_none(const std::optional<double>& v) { return v ? py::cast(*v) : py::none(); }

class PyReplanner {
 public:
  explicit PyReplanner(const atstar::PlannerOptions& o) : planner_(o) {}

  py::dict plan(const py::array& free, atstar::Cell start, atstar::Cell goal, std::optional<double> prev,
                const py::object& cost) {
    BusyGuard guard(busy_, "this planner");
    const FreeMap grid = free_view(free);
    atstar::Branch branch;
    if (cost.is_none()) {
      py::gil_scoped_release release;
      branch = planner_.plan(grid, start, goal, prev);
    } else {
      const CostMap costs = cost_view(cost.cast<py::array>());
      py::gil_scoped_release release;
      branch = planner_.plan(grid, costs, start, goal, prev);
    }
    const atstar::Replanner& p = planner_;
    py::dict out;
    out["branch"] = static_cast<int>(branch);
    const bool found = branch != atstar::Branch::kNoPath;
    out["path"] = found ? py::object(cells_array(p.path().data(), p.path().size())) : py::none();
    out["vertices"] = found ? py::object(points_array(p.vertices())) : py::none();
    out["smoothed"] = found ? py::object(points_array(p.smoothed())) : py::none();
    out["astar_path"] = found ? py::object(cells_array(p.astar_path().data(), p.astar_path().size())) : py::none();
    out["heading"] = float_or_none(p.heading());
    out["astar_heading"] = float_or_none(p.astar_heading());
    out["connection_point"] = cell_or_none(p.connection_point());
    out["committed_side"] = p.committed_side();
    out["candidates"] = cells_array(p.candidates().data(), p.candidates().size());
    if (p.thinned()) {
      py::array_t<bool> sk({static_cast<py::ssize_t>(p.skeleton().rows()), static_cast<py::ssize_t>(p.skeleton().cols())});
      std::memcpy(sk.mutable_data(), p.skeleton().data(), static_cast<std::size_t>(p.skeleton().size()));
      out["skeleton"] = sk;
    } else {
      out["skeleton"] = py::none();
    }
    const atstar::PlanTimings& t = p.timings();
    py::dict timings;
    timings["astar"] = t.astar;
    timings["smoothing"] = t.smoothing;
    timings["thinning"] = t.thinning;
    timings["candidates"] = t.candidates;
    timings["connection"] = t.connection;
    timings["total"] = t.total;
    out["timings"] = timings;
    return out;
  }

  void reset() {
    BusyGuard guard(busy_, "this planner");
    planner_.reset();
  }

 private:
  atstar::Replanner planner_;
  std::atomic<bool> busy_{false};
};

}  // namespace

void init_planning(py::module_& m) {
  m.def(
      "select_goal",
      [](const py::array& free, std::int64_t rr, std::int64_t rc, double tr, double tc, std::optional<double> prev) {
        const FreeMap grid = free_view(free);
        return cell_or_none(atstar::select_goal(grid, to_cell(rr, rc, "robot"), atstar::Point{tr, tc}, prev));
      },
      py::arg("free"), py::arg("robot_row"), py::arg("robot_col"), py::arg("target_row"), py::arg("target_col"),
      py::arg("prev_heading"));

  m.def(
      "select_reachable_goal",
      [](const py::array& free, std::int64_t rr, std::int64_t rc, double tr, double tc, std::optional<double> prev,
         bool diagonal, bool corner_cutting) {
        const FreeMap grid = free_view(free);
        std::optional<atstar::Cell> goal;
        const atstar::Cell robot = to_cell(rr, rc, "robot");
        {
          py::gil_scoped_release release;
          goal = atstar::select_reachable_goal(grid, robot, atstar::Point{tr, tc}, prev, diagonal, corner_cutting);
        }
        return cell_or_none(goal);
      },
      py::arg("free"), py::arg("robot_row"), py::arg("robot_col"), py::arg("target_row"), py::arg("target_col"),
      py::arg("prev_heading"), py::arg("diagonal"), py::arg("corner_cutting"));

  m.def(
      "smooth",
      [](const py::array& path, const py::object& free) {
        const auto cells = cells_view(path, "path");
        std::vector<atstar::Point> out;
        if (free.is_none()) {
          atstar::smooth_path(cells.first, cells.second, nullptr, out);
        } else {
          const FreeMap grid = free_view(free.cast<py::array>());
          const atstar::FreeRef ref(grid);
          check_inside(cells, grid);
          atstar::smooth_path(cells.first, cells.second, &ref, out);
        }
        return points_array(out);
      },
      py::arg("path"), py::arg("free"));

  m.def(
      "string_pull",
      [](const py::array& free, const py::array& path, double clearance) {
        const FreeMap grid = free_view(free);
        const auto cells = cells_view(path, "path");
        std::vector<atstar::Point> out;
        {
          py::gil_scoped_release release;
          atstar::pull_path(grid, cells.first, cells.second, clearance, out);
        }
        return points_array(out);
      },
      py::arg("free"), py::arg("path"), py::arg("clearance"));

  m.def(
      "smooth_vertices",
      [](const py::array& vertices, const py::object& free, double clearance) {
        const auto pts = points_of(vertices, "vertices");
        std::vector<atstar::Point> out;
        if (free.is_none()) {
          atstar::smooth_vertices(pts.first, pts.second, nullptr, clearance, out);
        } else {
          const FreeMap grid = free_view(free.cast<py::array>());
          const atstar::FreeRef ref(grid);
          atstar::smooth_vertices(pts.first, pts.second, &ref, clearance, out);
        }
        return points_array(out);
      },
      py::arg("vertices"), py::arg("free"), py::arg("clearance"));

  m.def(
      "shape_path",
      [](const py::array& path, const py::object& free, int mode, double clearance) {
        const auto cells = cells_view(path, "path");
        std::vector<atstar::Point> vertices, smoothed;
        if (free.is_none()) {
          atstar::shape_path(cells.first, cells.second, nullptr, static_cast<atstar::PathMode>(mode), clearance, 0,
                             vertices, smoothed);
        } else {
          const FreeMap grid = free_view(free.cast<py::array>());
          const atstar::FreeRef ref(grid);
          check_inside(cells, grid);
          atstar::shape_path(cells.first, cells.second, &ref, static_cast<atstar::PathMode>(mode), clearance, 0,
                             vertices, smoothed);
        }
        return py::make_tuple(points_array(vertices), points_array(smoothed));
      },
      py::arg("path"), py::arg("free"), py::arg("path_mode"), py::arg("clearance"));

  m.def(
      "segment_clearance",
      [](const py::array& free, double ar, double ac, double br, double bc, double cap) {
        const FreeMap grid = free_view(free);
        return atstar::segment_clearance(grid, atstar::Point{ar, ac}, atstar::Point{br, bc}, cap);
      },
      py::arg("free"), py::arg("a_row"), py::arg("a_col"), py::arg("b_row"), py::arg("b_col"), py::arg("cap"));

  m.def(
      "los_point",
      [](const py::array& points, double orow, double ocol, double lookahead) {
        const auto pts = points_of(points, "points");
        const atstar::Point p = atstar::los_point(pts.first, pts.second, atstar::Point{orow, ocol}, lookahead);
        return py::make_tuple(p.row, p.col);
      },
      py::arg("points"), py::arg("origin_row"), py::arg("origin_col"), py::arg("lookahead"));

  m.def(
      "connection_candidates",
      [](const py::array& skeleton, std::int64_t rr, std::int64_t rc, double lookahead) {
        const FreeMap grid = free_view(skeleton, "skeleton");
        std::vector<atstar::Cell> out;
        atstar::connection_candidates(grid, to_cell(rr, rc, "robot"), lookahead, out);
        return cells_array(out.data(), out.size());
      },
      py::arg("skeleton"), py::arg("robot_row"), py::arg("robot_col"), py::arg("lookahead"));

  py::class_<PyReplanner>(m, "Replanner")
      .def(py::init([](double lookahead, double threshold, bool thinning, bool diagonal, bool corner_cutting,
                       int path_mode, double clearance, std::vector<double> candidate_radii, bool commit_side) {
             atstar::PlannerOptions o;
             o.lookahead = lookahead;
             o.heading_threshold = threshold;
             o.thinning = thinning;
             o.diagonal = diagonal;
             o.corner_cutting = corner_cutting;
             o.path_mode = static_cast<atstar::PathMode>(path_mode);
             o.clearance = clearance;
             o.candidate_radii = std::move(candidate_radii);
             o.commit_side = commit_side;
             return new PyReplanner(o);
           }),
           py::arg("lookahead"), py::arg("heading_threshold"), py::arg("thinning"), py::arg("diagonal"),
           py::arg("corner_cutting"), py::arg("path_mode"), py::arg("clearance"), py::arg("candidate_radii"),
           py::arg("commit_side"))
      .def("reset", &PyReplanner::reset)
      .def(
          "plan",
          [](PyReplanner& self, const py::array& free, std::int64_t sr, std::int64_t sc, std::int64_t gr,
             std::int64_t gc, std::optional<double> prev, const py::object& cost) {
            return self.plan(free, to_cell(sr, sc, "start"), to_cell(gr, gc, "goal"), prev, cost);
          },
          py::arg("free"), py::arg("start_row"), py::arg("start_col"), py::arg("goal_row"), py::arg("goal_col"),
          py::arg("prev_heading"), py::arg("cost") = py::none());

  m.def(
      "vfh",
      [](const py::array& free, std::int64_t rr, std::int64_t rc, double tr, double tc, double d_max,
         double sector_deg, double threshold, int smoothing, double fov_deg, double target_weight, double prev_weight,
         std::optional<double> prev) {
        const FreeMap grid = free_view(free);
        atstar::VFHOptions o;
        o.d_max = d_max;
        o.sector_deg = sector_deg;
        o.threshold = threshold;
        o.smoothing = smoothing;
        o.fov_deg = fov_deg;
        o.target_weight = target_weight;
        o.prev_weight = prev_weight;
        std::vector<double> hist;
        const auto heading =
            atstar::vfh_heading(grid, to_cell(rr, rc, "robot"), atstar::Point{tr, tc}, o, &hist, prev);
        return py::make_tuple(float_or_none(heading), vector_array(hist));
      },
      py::arg("free"), py::arg("robot_row"), py::arg("robot_col"), py::arg("target_row"), py::arg("target_col"),
      py::arg("d_max"), py::arg("sector_deg"), py::arg("threshold"), py::arg("smoothing"), py::arg("fov_deg"),
      py::arg("target_weight"), py::arg("prev_weight"), py::arg("prev_heading"));
}

}  // namespace atstar_bind
