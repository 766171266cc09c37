// Bindings of atstar/astar.hpp. Arguments are checked and mapped (no copy)
// while the GIL is held; the search runs with the GIL released. That is safe
// because the arrays are kept alive by the call's arguments and the core
// touches no Python object.

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "arrays.hpp"
#include "atstar/astar.hpp"

namespace atstar_bind {

namespace {

// Ctrl-C: checked every 4096 expansions with the GIL briefly re-acquired.
bool python_signal_pending() {
  py::gil_scoped_acquire acquire;
  return PyErr_CheckSignals() != 0;
}

py::tuple run(atstar::AStar& workspace, const py::array& free, atstar::Cell start, atstar::Cell goal,
              const atstar::AStarOptions& options, const py::object& cost) {
  const FreeMap grid = free_view(free);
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

class PyAStar {
 public:
  explicit PyAStar(const atstar::AStarOptions& options) : options_(options) {}
  py::tuple search(const py::array& free, atstar::Cell start, atstar::Cell goal, const py::object& cost) {
    BusyGuard guard(busy_, "this AStar object");
    return run(workspace_, free, start, goal, options_, cost);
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
        atstar::AStarOptions options;
        options.diagonal = diagonal;
        options.corner_cutting = corner_cutting;
        options.max_expansions = max_expansions;
        return run(workspace, free, to_cell(sr, sc, "start"), to_cell(gr, gc, "goal"), options, cost);
      },
      py::arg("free"), py::arg("start_row"), py::arg("start_col"), py::arg("goal_row"), py::arg("goal_col"),
      py::arg("diagonal"), py::arg("corner_cutting"), py::arg("cost"), py::arg("max_expansions"),
      "A* on a bool/uint8 grid; returns (path (k, 2) int32 or None, cost, expansions, status).");

  py::class_<PyAStar>(m, "AStar")
      .def(py::init([](bool diagonal, bool corner_cutting, bool jump_points, std::int64_t max_expansions) {
             atstar::AStarOptions options;
             options.diagonal = diagonal;
             options.corner_cutting = corner_cutting;
             options.jump_points = jump_points;
             options.max_expansions = max_expansions;
             return new PyAStar(options);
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
