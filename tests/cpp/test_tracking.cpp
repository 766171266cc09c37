// Unit tests of the follower's tracking core (tracking.hpp): clusters and their
// flags against brute force, and the tracker's association and filter.

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "atstar/detail/hypot_compare.hpp"
#include "atstar/tracking.hpp"
#include "atstar/frames.hpp"
#include "check.hpp"

using namespace atstar;

namespace {


// Points along a segment from (x0, y0) to (x1, y1), n of them.
void add_line(std::vector<double>& xy, double x0, double y0, double x1, double y1, int n) {
  for (int i = 0; i < n; ++i) {
    const double t = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
    xy.push_back(x0 + t * (x1 - x0));
    xy.push_back(y0 + t * (y1 - y0));
  }
}

// The visible arc of a body of radius r at (cx, cy), seen from the origin: n points.
std::vector<double> body(double cx, double cy, double r, int n) {
  std::vector<double> xy;
  const double d = std::hypot(cx, cy), b = std::atan2(cy, cx), half = std::asin(r / d) * 0.8;
  for (int i = 0; i < n; ++i) {
    const double a = b - half + 2 * half * i / (n - 1);
    // the nearer intersection of the ray a with the circle
    const double proj = d * std::cos(a - b), perp = d * std::sin(a - b);
    const double t = proj - std::sqrt(r * r - perp * perp);
    xy.push_back(t * std::cos(a));
    xy.push_back(t * std::sin(a));
  }
  return xy;
}

bool brute_near(const std::vector<double>& other, double x, double y, double gap) {
  for (std::size_t k = 0; k < other.size(); k += 2)
    if (std::hypot(x - other[k], y - other[k + 1]) <= gap) return true;
  return false;
}

}  // namespace

TEST(clusters_break_at_the_gap_and_stand_for_a_body) {
  std::vector<double> xy;
  add_line(xy, 3.0, -1.0, 3.0, -0.3, 8);  // a wall piece
  const std::vector<double> arc = body(1.5, 0.0, 0.3, 7);
  xy.insert(xy.end(), arc.begin(), arc.end());
  add_line(xy, 3.0, 0.3, 3.0, 1.0, 8);
  const Clusters c = cluster_points(xy.data(), xy.size() / 2, 0.15, 0.3, 0.0, 0.0, nullptr, 0, nullptr, 0);
  CHECK_EQ(c.size(), std::size_t{3});
  CHECK_EQ(c.start[1], std::int64_t{8});
  CHECK_EQ(c.stop[1], std::int64_t{15});
  CHECK(c.foreground[1] && !c.foreground[0] && !c.foreground[2]);  // the wall's pieces end at the body's edges
  CHECK(c.centre[2] > 1.5 - 0.3 + 0.3 * 2 / kPi - 0.05 && c.centre[2] < 1.5 + 0.05);  // behind the visible arc
  CHECK_NEAR(c.centre[3], 0.0, 1e-12);
  CHECK_NEAR(c.width[0], 0.7, 1e-12);
  CHECK(c.span[2] < 0 && c.span[3] > 0);  // the body's bearings straddle 0
  CHECK(!c.is_static[0] && !c.continues[0]);  // no old or previous points given
  // the chaining threshold is inclusive: a step of exactly the gap keeps one cluster
  const double pair[4] = {0.0, 0.0, 0.0, 0.25};
  CHECK_EQ(cluster_points(pair, 2, 0.25, 0.3, 0, 0, nullptr, 0, nullptr, 0).size(), std::size_t{1});
  CHECK_EQ(cluster_points(pair, 2, 0.2499, 0.3, 0, 0, nullptr, 0, nullptr, 0).size(), std::size_t{2});
  CHECK_EQ(cluster_points(nullptr, 0, 0.15, 0.3, 0, 0, nullptr, 0, nullptr, 0).size(), std::size_t{0});
  CHECK_THROWS(cluster_points(pair, 2, 0.0, 0.3, 0, 0, nullptr, 0, nullptr, 0), std::invalid_argument, "gap");
  CHECK_THROWS(cluster_points(pair, 2, 0.1, NAN, 0, 0, nullptr, 0, nullptr, 0), std::invalid_argument, "body_radius");
}

TEST(static_and_continues_flags_equal_brute_force) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int statics = 0, total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> xy, old, previous;
    // a random walk of points (clusters with breaks) and old points near some of them
    double x = -2 + 4 * unit(rng), y = -2 + 4 * unit(rng);
    const int n = 1 + trial % 90;
    for (int i = 0; i < n; ++i) {
      x += unit(rng) < 0.1 ? 0.5 : 0.12 * (unit(rng) - 0.5);
      y += 0.12 * (unit(rng) - 0.5);
      xy.push_back(x);
      xy.push_back(y);
      if (unit(rng) < 0.6) {
        old.push_back(x + 0.3 * (unit(rng) - 0.5));
        old.push_back(y + 0.3 * (unit(rng) - 0.5));
      }
      if (unit(rng) < 0.2) {
        previous.push_back(x + 0.2 * (unit(rng) - 0.5));
        previous.push_back(y + 0.2 * (unit(rng) - 0.5));
      }
    }
    if (trial % 10 == 0 && n > 1) {  // an old point at exactly the gap from a point: within
      old.push_back(xy[0] + 0.15);
      old.push_back(xy[1]);
    }
    const double gap = 0.15;
    const Clusters c = cluster_points(xy.data(), xy.size() / 2, gap, 0.3, 0.1, -0.2, old.data(), old.size() / 2,
                                      previous.data(), previous.size() / 2);
    for (std::size_t i = 0; i < c.size(); ++i) {
      int near_old = 0, near_prev = 0;
      const auto a = static_cast<std::size_t>(c.start[i]), b = static_cast<std::size_t>(c.stop[i]);
      for (std::size_t k = a; k < b; ++k) {
        near_old += brute_near(old, xy[2 * k], xy[2 * k + 1], gap);
        near_prev += brute_near(previous, xy[2 * k], xy[2 * k + 1], gap);
      }
      CHECK_EQ(c.is_static[i] != 0, 2 * near_old >= static_cast<int>(b - a));
      CHECK_EQ(c.continues[i] != 0, 2 * near_prev >= static_cast<int>(b - a));
      statics += c.is_static[i];
      ++total;
    }
  }
  CHECK(statics > total / 5 && statics < total);  // both outcomes occur
}

TEST(tracker_follows_a_walking_person_and_ignores_a_box) {
  Tracker t;
  const double pose[3] = {0.0, 0.0, 0.0};
  std::vector<double> box;
  add_line(box, 2.0, 0.6, 2.0, 0.9, 6);
  std::optional<TrackEstimate> e;
  for (int k = 0; k < 10; ++k) {  // walking away at 1 m/s, seen by the laser, the camera confirming
    std::vector<double> pts;
    add_line(pts, 1.5 + 0.1 * k, -0.12, 1.5 + 0.1 * k, 0.12, 5);
    pts.insert(pts.end(), box.begin(), box.end());
    e = t.update(pts.data(), pts.size() / 2, nullptr, 0, pose, 0.1, 0.0, nullptr, k ? box.data() : nullptr, k ? 6 : 0);
  }
  CHECK(e && e->seen && std::fabs(e->vx - 1.0) < 0.25);
  CHECK_EQ(e->first, std::int64_t{0});
  CHECK_EQ(e->last, std::int64_t{5});
  for (int k = 0; k < 5; ++k) {  // gone: the static box near the prediction does not capture the track
    e = t.update(box.data(), 6, nullptr, 0, pose, 0.1, std::nullopt, nullptr, box.data(), 6);
    CHECK(e && !e->seen && e->y < 0.3);
  }
  for (int k = 0; k < 51; ++k) e = t.update(nullptr, 0, nullptr, 0, pose, 0.1, std::nullopt, nullptr, nullptr, 0);
  CHECK(!e && t.ever_seen() && !t.has_track());  // lost for longer than lost_timeout: dropped
}

TEST(tracker_detections_bearings_and_frames) {
  Tracker t;
  // a detector's position alone starts a track; in a turned and moved odometry frame
  const double pose[3] = {1.0, 2.0, kPi / 2};
  const double det[2] = {3.0, 0.0};
  auto e = t.update(nullptr, 0, nullptr, 0, pose, 0.1, std::nullopt, det, nullptr, 0);
  CHECK(e && e->seen);
  CHECK_NEAR(e->x, 3.0, 1e-12);
  CHECK_NEAR(e->y, 0.0, 1e-12);
  CHECK_NEAR(t.state()[0], 1.0, 1e-12);  // 3 m along the robot's x = world +y
  CHECK_NEAR(t.state()[1], 5.0, 1e-12);
  // a detection near a person-sized cluster is refined by it, and the cluster's points are the person's
  const std::vector<double> arc = body(3.0, 0.2, 0.3, 9);
  const double near_det[2] = {3.2, 0.1};
  e = t.update(arc.data(), 9, nullptr, 0, pose, 0.1, std::nullopt, near_det, nullptr, 0);
  CHECK(e && e->seen && e->first == 0 && e->last == 9);
  // a bearing alone, no cluster: a bearing update pulls the estimate toward the bearing
  const double before = std::atan2(e->y, e->x);
  e = t.update(nullptr, 0, nullptr, 0, pose, 0.1, 0.3, nullptr, nullptr, 0);
  CHECK(e && e->seen && e->first == e->last);
  CHECK(std::atan2(e->y, e->x) > before);
  // no track yet, a bearing and a confirming cluster: that cluster starts the track
  Tracker fresh;
  const std::vector<double> ahead = body(2.0, 0.0, 0.3, 9);
  e = fresh.update(ahead.data(), 9, nullptr, 0, pose, 0.1, 0.0, nullptr, nullptr, 0);
  CHECK(e && e->seen && e->x > 1.8 && e->x < 2.1);
  Tracker none;
  CHECK(!none.update(ahead.data(), 9, nullptr, 0, pose, 0.1, std::nullopt, nullptr, nullptr, 0));  // nothing says it is the person
  CHECK(!none.ever_seen());
  TrackerOptions bad;
  bad.gate_growth = -1.0;
  CHECK_THROWS(Tracker{bad}, std::invalid_argument, "gate_growth");
  bad = TrackerOptions{};
  bad.coast_time = 0.0;
  CHECK_THROWS(Tracker{bad}, std::invalid_argument, "coast_time");
}


// Two legs of a person at (cx, cy) seen from the origin: two small arcs `spacing` apart across the ray.
std::vector<double> legs(double cx, double cy, double spacing = 0.2, double radius = 0.07) {
  const double d = std::hypot(cx, cy), ux = cx / d, uy = cy / d;
  std::vector<double> xy;
  for (double side : {-0.5, 0.5}) {  // right leg first (beam order runs right to left)
    const std::vector<double> one = body(cx - uy * side * spacing, cy + ux * side * spacing, radius, 4);
    xy.insert(xy.end(), one.begin(), one.end());
  }
  return xy;
}

TEST(least_cost_assignment_equals_brute_force) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t rows = 1 + rng() % 4, cols = 1 + rng() % 4;
    std::vector<double> cost(rows * cols);
    for (double& c : cost) c = (rng() % 5 == 0) ? std::numeric_limits<double>::infinity() : u(rng);
    std::vector<long> got;
    assign_least_cost(cost.data(), rows, cols, got);
    // brute force: the most pairs first (every allowed pair is worth taking), then the least cost
    std::vector<long> pick(rows, -1);
    double best_cost = std::numeric_limits<double>::infinity();
    int best_pairs = -1;
    std::vector<long> best(rows, -1);
    std::vector<char> used(cols, 0);
    std::function<void(std::size_t, int, double)> go = [&](std::size_t r, int pairs, double total) {
      if (r == rows) {
        if (pairs > best_pairs || (pairs == best_pairs && total < best_cost - 1e-9)) {
          best_pairs = pairs;
          best_cost = total;
          best = pick;
        }
        return;
      }
      pick[r] = -1;
      go(r + 1, pairs, total);
      for (std::size_t c = 0; c < cols; ++c) {
        if (used[c] || !std::isfinite(cost[r * cols + c])) continue;
        used[c] = 1;
        pick[r] = static_cast<long>(c);
        go(r + 1, pairs + 1, total + cost[r * cols + c]);
        used[c] = 0;
        pick[r] = -1;
      }
    };
    go(0, 0, 0.0);
    int pairs = 0;
    double total = 0.0;
    std::vector<char> seen(cols, 0);
    for (std::size_t r = 0; r < rows; ++r) {
      if (got[r] < 0) continue;
      CHECK(!seen[static_cast<std::size_t>(got[r])]);
      seen[static_cast<std::size_t>(got[r])] = 1;
      CHECK(std::isfinite(cost[r * cols + static_cast<std::size_t>(got[r])]));
      ++pairs;
      total += cost[r * cols + static_cast<std::size_t>(got[r])];
    }
    CHECK_EQ(pairs, best_pairs);
    CHECK_NEAR(total, best_cost, 1e-9);
  }
}

TEST(tracker_tracks_everyone_as_bodies_from_their_legs) {
  Tracker t;
  const double pose[3] = {0.0, 0.0, 0.0};
  const double det[2] = {3.0, 0.0};
  std::optional<TrackEstimate> e;
  // the followed person stands 3 m ahead; a walker crosses from the right 2 m ahead at 1 m/s
  for (int k = 0; k < 15; ++k) {
    std::vector<double> pts = legs(2.0, -2.5 + 0.1 * k);  // to the right of the person: first in beam order
    const std::vector<double> me = legs(3.0, 0.0);
    pts.insert(pts.end(), me.begin(), me.end());
    e = t.update(pts.data(), pts.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, k == 0 ? det : nullptr, nullptr, 0);
  }
  CHECK(e && e->seen);
  // the followed person's estimate is the legs' centre (within 5 cm), not a body beyond them
  CHECK_NEAR(e->x, 3.0, 0.05);
  CHECK_NEAR(e->y, 0.0, 0.05);
  CHECK_EQ(e->last - e->first, std::int64_t{8});  // both legs are theirs
  const auto& people = t.people();
  CHECK_EQ(people.size(), std::size_t{2});
  CHECK(people[0].followed && people[0].id == e->id);
  const PersonEstimate walker = people[1];  // a copy: people() is rebuilt by the next update
  CHECK(walker.confirmed && !walker.followed);
  CHECK_NEAR(walker.x, 2.0, 0.08);
  CHECK_NEAR(walker.y, -2.5 + 0.1 * 14, 0.1);
  CHECK(std::fabs(walker.vy - 1.0) < 0.3 && std::fabs(walker.vx) < 0.3);
  // follow the walker instead: the same tracks, the other one followed
  CHECK(t.follow(walker.id));
  CHECK(!t.follow(12345));
  std::vector<double> pts = legs(2.0, -1.0);
  const std::vector<double> me = legs(3.0, 0.0);
  pts.insert(pts.end(), me.begin(), me.end());
  e = t.update(pts.data(), pts.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, nullptr, nullptr, 0);
  CHECK(e && e->id == walker.id && std::fabs(e->x - 2.0) < 0.1 && std::fabs(e->y + 1.0) < 0.1);
  CHECK_EQ(t.people().size(), std::size_t{2});
}

// A laser's returns (beam order, every 0.5 degrees from -40 to 40) from two legs of radius 0.07 at
// (x, +-half) and a wall at x = wall behind them: the beams between the legs reach the wall.
std::vector<double> legs_before_wall(double x, double half, double wall) {
  std::vector<double> xy;
  for (int k = -80; k <= 80; ++k) {
    const double a = k * 0.5 * kPi / 180.0, ca = std::cos(a), sa = std::sin(a);
    double t = wall / ca;
    for (double side : {-1.0, 1.0}) {
      const double cx = x, cy = side * half, proj = cx * ca + cy * sa, perp = -cx * sa + cy * ca;
      if (std::fabs(perp) < 0.07) t = std::min(t, proj - std::sqrt(0.07 * 0.07 - perp * perp));
    }
    xy.push_back(t * ca);
    xy.push_back(t * sa);
  }
  return xy;
}

TEST(the_followed_persons_legs_are_theirs_with_the_background_seen_between_them) {
  // A person 2 m ahead in mid-stride (legs 0.3 m apart across the beams), a wall 1 m behind them: the
  // beams between the legs return from the wall, so the legs are not next to each other in beam order.
  const std::vector<double> pts = legs_before_wall(2.0, 0.15, 3.0);
  const std::size_t n = pts.size() / 2;
  Tracker t;
  const double pose[3] = {0.0, 0.0, 0.0};
  const double det[2] = {2.0, 0.0};
  std::optional<TrackEstimate> e;
  for (int k = 0; k < 5; ++k)
    e = t.update(pts.data(), n, nullptr, 0, pose, 0.1, std::nullopt, k == 0 ? det : nullptr, nullptr, 0);
  CHECK(e && e->seen);
  // the estimate is the legs' centre, not one leg's body (0.15 m to the side)
  CHECK_NEAR(e->x, 2.0, 0.05);
  CHECK_NEAR(e->y, 0.0, 0.05);
  // the person's points are every leg return and no wall return
  std::size_t mine = 0, leg_points = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const bool leg = pts[2 * k] < 2.5;
    const auto i = static_cast<std::int64_t>(k);
    const bool taken = e->first <= i && i < e->last && !(e->gap_first <= i && i < e->gap_last);
    leg_points += leg;
    mine += taken;
    CHECK(taken == leg);
  }
  CHECK(leg_points >= 8 && mine == leg_points);
  CHECK(e->gap_last > e->gap_first);  // the wall seen between the legs
}


TEST(tracker_makes_no_tracks_of_the_static_background) {
  Tracker t;
  const double pose[3] = {0.0, 0.0, 0.0};
  // posts and a wall that were there before (the old points are the same): never born
  std::vector<double> pts;
  add_line(pts, 2.0, -1.0, 2.05, -0.95, 3);
  add_line(pts, 3.0, 0.0, 3.0, 0.1, 4);
  add_line(pts, 4.0, 1.0, 4.0, 3.0, 30);
  for (int k = 0; k < 20; ++k) t.update(pts.data(), pts.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, nullptr,
                                        pts.data(), pts.size() / 2);
  CHECK(t.people().empty());
  // the same posts appearing for the first time are tentative bodies, never confirmed while they stand
  Tracker fresh;
  for (int k = 0; k < 20; ++k) fresh.update(pts.data(), pts.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, nullptr,
                                            k >= 5 ? pts.data() : nullptr, k >= 5 ? pts.size() / 2 : 0);
  for (const PersonEstimate& p : fresh.people()) CHECK(!p.confirmed && p.still);
  // a detection where no laser cluster is: a tentative track that dies when it is not seen again
  Tracker phantom;
  const double ghost[2] = {1.0, 1.0};
  phantom.update(nullptr, 0, nullptr, 0, pose, 0.1, std::nullopt, nullptr, nullptr, 0, ghost, 1);
  CHECK_EQ(phantom.people().size(), std::size_t{1});
  CHECK(!phantom.people()[0].confirmed);
  for (int k = 0; k < 5; ++k) phantom.update(nullptr, 0, nullptr, 0, pose, 0.1, std::nullopt, nullptr, nullptr, 0);
  CHECK(phantom.people().empty());
}

TEST(tracker_ignores_a_false_detection_that_does_not_fit_the_prediction) {
  Tracker t;
  const double pose[3] = {0.0, 0.0, 0.0};
  const double det[2] = {3.0, 0.0};
  std::optional<TrackEstimate> e;
  for (int k = 0; k < 10; ++k) {
    const std::vector<double> pts = legs(3.0, 0.0);
    e = t.update(pts.data(), pts.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, det, nullptr, 0);
  }
  // a false positive 1.5 m away (within gate_max): outside the prediction's 99.9 % gate, not taken
  const double wrong[2] = {3.0, 1.5};
  std::vector<double> pts = legs(3.0, 0.0);
  e = t.update(pts.data(), pts.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, wrong, nullptr, 0);
  CHECK(e && std::fabs(e->y) < 0.05);
}

TEST(tracker_mends_a_wrong_lock_by_the_detectors_votes) {
  // The first detection of "the person" was someone else (A, at 2 m to the right); the real person B
  // stands 3 m ahead-left. Later detections fall on B, farther from the followed track than its gate:
  // each is a vote for B's track, and after a few B becomes the followed person.
  Tracker t;
  const double pose[3] = {0.0, 0.0, 0.0};
  const double wrong[2] = {2.0, -1.0}, right[2] = {3.0, 1.0};
  std::optional<TrackEstimate> e;
  std::int64_t first_id = -1;
  for (int k = 0; k < 30; ++k) {
    std::vector<double> pts = legs(2.0, -1.0);
    const std::vector<double> b = legs(3.0, 1.0);
    pts.insert(pts.end(), b.begin(), b.end());
    const double* det = k == 0 ? wrong : (k % 2 == 0 ? right : nullptr);
    e = t.update(pts.data(), pts.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, det, nullptr, 0, k > 0 ? right : nullptr,
                 k > 0 ? 1 : 0);
    if (k == 0) first_id = e->id;
  }
  CHECK(e && e->id != first_id);
  CHECK_NEAR(e->x, 3.0, 0.1);
  CHECK_NEAR(e->y, 1.0, 0.1);
}

TEST(tracker_takes_no_detection_the_laser_sees_past) {
  // A wall 6 m ahead; a "person" detected at 3 m straight ahead where the laser's beams pass to the
  // wall: a detector's false positive. As someone else's detection it starts no track.
  Tracker t;
  const double pose[3] = {0.0, 0.0, 0.0};
  std::vector<double> wall;
  add_line(wall, 6.0, -1.0, 6.0, 1.0, 60);
  const double ghost[2] = {3.0, 0.0};
  t.update(wall.data(), wall.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, nullptr, wall.data(), wall.size() / 2,
           ghost, 1);
  CHECK(t.people().empty());
  // given as the followed person's detection it is taken all the same: the caller names the person
  // (their later detections must fit the track's prediction)
  auto e = t.update(wall.data(), wall.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, ghost, wall.data(),
                    wall.size() / 2);
  CHECK(e && std::fabs(e->x - 3.0) < 1e-9);
  t.reset();
  // with a person there (legs before the wall), the same detection is theirs
  std::vector<double> pts = legs(3.0, 0.0);
  std::vector<double> left, right;
  add_line(right, 6.0, -1.0, 6.0, -0.3, 20);
  add_line(left, 6.0, 0.3, 6.0, 1.0, 20);
  std::vector<double> scan = right;
  scan.insert(scan.end(), pts.begin(), pts.end());
  scan.insert(scan.end(), left.begin(), left.end());
  e = t.update(scan.data(), scan.size() / 2, nullptr, 0, pose, 0.1, std::nullopt, ghost, nullptr, 0);
  CHECK(e && e->seen && std::fabs(e->x - 3.0) < 0.1);
}

TEST(clusters_of_two_lasers_never_chain_and_use_their_own_origin) {
  // the front laser's last point and the rear laser's first point lie 5 cm apart
  const std::vector<double> xy = {1.0, 0.50, 1.0, 0.55, 1.0, 0.60,   // front laser: one cluster
                                  1.0, 0.65, 1.0, 0.70};             // rear laser: another
  ScanSegment segs[2];
  segs[1].begin = 3;
  segs[1].origin_x = -0.3;
  const Clusters c = cluster_segments(xy.data(), 5, 0.15, 0.3, segs, 2, nullptr, 0, nullptr, 0);
  CHECK_EQ(c.size(), std::size_t{2});
  CHECK_EQ(c.stop[0], std::int64_t{3});
  // each cluster's centre is pushed away from its own laser: the rear one's from (-0.3, 0)
  const double rx = 1.0 + 0.3, ry = 0.675;
  const double d = std::hypot(rx, ry), off = 2.0 / kPi * 0.3;
  CHECK_NEAR(c.centre[2], 1.0 + rx / d * off, 1e-12);
  CHECK_NEAR(c.centre[3], 0.675 + ry / d * off, 1e-12);
  // both are foreground: their neighbours across the laser boundary do not count
  CHECK(c.foreground[0] && c.foreground[1]);
  const Clusters one = cluster_segments(xy.data(), 5, 0.15, 0.3, segs, 1, nullptr, 0, nullptr, 0);
  CHECK_EQ(one.size(), std::size_t{1});
  ScanSegment bad[2] = {segs[0], segs[1]};
  bad[1].begin = 0;
  CHECK_THROWS(cluster_segments(xy.data(), 5, 0.15, 0.3, bad, 2, nullptr, 0, nullptr, 0), std::invalid_argument,
               "segments");
  bad[1].begin = 7;
  CHECK_THROWS(cluster_segments(xy.data(), 5, 0.15, 0.3, bad, 2, nullptr, 0, nullptr, 0), std::invalid_argument,
               "segments");
}

ATSTAR_TEST_MAIN

// The tracker's geometry without most of its std::hypot and atan2 calls (detail::hypot_greater,
// hypot_finite, BearingApart, RadiusTest in partner / foreground / the gates) answers as the plain
// expressions it replaced: seeded pairs of vectors at every scale from 1e-8 to 1e8 m, pairs of
// equal length and lengths 1 ulp .. 1e-9 apart, bearings on each limit and 1e-15 .. 1e-3 rad to
// either side of it (limits of 2 degrees, the leg-pair reaches, 0 and pi), zero vectors and NaN.
TEST(tracker_geometry_tests_answer_as_hypot_and_atan2) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double two_pi = 2.0 * 3.14159265358979323846;
  std::size_t greater = 0, apart = 0, ranges = 0, bearings = 0;
  auto same_ranges = [&](double ax, double ay, double bx, double by) {
    const bool want = std::hypot(ax, ay) > std::hypot(bx, by);
    CHECK(detail::hypot_greater(ax, ay, bx, by) == want);
    CHECK(detail::hypot_finite(ax, ay) == (std::numeric_limits<double>::infinity() > std::hypot(ax, ay)));
    greater += want ? 1 : 0;
    ++ranges;
  };
  auto same_bearings = [&](double px, double py, double qx, double qy, double limit) {
    const double d = std::fabs(std::remainder(std::atan2(qy, qx) - std::atan2(py, px), two_pi));
    const detail::BearingApart test(px, py, limit, std::cos(limit));
    CHECK(test.beyond(qx, qy) == (d > limit));
    CHECK(test.within(qx, qy) == (d <= limit));
    apart += d > limit ? 1 : 0;
    ++bearings;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 20000; ++k) {
    const double scale = std::pow(10.0, 16.0 * (u(rng) + 1.0) / 2.0 - 8.0);
    const double ax = scale * u(rng), ay = scale * u(rng);
    same_ranges(ax, ay, scale * u(rng), scale * u(rng));
    same_ranges(ax, ay, ay, ax);  // equal lengths
    same_ranges(ax, ay, -ax, ay);
    for (const double f : {1.0 + 1e-16, 1.0 - 1e-16, 1.0 + 1e-13, 1.0 - 1e-13, 1.0 + 1e-9, 1.0 - 1e-9}) {
      same_ranges(ax, ay, ax * f, ay);
      same_ranges(ax, ay, std::nextafter(ax, 2 * ax), ay);
    }
    const double limit = k % 4 == 0 ? 2.0 * 3.14159265358979323846 / 180.0 : std::asin(0.55 / (0.6 + 5.0 * (u(rng) + 1.0)));
    const double b = std::atan2(ay, ax);
    for (const double off : {0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 1e-7, -1e-7, 1e-3, -1e-3}) {
      for (const double side : {1.0, -1.0}) {
        const double r = scale * (u(rng) + 1.5);
        same_bearings(ax, ay, r * std::cos(b + side * (limit + off)), r * std::sin(b + side * (limit + off)), limit);
      }
    }
    same_bearings(ax, ay, scale * u(rng), scale * u(rng), limit);
    same_bearings(ax, ay, -ax, -ay, limit);  // opposite: pi apart
    same_bearings(ax, ay, ax, ay, 0.0);
    same_bearings(ax, ay, -ax, ay, 3.14159265358979323846);
  }
  same_ranges(0.0, 0.0, 0.0, 0.0);
  same_ranges(nan, 1.0, 1.0, 1.0);
  same_ranges(1.0, 1.0, nan, 0.0);
  same_ranges(1e300, 1e300, 1.0, 1.0);
  same_bearings(0.0, 0.0, 1.0, 0.0, 0.1);
  same_bearings(1.0, 0.0, 0.0, 0.0, 0.1);
  same_bearings(1.0, 0.0, nan, 1.0, 0.1);
  same_bearings(nan, 0.0, 1.0, 1.0, 0.1);
  CHECK(greater > ranges / 10 && greater < ranges * 9 / 10);  // both answers were asked for
  CHECK(apart > bearings / 10 && apart < bearings * 9 / 10);
}
