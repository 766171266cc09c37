// Unit tests of string pulling with clearance (pulling.hpp), eq. 2 over given
// vertices, shape_path, and the planners' path modes.

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "atstar/astar.hpp"
#include "atstar/los.hpp"
#include "atstar/planner.hpp"
#include "atstar/pulling.hpp"
#include "atstar/smoothing.hpp"
#include "check.hpp"
#include "grid_helpers.hpp"

using namespace atstar;

namespace {

bool same(Point a, Point b) { return a.row == b.row && a.col == b.col; }

std::vector<Cell> astar_path(FreeRef g, Cell a, Cell b) {
  AStar search;
  if (search.search(g, a, b).status != SearchStatus::kFound) return {};
  return std::vector<Cell>(search.path().begin(), search.path().end());
}

// Clearance of a polyline by dense sampling: an independent (upper) estimate.
double sampled_clearance(const GridU8& g, const std::vector<Point>& pts) {
  double best = 1e9;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const int k = 1 + static_cast<int>(distance(pts[i], pts[i + 1]) / 0.01);
    for (int s = 0; s <= k; ++s) {
      const double t = static_cast<double>(s) / k;
      const Point p{pts[i].row + t * (pts[i + 1].row - pts[i].row), pts[i].col + t * (pts[i + 1].col - pts[i].col)};
      for (int r = 0; r < g.rows(); ++r)
        for (int c = 0; c < g.cols(); ++c) {
          if (g(r, c)) continue;
          const double dr = std::max(0.0, std::fabs(p.row - r) - 0.5), dc = std::max(0.0, std::fabs(p.col - c) - 0.5);
          best = std::min(best, std::hypot(dr, dc));
        }
    }
  }
  return best;
}

}  // namespace

TEST(segment_cell_distance_by_hand) {
  // The square of cell (0, 0) is [-0.5, 0.5]^2.
  CHECK_NEAR(segment_cell_distance({2, -3}, {2, 3}, {0, 0}), 1.5, 1e-12);     // a horizontal pass
  CHECK_NEAR(segment_cell_distance({0, 0.5}, {0, 3}, {0, 0}), 0.0, 0);        // touching an edge
  CHECK_NEAR(segment_cell_distance({-3, -3}, {3, 3}, {0, 0}), 0.0, 0);        // crossing
  CHECK_NEAR(segment_cell_distance({1.5, 0}, {0, 1.5}, {0, 0}), 0.5 / std::sqrt(2.0), 1e-12);  // to the corner (0.5, 0.5)
  CHECK_NEAR(segment_cell_distance({3, 3}, {3, 3}, {0, 0}), std::hypot(2.5, 2.5), 1e-12);  // a point
  CHECK_NEAR(segment_cell_distance({2, 5}, {2, 9}, {0, 0}), std::hypot(1.5, 4.5), 1e-12);  // past the end
}

TEST(segment_clearance_and_clear) {
  const GridU8 g = test::grid_from({
      ".....",
      "..#..",
      ".....",
  });
  CHECK_NEAR(segment_clearance(g, {0, 0}, {0, 4}, 5.0), 0.5, 1e-12);
  CHECK_NEAR(segment_clearance(g, {0, 0}, {0, 4}, 0.3), 0.3, 0);  // capped
  CHECK(segment_clear(g, {0, 0}, {0, 4}, 0.5));
  CHECK(!segment_clear(g, {0, 0}, {0, 4}, 0.6));
  CHECK(!segment_clear(g, {1, 0}, {1, 4}, 0.0));  // crossing is never clear
  CHECK(segment_clear(g, {0.5, 0}, {0.5, 4}, 0.0));  // touching is, at zero clearance
  // Outside the grid is not an obstacle: the robot stands on the border.
  CHECK_NEAR(segment_clearance(test::open_grid(3, 3), {0, 0}, {2, 2}, 1.0), 1.0, 0);
  CHECK_THROWS(segment_clearance(g, {0, 0}, {0, 1}, -1.0), std::invalid_argument, "clearance");
}

TEST(pull_on_open_grid_is_the_straight_line) {
  const GridU8 g = test::open_grid(50, 50);
  for (int r = 0; r < 50; ++r) {
    const std::vector<Cell> path = astar_path(g, {25, 0}, {r, 49});
    const std::vector<Point> v = pull_path(g, path);
    CHECK_EQ(v.size(), 2u);
    CHECK(same(v.front(), {25, 0}));
    CHECK(same(v.back(), {static_cast<double>(r), 49}));
  }
  CHECK_EQ(pull_path(g, std::vector<Cell>{{3, 3}}).size(), 1u);
  CHECK(pull_path(g, std::vector<Cell>{}).empty());
}

TEST(pull_around_a_corner_keeps_the_clearance) {
  // A wall from the top to row 5 at column 6; the path goes from the top left to the top right.
  GridU8 g = test::open_grid(12, 13);
  for (int r = 0; r <= 5; ++r) g(r, 6) = 0;
  const std::vector<Cell> path = astar_path(g, {0, 0}, {0, 12});
  CHECK(!path.empty());
  for (const double clearance : {0.0, 0.5, 1.0, 2.0}) {
    std::vector<Point> pulled;
    pull_path(g, path.data(), path.size(), clearance, pulled);
    std::vector<Point> raw;
    for (const Cell& c : path) raw.push_back(to_point(c));
    const double need = std::min(clearance, sampled_clearance(g, raw));
    CHECK(sampled_clearance(g, pulled) >= need - 1e-9);
    CHECK(pulled.size() >= 3u);  // it must bend around the wall's end
    // Every vertex is a path cell, in order, from start to goal.
    std::size_t at = 0;
    for (const Point& p : pulled) {
      while (at < path.size() && !same(to_point(path[at]), p)) ++at;
      CHECK(at < path.size());
    }
  }
}

TEST(pull_through_a_one_cell_gap_is_as_close_as_the_grid_path) {
  const GridU8 g = test::grid_from({
      "...........",
      "...........",
      "...........",
      "#####.#####",
      "...........",
      "...........",
      "...........",
  });
  const std::vector<Cell> path = astar_path(g, {0, 0}, {6, 10});
  std::vector<Point> raw;
  for (const Cell& c : path) raw.push_back(to_point(c));
  const std::vector<Point> v = pull_path(g, path, 1.0);
  CHECK_NEAR(sampled_clearance(g, raw), 0.5, 1e-9);
  CHECK(sampled_clearance(g, v) >= 0.5 - 1e-9);  // no closer than the grid path in the gap
  bool gap = false;
  for (const Point& p : v) gap = gap || (p.row >= 2 && p.row <= 4 && p.col == 5);
  CHECK(gap);  // a vertex at the gap
}

TEST(pull_random_grids_keep_min_of_clearance_and_grid_path) {
  std::mt19937 rng(12);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    GridU8 g = test::random_grid(rng, 20, 20, 0.2);
    g(10, 0) = 1;
    const Cell goal{static_cast<int>(rng() % 20), 19};
    g(goal.row, goal.col) = 1;
    const std::vector<Cell> path = astar_path(g, {10, 0}, goal);
    if (path.empty()) continue;
    ++checked;
    std::vector<Point> raw;
    for (const Cell& c : path) raw.push_back(to_point(c));
    const double raw_clear = sampled_clearance(g, raw);
    for (const double clearance : {0.5, 1.0, 2.0}) {
      const std::vector<Point> v = pull_path(g, path, clearance);
      CHECK(sampled_clearance(g, v) >= std::min(clearance, raw_clear) - 1e-9);
      std::vector<Point> s;
      const FreeRef ref(g);
      smooth_vertices(v.data(), v.size(), &ref, clearance, s);
      CHECK(sampled_clearance(g, s) >= std::min(clearance, raw_clear) - 1e-9);
      for (const Point& p : s) CHECK(g(static_cast<int>(std::floor(p.row + 0.5)), static_cast<int>(std::floor(p.col + 0.5))));
      for (std::size_t i = 1; i < s.size(); ++i) CHECK(distance(s[i - 1], s[i]) <= 1.0 + 1e-12);
      CHECK(same(s.front(), to_point(path.front())) && same(s.back(), to_point(path.back())));
    }
  }
  CHECK(checked > 30);
}

TEST(smooth_vertices_rounds_corners_and_falls_back) {
  // Three vertices, an L: the spline cuts the corner at (0, 0) through (0.5, 0.5) and beyond.
  const std::vector<Point> v{{8, 0}, {0, 0}, {0, 8}};
  std::vector<Point> s;
  smooth_vertices(v.data(), v.size(), nullptr, 1.0, s);
  // Segment 1 of the clamped control polygon (P0, P1, P2) = ((8,0), (0,0), (0,8)) at t = 1/2:
  // 1/8 P0 + 3/4 P1 + 1/8 P2 = (1, 1).
  bool mid = false;
  for (const Point& p : s) mid = mid || (std::fabs(p.row - 1) < 1e-12 && std::fabs(p.col - 1) < 1e-12);
  CHECK(mid);
  CHECK(same(s.front(), v.front()) && same(s.back(), v.back()));
  GridU8 g = test::open_grid(10, 10);
  g(2, 2) = 0;  // the curve would pass within 1 cell of this cell: keep the polyline
  const FreeRef ref(g);
  smooth_vertices(v.data(), v.size(), &ref, 1.0, s);
  bool corner = false;
  for (const Point& p : s) corner = corner || same(p, {0, 0});
  CHECK(corner);
  CHECK_THROWS(smooth_vertices(v.data(), v.size(), nullptr, -1.0, s), std::invalid_argument, "clearance");
  const std::vector<Point> bad{{0, 0}, {NAN, 1}};
  CHECK_THROWS(smooth_vertices(bad.data(), bad.size(), nullptr, 1.0, s), std::invalid_argument, "vertices[1]");
}

TEST(shape_path_modes) {
  const GridU8 grid = test::open_grid(50, 50);
  const FreeRef g(grid);
  const std::vector<Cell> path = astar_path(g, {25, 0}, {30, 49});
  std::vector<Point> vertices, smoothed;
  shape_path(path.data(), path.size(), &g, PathMode::kGrid, 1.0, 0, vertices, smoothed);
  CHECK_EQ(vertices.size(), 3u);  // the grid path's inflection points: start, the turn, the goal
  CHECK(std::fabs(los_heading(smoothed.data(), smoothed.size(), {25, 0}, 4.0) - std::atan2(5.0, 49.0)) > 0.5);
  shape_path(path.data(), path.size(), &g, PathMode::kPulled, 1.0, 0, vertices, smoothed);
  CHECK_EQ(vertices.size(), 2u);
  CHECK_NEAR(los_heading(smoothed.data(), smoothed.size(), {25, 0}, 4.0), std::atan2(5.0, 49.0), 1e-12);
  // Forced through a cell inside the path.
  shape_path(path.data(), path.size(), &g, PathMode::kPulled, 1.0, 3, vertices, smoothed);
  CHECK_EQ(vertices.size(), 3u);
  CHECK(same(vertices[1], to_point(path[3])));
  CHECK_THROWS(shape_path(path.data(), path.size(), nullptr, PathMode::kPulled, 1.0, 0, vertices, smoothed),
               std::invalid_argument, "needs the grid");
  const std::vector<Cell> gap{{0, 0}, {0, 2}};
  CHECK_THROWS(pull_path(g, gap), std::invalid_argument, "not 8-adjacent");
  const std::vector<Cell> out{{0, 0}, {-1, 0}};
  CHECK_THROWS(pull_path(g, out), std::out_of_range, "path[1]");
}

TEST(planners_heading_on_an_empty_window_is_the_bearing) {
  const GridU8 g = test::open_grid(50, 50);
  PlannerOptions astar_options;
  astar_options.thinning = false;
  Replanner a(astar_options), at;
  for (int i = 0; i < 196; ++i) {
    // every border cell but the robot's own
    Cell goal = i < 50 ? Cell{0, i} : i < 100 ? Cell{49, i - 50} : i < 148 ? Cell{i - 100 + 1, 49} : Cell{i - 148 + 1, 0};
    if (goal == Cell{25, 0}) continue;
    const double bearing = std::atan2(goal.row - 25.0, static_cast<double>(goal.col));
    CHECK(a.plan(g, {25, 0}, goal) == Branch::kAStar);
    CHECK_NEAR(*a.heading(), bearing, 1e-9);
    CHECK(at.plan(g, {25, 0}, goal) == Branch::kAStar);
    CHECK_NEAR(*at.heading(), bearing, 1e-9);
  }
  CHECK_THROWS(Replanner([] {
                 PlannerOptions o;
                 o.clearance = NAN;
                 return o;
               }()),
               std::invalid_argument, "clearance");
}

TEST(connection_path_is_pulled_through_the_connection_point) {
  GridU8 g = test::open_grid(50, 50);
  for (int r = 19; r < 32; ++r)
    for (int c = 6; c < 12; ++c) g(r, c) = 0;
  Replanner at;
  CHECK(at.plan(g, {25, 0}, {29, 49}, -0.7) == Branch::kConnection);
  const Point r = to_point(*at.connection_point());
  bool through = false;
  for (const Point& p : at.vertices()) through = through || same(p, r);
  CHECK(through);
  CHECK(heading_change(*at.heading(), -0.7) < heading_change(*at.astar_heading(), -0.7));
}

ATSTAR_TEST_MAIN
