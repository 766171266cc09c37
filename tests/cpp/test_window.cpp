// Unit tests of the rolling window's rasterisation (window.hpp) and of
// reachable goal selection (goal.hpp).

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "atstar/goal.hpp"
#include "atstar/window.hpp"
#include "check.hpp"
#include "grid_helpers.hpp"

using namespace atstar;

namespace {

// Distance (m) from a point to the square of window cell (r, c): robot at (n / 2, 0), cell centre (c s, (r - n / 2) s).
double square_distance(double x, double y, int r, int c, int n, double s) {
  const double dx = std::max(std::fabs(x - c * s) - s / 2, 0.0), dy = std::max(std::fabs(y - (r - n / 2) * s) - s / 2, 0.0);
  return std::hypot(dx, dy);
}

// select_reachable_goal as specified: a breadth-first flood fill with A*'s moves, then the reachable
// cell nearest the target (ties: smaller row, then column).
std::optional<Cell> reachable_reference(const GridU8& g, Cell robot, Point target, bool diagonal, bool corner_cutting) {
  const std::optional<Cell> goal = select_goal(g, robot, target);
  if (!goal || !g(robot.row, robot.col)) return std::nullopt;
  const int rows = static_cast<int>(g.rows()), cols = static_cast<int>(g.cols());
  auto walkable = [&](int r, int c) { return r >= 0 && c >= 0 && r < rows && c < cols && g(r, c) != 0; };
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(rows * cols), 0);
  std::vector<Cell> queue{robot};
  seen[static_cast<std::size_t>(robot.row * cols + robot.col)] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Cell cell = queue[head];
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        if ((dr == 0 && dc == 0) || (!diagonal && dr != 0 && dc != 0)) continue;
        const int r = cell.row + dr, c = cell.col + dc;
        if (!walkable(r, c) || seen[static_cast<std::size_t>(r * cols + c)]) continue;
        if (dr != 0 && dc != 0 && !corner_cutting && !(walkable(cell.row + dr, cell.col) && walkable(cell.row, cell.col + dc)))
          continue;
        seen[static_cast<std::size_t>(r * cols + c)] = 1;
        queue.push_back(Cell{r, c});
      }
  }
  if (seen[static_cast<std::size_t>(goal->row * cols + goal->col)]) return goal;
  double best = 1e300;
  Cell pick = robot;
  for (const Cell& c : queue) {
    const double d = std::hypot(c.row - target.row, c.col - target.col);
    if (d < best || (d == best && (c.row < pick.row || (c.row == pick.row && c.col < pick.col)))) {
      best = d;
      pick = c;
    }
  }
  return pick;
}

}  // namespace

TEST(reachable_goal_equals_a_flood_fill_on_random_grids) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int pockets = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int rows = 3 + trial % 29, cols = trial % 7 == 0 ? 65 + trial % 9 : 3 + (trial * 5) % 62;  // words and the fallback
    const GridU8 g = test::random_grid(rng, rows, cols, 0.15 + 0.4 * unit(rng));
    const Cell robot{static_cast<int>(unit(rng) * rows), static_cast<int>(unit(rng) * cols)};
    const Point target{-5 + (rows + 10) * unit(rng), -5 + (cols + 10) * unit(rng)};
    for (int mode = 0; mode < 3; ++mode) {
      const bool diagonal = mode != 0, cutting = mode == 2;
      const auto want = reachable_reference(g, robot, target, diagonal, cutting);
      const auto got = select_reachable_goal(g, robot, target, std::nullopt, diagonal, cutting);
      CHECK_EQ(got.has_value(), want.has_value());
      if (got && want) {
        CHECK(*got == *want);
        pockets += *got != *select_goal(g, robot, target);
      }
    }
  }
  CHECK(pockets > 50);  // the goal is replaced often enough to test the nearest-cell search
}

TEST(window_blocks_exactly_the_cells_within_the_inflation) {
  WindowOptions o;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-0.6, 5.6), uy(-3.0, 3.0);
  GridU8 out(o.cells, o.cells);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<double> xy;
    for (int i = 0; i < 30; ++i) {
      xy.push_back(ux(rng));
      xy.push_back(uy(rng));
    }
    const double nearest = rasterize_window(xy.data(), xy.size() / 2, o, out);
    double want = 1e300;
    for (std::size_t i = 0; i < xy.size(); i += 2) want = std::min(want, std::hypot(xy[i], xy[i + 1]));
    CHECK_NEAR(nearest, want, 1e-12);
    for (int r = 0; r < o.cells; ++r)
      for (int c = 0; c < o.cells; ++c) {
        double d = 1e300;
        for (std::size_t i = 0; i < xy.size(); i += 2) d = std::min(d, square_distance(xy[i], xy[i + 1], r, c, o.cells, o.cell));
        const bool own = std::hypot((r - o.cells / 2) * o.cell, c * o.cell) <= o.inflation + 1e-12;
        if (r == o.cells / 2 && c == 0) {  // the robot's own cell: contact with its disc only
          CHECK_EQ(out(r, c) == 0, nearest < o.robot_radius);
          continue;
        }
        const bool blocked = d < (own ? o.robot_radius : o.inflation);
        if (std::fabs(d - (own ? o.robot_radius : o.inflation)) > 1e-9) CHECK_EQ(out(r, c) == 0, blocked);
      }
  }
}

TEST(window_contact_and_errors) {
  WindowOptions o;
  GridU8 out(o.cells, o.cells);
  const double touching[2] = {0.2, 0.0};
  CHECK(rasterize_window(touching, 1, o, out) < o.robot_radius);
  CHECK(out(o.cells / 2, 0) == 0);  // contact is never cleared
  const double margin[2] = {0.31, 0.0};
  rasterize_window(margin, 1, o, out);
  CHECK(out(o.cells / 2, 0) == 1);  // within the margin only: the robot may plan its way out
  const double nan_point[2] = {NAN, 1.0};
  CHECK(std::isinf(rasterize_window(nan_point, 1, o, out)));
  CHECK(out.minCoeff() == 1);
  WindowOptions bad = o;
  bad.robot_radius = 0.5;
  CHECK_THROWS(rasterize_window(touching, 1, bad, out), std::invalid_argument, "robot_radius");
  bad = o;
  bad.cells = 2;
  CHECK_THROWS(check_window_options(bad), std::invalid_argument, "cells");
  GridU8 small(10, 10);
  CHECK_THROWS(rasterize_window(touching, 1, o, small), std::invalid_argument, "out: shape 10x10");
}

TEST(reachable_goal_replaces_a_pocket) {
  const GridU8 g = test::grid_from({
      "..........",
      "......###.",
      "......#.#.",
      "......###.",
      "..........",
  });
  // the target sits in the sealed pocket (2, 7): the goal is the reachable cell nearest it
  const auto plain = select_goal(g, {2, 0}, {2.0, 7.0});
  CHECK(plain && *plain == (Cell{2, 7}));
  const auto reach = select_reachable_goal(g, {2, 0}, {2.0, 7.0});
  CHECK(reach.has_value());
  CHECK_NEAR(std::hypot(reach->row - 2.0, reach->col - 7.0), 2.0, 1e-12);  // (0, 7), (2, 5), (2, 9) or (4, 7)
  CHECK(g(reach->row, reach->col) == 1 && !(*reach == Cell{2, 7}));
  CHECK(*reach == (Cell{0, 7}));  // ties: the smaller row
  // a reachable goal stands; a blocked robot cell gives none
  CHECK(*select_reachable_goal(g, {2, 0}, {4.0, 9.0}) == (Cell{4, 9}));
  GridU8 blocked = g;
  blocked(2, 0) = 0;
  CHECK(!select_reachable_goal(blocked, {2, 0}, {4.0, 9.0}).has_value());
  // no corner cutting: a diagonal gap does not connect
  const GridU8 diag = test::grid_from({
      "..#",
      ".#.",
      "#..",
  });
  CHECK(*select_reachable_goal(diag, {0, 0}, {2.0, 2.0}) == (Cell{0, 1}));
  CHECK(*select_reachable_goal(diag, {0, 0}, {2.0, 2.0}, std::nullopt, true, true) == (Cell{2, 2}));
}

ATSTAR_TEST_MAIN

// select_goal's nearest walkable cell to a target inside the window whose own cell is blocked (std::hypot
// only for cells whose square could beat the best so far, detail::NearerThan) is the plain search's: the
// first cell in row-major order of least std::hypot. Random grids and targets, half-integer targets
// among them (many cells at exactly equal distances: the ties).
TEST(select_goal_inside_equals_the_plain_nearest_cell_search) {
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int blocked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int rows = 2 + trial % 40, cols = 2 + (trial * 7) % 61;
    const GridU8 g = test::random_grid(rng, rows, cols, 0.2 + 0.75 * unit(rng));
    const Cell robot{static_cast<int>(unit(rng) * rows), static_cast<int>(unit(rng) * cols)};
    Point target{-0.5 + rows * unit(rng) * 0.999, -0.5 + cols * unit(rng) * 0.999};
    if (trial % 3 == 0) target = Point{std::floor(target.row) + 0.5, std::floor(target.col) + 0.5};
    if (trial % 3 == 1) target = Point{std::floor(target.row + 0.5), std::floor(target.col + 0.5) + 0.5};
    if (target.row >= rows - 0.5 || target.col >= cols - 0.5) continue;
    const Cell own{static_cast<int>(std::floor(target.row + 0.5)), static_cast<int>(std::floor(target.col + 0.5))};
    if (g(own.row, own.col)) continue;
    ++blocked;
    double best = 1e300;
    std::optional<Cell> want;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        if (!g(r, c)) continue;
        const double d = std::hypot(static_cast<double>(r) - target.row, static_cast<double>(c) - target.col);
        if (d < best) {
          best = d;
          want = Cell{r, c};
        }
      }
    const auto got = select_goal(g, robot, target);
    CHECK_EQ(got.has_value(), want.has_value());
    if (got && want) CHECK(*got == *want);
  }
  CHECK(blocked > 1000);
}
