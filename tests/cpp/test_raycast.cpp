// Unit tests of the simulator's ray casting (raycast.hpp): rays against
// segments and circles, and against a grid map's squares, checked against a
// brute-force reference in world coordinates.

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "atstar/raycast.hpp"
#include "atstar/frames.hpp"
#include "check.hpp"

using namespace atstar;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double one_ray(double ox, double oy, double angle, const std::vector<double>& segments,
               const std::vector<double>& circles, double max_range = kInf) {
  double out = 0.0;
  cast_rays(ox, oy, &angle, 1, segments.data(), segments.size() / 4, circles.data(), circles.size() / 3, max_range,
            &out);
  return out;
}

// '#' marks an obstacle (nonzero); row 0 is the top row.
GridU8 obstacles_from(const std::vector<std::string>& rows) {
  GridU8 g(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.at(0).size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c)
      g(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c] == '#' ? 1 : 0;
  return g;
}

double grid_ray(const GridU8& g, const MapPose& pose, double ox, double oy, double angle, double max_range = kInf) {
  double out = 0.0;
  cast_rays_grid(ox, oy, &angle, 1, g, pose, max_range, &out);
  return out;
}

// Brute force: every obstacle cell as a square in the world (its corners from the map pose),
// 0 when the origin is inside one, else the nearest crossing of a square's edge.
double reference(const GridU8& g, const MapPose& p, double ox, double oy, double angle, double max_range) {
  const double cs = std::cos(p.yaw), sn = std::sin(p.yaw), dx = std::cos(angle), dy = std::sin(angle);
  const auto rows = static_cast<int>(g.rows());
  double best = kInf;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < g.cols(); ++c) {
      if (!g(r, c)) continue;
      const double mx[4] = {c * p.resolution, (c + 1) * p.resolution, (c + 1) * p.resolution, c * p.resolution};
      const double y0 = (rows - 1 - r) * p.resolution, y1 = (rows - r) * p.resolution;
      const double my[4] = {y0, y0, y1, y1};
      double wx[4], wy[4];
      for (int k = 0; k < 4; ++k) {
        wx[k] = p.x + cs * mx[k] - sn * my[k];
        wy[k] = p.y + sn * mx[k] + cs * my[k];
      }
      bool inside = true;
      for (int k = 0; k < 4; ++k) {
        const int n = (k + 1) % 4;
        inside &= (wx[n] - wx[k]) * (oy - wy[k]) - (wy[n] - wy[k]) * (ox - wx[k]) >= 0;  // counter-clockwise
      }
      if (inside) return 0.0;
      for (int k = 0; k < 4; ++k) {
        const int n = (k + 1) % 4;
        const double ex = wx[n] - wx[k], ey = wy[n] - wy[k], ax = wx[k] - ox, ay = wy[k] - oy;
        const double den = dx * ey - dy * ex;
        if (std::fabs(den) < 1e-15) continue;
        const double t = (ax * ey - ay * ex) / den, u = (ax * dy - ay * dx) / den;
        if (t >= 0 && u >= 0 && u <= 1) best = std::min(best, t);
      }
    }
  return best <= max_range ? best : kInf;
}

}  // namespace

TEST(rays_against_segments_and_circles) {
  const std::vector<double> box = {2.5, -2, 2.5, 2, 2.5, 2, 3.5, 2, 3.5, 2, 3.5, -2, 3.5, -2, 2.5, -2};
  CHECK_NEAR(one_ray(0, 0, 0.0, box, {}), 2.5, 1e-12);
  CHECK_NEAR(one_ray(0, 0, kPi / 6, box, {}), 2.5 / std::cos(kPi / 6), 1e-12);
  CHECK(std::isinf(one_ray(0, 0, kPi, box, {})));                    // behind
  CHECK(std::isinf(one_ray(0, 0, 0.0, box, {}, 2.4)));               // beyond max_range
  CHECK_NEAR(one_ray(0, 0, std::atan2(2, 2.5), box, {}), std::hypot(2, 2.5), 1e-12);  // the corner counts
  CHECK(std::isinf(one_ray(0, 2, 0.0, {1, 2, 3, 2}, {})));            // along a segment: never hit
  const std::vector<double> disc = {0, 2, 0.5};
  CHECK_NEAR(one_ray(0, 0, kPi / 2, {}, disc), 1.5, 1e-12);
  CHECK_NEAR(one_ray(0, 2, 0.0, {}, disc), 0.5, 1e-12);               // from inside: the exit
  CHECK_NEAR(one_ray(0, 0, kPi / 2, box, disc), 1.5, 1e-12);          // the nearer of both
  CHECK(std::isinf(one_ray(0, 0, -kPi / 2, {}, disc)));
  CHECK(std::isinf(one_ray(0, 0, NAN, box, disc)));
  std::vector<double> out(3, 0.0);
  const double angles[3] = {0.0, kPi / 2, 1.0};
  cast_rays(0, 0, angles, 3, nullptr, 0, nullptr, 0, 8.0, out.data());  // nothing: no returns
  CHECK(std::isinf(out[0]) && std::isinf(out[1]) && std::isinf(out[2]));
}

TEST(grid_rays_hit_the_first_square_touched) {
  // 4 x 6 map of 1 m cells, origin at the world origin: cell (row, col) covers x in [col, col + 1],
  // y in [3 - row, 4 - row].
  const GridU8 g = obstacles_from({
      "......",
      "....#.",
      "......",
      "##....",
  });
  MapPose p;
  CHECK_NEAR(grid_ray(g, p, 0.5, 2.5, 0.0), 3.5, 1e-12);            // along row 1 to the square at col 4
  CHECK(std::isinf(grid_ray(g, p, 0.5, 2.5, 0.0, 3.4)));            // beyond max_range
  CHECK_NEAR(grid_ray(g, p, 0.5, 2.5, 0.0, 3.5), 3.5, 1e-12);       // at max_range: still a return
  CHECK(std::isinf(grid_ray(g, p, 0.5, 3.5, 0.0)));                 // row 0 is empty; nothing beyond the map
  CHECK_NEAR(grid_ray(g, p, 0.5, 1.0, 0.0), 0.0, 0.0);              // on the top edge of (3, 0): touching is a hit
  CHECK_NEAR(grid_ray(g, p, -1.0, 1.0, 0.0), 1.0, 1e-12);           // along that edge, toward the square
  CHECK_NEAR(grid_ray(g, p, 3.0, 2.0, 0.0), 1.0, 1e-12);            // along the bottom edge of (1, 4)
  CHECK_NEAR(grid_ray(g, p, 0.0, 3.0, 0.0), 4.0, 1e-12);            // along the top edge of (1, 4)
  CHECK(std::isinf(grid_ray(g, p, 0.0, 4.0, 0.0)));                 // along the map's top edge: row 0 is empty
  CHECK(std::isinf(grid_ray(g, p, 4.5, 0.5, -kPi / 2)));            // down off the map: nothing there
  CHECK_NEAR(grid_ray(g, p, 4.5, 1.5, kPi / 2), 0.5, 1e-12);        // up into (1, 4) from below
  CHECK_NEAR(grid_ray(g, p, 0.5, 0.5, 0.3), 0.0, 0.0);              // from inside an obstacle square: 0
  CHECK_NEAR(grid_ray(g, p, -2.0, 2.5, 0.0), 6.0, 1e-12);           // from outside the map
  CHECK(std::isinf(grid_ray(g, p, 0.5, 2.5, NAN)));
}

TEST(grid_rays_equal_a_brute_force_reference) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int hits = 0, total = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // small grids, and larger sparse ones whose empty 8 x 8 blocks the caster steps over
    const bool large = trial % 5 == 0;
    const int rows = large ? 40 + trial : 5 + trial % 13, cols = large ? 50 + trial / 2 : 4 + (trial * 7) % 17;
    GridU8 g(rows, cols);
    const double density = large ? 0.002 + 0.02 * unit(rng) : 0.05 + 0.3 * unit(rng);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) g(r, c) = unit(rng) < density ? 1 : 0;
    MapPose p;
    p.resolution = 0.05 + unit(rng);
    p.x = -3 + 6 * unit(rng);
    p.y = -3 + 6 * unit(rng);
    p.yaw = trial % 3 == 0 ? 0.0 : -kPi + 2 * kPi * unit(rng);
    const double max_range = trial % 4 == 0 ? kInf : 2 + 10 * unit(rng) * p.resolution;
    for (int k = 0; k < 40; ++k) {
      // origins on and around the map
      const double mx = (-0.3 + 1.6 * unit(rng)) * cols * p.resolution, my = (-0.3 + 1.6 * unit(rng)) * rows * p.resolution;
      const double ox = p.x + std::cos(p.yaw) * mx - std::sin(p.yaw) * my;
      const double oy = p.y + std::sin(p.yaw) * mx + std::cos(p.yaw) * my;
      const double a = -kPi + 2 * kPi * unit(rng);
      const double got = grid_ray(g, p, ox, oy, a, max_range), want = reference(g, p, ox, oy, a, max_range);
      ++total;
      if (std::isinf(want)) {
        CHECK(std::isinf(got));
      } else {
        ++hits;
        CHECK_NEAR(got, want, 1e-9);
      }
    }
  }
  CHECK(hits > total / 4 && hits < total);  // the cases do hit and miss
}

TEST(grid_rays_bad_input) {
  const GridU8 g = obstacles_from({"#."});
  MapPose p;
  p.resolution = 0.0;
  CHECK_THROWS(grid_ray(g, p, 0, 0, 0), std::invalid_argument, "resolution");
  p = MapPose{};
  p.yaw = NAN;
  CHECK_THROWS(grid_ray(g, p, 0, 0, 0), std::invalid_argument, "map origin");
  p = MapPose{};
  CHECK_THROWS(grid_ray(g, p, NAN, 0, 0), std::invalid_argument, "origin");
  CHECK_THROWS(grid_ray(g, p, 0, 0, 0, -1.0), std::invalid_argument, "max_range");
  GridU8 empty(0, 3);
  CHECK_THROWS(grid_ray(empty, p, 0, 0, 0), std::invalid_argument, "obstacles");
}

TEST(swept_polygon_clearance_is_the_least_distance_along_the_segment) {
  // a unit square [0, 1] x [0, 1]
  const std::vector<double> seg = {0, 0, 1, 0, 1, 0, 1, 1, 1, 1, 0, 1, 0, 1, 0, 0};
  const std::int32_t ends[1] = {4};
  // passing the corner (1, 1) diagonally: the nearest point is inside the segment, not at an end
  const double d = swept_polygon_clearance(2.0, 1.0, 1.0, 2.0, seg.data(), ends, 1);
  CHECK_NEAR(d, std::sqrt(0.5), 1e-12);
  CHECK(std::min(signed_clearance(2.0, 1.0, seg.data(), ends, 1, nullptr, 0),
                 signed_clearance(1.0, 2.0, seg.data(), ends, 1, nullptr, 0)) > d + 0.2);  // the ends are farther
  CHECK_EQ(swept_polygon_clearance(-1.0, 0.5, 2.0, 0.5, seg.data(), ends, 1), 0.0);  // through it
  CHECK_EQ(swept_polygon_clearance(1.5, 0.5, 0.9, 0.5, seg.data(), ends, 1), 0.0);   // into it
  CHECK_NEAR(swept_polygon_clearance(0.5, 0.4, 0.5, 0.6, seg.data(), ends, 1), -0.4, 1e-12);  // starts inside
  CHECK_NEAR(swept_polygon_clearance(3.0, 0.5, 3.0, 0.5, seg.data(), ends, 1), 2.0, 1e-12);   // standing still
  CHECK(std::isinf(swept_polygon_clearance(0, 0, 1, 1, seg.data(), ends, 0)));
  // random segments against dense sampling
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  for (int k = 0; k < 500; ++k) {
    const double x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng);
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 2000; ++i) {
      const double t = i / 2000.0;
      sampled = std::min(sampled, signed_clearance(x0 + t * (x1 - x0), y0 + t * (y1 - y0), seg.data(), ends, 1,
                                                   nullptr, 0));
    }
    const double got = swept_polygon_clearance(x0, y0, x1, y1, seg.data(), ends, 1);
    if (signed_clearance(x0, y0, seg.data(), ends, 1, nullptr, 0) < 0) {
      CHECK(got < 0);
    } else if (sampled > 1e-3) {
      CHECK(got <= sampled + 1e-12 && got > sampled - 3e-3);  // exact, the sampling a little above it
    } else {
      CHECK(got < 3e-3);
    }
  }
}

TEST(visible_fraction_counts_the_rays_that_reach_each_body) {
  // three bodies of 0.3 m: one 4 m ahead, one 2 m ahead in front of it, one 2 m ahead and 1 m left
  const double bodies[] = {4.0, 0.0, 0.3, 2.0, 0.0, 0.3, 2.0, 1.0, 0.3};
  const double offsets[] = {-0.8, -0.4, 0.0, 0.4, 0.8};
  double out[3];
  visible_fraction(0.0, 0.0, bodies, 3, offsets, 5, nullptr, 0, bodies, 3, 8.0, out);
  CHECK_EQ(out[0], 0.0);  // hidden behind the second, wholly
  CHECK_EQ(out[1], 1.0);  // its own disc is where its rays end: not in the way
  CHECK_EQ(out[2], 1.0);
  // a wall segment across the left one's right half
  const double wall[] = {1.5, 0.75, 1.5, 1.05};
  visible_fraction(0.0, 0.0, bodies, 3, offsets, 5, wall, 1, bodies, 3, 8.0, out);
  CHECK(out[2] > 0.0 && out[2] < 1.0);
  CHECK_EQ(out[1], 1.0);
  // beyond max_range, or with the origin inside a body: not seen
  visible_fraction(0.0, 0.0, bodies, 3, offsets, 5, nullptr, 0, bodies, 3, 3.0, out);
  CHECK_EQ(out[0], 0.0);
  const double around[] = {0.1, 0.0, 0.3};
  visible_fraction(0.0, 0.0, around, 1, offsets, 5, nullptr, 0, nullptr, 0, 8.0, out);
  CHECK_EQ(out[0], 0.0);
}

TEST(closest_approach_over_pieces_against_moving_bodies) {
  // the robot drives along x from (-2, 0) to (2, 0) in two pieces; body 0 stands at (0, 1), body 1
  // walks from (1, -1) to (1, 1) (at (1, 0) halfway through the second piece), body 2 moves with the robot
  const double robot[] = {-2.0, 0.0, 0.0, 0.0, 2.0, 0.0};
  const double bodies[] = {0.0, 1.0, 1.0, -3.0, -2.0, 3.0,   // instant 0
                           0.0, 1.0, 1.0, -1.0, 0.0, 3.0,    // instant 1
                           0.0, 1.0, 1.0, 1.0, 2.0, 3.0};    // instant 2
  const double reach[] = {0.5, 0.3, 4.0};
  double distance[6], onset[6];
  closest_approach(robot, 2, bodies, 3, reach, distance, onset);
  CHECK_EQ(distance[0], 1.0);  // piece 0 ends beneath the standing body
  CHECK_EQ(onset[0], 1.0);     // never within 0.5 of it
  CHECK_EQ(distance[3], 1.0);
  CHECK_EQ(distance[4], 0.0);  // piece 1: robot and walker meet at (1, 0)
  CHECK_NEAR(onset[4], 0.5 - 0.3 / std::sqrt(8.0), 1e-12);  // closing at sqrt(8) per piece
  CHECK_EQ(distance[2], 3.0);  // no relative motion: the distance stands
  CHECK_EQ(onset[2], 0.0);     // within reach from the start
  CHECK_EQ(onset[5], 0.0);
}

ATSTAR_TEST_MAIN
