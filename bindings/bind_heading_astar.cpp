// Bindings of atstar/heading_astar.hpp. Arguments are checked and mapped (no
// copy) while the GIL is held; the search runs with the GIL released, which is
// safe because the grid is kept alive by the call's argument and the core
// touches no Python object.

#include <cstdint>
#include <optional>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "atstar/heading_astar.hpp"

namespace atstar_bind {

namespace {

// Ctrl-C: checked every 4096 expansions with the GIL briefly re-acquired.
bool signal_pending() {
  py::gil_scoped_acquire acquire;
  return PyErr_CheckSignals() != 0;
}

}  // namespace

void init_heading_astar(py::module_& m) {
  m.def(
      "heading_astar",
      [](const py::array& free, std::int64_t sr, std::int64_t sc, std::int64_t gr, std::int64_t gc,
         std::optional<double> prev_heading, double weight, bool corner_cutting, std::int64_t max_expansions) {
        thread_local atstar::HeadingAStar workspace;  // one per thread: repeated calls reuse its nodes
        const FreeMap grid = free_view(free);
        const atstar::Cell start = to_cell(sr, sc, "start"), goal = to_cell(gr, gc, "goal");
        atstar::HeadingAStarOptions options;
        options.weight = weight;
        options.corner_cutting = corner_cutting;
        options.max_expansions = max_expansions;
        workspace.set_interrupt(signal_pending);
        atstar::HeadingSearchStats stats;
        {
          py::gil_scoped_release release;
          stats = workspace.search(grid, start, goal, prev_heading, options);
        }
        if (stats.status == atstar::SearchStatus::kInterrupted) throw py::error_already_set();
        py::object path = py::none();
        if (stats.status == atstar::SearchStatus::kFound) {
          path = cells_array(workspace.path().data(), workspace.path().size());
        }
        return py::make_tuple(path, stats.cost, stats.length, stats.turning, stats.expansions,
                              static_cast<int>(stats.status));
      },
      py::arg("free"), py::arg("start_row"), py::arg("start_col"), py::arg("goal_row"), py::arg("goal_col"),
      py::arg("prev_heading"), py::arg("weight"), py::arg("corner_cutting"), py::arg("max_expansions"),
      "A* over (cell, direction) with a heading-change penalty; returns (path (k, 2) int32 or None, cost, "
      "length, turning, expansions, status).");
}

}  // namespace atstar_bind
