// Unit tests of the safety layer (safety.hpp): the footprint, the times before
// collision (closed form against a brute-force rollout), the vehicle limits, the
// check and the collision monitor.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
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
  // a polygon footprint (closed form) agrees with its geometry: front face 0.3 m ahead of the centre
  const std::vector<double> square = {0.3, 0.2, -0.3, 0.2, -0.3, -0.2, 0.3, -0.2};
  const Footprint box(square.data(), 4);
  CHECK_NEAR(collision_times(box, o, 1.0, 0.0, view(ahead), PeopleView{}).stop, 2.0 - 0.3 - 0.05, 1e-12);
  // turning in place, its corner sweeps a point beside it that the disc would not reach
  const std::vector<double> corner = {0.3, 0.27};
  CHECK(collision_times(box, o, 0.0, 1.0, view(corner), PeopleView{}).stop < 0.5);
}

// The robot's pose after t s of (v, omega) from the origin, heading 0 (the oracle's own arc).
void oracle_pose(double v, double omega, double t, double& x, double& y, double& th) {
  th = omega * t;
  if (std::fabs(omega) > 1e-9) {
    x = v / omega * std::sin(th);
    y = v / omega * (1.0 - std::cos(th));
  } else {
    x = v * t;
    y = 0.0;
  }
}

// The point (px, py)'s distance to the footprint with the robot at time t.
double oracle_distance(const Footprint& fp, double v, double omega, double t, double px, double py) {
  double x, y, th;
  oracle_pose(v, omega, t, x, y, th);
  const double c = std::cos(th), s = std::sin(th);
  return fp.distance(c * (px - x) + s * (py - y), -s * (px - x) + c * (py - y));
}

TEST(the_polygon_check_in_closed_form_against_a_rollout_sampled_every_millimetre) {
  // Random simple polygons about the base origin (star-shaped: vertices at sorted angles), random
  // points and arcs; the oracle samples the motion every 1 mm of travel and 1 mrad of turn. The closed
  // form misses no contact the oracle finds (never later than the oracle's first sample within the
  // margin) and reports none more than 1 mm from contact.
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int contacts = 0, checked = 0, grazes = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 3 + static_cast<int>(u(rng) * 6);
    std::vector<double> angles(static_cast<std::size_t>(k));
    for (double& a : angles) a = u(rng) * 6.283185307179586;
    std::sort(angles.begin(), angles.end());
    std::vector<double> xy;
    for (double a : angles) {
      const double r = 0.15 + 0.5 * u(rng);
      xy.push_back(r * std::cos(a));
      xy.push_back(r * std::sin(a));
    }
    FootprintView fv{0.0, xy.data(), static_cast<std::size_t>(k)};
    try {
      check_footprint(fv);
    } catch (const std::invalid_argument&) {
      continue;  // the origin on the boundary or outside (angles more than pi apart): draw again
    }
    const Footprint fp(fv);
    SafetyOptions o;
    o.horizon = 2.0;
    o.margin = trial % 4 == 0 ? 0.0 : 0.1 * u(rng);
    const double v = trial % 7 == 0 ? 0.0 : -1.5 + 3.0 * u(rng);
    const double omega = trial % 5 == 0 ? 0.0 : -1.5 + 3.0 * u(rng);
    if (v == 0.0 && omega == 0.0) continue;
    const double travel = std::fabs(v) * o.horizon, turn = std::fabs(omega) * o.horizon;
    const int samples = static_cast<int>(std::ceil(std::max(travel / 1e-3, turn / 1e-3)));
    for (int p = 0; p < 12; ++p) {
      double px, py;
      if (p % 2 == 0) {  // anywhere within 3.2 m
        const double r = 0.2 + 3.0 * u(rng), a = u(rng) * 6.283185307179586;
        px = r * std::cos(a);
        py = r * std::sin(a);
      } else {  // beside the path: where the robot will be at some time, up to 0.8 m to a side
        double x, y, th;
        oracle_pose(v, omega, o.horizon * u(rng), x, y, th);
        const double side = -0.8 + 1.6 * u(rng), ahead = -0.8 + 1.6 * u(rng);
        px = x + std::cos(th) * ahead - std::sin(th) * side;
        py = y + std::sin(th) * ahead + std::cos(th) * side;
      }
      if (fp.distance(px, py) < o.margin + 1e-6) continue;  // starts outside the margin
      const std::vector<double> one = {px, py};
      const double t = collision_times(fp, o, v, omega, view(one), PeopleView{}).stop;
      double first = kInf;
      for (int s = 0; s <= samples; ++s) {
        const double ts = o.horizon * s / samples;
        if (oracle_distance(fp, v, omega, ts, px, py) < o.margin) {
          first = ts;
          break;
        }
      }
      ++checked;
      if (first < kInf) {
        ++contacts;
        CHECK(t <= first + 1e-9);  // no contact missed, none reported late
      }
      if (t < kInf) {
        CHECK(std::fabs(oracle_distance(fp, v, omega, t, px, py) - o.margin) <= 1e-3);  // at contact
        if (first == kInf) ++grazes;
      }
    }
  }
  CHECK(checked > 1000);
  CHECK(contacts > 200);  // the draw meets the footprint often enough to mean something
  CHECK(grazes < contacts / 10);
}

TEST(the_polygon_check_meets_the_disc_closed_form_for_a_many_sided_disc) {
  // A 720-gon inscribed in a 0.3 m circle against the disc of 0.3 m: the same times within the
  // polygon's sagitta (0.3 (1 - cos(pi / 720)) = 3 µm) over the travel.
  std::vector<double> xy;
  for (int i = 0; i < 720; ++i) {
    const double a = 6.283185307179586 * i / 720;
    xy.push_back(0.3 * std::cos(a));
    xy.push_back(0.3 * std::sin(a));
  }
  const Footprint poly(xy.data(), 720), disc(0.3);
  SafetyOptions o;
  o.horizon = 2.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  int met = 0;
  for (int i = 0; i < 300; ++i) {
    const double v = 0.6 * u(rng), omega = 0.6 * u(rng);
    double x, y, th;  // beside the path
    oracle_pose(v, omega, (u(rng) + 2.5) / 2.5, x, y, th);
    const std::vector<double> one = {x + 0.3 * u(rng) * std::sin(th), y - 0.3 * u(rng) * std::cos(th)};
    if (disc.distance(one[0], one[1]) < o.margin + 0.01) continue;
    const double a = collision_times(poly, o, v, omega, view(one), PeopleView{}).stop;
    const double b = collision_times(disc, o, v, omega, view(one), PeopleView{}).stop;
    if (b < kInf) ++met;
    if (a < kInf && b < kInf) {
      CHECK(std::fabs(a - b) * std::max(std::fabs(v), 0.3 * std::fabs(omega)) < 1e-3);
    } else if (a < kInf || b < kInf) {  // a graze the sagitta decides
      const double t = std::min(a, b);
      CHECK(std::fabs(oracle_distance(disc, v, omega, t, one[0], one[1]) - o.margin) < 1e-3);
    }
  }
  CHECK(met > 100);
}

TEST(a_polygon_standing_within_the_margin_of_a_point_may_not_move_into_it) {
  // From a standstill the command's first piece (the ramp's first half) does not move, so a point
  // already within the margin is judged on the second piece, as the disc's is (a review found the
  // polygon passed these: the body drove, or turned, into the point).
  const std::vector<double> box = {-0.3, -0.25, 0.3, -0.25, 0.3, 0.25, -0.3, 0.25};
  const Footprint fp(box.data(), 4);
  SafetyOptions o;
  o.margin = 0.1;
  const std::vector<double> ahead = {0.35, 0.0};
  CheckResult r = check_command(fp, o, 0.5, 0.0, 0.0, 0.0, 0.1, 0.0, view(ahead), PeopleView{});
  CHECK(!r.passed);  // what it sends instead can stop before it touches
  CHECK(r.times.stop >= o.reaction + std::fabs(r.v) / (2.0 * o.decel_max) - 1e-12);
  const std::vector<double> corner = {0.34, 0.15};  // 4 cm off the front face, beside its left corner
  r = check_command(fp, o, 0.0, -1.5, 0.0, 0.0, 0.1, 0.0, view(corner), PeopleView{});
  CHECK(!r.passed);  // turning in place sweeps the corner into it: the turn has to be stoppable too
  // leaving it is allowed: backing away from the point ahead
  r = check_command(fp, o, -0.3, 0.0, 0.0, 0.0, 0.1, -0.3, view(ahead), PeopleView{});
  CHECK(r.passed);
}

TEST(many_points_at_once_give_the_least_of_their_times) {
  // The grid visits a candidate's cells in time order and stops past the earliest contact: the time
  // of a whole scan equals the least of its points' times taken one at a time (each of which the
  // oracle test checks), discs and polygons, lines and arcs.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<double> box = {-0.2, -0.28, 0.6, -0.28, 0.6, 0.28, -0.2, 0.28};
  const Footprint poly(box.data(), 4), disc(0.4);
  int hits = 0;
  for (int scene = 0; scene < 60; ++scene) {
    SafetyOptions o;
    o.margin = 0.05 * u(rng);
    const double v = -1.5 + 3.0 * u(rng), omega = scene % 4 == 0 ? 0.0 : -1.5 + 3.0 * u(rng);
    std::vector<double> xy;
    for (int i = 0; i < 80; ++i) {
      const double r = 0.7 + 3.5 * u(rng), a = u(rng) * 6.283185307179586;
      xy.push_back(r * std::cos(a));
      xy.push_back(r * std::sin(a));
    }
    for (const Footprint* fp : {&poly, &disc}) {
      const double all = collision_times(*fp, o, v, omega, view(xy), PeopleView{}).stop;
      double least = kInf;
      for (std::size_t i = 0; i < xy.size(); i += 2) {
        const std::vector<double> one = {xy[i], xy[i + 1]};
        least = std::min(least, collision_times(*fp, o, v, omega, view(one), PeopleView{}).stop);
      }
      CHECK_EQ(all, least);
      if (least < kInf) ++hits;
    }
  }
  CHECK(hits > 30);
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

namespace {

// Bit for bit: the same double, infinities included.
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(the_search_gives_what_the_exhaustive_scan_gives_bit_for_bit) {
  // Random scenes (a disc or a star-shaped polygon; walls, clutter and walkers, some followed; every
  // speed and turn rate; both checks): check_command (the targets cheapest first up to the first safe
  // one, rollouts cut short) against check_command_exhaustive (every target in full, in the grid's
  // order). The same command, flags and times bit for bit; never more candidates.
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int searched = 0, found = 0, infeasible = 0, fewer = 0, scenes = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<double> xy;
    if (trial % 3 != 0) {
      const int k = 3 + static_cast<int>(u(rng) * 5);
      std::vector<double> angles(static_cast<std::size_t>(k));
      for (double& a : angles) a = u(rng) * 6.283185307179586;
      std::sort(angles.begin(), angles.end());
      for (double a : angles) {
        const double r = 0.15 + 0.5 * u(rng);
        xy.push_back(r * std::cos(a));
        xy.push_back(r * std::sin(a));
      }
      try {
        check_footprint(FootprintView{0.0, xy.data(), static_cast<std::size_t>(k)});
      } catch (const std::invalid_argument&) {
        continue;
      }
    }
    const Footprint fp = xy.empty() ? Footprint(0.15 + 0.4 * u(rng)) : Footprint(xy.data(), xy.size() / 2);
    SafetyOptions o;
    o.mode = trial % 5 == 4 ? CheckMode::velocity_obstacle : CheckMode::rollout;
    o.horizon = 1.0 + 2.0 * u(rng);
    o.people_time = std::min(o.horizon, 0.5 + 2.0 * u(rng));
    o.margin = trial % 4 == 0 ? 0.0 : 0.1 * u(rng);
    o.v_samples = 2 + static_cast<int>(u(rng) * 7);
    o.omega_samples = 2 + static_cast<int>(u(rng) * 9);
    std::vector<double> pts;
    const int walls = static_cast<int>(u(rng) * 3);
    for (int w = 0; w < walls; ++w) {  // a wall: a line of points 2 cm apart
      const double d = 0.4 + 2.5 * u(rng), a = u(rng) * 6.283185307179586, half = 0.3 + 2.0 * u(rng);
      const double cx = d * std::cos(a), cy = d * std::sin(a), tx = -std::sin(a), ty = std::cos(a);
      for (double s = -half; s <= half; s += 0.02) {
        pts.push_back(cx + s * tx);
        pts.push_back(cy + s * ty);
      }
    }
    const int clutter = static_cast<int>(u(rng) * 60);
    for (int c = 0; c < clutter; ++c) {
      const double r = 0.3 + 4.0 * u(rng), a = u(rng) * 6.283185307179586;
      pts.push_back(r * std::cos(a));
      pts.push_back(r * std::sin(a));
    }
    People p;
    const int walkers = static_cast<int>(u(rng) * 6);
    const std::size_t steps = 1 + static_cast<std::size_t>(u(rng) * 30);
    for (int w = 0; w < walkers; ++w) {
      const double r = 0.5 + 3.5 * u(rng), a = u(rng) * 6.283185307179586;
      p.add(r * std::cos(a), r * std::sin(a), -1.5 + 3.0 * u(rng), -1.5 + 3.0 * u(rng), 0.2 + 0.2 * u(rng),
            w == 0 && u(rng) < 0.5, steps);
    }
    // speeds on a coarse grid at times, so that targets tie on cost and collisions on time
    const bool coarse = trial % 2 == 0;
    auto speed = [&](double lo, double hi) {
      const double x = lo + (hi - lo) * u(rng);
      return coarse ? std::round(x * 4.0) / 4.0 : x;
    };
    const double v = speed(-0.5, 1.5), omega = speed(-1.5, 1.5);
    const double v0 = speed(-0.3, 1.5), omega0 = speed(-1.5, 1.5);
    const double dt = 0.05 + 0.1 * u(rng), v_min = u(rng) < 0.5 ? 0.0 : -0.3;
    const CheckResult a = check_command(fp, o, v, omega, v0, omega0, dt, v_min, view(pts), p.view());
    const CheckResult b = check_command_exhaustive(fp, o, v, omega, v0, omega0, dt, v_min, view(pts), p.view());
    ++scenes;
    const bool equal = same(a.v, b.v) && same(a.omega, b.omega) && a.passed == b.passed && a.feasible == b.feasible &&
                       same(a.times.stop, b.times.stop) && same(a.times.people, b.times.people) &&
                       same(a.times.gap, b.times.gap) && a.evaluated <= b.evaluated;
    CHECK(equal);
    if (!equal) {
      std::printf("  trial %d: v %.17g / %.17g, omega %.17g / %.17g, passed %d / %d, feasible %d / %d, stop %.17g / %.17g, "
                  "people %.17g / %.17g, gap %.17g / %.17g, evaluated %d / %d\n",
                  trial, a.v, b.v, a.omega, b.omega, a.passed, b.passed, a.feasible, b.feasible, a.times.stop,
                  b.times.stop, a.times.people, b.times.people, a.times.gap, b.times.gap, a.evaluated, b.evaluated);
    }
    if (!b.passed) {
      ++searched;
      if (b.feasible) ++found; else ++infeasible;
      if (a.evaluated < b.evaluated) ++fewer;
    }
  }
  std::printf("  %d scenes, %d searched: %d with a safe target, %d without; %d with fewer candidates checked\n", scenes,
              searched, found, infeasible, fewer);
  // the draw must reach every branch often enough to mean something
  CHECK(scenes > 1400);
  CHECK(found > 150);
  CHECK(infeasible > 200);
  CHECK(fewer > 150);
}

TEST(the_search_matches_the_exhaustive_scan_under_other_limits_and_mirrored_scenes) {
  // The same bit-for-bit check under what the first one keeps at its defaults: the reaction time,
  // window time, speed, acceleration and turn limits, the people's prediction step and margin, a cycle
  // longer than the window; and scenes mirrored about the robot's axis with a straight desired and
  // current command (targets of equal cost and equal collision times, in pairs: the tie rules). A
  // second call on the same scene gives the same (nothing carried over from call to call).
  std::mt19937 rng(31025);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int scenes = 0, mirrored = 0, found = 0, infeasible = 0, differ = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const bool mirror = trial % 3 == 0;
    std::vector<double> xy;
    if (trial % 5 < 3) {  // a box about the axis, or a star-shaped polygon
      if (mirror || trial % 5 == 0) {
        const double a = 0.1 + 0.4 * u(rng), b = 0.1 + 0.3 * u(rng), back = 0.1 + 0.4 * u(rng);
        xy = {a, b, -back, b, -back, -b, a, -b};
      } else {
        const int k = 3 + static_cast<int>(u(rng) * 6);
        std::vector<double> angles(static_cast<std::size_t>(k));
        for (double& x : angles) x = u(rng) * 6.283185307179586;
        std::sort(angles.begin(), angles.end());
        for (double x : angles) {
          const double r = 0.1 + 0.6 * u(rng);
          xy.push_back(r * std::cos(x));
          xy.push_back(r * std::sin(x));
        }
      }
      try {
        check_footprint(FootprintView{0.0, xy.data(), xy.size() / 2});
      } catch (const std::invalid_argument&) {
        continue;
      }
    }
    const Footprint fp = xy.empty() ? Footprint(0.1 + 0.4 * u(rng)) : Footprint(xy.data(), xy.size() / 2);
    SafetyOptions o;
    o.mode = trial % 7 == 6 ? CheckMode::velocity_obstacle : CheckMode::rollout;
    o.horizon = 0.5 + 3.0 * u(rng);
    o.people_time = std::min(o.horizon, 0.2 + 2.5 * u(rng));
    o.margin = trial % 4 == 1 ? 0.0 : 0.15 * u(rng);
    o.people_margin = 0.3 * u(rng);
    o.reaction = trial % 4 == 2 ? 0.0 : 0.5 * u(rng);
    o.v_max = 0.5 + 1.5 * u(rng);
    o.omega_max = 0.5 + 2.0 * u(rng);
    o.accel_max = 0.3 + 3.0 * u(rng);
    o.decel_max = o.accel_max + 3.0 * u(rng);
    o.alpha_max = 0.5 + 8.0 * u(rng);
    o.emergency_decel = std::max(o.decel_max, 6.0 * u(rng));
    o.v_samples = 2 + static_cast<int>(u(rng) * 10);
    o.omega_samples = 2 + static_cast<int>(u(rng) * 12);
    o.window_time = 0.05 + u(rng);
    check_safety_options(o);
    std::vector<double> pts;
    auto put = [&](double x, double y) {
      pts.push_back(x);
      pts.push_back(y);
      if (mirror) {
        pts.push_back(x);
        pts.push_back(-y);
      }
    };
    const int walls = static_cast<int>(u(rng) * 4);
    for (int w = 0; w < walls; ++w) {
      const double d = 0.2 + 2.5 * u(rng), a = u(rng) * 6.283185307179586, half = 0.2 + 2.0 * u(rng);
      const double cx = d * std::cos(a), cy = d * std::sin(a), tx = -std::sin(a), ty = std::cos(a);
      const double spacing = u(rng) < 0.5 ? 0.02 : 0.05;
      for (double s = -half; s <= half; s += spacing) put(cx + s * tx, cy + s * ty);
    }
    const int clutter = static_cast<int>(u(rng) * 80);
    for (int c = 0; c < clutter; ++c) {
      const double r = (u(rng) < 0.1 ? 0.05 : 0.3) + 4.0 * u(rng), a = u(rng) * 6.283185307179586;
      put(r * std::cos(a), r * std::sin(a));
    }
    People p;
    p.step = 0.05 + 0.2 * u(rng);
    const int walkers = mirror ? 0 : static_cast<int>(u(rng) * 7);
    const std::size_t steps = 1 + static_cast<std::size_t>(u(rng) * 40);
    for (int w = 0; w < walkers; ++w) {
      const double r = 0.3 + 3.5 * u(rng), a = u(rng) * 6.283185307179586;
      p.add(r * std::cos(a), r * std::sin(a), -1.5 + 3.0 * u(rng), -1.5 + 3.0 * u(rng), 0.1 + 0.4 * u(rng),
            w == 0 && u(rng) < 0.5, steps);
    }
    const bool coarse = trial % 2 == 0;
    auto speed = [&](double lo, double hi) {
      const double x = lo + (hi - lo) * u(rng);
      return coarse ? std::round(x * 4.0) / 4.0 : x;
    };
    const double v = speed(-0.5, 2.0), v0 = speed(-0.4, 1.6);
    const double omega = mirror ? 0.0 : speed(-2.0, 2.0), omega0 = mirror ? 0.0 : speed(-1.5, 1.5);
    const double dt = trial % 6 == 5 ? 0.5 + 0.5 * u(rng) : 0.02 + 0.15 * u(rng);
    const double v_min = u(rng) < 0.5 ? 0.0 : -0.4 * u(rng);
    const CheckResult a = check_command(fp, o, v, omega, v0, omega0, dt, v_min, view(pts), p.view());
    const CheckResult b = check_command_exhaustive(fp, o, v, omega, v0, omega0, dt, v_min, view(pts), p.view());
    const CheckResult again = check_command(fp, o, v, omega, v0, omega0, dt, v_min, view(pts), p.view());
    ++scenes;
    mirrored += mirror;
    auto equal = [](const CheckResult& x, const CheckResult& y) {
      return same(x.v, y.v) && same(x.omega, y.omega) && x.passed == y.passed && x.feasible == y.feasible &&
             same(x.times.stop, y.times.stop) && same(x.times.people, y.times.people) &&
             same(x.times.gap, y.times.gap);
    };
    const bool ok = equal(a, b) && equal(a, again) && a.evaluated == again.evaluated && a.evaluated <= b.evaluated;
    CHECK(ok);
    if (!ok && ++differ <= 5) {
      std::printf("  trial %d: v %.17g / %.17g, omega %.17g / %.17g, passed %d / %d, feasible %d / %d, stop %.17g / "
                  "%.17g, evaluated %d / %d\n",
                  trial, a.v, b.v, a.omega, b.omega, a.passed, b.passed, a.feasible, b.feasible, a.times.stop,
                  b.times.stop, a.evaluated, b.evaluated);
    }
    if (!b.passed) {
      if (b.feasible) ++found; else ++infeasible;
    }
  }
  std::printf("  %d scenes (%d mirrored): %d searched with a safe target, %d without\n", scenes, mirrored, found,
              infeasible);
  CHECK(scenes > 2500 && mirrored > 800 && found > 200 && infeasible > 700);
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
