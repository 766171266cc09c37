// Unit tests of the safety layer (safety.hpp): the footprint, the times before
// collision (closed form against a brute-force rollout), the vehicle limits, the
// check and the collision monitor.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "atstar/safety.hpp"
#include "check.hpp"

using namespace atstar;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

PointsView view(const std::vector<double>& xy) { return PointsView{xy.data(), xy.size() / 2}; }

struct People {
  std::vector<double> xy, radius;
  std::vector<std::uint8_t> followed;
  std::size_t steps = 0;
  double step = 0.1;
  // one person from (x, y) walking at (vx, vy) for `steps` predictions
  void add(double x, double y, double vx, double vy, double r, bool follow, std::size_t k = 31) {
    steps = k;
    for (std::size_t i = 0; i < k; ++i) {
      xy.push_back(x + vx * step * static_cast<double>(i));
      xy.push_back(y + vy * step * static_cast<double>(i));
      radius.push_back(r);
    }
    followed.push_back(follow ? 1 : 0);
  }
  PeopleView view() const {
    return PeopleView{xy.data(), radius.data(), followed.data(), followed.size(), steps, step};
  }
};

// The first time (s) a disc of radius rho about the robot's centre, driving (v, omega), touches (px, py):
// a brute-force rollout at 0.1 ms, the independent oracle of the closed form.
double brute_time(double v, double omega, double px, double py, double rho, double horizon) {
  for (double t = 0.0; t <= horizon; t += 1e-4) {
    double x, y;
    if (std::fabs(omega) > 1e-9) {
      x = v / omega * std::sin(omega * t);
      y = v / omega * (1.0 - std::cos(omega * t));
    } else {
      x = v * t;
      y = 0.0;
    }
    if (std::hypot(px - x, py - y) <= rho) return t;
  }
  return kInf;
}

SafetyOptions options() {
  SafetyOptions o;
  o.horizon = 3.0;
  return o;
}

}  // namespace

TEST(footprint_disc_and_polygon) {
  Footprint disc(0.25);
  CHECK(disc.is_disc());
  CHECK_NEAR(disc.distance(1.0, 0.0), 0.75, 1e-12);
  CHECK_NEAR(disc.distance(0.0, 0.0), -0.25, 1e-12);
  const std::vector<double> square = {0.3, 0.2, -0.3, 0.2, -0.3, -0.2, 0.3, -0.2};
  Footprint box(square.data(), 4);
  CHECK(!box.is_disc());
  CHECK_NEAR(box.reach(), std::hypot(0.3, 0.2), 1e-12);
  CHECK_NEAR(box.distance(1.0, 0.0), 0.7, 1e-12);
  CHECK_NEAR(box.distance(0.0, 0.5), 0.3, 1e-12);
  CHECK_NEAR(box.distance(0.0, 0.0), -0.2, 1e-12);
  CHECK_NEAR(box.distance(1.3, 1.2), std::hypot(1.0, 1.0), 1e-12);
  CHECK_THROWS(Footprint(0.0), std::invalid_argument, "footprint radius");
  CHECK_THROWS(Footprint(square.data(), 2), std::invalid_argument, "at least 3 vertices");
  const std::vector<double> away = {1.0, 1.0, 2.0, 1.0, 2.0, 2.0};
  CHECK_THROWS(Footprint(away.data(), 3), std::invalid_argument, "must lie inside");
  // The safety layer's footprint is the one footprint type: a self-crossing polygon is refused here too.
  const std::vector<double> bowtie = {0.3, 0.2, -0.3, -0.2, -0.3, 0.2, 0.3, -0.2};
  CHECK_THROWS(Footprint(bowtie.data(), 4), std::invalid_argument, "cross or touch");
}

TEST(closed_form_times_match_a_brute_force_rollout) {
  SafetyOptions o = options();
  o.margin = 0.05;
  const Footprint fp(0.25);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), speed(-1.5, 1.5), turn(-1.5, 1.5);
  int hits = 0;
  for (int n = 0; n < 1000; ++n) {
    const double v = speed(rng), w = n % 5 == 0 ? 0.0 : turn(rng);
    const double px = pos(rng), py = pos(rng);
    if (std::hypot(px, py) <= 0.3) continue;
    const std::vector<double> pt = {px, py};
    const double got = collision_times(fp, o, v, w, view(pt), PeopleView{}).stop;
    const double want = brute_time(v, w, px, py, 0.3, o.horizon);
    if (std::isinf(want)) {
      CHECK(std::isinf(got) || got > o.horizon - 1e-3);
    } else {
      ++hits;
      CHECK_NEAR(got, want, 2e-4);
    }
  }
  CHECK(hits > 40);  // the property is tested on real hits, not only misses
}

TEST(times_straight_reverse_and_inside) {
  SafetyOptions o = options();
  o.margin = 0.05;
  const Footprint fp(0.25);
  const std::vector<double> ahead = {2.0, 0.0}, behind = {-1.0, 0.0}, touching = {0.28, 0.0};
  CHECK_NEAR(collision_times(fp, o, 1.0, 0.0, view(ahead), PeopleView{}).stop, 1.7, 1e-12);
  CHECK_NEAR(collision_times(fp, o, -1.0, 0.0, view(behind), PeopleView{}).stop, 0.7, 1e-12);
  CHECK(std::isinf(collision_times(fp, o, 1.0, 0.0, view(behind), PeopleView{}).stop));
  // within the margin already: 0 when driving toward it, none when leaving or turning in place
  CHECK_EQ(collision_times(fp, o, 0.5, 0.0, view(touching), PeopleView{}).stop, 0.0);
  CHECK(std::isinf(collision_times(fp, o, -0.5, 0.0, view(touching), PeopleView{}).stop));
  CHECK(std::isinf(collision_times(fp, o, 0.0, 1.0, view(touching), PeopleView{}).stop));
  // a polygon footprint (sampled rollout) agrees with its geometry: front face 0.3 m ahead of the centre
  const std::vector<double> square = {0.3, 0.2, -0.3, 0.2, -0.3, -0.2, 0.3, -0.2};
  const Footprint box(square.data(), 4);
  CHECK_NEAR(collision_times(box, o, 1.0, 0.0, view(ahead), PeopleView{}).stop, 2.0 - 0.3 - 0.05, 0.021);
  // turning in place, its corner sweeps a point beside it that the disc would not reach
  const std::vector<double> corner = {0.3, 0.27};
  CHECK(collision_times(box, o, 0.0, 1.0, view(corner), PeopleView{}).stop < 0.5);
}

TEST(people_in_time_rollout_and_velocity_obstacle) {
  SafetyOptions o = options();
  const Footprint fp(0.25);
  People p;
  p.add(2.0, -2.0, 0.0, 1.0, 0.3, false);  // crosses the robot's line at x = 2 at t = 2
  // robot (t, 0), person (2, t - 2): within 0.25 + 0.3 + 0.15 = 0.7 first at (t - 2)^2 * 2 = 0.49
  const double want = 2.0 - std::sqrt(0.49 / 2.0);
  const CollisionTimes roll = collision_times(fp, o, 1.0, 0.0, PointsView{}, p.view());
  CHECK_NEAR(roll.people, want, 1e-9);
  CHECK(std::isinf(roll.stop));
  o.mode = CheckMode::velocity_obstacle;
  CHECK_NEAR(collision_times(fp, o, 1.0, 0.0, PointsView{}, p.view()).people, want, 1e-9);
  // standing still, the person passes 2 m ahead: no collision; the followed person counts as `stop`
  o.mode = CheckMode::rollout;
  CHECK(std::isinf(collision_times(fp, o, 0.0, 0.0, PointsView{}, p.view()).people));
  People f;
  f.add(1.5, 0.0, 0.5, 0.0, 0.3, true);
  const CollisionTimes ft = collision_times(fp, o, 1.5, 0.0, PointsView{}, f.view());
  CHECK(std::isinf(ft.people));
  CHECK_NEAR(ft.stop, (1.5 - 0.6) / 1.0, 1e-9);  // closing at 1 m/s from 0.9 m beyond contact + margin
}

TEST(limits_accel_decel_alpha_and_reverse) {
  const SafetyOptions o = options();
  double v, w;
  limit_command(o, 1.5, 1.5, 0.0, 0.0, 0.1, 0.0, v, w);
  CHECK_NEAR(v, o.accel_max * 0.1, 1e-12);
  CHECK_NEAR(w, o.alpha_max * 0.1, 1e-12);
  limit_command(o, 0.0, -1.5, 1.5, 1.5, 0.1, 0.0, v, w);
  CHECK_NEAR(v, 1.5 - o.decel_max * 0.1, 1e-12);
  CHECK_NEAR(w, 1.5 - o.alpha_max * 0.1, 1e-12);
  limit_command(o, -0.5, 0.0, 0.0, 0.0, 0.1, 0.0, v, w);  // no reverse allowed
  CHECK_EQ(v, 0.0);
  limit_command(o, -0.5, 0.0, 0.0, 0.0, 0.1, -0.3, v, w);  // reverse within accel_max
  CHECK_NEAR(v, -o.accel_max * 0.1, 1e-12);
  limit_command(o, 0.0, 0.0, 2.0, 2.0, 0.1, 0.0, v, w);  // above the limits: brake within decel / alpha
  CHECK_NEAR(v, 2.0 - o.decel_max * 0.1, 1e-12);
  CHECK_NEAR(w, 2.0 - o.alpha_max * 0.1, 1e-12);
}

TEST(check_passes_free_commands_and_mends_unsafe_ones) {
  SafetyOptions o = options();
  o.horizon = 2.0;
  const Footprint fp(0.25);
  const std::vector<double> none;
  CheckResult r = check_command(fp, o, 1.5, 0.0, 1.5, 0.0, 0.1, 0.0, view(none), PeopleView{});
  CHECK(r.passed && r.feasible && r.evaluated == 1);
  CHECK_EQ(r.v, 1.5);
  // a wall 0.8 m ahead at full speed: the desired command cannot stop in time
  std::vector<double> wall;
  for (int i = -20; i <= 20; ++i) {
    wall.push_back(0.8);
    wall.push_back(0.05 * i);
  }
  r = check_command(fp, o, 1.5, 0.0, 1.5, 0.0, 0.1, 0.0, view(wall), PeopleView{});
  CHECK(!r.passed && r.evaluated > 1);
  CHECK(r.v < 1.5);
  CHECK(r.v >= 1.5 - o.decel_max * 0.1 - 1e-12);  // within the dynamic window
  // a walker about to cross: the check picks a command that keeps people_time from them
  People p;
  p.add(1.5, -1.2, 0.0, 1.2, 0.3, false);
  r = check_command(fp, o, 1.0, 0.0, 1.0, 0.0, 0.1, 0.0, view(none), p.view());
  CHECK(!r.passed);
  const CollisionTimes kept = collision_times(fp, o, r.v, r.omega, view(none), p.view());
  if (r.feasible) CHECK(std::min(kept.people, o.horizon) >= o.people_time - 1e-9);
  // with no check the desired command only meets the limits
  o.mode = CheckMode::none;
  r = check_command(fp, o, 1.5, 0.0, 1.5, 0.0, 0.1, 0.0, view(wall), PeopleView{});
  CHECK(r.passed && r.evaluated == 0 && r.v == 1.5);
}

TEST(monitor_zones_approach_and_emergency) {
  SafetyOptions o = options();
  o.horizon = 2.0;
  const Footprint fp(0.25);
  const std::vector<double> none;
  MonitorResult m = monitor_command(fp, o, 1.0, 0.0, 1.0, 0.1, view(none), PeopleView{});
  CHECK(m.action == MonitorAction::none && m.v == 1.0);
  // an obstacle 1.0 m ahead at 1.5 m/s: approach slows within decel_max
  const std::vector<double> ahead = {1.0, 0.0};
  m = monitor_command(fp, o, 1.5, 0.0, 1.5, 0.1, view(ahead), PeopleView{});
  CHECK(m.action == MonitorAction::approach);
  CHECK_NEAR(m.v, 1.5 - o.decel_max * 0.1, 1e-12);
  CHECK_NEAR(m.time_to_collision, 0.7 / 1.5, 1e-12);
  // 2 cm beyond the footprint ahead (stop zone): slow enough, a normal stop; fast, an emergency stop
  const std::vector<double> touching = {0.27, 0.05};
  m = monitor_command(fp, o, 0.2, 0.0, 0.2, 0.1, view(touching), PeopleView{});
  CHECK(m.action == MonitorAction::stop && m.v == 0.0);
  m = monitor_command(fp, o, 1.0, 0.0, 1.0, 0.1, view(touching), PeopleView{});
  CHECK(m.action == MonitorAction::emergency);
  CHECK_NEAR(m.v, 1.0 - o.emergency_decel * 0.1, 1e-12);
  // behind the direction of motion: no zone; reversing toward it: stop
  m = monitor_command(fp, o, -0.2, 0.0, -0.2, 0.1, view(std::vector<double>{-0.27, 0.0}), PeopleView{});
  CHECK(m.action == MonitorAction::stop && m.v == 0.0);
  m = monitor_command(fp, o, 0.2, 0.0, 0.2, 0.1, view(std::vector<double>{-0.27, 0.0}), PeopleView{});
  CHECK(m.action == MonitorAction::none);
  // another person beside ahead within the slow-down zone caps the speed; the followed person does not
  o.slowdown_margin = 0.25;
  People other, followed;
  other.add(0.1, 0.75, 0.0, 0.0, 0.3, false);
  followed.add(0.1, 0.75, 0.0, 0.0, 0.3, true);
  m = monitor_command(fp, o, 1.0, 0.0, 1.0, 0.1, view(none), other.view());
  CHECK(m.action == MonitorAction::slowdown);
  CHECK_NEAR(m.v, std::max(o.slowdown_ratio * o.v_max, 1.0 - o.decel_max * 0.1), 1e-12);
  m = monitor_command(fp, o, 1.0, 0.0, 1.0, 0.1, view(none), followed.view());
  CHECK(m.action == MonitorAction::none);
  // turning in place is never limited
  m = monitor_command(fp, o, 0.0, 1.0, 0.0, 0.1, view(touching), PeopleView{});
  CHECK(m.action == MonitorAction::none && m.omega == 1.0);
}

TEST(bad_input_names_the_argument) {
  SafetyOptions o;
  o.horizon = 0.0;
  CHECK_THROWS(check_safety_options(o), std::invalid_argument, "horizon");
  o = SafetyOptions();
  o.emergency_decel = 1.0;
  CHECK_THROWS(check_safety_options(o), std::invalid_argument, "emergency_decel");
  o = SafetyOptions();
  o.people_time = 5.0;
  CHECK_THROWS(check_safety_options(o), std::invalid_argument, "people_time");
  o = SafetyOptions();
  o.slowdown_ratio = 1.5;
  CHECK_THROWS(check_safety_options(o), std::invalid_argument, "slowdown_ratio");
  check_safety_options(SafetyOptions());
  const Footprint fp(0.25);
  CHECK_THROWS(check_command(fp, o, std::nan(""), 0.0, 0.0, 0.0, 0.1, 0.0, PointsView{}, PeopleView{}),
               std::invalid_argument, "v:");
  CHECK_THROWS(monitor_command(fp, o, 1.0, 0.0, 0.0, 0.0, PointsView{}, PeopleView{}), std::invalid_argument, "dt");
  PeopleView bad;
  bad.tracks = 1;
  CHECK_THROWS(check_people(bad), std::invalid_argument, "people");
}

ATSTAR_TEST_MAIN
