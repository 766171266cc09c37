// Bindings of atstar/astar.hpp. Arguments are checked and mapped (no copy)
// while the GIL is held; the search runs with the GIL released. That is safe
// because the arrays are kept alive by the call's arguments and the core
// touches no Python object.

#include <atomic>
#include <cstdint>
#include <cstring>
#include <vector>
#include <stdexcept>
#include <string>

#include "arrays.hpp"
#include "atstar/astar.hpp"
#include "atstar/prepared_grid.hpp"

namespace atstar_bind {

namespace {

// Ctrl-C: checked every 4096 expansions with the GIL briefly re-acquired.
bool python_signal_pending() {
  py::gil_scoped_acquire acquire;
  return PyErr_CheckSignals() != 0;
}

atstar::AStarOptions options_of(bool diagonal, bool corner_cutting, bool jump_points, std::int64_t max_expansions) {
  atstar::AStarOptions options;
  options.diagonal = diagonal;
  options.corner_cutting = corner_cutting;
  options.jump_points = jump_points;
  options.max_expansions = max_expansions;
  return options;
}

// One search on `grid` (a FreeRef or a PreparedGrid) with the GIL released.
template <class Grid>
py::tuple run_on(atstar::AStar& workspace, const Grid& grid, atstar::Cell start, atstar::Cell goal,
                 const atstar::AStarOptions& options, const py::object& cost) {
  workspace.set_interrupt(python_signal_pending);
  atstar::SearchStats stats;
  if (cost.is_none()) {
    py::gil_scoped_release release;
    stats = workspace.search(grid, start, goal, options);
  } else {
    const CostMap costs = cost_view(cost.cast<py::array>());
    py::gil_scoped_release release;
    stats = workspace.search(grid, costs, start, goal, options);
  }
  // Interrupted: PyErr_CheckSignals set the KeyboardInterrupt (or the handler's exception).
  if (stats.status == atstar::SearchStatus::kInterrupted) throw py::error_already_set();
  py::object path = py::none();
  if (stats.status == atstar::SearchStatus::kFound) path = cells_array(workspace.path().data(), workspace.path().size());
  return py::make_tuple(path, stats.cost, stats.expansions, static_cast<int>(stats.status));
}

py::tuple run(atstar::AStar& workspace, const py::array& free, atstar::Cell start, atstar::Cell goal,
              const atstar::AStarOptions& options, const py::object& cost) {
  const atstar::FreeRef grid = free_view(free);
  return run_on(workspace, grid, start, goal, options, cost);
}

// A prepared grid is immutable: any number of threads may search it at once.
py::tuple run_prepared(atstar::AStar& workspace, const atstar::PreparedGrid& grid, atstar::Cell start,
                       atstar::Cell goal, const atstar::AStarOptions& options, const py::object& cost) {
  return run_on(workspace, grid, start, goal, options, cost);
}

class PyAStar {
 public:
  explicit PyAStar(const atstar::AStarOptions& options) : options_(options) {}
  py::tuple search(const py::array& free, atstar::Cell start, atstar::Cell goal, const py::object& cost) {
    BusyGuard guard(busy_, "this AStar object");
    return run(workspace_, free, start, goal, options_, cost);
  }
  py::tuple search_prepared(const atstar::PreparedGrid& grid, atstar::Cell start, atstar::Cell goal,
                            const py::object& cost) {
    BusyGuard guard(busy_, "this AStar object");
    return run_prepared(workspace_, grid, start, goal, options_, cost);
  }
  const atstar::AStar& workspace() const { return workspace_; }
  const atstar::AStarOptions& options() const { return options_; }

 private:
  atstar::AStar workspace_;
  atstar::AStarOptions options_;
  std::atomic<bool> busy_{false};
};

}  // namespace

void init_astar(py::module_& m) {
  m.def(
      "astar",
      [](const py::array& free, std::int64_t sr, std::int64_t sc, std::int64_t gr, std::int64_t gc, bool diagonal,
         bool corner_cutting, const py::object& cost, std::int64_t max_expansions) {
        // One workspace per thread: repeated calls allocate nothing.
        thread_local atstar::AStar workspace;
        return run(workspace, free, to_cell(sr, sc, "start"), to_cell(gr, gc, "goal"),
                   options_of(diagonal, corner_cutting, true, max_expansions), cost);
      },
      py::arg("free"), py::arg("start_row"), py::arg("start_col"), py::arg("goal_row"), py::arg("goal_col"),
      py::arg("diagonal"), py::arg("corner_cutting"), py::arg("cost"), py::arg("max_expansions"),
      "A* on a bool/uint8 grid; returns (path (k, 2) int32 or None, cost, expansions, status).");

  py::class_<atstar::PreparedGrid>(m, "PreparedGrid")
      .def(py::init([](const py::array& free, int landmarks, int jump_cap) {
             const FreeMap grid = free_view(free);
             py::gil_scoped_release release;
             return new atstar::PreparedGrid(grid, landmarks, jump_cap);
           }),
           py::arg("free"), py::arg("landmarks"), py::arg("jump_cap"))
      .def_property_readonly("rows", &atstar::PreparedGrid::rows)
      .def_property_readonly("cols", &atstar::PreparedGrid::cols)
      .def_property_readonly("memory_bytes", &atstar::PreparedGrid::memory_bytes)
      .def_property_readonly("components", &atstar::PreparedGrid::components)
      .def_property_readonly("landmarks",
                             [](const atstar::PreparedGrid& g) {
                               std::vector<atstar::Cell> cells;
                               for (int k = 0; k < g.landmark_count(); ++k) cells.push_back(g.landmark(k));
                               return cells_array(cells.data(), cells.size());
                             })
      .def(
          "free",
          [](const atstar::PreparedGrid& g) {
            const atstar::FreeRef f = g.free();
            py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(f.rows()), static_cast<py::ssize_t>(f.cols())});
            std::memcpy(out.mutable_data(), f.data(), static_cast<std::size_t>(f.size()));
            return out;
          },
          "A copy of the prepared walkable flags (uint8 0/1).")
      .def(
          "component",
          [](const atstar::PreparedGrid& g, std::int64_t row, std::int64_t col) {
            const atstar::Cell cell = to_cell(row, col, "cell");
            if (!atstar::in_bounds(cell, g.rows(), g.cols())) {
              throw py::index_error("cell (" + std::to_string(row) + ", " + std::to_string(col) +
                                    ") is outside the grid of shape " + std::to_string(g.rows()) + "x" +
                                    std::to_string(g.cols()));
            }
            return g.component(cell.row * g.cols() + cell.col);
          },
          py::arg("row"), py::arg("col"));

  m.def(
      "astar_prepared",
      [](const atstar::PreparedGrid& grid, std::int64_t sr, std::int64_t sc, std::int64_t gr, std::int64_t gc,
         bool diagonal, bool corner_cutting, const py::object& cost, std::int64_t max_expansions) {
        thread_local atstar::AStar workspace;
        return run_prepared(workspace, grid, to_cell(sr, sc, "start"), to_cell(gr, gc, "goal"),
                            options_of(diagonal, corner_cutting, true, max_expansions), cost);
      },
      py::arg("grid"), py::arg("start_row"), py::arg("start_col"), py::arg("goal_row"), py::arg("goal_col"),
      py::arg("diagonal"), py::arg("corner_cutting"), py::arg("cost"), py::arg("max_expansions"),
      "A* on a PreparedGrid; returns (path (k, 2) int32 or None, cost, expansions, status).");

  py::class_<PyAStar>(m, "AStar")
      .def(py::init([](bool diagonal, bool corner_cutting, bool jump_points, std::int64_t max_expansions) {
             return new PyAStar(options_of(diagonal, corner_cutting, jump_points, max_expansions));
           }),
           py::arg("diagonal"), py::arg("corner_cutting"), py::arg("jump_points"), py::arg("max_expansions"))
      .def(
          "search",
          [](PyAStar& self, const py::array& free, std::int64_t sr, std::int64_t sc, std::int64_t gr, std::int64_t gc,
             const py::object& cost) {
            return self.search(free, to_cell(sr, sc, "start"), to_cell(gr, gc, "goal"), cost);
          },
          py::arg("free"), py::arg("start_row"), py::arg("start_col"), py::arg("goal_row"), py::arg("goal_col"),
          py::arg("cost"))
      .def(
          "search_prepared",
          [](PyAStar& self, const atstar::PreparedGrid& grid, std::int64_t sr, std::int64_t sc, std::int64_t gr,
             std::int64_t gc, const py::object& cost) {
            return self.search_prepared(grid, to_cell(sr, sc, "start"), to_cell(gr, gc, "goal"), cost);
          },
          py::arg("grid"), py::arg("start_row"), py::arg("start_col"), py::arg("goal_row"), py::arg("goal_col"),
          py::arg("cost"))
      .def_property_readonly("diagonal", [](const PyAStar& s) { return s.options().diagonal; })
      .def_property_readonly("corner_cutting", [](const PyAStar& s) { return s.options().corner_cutting; })
      .def_property_readonly("jump_points", [](const PyAStar& s) { return s.options().jump_points; })
      .def_property_readonly("queries", [](const PyAStar& s) { return s.workspace().queries(); })
      .def_property_readonly("total_expansions", [](const PyAStar& s) { return s.workspace().total_expansions(); })
      .def_property_readonly("last_expansions", [](const PyAStar& s) { return s.workspace().last().expansions; })
      .def_property_readonly("last_cost", [](const PyAStar& s) { return s.workspace().last().cost; })
      .def_property_readonly("max_expansions", [](const PyAStar& s) { return s.options().max_expansions; })
      .def_property_readonly("last_status", [](const PyAStar& s) { return static_cast<int>(s.workspace().last().status); })
      .def_property_readonly("last_found", [](const PyAStar& s) {
        return s.workspace().queries() > 0 && s.workspace().last().status == atstar::SearchStatus::kFound;
      });

  m.def(
      "path_length",
      [](const py::array& path) {
        const auto cells = cells_view(path, "path");
        return atstar::path_length(cells.first, cells.second);
      },
      py::arg("path"), "Octile length of a (k, 2) int32 cell path, in cells.");
}

}  // namespace atstar_bind
