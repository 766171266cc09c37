#include "atstar/goal.hpp"

#include "atstar/detail/hypot_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace atstar {

int border_length(Eigen::Index rows, Eigen::Index cols) {
  if (rows == 1) return static_cast<int>(cols);
  if (cols == 1) return static_cast<int>(rows);
  return static_cast<int>(2 * (rows + cols) - 4);
}

// The cycle: row 0 left to right, the last column bottom to top (increasing
// row), the last row right to left, column 0 back down.
Cell border_cell(int index, Eigen::Index rows, Eigen::Index cols) {
  const int n = border_length(rows, cols);
  int i = ((index % n) + n) % n;
  const int r = static_cast<int>(rows), c = static_cast<int>(cols);
  if (rows == 1) return Cell{0, i};
  if (cols == 1) return Cell{i, 0};
  if (i < c) return Cell{0, i};
  i -= c;
  if (i < r - 1) return Cell{1 + i, c - 1};
  i -= r - 1;
  if (i < c - 1) return Cell{r - 1, c - 2 - i};
  i -= c - 1;
  return Cell{r - 2 - i, 0};
}

int border_index(Cell cell, Eigen::Index rows, Eigen::Index cols) {
  const int r = static_cast<int>(rows), c = static_cast<int>(cols);
  if (!in_bounds(cell, rows, cols) ||
      !(cell.row == 0 || cell.col == 0 || cell.row == r - 1 || cell.col == c - 1)) {
    throw std::invalid_argument("cell " + to_string(cell) + " is not on the border of a " + std::to_string(rows) +
                                "x" + std::to_string(cols) + " grid");
  }
  if (rows == 1) return cell.col;
  if (cols == 1) return cell.row;
  if (cell.row == 0) return cell.col;
  if (cell.col == c - 1) return c + cell.row - 1;
  if (cell.row == r - 1) return c + (r - 1) + (c - 2 - cell.col);
  return c + (r - 1) + (c - 1) + (r - 2 - cell.row);
}

std::optional<Cell> select_goal(FreeRef free, Cell robot, Point target, std::optional<double> prev_heading) {
  check_grid_shape(free.rows(), free.cols(), "free");
  const Eigen::Index rows = free.rows(), cols = free.cols();
  if (!in_bounds(robot, rows, cols)) {
    throw std::out_of_range("robot " + to_string(robot) + " is outside the grid of shape " + std::to_string(rows) +
                            "x" + std::to_string(cols));
  }
  if (!std::isfinite(target.row) || !std::isfinite(target.col)) {
    throw std::invalid_argument("target: (" + std::to_string(target.row) + ", " + std::to_string(target.col) +
                                ") is not a finite point");
  }
  if (prev_heading && !std::isfinite(*prev_heading)) {
    throw std::invalid_argument("prev_heading: " + std::to_string(*prev_heading) + " is not a finite angle");
  }
  const double lo = -0.5, hi_r = static_cast<double>(rows) - 0.5, hi_c = static_cast<double>(cols) - 0.5;
  auto clamp_cell = [&](Point p) {
    return Cell{static_cast<std::int32_t>(std::clamp<double>(std::floor(p.row + 0.5), 0.0, static_cast<double>(rows - 1))),
                static_cast<std::int32_t>(std::clamp<double>(std::floor(p.col + 0.5), 0.0, static_cast<double>(cols - 1)))};
  };
  const bool inside = target.row >= lo && target.row < hi_r && target.col >= lo && target.col < hi_c;
  if (inside) {
    const Cell cell = clamp_cell(target);
    if (free(cell.row, cell.col)) return cell;
    // The walkable cell nearest the target (ties: smaller row, then column).
    double best = std::numeric_limits<double>::infinity();
    std::optional<Cell> found;
    detail::NearerThan nearer;  // std::hypot only for cells whose square could beat the best
    for (Eigen::Index r = 0; r < rows; ++r)
      for (Eigen::Index c = 0; c < cols; ++c) {
        if (!free(r, c)) continue;
        const double dr = static_cast<double>(r) - target.row, dc = static_cast<double>(c) - target.col;
        if (nearer.farther(dr, dc)) continue;
        const double d = std::hypot(dr, dc);
        if (d < best) {
          best = d;
          nearer.set(d);
          found = Cell{static_cast<std::int32_t>(r), static_cast<std::int32_t>(c)};
        }
      }
    return found;
  }
  // Where the segment robot -> target leaves the window rectangle (slab method).
  const Point a = to_point(robot);
  const double dr = target.row - a.row, dc = target.col - a.col;
  double t_exit = 1.0;
  if (dr > 0) t_exit = std::min(t_exit, (hi_r - a.row) / dr);
  if (dr < 0) t_exit = std::min(t_exit, (lo - a.row) / dr);
  if (dc > 0) t_exit = std::min(t_exit, (hi_c - a.col) / dc);
  if (dc < 0) t_exit = std::min(t_exit, (lo - a.col) / dc);
  const Cell exit = clamp_cell(Point{a.row + t_exit * dr, a.col + t_exit * dc});
  const int n = border_length(rows, cols);
  const int start = border_index(exit, rows, cols);
  if (free(exit.row, exit.col)) return exit;
  int first = +1;  // counter-clockwise first, unless the previous heading points the other way
  if (prev_heading) {
    const Point origin = to_point(robot);
    const double ccw = heading_change(heading_between(origin, to_point(border_cell(start + 1, rows, cols))), *prev_heading);
    const double cw = heading_change(heading_between(origin, to_point(border_cell(start - 1, rows, cols))), *prev_heading);
    if (cw < ccw) first = -1;
  }
  for (int k = 1; k <= n / 2; ++k) {
    for (const int side : {first, -first}) {
      const Cell cell = border_cell(start + side * k, rows, cols);
      if (free(cell.row, cell.col)) return cell;
    }
  }
  return std::nullopt;
}

namespace {

// The cells of the runs of ones of `free_word` that contain a bit of `seed` (seed within free_word).
inline std::uint64_t spread_in_row(std::uint64_t free_word, std::uint64_t seed) {
  // Toward higher bits: adding the seeds carries through each run from its lowest seed to its top.
  std::uint64_t g = (((free_word + seed) ^ free_word) | seed) & free_word;
  // Toward lower bits: a Kogge-Stone fill, 1, 2, 4, ... 32 cells at a time.
  std::uint64_t p = free_word;
  g |= p & (g >> 1);
  p &= p >> 1;
  g |= p & (g >> 2);
  p &= p >> 2;
  g |= p & (g >> 4);
  p &= p >> 4;
  g |= p & (g >> 8);
  p &= p >> 8;
  g |= p & (g >> 16);
  p &= p >> 16;
  g |= p & (g >> 32);
  return g;
}

// The cells reachable from `robot` (walkable) as one word per row, for grids of up to 64 columns:
// 4-connected, or 8-connected when diagonals may cut corners. Without corner cutting A*'s diagonal
// moves reach no other cells than the straight ones: a diagonal needs both side cells walkable, and
// two straight moves through either of them get there too. Sweeps down and up the rows until
// nothing changes, or until `goal` is reached.
bool reach_by_words(FreeRef free, Cell robot, Cell goal, bool eight, std::vector<std::uint64_t>& walk,
                    std::vector<std::uint64_t>& reach) {
  const int rows = static_cast<int>(free.rows()), cols = static_cast<int>(free.cols());
  walk.assign(static_cast<std::size_t>(rows), 0);
  reach.assign(static_cast<std::size_t>(rows), 0);
  for (int r = 0; r < rows; ++r) {
    std::uint64_t w = 0;
    for (int c = 0; c < cols; ++c) w |= static_cast<std::uint64_t>(free(r, c) != 0) << c;
    walk[static_cast<std::size_t>(r)] = w;
  }
  const std::uint64_t goal_bit = std::uint64_t{1} << goal.col;
  auto goal_reached = [&] { return (reach[static_cast<std::size_t>(goal.row)] & goal_bit) != 0; };
  auto from = [&](int r) {  // the cells row r's reach touches in a neighbouring row
    const std::uint64_t w = reach[static_cast<std::size_t>(r)];
    return eight ? (w | (w << 1) | (w >> 1)) : w;
  };
  auto update = [&](int r, std::uint64_t seed) {
    const std::uint64_t f = walk[static_cast<std::size_t>(r)];
    std::uint64_t& w = reach[static_cast<std::size_t>(r)];
    const std::uint64_t next = spread_in_row(f, (seed | w) & f);
    const bool changed = next != w;
    w = next;
    return changed;
  };
  update(robot.row, std::uint64_t{1} << robot.col);
  for (bool changed = true; changed && !goal_reached();) {
    changed = false;
    for (int r = 1; r < rows; ++r) changed |= update(r, from(r - 1));
    for (int r = rows - 2; r >= 0; --r) changed |= update(r, from(r + 1));
  }
  return goal_reached();
}

}  // namespace

std::optional<Cell> select_reachable_goal(FreeRef free, Cell robot, Point target, std::optional<double> prev_heading,
                                          bool diagonal, bool corner_cutting) {
  const std::optional<Cell> goal = select_goal(free, robot, target, prev_heading);
  if (!goal || !free(robot.row, robot.col)) return std::nullopt;
  const int rows = static_cast<int>(free.rows()), cols = static_cast<int>(free.cols());
  // A pocket: the reachable cell nearest the target (the first in row-major order among equals).
  double best = std::numeric_limits<double>::infinity();
  Cell pick = robot;
  detail::NearerThan nearer;  // std::hypot only for cells whose square could come to the best
  auto consider = [&](int r, int c) {
    if (nearer.farther(r - target.row, c - target.col)) return;
    const double d = std::hypot(r - target.row, c - target.col);
    if (d < best || (d == best && (r < pick.row || (r == pick.row && c < pick.col)))) {
      best = d;
      nearer.set(d);
      pick = Cell{r, c};
    }
  };
  if (cols <= 64) {  // the rolling window: one word per row
    thread_local std::vector<std::uint64_t> walk, reach;
    if (reach_by_words(free, robot, *goal, diagonal && corner_cutting, walk, reach)) return goal;
    for (int r = 0; r < rows; ++r)
      for (std::uint64_t w = reach[static_cast<std::size_t>(r)]; w != 0; w &= w - 1) consider(r, __builtin_ctzll(w));
    return pick;
  }
  // Flood fill from the robot with A*'s moves; scratch per thread, no allocation on reuse.
  thread_local std::vector<std::uint8_t> seen;
  thread_local std::vector<Cell> queue;
  seen.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0);
  queue.clear();
  auto at = [&](int r, int c) -> std::uint8_t& { return seen[static_cast<std::size_t>(r) * cols + c]; };
  auto walkable = [&](int r, int c) { return r >= 0 && c >= 0 && r < rows && c < cols && free(r, c) != 0; };
  at(robot.row, robot.col) = 1;
  queue.push_back(robot);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Cell cell = queue[head];
    if (cell == *goal) return goal;  // reachable: the goal stands
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        if ((dr == 0 && dc == 0) || (!diagonal && dr != 0 && dc != 0)) continue;
        const int r = cell.row + dr, c = cell.col + dc;
        if (!walkable(r, c) || at(r, c)) continue;
        if (dr != 0 && dc != 0 && !corner_cutting && !(walkable(cell.row + dr, cell.col) && walkable(cell.row, cell.col + dc)))
          continue;
        at(r, c) = 1;
        queue.push_back(Cell{r, c});
      }
  }
  for (const Cell& cell : queue) consider(cell.row, cell.col);
  return pick;
}

}  // namespace atstar
