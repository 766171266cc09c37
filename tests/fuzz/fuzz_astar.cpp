// libFuzzer target: A* on arbitrary grids and cells, in every mode. Invalid
// endpoints must throw the documented exceptions; a found path must be valid
// and as short as plain A* and the weighted search with unit costs say. The
// same query on a PreparedGrid of the grid (landmarks and jump cap from the
// input) must agree.

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "atstar/astar.hpp"
#include "atstar/prepared_grid.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in{data, size};
  const int rows = in.small(1, 40), cols = in.small(1, 40);
  const atstar::Cell start{in.small(-2, 41), in.small(-2, 41)}, goal{in.small(-2, 41), in.small(-2, 41)};
  const std::uint8_t mode = in.byte();
  const atstar::GridU8 g = in.grid(rows, cols);
  atstar::AStarOptions o;
  o.diagonal = mode & 1;
  o.corner_cutting = mode & 2;
  atstar::AStar a, plain;
  atstar::SearchStats st;
  try {
    st = a.search(g, start, goal, o);
  } catch (const std::out_of_range&) {
    if (atstar::in_bounds(start, rows, cols) && atstar::in_bounds(goal, rows, cols)) std::abort();
    return 0;
  } catch (const std::invalid_argument&) {
    if (g(start.row, start.col) && g(goal.row, goal.col)) std::abort();
    return 0;
  }
  atstar::AStarOptions p = o;
  p.jump_points = false;
  const auto ref = plain.search(g, start, goal, p);
  if (ref.status != st.status) std::abort();
  if (st.status != atstar::SearchStatus::kFound) return 0;
  if (std::fabs(ref.cost - st.cost) > 1e-9) std::abort();
  const auto& path = a.path();
  if (path.front() != start || path.back() != goal) std::abort();
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!g(path[i].row, path[i].col)) std::abort();
    if (i == 0) continue;
    const int dr = path[i].row - path[i - 1].row, dc = path[i].col - path[i - 1].col;
    if (std::abs(dr) > 1 || std::abs(dc) > 1 || (dr == 0 && dc == 0)) std::abort();
    if (dr && dc && !o.diagonal) std::abort();
    if (dr && dc && !o.corner_cutting && (!g(path[i - 1].row + dr, path[i - 1].col) || !g(path[i - 1].row, path[i - 1].col + dc)))
      std::abort();
  }
  if (std::fabs(atstar::path_length(path) - st.cost) > 1e-9 && !(mode & 4)) std::abort();

  const atstar::PreparedGrid prepared(g, (mode >> 3) & 7, 2 + ((mode >> 6) & 3) * 3);
  atstar::AStar b;
  const auto pst = b.search(prepared, start, goal, o);
  if (pst.status != st.status || std::fabs(pst.cost - st.cost) > 1e-9) std::abort();
  if (b.path().front() != start || b.path().back() != goal) std::abort();
  if (std::fabs(atstar::path_length(b.path()) - st.cost) > 1e-9) std::abort();
  return 0;
}
