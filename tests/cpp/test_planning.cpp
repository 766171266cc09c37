// Unit tests of the AT* building blocks and planners: goal selection,
// B-spline smoothing (eq. 2 by hand), LOS (eq. 7), connection candidates,
// the re-planner's branches, and VFH.

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include "atstar/goal.hpp"
#include "atstar/los.hpp"
#include "atstar/planner.hpp"
#include "atstar/smoothing.hpp"
#include "atstar/vfh.hpp"
#include "alloc_counter.hpp"
#include "check.hpp"
#include "grid_helpers.hpp"

using namespace atstar;


namespace {
bool eq(Cell a, Cell b) { return a == b; }
}  // namespace

TEST(wrap_angle_range) {
  CHECK_NEAR(wrap_angle(kPi), kPi, 1e-15);
  CHECK_NEAR(wrap_angle(-kPi), kPi, 1e-15);
  CHECK_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  CHECK_NEAR(wrap_angle(-7.0), -7.0 + 2 * kPi, 1e-12);
  CHECK_NEAR(heading_change(0.1, -0.1 + 2 * kPi), 0.2, 1e-12);
}

TEST(goal_inside_window) {
  GridU8 g = test::open_grid(10, 10);
  CHECK(eq(*select_goal(g, {5, 0}, {3.2, 6.7}), {3, 7}));
  g(3, 7) = 0;  // the person stands inside an obstacle's inflation
  CHECK(eq(*select_goal(g, {5, 0}, {3.2, 6.7}), {3, 6}));  // nearest walkable cell
  GridU8 blocked = GridU8::Zero(4, 4);
  CHECK(!select_goal(blocked, {0, 0}, {2, 2}).has_value());
}

TEST(goal_outside_window_in_all_directions) {
  const GridU8 g = test::open_grid(11, 11);
  const Cell robot{5, 0};
  CHECK(eq(*select_goal(g, robot, {5, 40}), {5, 10}));    // straight ahead
  CHECK(eq(*select_goal(g, robot, {40, 0}), {10, 0}));    // to the left (row up)
  CHECK(eq(*select_goal(g, robot, {-40, 0}), {0, 0}));    // to the right
  CHECK(eq(*select_goal(g, robot, {5, -40}), {5, 0}));    // behind: leaves through the rear edge
  CHECK(eq(*select_goal(g, robot, {60, 60}), {10, 6}));   // beyond a corner: the top edge first
  CHECK(eq(*select_goal(g, {5, 5}, {100, 100}), {10, 10}));  // exactly through the corner
}

TEST(goal_blocked_border_walks_both_ways) {
  GridU8 g = test::open_grid(9, 9);
  for (int r = 2; r <= 6; ++r) g(r, 8) = 0;  // the far edge blocked around the crossing (4, 8)
  // Counter-clockwise from (4, 8) on the last column is toward higher rows: (7, 8) is reached
  // in 3 steps that way, (1, 8) in 3 steps the other way; the counter-clockwise side wins the tie.
  CHECK(eq(*select_goal(g, {4, 0}, {4, 30}), {7, 8}));
  g(7, 8) = 0;
  CHECK(eq(*select_goal(g, {4, 0}, {4, 30}), {1, 8}));
  GridU8 ring = test::open_grid(6, 6);
  for (int i = 0; i < 6; ++i) ring(0, i) = ring(5, i) = ring(i, 0) = ring(i, 5) = 0;
  CHECK(!select_goal(ring, {2, 2}, {2, 40}).has_value());  // a fully blocked border
  CHECK_THROWS(select_goal(ring, {6, 0}, {1, 1}), std::out_of_range, "robot (6, 0)");
  CHECK_THROWS(select_goal(ring, {1, 1}, {NAN, 1}), std::invalid_argument, "target");
}

TEST(border_cycle_round_trip) {
  for (int rows : {1, 2, 5}) {
    for (int cols : {1, 3, 7}) {
      const int n = border_length(rows, cols);
      for (int i = 0; i < n; ++i) CHECK_EQ(border_index(border_cell(i, rows, cols), rows, cols), i);
    }
  }
  CHECK_EQ(border_length(5, 7), 20);
  CHECK(eq(border_cell(7, 5, 7), {1, 6}));  // after row 0 comes the last column, going up in row
  CHECK_THROWS(border_index({2, 3}, 5, 7), std::invalid_argument, "not on the border");
}

TEST(inflection_points_and_spline_by_hand) {
  const std::vector<Cell> path{{0, 0}, {0, 1}, {0, 2}, {1, 3}, {2, 4}};
  std::vector<Cell> q;
  inflection_points(path.data(), path.size(), q);
  CHECK_EQ(q.size(), 3u);
  CHECK(eq(q[1], {0, 2}));
  const std::vector<Point> s = smooth_path(path);
  // Starts at the start, ends at the goal.
  CHECK_NEAR(s.front().row, 0, 0);
  CHECK_NEAR(s.front().col, 0, 0);
  CHECK_NEAR(s.back().row, 2, 1e-12);
  CHECK_NEAR(s.back().col, 4, 1e-12);
  // The middle segment (P0, P1, P2) = ((0,0), (0,2), (2,4)) has legs 1 and
  // sqrt(2), so 3 intervals; at t = 1/3 eq. 2 gives 2/9 P0 + 13/18 P1 + 1/18 P2
  // = (1/9, 5/3). It is among the samples.
  bool found = false;
  for (const Point& p : s)
    found = found || (std::fabs(p.row - 1.0 / 9) < 1e-12 && std::fabs(p.col - 5.0 / 3) < 1e-12);
  CHECK(found);
  for (std::size_t i = 1; i < s.size(); ++i) CHECK(distance(s[i - 1], s[i]) <= 1.0 + 1e-12);
  CHECK_EQ(smooth_path(std::vector<Cell>{{3, 3}}).size(), 1u);
  CHECK_THROWS(smooth_path(std::vector<Cell>{{0, 0}, {0, 2}}), std::invalid_argument, "not 8-adjacent");
}

TEST(smoothing_keeps_polyline_near_obstacles) {
  // An L: 4 cells up column 0, then 4 along row 0. The spline's middle
  // segment runs from (2, 0) to (0, 2) around the control point (0, 0), and
  // at t = 1/2 passes (0.5, 0.5): the cell (1, 1).
  const std::vector<Cell> path{{4, 0}, {3, 0}, {2, 0}, {1, 0}, {0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}};
  GridU8 g = test::open_grid(5, 5);
  const std::vector<Point> free_curve = smooth_path(path);
  bool cuts = false;
  for (const Point& p : free_curve) cuts = cuts || (std::fabs(p.row - 0.5) < 1e-12 && std::fabs(p.col - 0.5) < 1e-12);
  CHECK(cuts);
  g(1, 1) = 0;
  const FreeRef ref(g);
  const std::vector<Point> s = smooth_path(path, &ref);
  for (const Point& p : s) CHECK(g(static_cast<int>(std::floor(p.row + 0.5)), static_cast<int>(std::floor(p.col + 0.5))) == 1);
  bool corner = false;
  for (const Point& p : s) corner = corner || (p.row == 0.0 && p.col == 0.0);
  CHECK(corner);  // the raw polyline passes through the inflection point itself
  for (std::size_t i = 1; i < s.size(); ++i) CHECK(distance(s[i - 1], s[i]) <= 1.0 + 1e-12);
}

TEST(los_straight_lines_and_short_paths) {
  for (int k = 0; k < 8; ++k) {
    const double a = k * kPi / 4;
    std::vector<Point> pts;
    for (int i = 0; i <= 10; ++i) pts.push_back(Point{20 + i * std::sin(a), 20 + i * std::cos(a)});
    const Point p = los_point(pts.data(), pts.size(), {20, 20}, 4.0);
    CHECK_NEAR(distance(p, {20, 20}), 4.0, 1e-9);
    CHECK_NEAR(heading_change(los_heading(pts.data(), pts.size(), {20, 20}, 4.0), a), 0.0, 1e-9);
  }
  const std::vector<Point> short_path{{0, 0}, {1, 1}};
  CHECK_NEAR(los_point(short_path.data(), 2, {0, 0}, 4.0).col, 1.0, 0);  // never leaves: its end
  // Leaves the circle, comes back: the first crossing counts.
  const std::vector<Point> back{{0, 0}, {0, 5}, {0, 0}, {0, -9}};
  CHECK_NEAR(los_point(back.data(), 4, {0, 0}, 4.0).col, 4.0, 1e-12);
  CHECK_THROWS(los_point(back.data(), 4, {0, 0}, 0.0), std::invalid_argument, "lookahead");
  CHECK_THROWS(los_point(back.data(), 0, {0, 0}, 4.0), std::invalid_argument, "empty");
}

TEST(candidates_one_per_run) {
  GridU8 sk = GridU8::Zero(11, 11);
  for (int c = 0; c < 11; ++c) sk(5, c) = 1;  // a horizontal skeleton line through the robot row
  for (int r = 0; r < 11; ++r) sk(r, 8) = 1;  // and a vertical one
  const std::vector<Cell> c = connection_candidates(sk, {5, 0}, 4.0);
  CHECK_EQ(c.size(), 1u);
  CHECK(eq(c[0], {5, 4}));
  const std::vector<Cell> c2 = connection_candidates(sk, {5, 5}, 3.0);
  // crossings: (5, 2) west, (5, 8) east (the vertical line meets the circle there too)
  CHECK(c2.size() >= 2u);
  CHECK_THROWS(connection_candidates(sk, {11, 0}, 4.0), std::out_of_range, "robot");
}

TEST(replanner_branches) {
  GridU8 g = test::open_grid(30, 30);
  Replanner astar_only(PlannerOptions{4.0, 0.5, false});
  CHECK(astar_only.plan(g, {15, 0}, {15, 29}, 1.0) == Branch::kAStar);  // A* never re-plans
  Replanner at;
  CHECK(at.plan(g, {15, 0}, {15, 29}) == Branch::kAStar);          // no previous heading
  CHECK(at.plan(g, {15, 0}, {15, 29}, 0.2) == Branch::kAStar);     // within the threshold
  CHECK_NEAR(*at.heading(), 0.0, 1e-12);
  CHECK(!at.thinned());
  // Open space, a big heading change: the skeleton offers nothing better: fallback.
  const Branch b = at.plan(g, {15, 0}, {15, 29}, 1.4);
  CHECK(b == Branch::kFallback || b == Branch::kConnection);
  CHECK(at.thinned());
  GridU8 wall = g;
  for (int r = 0; r < 30; ++r) wall(r, 20) = 0;
  CHECK(at.plan(wall, {15, 0}, {15, 29}, 0.0) == Branch::kNoPath);
  CHECK(at.path().empty() && !at.heading());
  CHECK_THROWS(at.plan(g, {15, 0}, {15, 29}, NAN), std::invalid_argument, "prev_heading");
  CHECK_THROWS(Replanner(PlannerOptions{0.0}), std::invalid_argument, "lookahead");
  CHECK_THROWS(Replanner(PlannerOptions{4.0, -1.0}), std::invalid_argument, "heading_threshold");
}

TEST(replanner_with_a_cost_grid) {
  // A box ahead, both sides equally long: a cost grid that makes rows < 25 dear sends every
  // search (the plain path and the connection legs) the other way.
  GridU8 g = test::open_grid(50, 50);
  for (int r = 18; r < 33; ++r)
    for (int c = 10; c < 16; ++c) g(r, c) = 0;
  atstar::GridF64 ones = atstar::GridF64::Ones(50, 50);
  atstar::GridF64 right = ones;
  for (int r = 0; r < 25; ++r)
    for (int c = 0; c < 50; ++c) right(r, c) = 3.0;
  Replanner plain, weighted;
  CHECK(plain.plan(g, {25, 0}, {25, 49}) == Branch::kAStar);
  CHECK(weighted.plan(g, ones, {25, 0}, {25, 49}) == Branch::kAStar);
  CHECK_NEAR(atstar::path_length(weighted.path()), atstar::path_length(plain.path()), 1e-9);
  CHECK(weighted.plan(g, right, {25, 0}, {25, 49}) == Branch::kAStar);
  for (const Cell& c : weighted.path()) CHECK(c.row >= 25);
  // Heading into the dear side (negative: toward row 0): AT* re-plans.
  const Branch b = weighted.plan(g, right, {25, 0}, {25, 49}, -0.9);
  CHECK(b == Branch::kConnection || b == Branch::kFallback);
  CHECK_THROWS(weighted.plan(g, atstar::GridF64::Ones(3, 3), {25, 0}, {25, 49}), std::invalid_argument, "cost: shape");
}

TEST(connection_branch_and_no_allocation_on_reuse) {
  GridU8 g = test::open_grid(50, 50);
  for (int r = 19; r < 32; ++r)
    for (int c = 6; c < 12; ++c) g(r, c) = 0;  // an obstacle ahead: passages fork near the robot
  Replanner at;
  CHECK(at.plan(g, {25, 0}, {29, 49}) == Branch::kAStar);
  CHECK(*at.heading() > 0.5);
  CHECK(at.plan(g, {25, 0}, {29, 49}, -0.7) == Branch::kConnection);
  CHECK(*at.heading() < 0);
  CHECK(heading_change(*at.heading(), -0.7) < heading_change(*at.astar_heading(), -0.7));
  CHECK(at.connection_point().has_value());
  CHECK(at.candidates().size() >= 2u);
  const long before = g_allocations.load();
  for (int i = 0; i < 3; ++i) {
    CHECK(at.plan(g, {25, 0}, {29, 49}, -0.7) == Branch::kConnection);
    CHECK(at.plan(g, {25, 0}, {29, 49}) == Branch::kAStar);
  }
  CHECK_EQ(g_allocations.load() - before, 0L);
}

TEST(vfh_heading_and_histogram) {
  GridU8 g = test::open_grid(21, 21);
  VFHOptions o;
  CHECK_NEAR(*vfh_heading(g, {10, 0}, {10, 40}, o), 5.0 * kPi / 180, 1e-12);  // free: centre of sector 0
  for (int r = 5; r <= 15; ++r) g(r, 4) = 0;  // a wall ahead
  std::vector<double> h;
  const auto heading = vfh_heading(g, {10, 0}, {10, 40}, o, &h);
  CHECK(h[0] > o.threshold && h[34] > o.threshold && h[35] > o.threshold);
  CHECK(heading.has_value());
  CHECK(std::fabs(*heading) > 40.0 * kPi / 180);  // steers around the wall
  CHECK_THROWS(vfh_heading(g, {10, 0}, {10, 40}, VFHOptions{20.0, 7.0}), std::invalid_argument, "sector_deg");
  VFHOptions raw;
  raw.smoothing = 0;
  // Unsmoothed, the empty sector 35 between the wall's cells at 0 and -14 degrees reads as a gap.
  CHECK_NEAR(*vfh_heading(g, {10, 0}, {10, 40}, raw), -5.0 * kPi / 180, 1e-12);
}

ATSTAR_TEST_MAIN
