// Unit tests of the follower's perception core (perception.hpp): a scan's
// points (REP-117), the obstacle memory, the person's clearing and the window.

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "atstar/detail/view_cone.hpp"
#include "atstar/perception.hpp"
#include "check.hpp"

using namespace atstar;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ScanView view_of(const std::vector<double>& ranges, double angle_min, double increment, double range_min,
                 double range_max) {
  ScanView s;
  s.ranges = ranges.data();
  s.count = ranges.size();
  s.angle_min = angle_min;
  s.angle_increment = increment;
  s.range_min = range_min;
  s.range_max = range_max;
  return s;
}

}  // namespace

TEST(scan_points_follow_rep117_and_the_laser_pose) {
  const std::vector<double> ranges = {1.0, kInf, -kInf, NAN, 9.0, 0.05, 2.0};
  const ScanView s = view_of(ranges, -kPi / 2, kPi / 6, 0.1, 8.0);
  std::vector<double> xy;
  std::vector<std::int64_t> beams;
  const double origin[3] = {0.0, 0.0, 0.0};
  CHECK_EQ(scan_points(s, origin, xy, beams), std::size_t{3});
  CHECK(beams == (std::vector<std::int64_t>{0, 2, 6}));  // a return, too close (at range_min), a return
  CHECK_NEAR(xy[0], 0.0, 1e-12);
  CHECK_NEAR(xy[1], -1.0, 1e-12);
  CHECK_NEAR(xy[2], 0.1 * std::cos(-kPi / 6), 1e-12);
  CHECK_NEAR(xy[5], 2.0, 1e-12);
  const double mounted[3] = {0.2, 0.1, kPi / 2};  // 0.2 m ahead, 0.1 m left, looking left
  xy.clear();
  beams.clear();
  scan_points(s, mounted, xy, beams);
  CHECK_NEAR(xy[0], 1.2, 1e-12);
  CHECK_NEAR(xy[1], 0.1, 1e-12);
}

// One laser at the robot's centre seeing [lo, hi] (radians, laser frame).
LaserView centred(double lo, double hi) {
  LaserView v;
  v.fov_low = lo;
  v.fov_high = hi;
  return v;
}

TEST(perception_remembers_what_it_passed_and_forgets_it) {
  PerceptionOptions o;
  Perception p(o);
  GridU8 out(o.window.cells, o.window.cells);
  std::vector<double> obstacles;
  const double left[2] = {0.0, 0.6};  // 0.6 m to the left, in view now
  const LaserView front = centred(-kPi / 2, kPi / 2), all = centred(-kPi, kPi);
  p.build(left, 1, nullptr, &front, 1, out, obstacles);
  CHECK_EQ(obstacles.size(), std::size_t{2});
  p.carry(0.2, 0.0, 0.0, 0.1);  // drove 0.2 m on: now behind-left, outside the field of view
  std::vector<double> old;
  CHECK_EQ(p.old_points(0.1, old), std::size_t{1});
  CHECK_NEAR(old[0], -0.2, 1e-12);
  CHECK_NEAR(old[1], 0.6, 1e-12);
  p.build(nullptr, 0, nullptr, &front, 1, out, obstacles);
  CHECK_EQ(obstacles.size(), std::size_t{2});  // remembered and rasterised
  CHECK(out(o.window.cells / 2 + 6, 0) == 0);  // 0.15 m from the point: within the inflation
  // with a wider field of view the laser would see it: not remembered then
  p.build(nullptr, 0, nullptr, &all, 1, out, obstacles);
  CHECK(obstacles.empty());
  // a quarter turn to the left in place: the point is now ahead, a little to the left
  p.carry(0.0, 0.0, kPi / 2, 0.1);
  old.clear();
  p.old_points(0.0, old);
  CHECK_NEAR(old[0], 0.6, 1e-12);
  CHECK_NEAR(old[1], 0.2, 1e-12);
  for (int k = 0; k < 10; ++k) p.carry(0.0, 0.0, 0.0, 0.1);
  old.clear();
  CHECK_EQ(p.old_points(0.0, old), std::size_t{0});  // forgotten after max(memory, static_after)
  CHECK(p.points().empty() && p.ages().empty() && p.person_flags().empty());
}

TEST(perception_clears_the_person_but_never_around_them_twice) {
  PerceptionOptions o;
  Perception p(o);
  GridU8 out(o.window.cells, o.window.cells);
  std::vector<double> obstacles;
  // the person's arc 2 m ahead, and a box face beside them 1 m further left
  const double pts[8] = {2.0, -0.1, 2.0, 0.1, 2.0, 1.2, 2.0, 1.3};
  const std::int64_t mine[1] = {-4};  // numpy-style index: the first point
  PersonView person;
  person.x = 2.3;
  person.y = 0.0;
  person.points = mine;
  person.count = 1;
  const LaserView front = centred(-kPi / 2, kPi / 2);
  p.build(pts, 4, &person, &front, 1, out, obstacles);
  CHECK_EQ(obstacles.size(), std::size_t{4});  // the box's two points; the person's (index and radius) cleared
  CHECK_NEAR(obstacles[1], 1.2, 0.0);
  CHECK(p.person_flags()[0] && p.person_flags()[1] && !p.person_flags()[2]);
  // remembered person points are never rasterised again, even outside the field of view
  p.carry(0.0, 0.0, kPi, 0.1);  // turned around: everything is behind now
  p.build(nullptr, 0, nullptr, &front, 1, out, obstacles);
  CHECK_EQ(obstacles.size(), std::size_t{4});
  const std::int64_t outside[1] = {4};
  person.points = outside;
  CHECK_THROWS(p.build(pts, 4, &person, &front, 1, out, obstacles), std::out_of_range, "person points");
  LaserView broken = front;
  broken.yaw = NAN;
  CHECK_THROWS(p.build(pts, 4, nullptr, &broken, 1, out, obstacles), std::invalid_argument, "laser view");
  PerceptionOptions bad;
  bad.memory = 0.0;
  CHECK_THROWS(Perception{bad}, std::invalid_argument, "memory");
  bad = PerceptionOptions{};
  bad.window.cells = 2;
  CHECK_THROWS(Perception{bad}, std::invalid_argument, "cells");
}

TEST(perception_window_is_rasterize_window_of_its_obstacles) {
  PerceptionOptions o;
  Perception p(o);
  GridU8 out(o.window.cells, o.window.cells), want(o.window.cells, o.window.cells);
  std::vector<double> obstacles;
  std::vector<double> pts;
  for (int i = 0; i < 40; ++i) {
    pts.push_back(0.5 + 0.1 * i);
    pts.push_back(std::sin(i * 0.7) * 2.0);
  }
  const LaserView front = centred(-kPi / 2, kPi / 2);
  const double nearest = p.build(pts.data(), 40, nullptr, &front, 1, out, obstacles);
  const double want_nearest = rasterize_window(obstacles.data(), obstacles.size() / 2, o.window, want);
  CHECK(out == want);
  CHECK_EQ(nearest, want_nearest);
}

TEST(perception_remembers_only_what_no_laser_sees) {
  // a front laser (180 deg at the centre) and a rear one (180 deg, 0.2 m behind, looking back)
  PerceptionOptions o;
  Perception p(o);
  GridU8 out(o.window.cells, o.window.cells);
  std::vector<double> obstacles;
  LaserView views[2] = {centred(-kPi / 2, kPi / 2), centred(-kPi / 2, kPi / 2)};
  views[1].x = -0.2;
  views[1].yaw = kPi;
  const double beside[2] = {0.0, 0.5};  // to the left: the front laser sees it
  p.build(beside, 1, nullptr, views, 1, out, obstacles);
  p.carry(0.3, 0.0, 0.0, 0.1);  // now at (-0.3, 0.5): behind the front laser's view
  p.build(nullptr, 0, nullptr, views, 1, out, obstacles);
  CHECK_EQ(obstacles.size(), std::size_t{2});  // front laser only: remembered
  p.build(nullptr, 0, nullptr, views, 2, out, obstacles);
  CHECK(obstacles.empty());  // the rear laser sees there now: what it sees (nothing) stands
}

ATSTAR_TEST_MAIN

// Perception::build's field-of-view test of the remembered points (detail::ViewCone, which skips the
// atan2 for points clearly inside or outside) decides every point as the bearing test it replaced:
// seeded views (one laser ahead, mounted off-centre and turned, narrow, 270 degrees, 360 degrees, the
// bounds given either way round) against random points, and against points on each edge of the field
// of view and 1e-15 .. 1e-3 rad to either side of it, the laser's own position among them.
TEST(view_cone_decides_every_point_as_the_bearing_test) {
  std::mt19937_64 rng(30);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<LaserView> views = {centred(-kPi / 2, kPi / 2), centred(kPi / 2, -kPi / 2), centred(-kPi, kPi),
                                  centred(-0.75 * kPi, 0.75 * kPi), centred(-0.01, 0.01), centred(0.0, 0.0)};
  for (int k = 0; k < 40; ++k) {
    LaserView v;
    v.x = 0.3 * u(rng);
    v.y = 0.3 * u(rng);
    v.yaw = kPi * u(rng);
    v.fov_low = kPi * u(rng);
    v.fov_high = v.fov_low + 1.2 * kPi * (u(rng) + 1.0);
    views.push_back(v);
  }
  std::size_t checked = 0, inside = 0;
  for (const LaserView& v : views) {
    const detail::ViewCone cone(v);
    auto same = [&](double x, double y) {
      const bool want = detail::in_view_by_bearing(v, x, y);
      CHECK(cone.contains(x, y) == want);
      ++checked;
      inside += want ? 1 : 0;
    };
    for (int k = 0; k < 2000; ++k) same(8.0 * u(rng), 8.0 * u(rng));
    same(v.x, v.y);
    for (const double edge : {v.fov_low, v.fov_high}) {
      for (const double off : {0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-10, -1e-10, 1e-9, -1e-9, 1e-8, -1e-8, 1e-6,
                               -1e-6, 1e-3, -1e-3}) {
        for (const double r : {0.05, 1.0, 7.5}) {
          const double a = v.yaw + edge + off;
          same(v.x + r * std::cos(a), v.y + r * std::sin(a));
        }
      }
    }
  }
  CHECK(inside > checked / 10 && inside < checked * 9 / 10);  // both answers were asked for
}
