#include "atstar/safety.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "atstar/arc.hpp"

namespace atstar {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.283185307179586;
// A point already within the margin is judged this far (m) or this much turn (rad) ahead: does the
// motion bring the robot closer?
constexpr double kProbeDistance = 0.02;
constexpr double kProbeTurn = 0.02;
// The points' grid (PointGrid): its cells (m), and how far (m) the robot goes between two of a
// candidate's visits.
constexpr double kGridCell = 0.3;
constexpr double kGridStep = 0.3;
// At most this many cells a side (a horizon or speed that reaches farther gets coarser cells).
constexpr double kGridMaxCells = 256.0;
// Unsafe candidates whose collision times differ by less than this (s), or predicted gaps by less than
// this (m), rank alike on that key.
constexpr double kSlackTie = 0.05;
constexpr double kGapTie = 0.02;
// A target's rollout capped at the time it needs, give or take this (s): what it finds decides a target
// only this far from what it needs (far beyond the closed form's rounding).
constexpr double kCapSlack = 1e-6;
// The monitor stops a robot it would let move slower than this (m/s).
constexpr double kCreep = 0.05;

// Euclidean norm (m): the values here are metres, far from overflow, and std::hypot's exact rounding
// cost 100x in the people's rollout (measured).
inline double norm2(double x, double y) { return std::sqrt(x * x + y * y); }

void finite(double v, const char* name) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(name) + ": expected a finite number, got " + std::to_string(v));
}

void positive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0)) {
    throw std::invalid_argument(std::string(name) + ": expected a finite value > 0, got " + std::to_string(v));
  }
}

void nonnegative(double v, const char* name) {
  if (!(std::isfinite(v) && v >= 0)) {
    throw std::invalid_argument(std::string(name) + ": expected a finite value >= 0, got " + std::to_string(v));
  }
}

// The robot's motion over the check: (v0, w0) for tau s, then (v1, w1) (a ramp to the target command
// taken as a step at its middle, which puts the robot where the ramp does on a straight line).
struct Motion {
  double v0 = 0.0, w0 = 0.0, tau = 0.0, v1 = 0.0, w1 = 0.0;
  // the pose where the first piece ends (x, y, its heading, the heading's cos and sin), set by `at`
  double x1 = 0.0, y1 = 0.0, c1 = 1.0, s1 = 0.0, th1 = 0.0;
};


Motion at(double v0, double w0, double tau, double v1, double w1) {
  Motion m{v0, w0, tau, v1, w1};
  arc_pose(v0, w0, tau, m.x1, m.y1, m.th1);
  m.c1 = std::cos(m.th1);
  m.s1 = std::sin(m.th1);
  return m;
}

Motion constant(double v, double omega) { return at(v, omega, 0.0, v, omega); }

void motion_pose(const Motion& m, double t, double& x, double& y, double& th) {
  if (t <= m.tau) {
    arc_pose(m.v0, m.w0, t, x, y, th);
    return;
  }
  // the first piece's end as `at` computed it (the same arc_pose, cos and sin: the same numbers)
  double dx, dy, dth;
  arc_pose(m.v1, m.w1, t - m.tau, dx, dy, dth);
  const double c = m.c1, sn = m.s1;
  x = m.x1 + c * dx - sn * dy;
  y = m.y1 + sn * dx + c * dy;
  th = m.th1 + dth;
}

// First time (s, within `horizon`) the centre of a robot driving (v, omega) from the origin comes within
// `rho` of the point (px, py); +inf when it does not. Closed form: the centre moves on a circle (or a line).
// A point already within rho counts at 0 only when the motion brings the robot closer.
double disc_point_time(double v, double omega, double px, double py, double rho, double horizon) {
  if (px * px + py * py <= rho * rho) return v * px > 0 ? 0.0 : kInf;
  if (v == 0.0) return kInf;  // turning in place: a disc stays where it is
  if (v < 0) {  // reversing is the forward motion seen through the origin
    v = -v;
    px = -px;
    py = -py;
  }
  if (omega < 0) {  // turning right is turning left seen in a mirror
    omega = -omega;
    py = -py;
  }
  const double radius = v / std::max(omega, 1e-300);
  if (omega <= kStraightOmega || radius > kStraightRadius) {
    if (std::fabs(py) >= rho) return kInf;
    const double u = px - std::sqrt(rho * rho - py * py);
    if (u < 0) return kInf;  // behind
    const double t = u / v;
    return t <= horizon ? t : kInf;
  }
  // The centre is at C + R (sin phi, -cos phi), C = (0, R), phi = omega t; the point at angle psi from C.
  const double a = px, b = radius - py;
  const double d = norm2(a, b);
  if (d < 1e-12) return kInf;
  const double k = (radius * radius + d * d - rho * rho) / (2.0 * radius * d);
  if (k >= 1.0 || k <= -1.0) return kInf;  // never within rho (k <= -1 would put the start within it)
  const double beta = std::acos(k);
  double phi = std::atan2(a, b) - beta;
  phi = std::fmod(phi, kTwoPi);
  if (phi < 0) phi += kTwoPi;
  const double t = phi / omega;
  return t <= horizon ? t : kInf;
}

// disc_point_time over a two-piece Motion: the first piece from the origin, the second from where it ends.
double motion_point_time(const Motion& m, double px, double py, double rho, double horizon) {
  if (m.tau <= 0) return disc_point_time(m.v1, m.w1, px, py, rho, horizon);
  const double first = disc_point_time(m.v0, m.w0, px, py, rho, std::min(m.tau, horizon));
  if (std::isfinite(first) || m.tau >= horizon) return first;
  const double qx = m.c1 * (px - m.x1) + m.s1 * (py - m.y1), qy = -m.s1 * (px - m.x1) + m.c1 * (py - m.y1);
  const double second = disc_point_time(m.v1, m.w1, qx, qy, rho, horizon - m.tau);
  return m.tau + second;
}

// The first moment (0..1 of the piece) two points moving linearly come within `reach`, or -1.
double linear_onset(double dx, double dy, double vx, double vy, double reach) {
  // |d + s v| = reach, s in [0, 1]
  const double a = vx * vx + vy * vy, b = dx * vx + dy * vy, c = dx * dx + dy * dy - reach * reach;
  if (c <= 0) return 0.0;
  if (a <= 0) return -1.0;
  const double disc = b * b - a * c;
  if (disc < 0) return -1.0;
  const double s = (-b - std::sqrt(disc)) / a;
  return s >= 0 && s <= 1 ? s : -1.0;
}

// Person i's predicted position and radius at step k (clamped to the last).
void person_at(const PeopleView& p, std::size_t i, std::size_t k, double& x, double& y, double& r) {
  const std::size_t j = std::min(k, p.steps - 1);
  x = p.xy[2 * (i * p.steps + j)];
  y = p.xy[2 * (i * p.steps + j) + 1];
  r = p.radius[i * p.steps + j];
}

// One point's first contact under a Motion, in closed form: a disc footprint by its centre's circle
// (motion_point_time), a polygon by SweptFootprint, piece by piece (the first piece for tau, the
// second from where it ends). A point already within the margin counts at 0 only if the motion brings
// the robot closer (a polygon: judged a short step ahead), and is passed over otherwise.
class PointCheck {
 public:
  PointCheck(const MarginBoundary& b, const SafetyOptions& o, const Motion& m)
      : fp_(b.footprint()), o_(o), m_(m), first_(b, m.v0, m.w0), second_(b, m.v1, m.w1) {
    const double travel = std::max(std::fabs(m.v0), std::fabs(m.v1)) * o.horizon;
    const double omega = std::max(std::fabs(m.w0), std::fabs(m.w1));
    const int n = static_cast<int>(std::ceil(std::max(travel / kProbeDistance, omega * o.horizon / kProbeTurn)));
    double th;
    const double probe = o.horizon / std::max(1, n);
    motion_pose(m, probe, xp_, yp_, th);
    cp_ = std::cos(th);
    sp_ = std::sin(th);
    arc_pose(m.v1, m.w1, probe, xq_, yq_, th);  // the same short step into the second piece, from where it starts
    cq_ = std::cos(th);
    sq_ = std::sin(th);
    tau_ = std::min(m.tau, o.horizon);
    rho_ = fp_.reach() + o.margin;
    speed_ = std::max(std::fabs(m.v0), std::fabs(m.v1));
  }

  // The point's first contact within `limit` (<= horizon), or +inf.
  double operator()(double px, double py, double limit) const {
    // the centre travels speed x limit at most: a point farther than that beyond the reach stays out
    const double bound = speed_ * limit + rho_;
    if (px * px + py * py > bound * bound) return kInf;
    if (fp_.is_disc()) return motion_point_time(m_, px, py, rho_, limit);
    const double qx = m_.c1 * (px - m_.x1) + m_.s1 * (py - m_.y1), qy = -m_.s1 * (px - m_.x1) + m_.c1 * (py - m_.y1);
    if (px * px + py * py <= rho_ * rho_) {
      const double d0 = fp_.distance(px, py);
      if (d0 < o_.margin) {
        // within the margin already: the first piece's motion brings the robot closer, or (as for the
        // disc) the second's does from where the first leaves it still within the margin
        if (fp_.distance(cp_ * (px - xp_) + sp_ * (py - yp_), -sp_ * (px - xp_) + cp_ * (py - yp_)) < d0) return 0.0;
        if (!(tau_ < limit)) return kInf;
        const double d1 = fp_.distance(qx, qy);
        if (d1 < o_.margin) {
          const bool closer = fp_.distance(cq_ * (qx - xq_) + sq_ * (qy - yq_), -sq_ * (qx - xq_) + cq_ * (qy - yq_)) < d1;
          return closer ? tau_ : kInf;
        }
        return tau_ + second_.contact_time(qx, qy, limit - tau_);  // out of it by then: the second piece from there
      }
    }
    double t = tau_ > 0 ? first_.contact_time(px, py, std::min(tau_, limit)) : kInf;
    if (t == kInf && tau_ < limit) t = tau_ + second_.contact_time(qx, qy, limit - tau_);
    return t;
  }

 private:
  const Footprint& fp_;
  const SafetyOptions& o_;
  const Motion& m_;
  SweptFootprint first_, second_;
  double xp_ = 0.0, yp_ = 0.0, cp_ = 1.0, sp_ = 0.0, tau_ = 0.0, rho_ = 0.0, speed_ = 0.0;
  double xq_ = 0.0, yq_ = 0.0, cq_ = 1.0, sq_ = 0.0;
};

// The obstacle points on a grid of square cells in the robot frame, built once per check for all of
// its candidates: a candidate visits only the cells its swept footprint can reach, in time order.
class PointGrid {
 public:
  // The points within `radius` of the origin, on cells of `cell` m.
  void build(const PointsView& pts, double radius, double cell) {
    xy_ = pts.xy;
    cell_ = std::max(cell, 2.0 * radius / kGridMaxCells);  // coarser cells for a long reach: a bounded grid
    n_ = std::max(1, static_cast<int>(std::ceil(2.0 * radius / cell_)));
    origin_ = -0.5 * n_ * cell;
    const std::size_t cells = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
    start_.assign(cells + 1, 0);
    seen_.assign(cells, 0);
    epoch_ = 0;
    cell_of_.resize(pts.count);
    const double r2 = radius * radius;
    for (std::size_t i = 0; i < pts.count; ++i) {
      const double x = pts.xy[2 * i], y = pts.xy[2 * i + 1];
      int c = -1;
      if (x * x + y * y <= r2) {
        const int cx = std::clamp(static_cast<int>(std::floor((x - origin_) / cell_)), 0, n_ - 1);
        const int cy = std::clamp(static_cast<int>(std::floor((y - origin_) / cell_)), 0, n_ - 1);
        c = cy * n_ + cx;
        ++start_[static_cast<std::size_t>(c) + 1];
      }
      cell_of_[i] = c;
    }
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    order_.resize(start_[cells]);
    fill_ = start_;
    for (std::size_t i = 0; i < pts.count; ++i) {
      if (cell_of_[i] >= 0) order_[fill_[static_cast<std::size_t>(cell_of_[i])]++] = static_cast<std::uint32_t>(i);
    }
  }

  // A new candidate: every cell unvisited again.
  void next() {
    if (++epoch_ == 0) {  // wrapped: clear the marks
      std::fill(seen_.begin(), seen_.end(), 0u);
      epoch_ = 1;
    }
  }

  // Calls f(x, y) for each point of the cells that the disc of `r` about (x, y) overlaps and that this
  // candidate has not visited yet, until f returns false (then false).
  template <class F>
  bool disc(double x, double y, double r, F&& f) {
    const int x0 = std::max(0, static_cast<int>(std::floor((x - r - origin_) / cell_)));
    const int x1 = std::min(n_ - 1, static_cast<int>(std::floor((x + r - origin_) / cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((y - r - origin_) / cell_)));
    const int y1 = std::min(n_ - 1, static_cast<int>(std::floor((y + r - origin_) / cell_)));
    for (int cy = y0; cy <= y1; ++cy) {
      for (int cx = x0; cx <= x1; ++cx) {
        const std::size_t c = static_cast<std::size_t>(cy * n_ + cx);
        if (seen_[c] == epoch_) continue;
        seen_[c] = epoch_;
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
          const std::uint32_t i = order_[k];
          if (!f(xy_[2 * i], xy_[2 * i + 1])) return false;
        }
      }
    }
    return true;
  }

 private:
  const double* xy_ = nullptr;
  double cell_ = 1.0, origin_ = 0.0;
  int n_ = 0;
  std::uint32_t epoch_ = 0;
  std::vector<std::uint32_t> start_, fill_, order_, seen_;
  std::vector<int> cell_of_;
};

// Rollout: the command's arc against the points, each point's first contact in closed form
// (PointCheck), for the points of the grid's cells that the footprint can sweep before the earliest
// contact found so far: the motion in steps of kGridStep m, each step's reach a disc about
// the centre's mid-step position (the footprint's reach, the margin and half the step).
// `enough(t)` is asked each time the earliest contact so far drops to t: when it says yes the walk
// stops there (`cut`) and returns t, which the whole walk's result cannot exceed (its earliest
// contact only drops). Otherwise the walk is the whole one.
// `cap` (s): a walk that looks no farther (the limit of every point's check). `where`, when given, gets
// the point of the earliest contact found.
template <class Enough>
double rollout_points(const MarginBoundary& b, const SafetyOptions& o, const Motion& m, const PointCheck& check,
                      PointGrid& grid, Enough&& enough, bool& cut, double cap = kInf, double* where = nullptr) {
  const Footprint& fp = b.footprint();
  const double horizon = std::min(o.horizon, cap);
  const double speed = std::max(std::fabs(m.v0), std::fabs(m.v1));
  double best = kInf;
  cut = false;
  grid.next();
  const double step = speed > 0 ? kGridStep / speed : horizon;  // s
  for (double t0 = 0.0; t0 < std::min(best, horizon); t0 += step) {
    const double t1 = std::min(t0 + step, horizon);
    double x, y, th;
    motion_pose(m, 0.5 * (t0 + t1), x, y, th);
    const bool whole = grid.disc(x, y, fp.reach() + o.margin + 0.5 * speed * (t1 - t0) + 1e-9,
                                 [&](double px, double py) {
                                   if (best > 0.0) {
                                     const double t = check(px, py, std::min(best, horizon));
                                     if (t < best) {
                                       best = t;
                                       if (where != nullptr) {
                                         where[0] = px;
                                         where[1] = py;
                                       }
                                       if (enough(best)) return false;
                                     }
                                   }
                                   return true;
                                 });
    if (!whole) {
      cut = true;
      return best;
    }
    if (best == 0.0) return 0.0;
  }
  return best;
}

template <class Enough>
double rollout_points(const MarginBoundary& b, const SafetyOptions& o, const Motion& m, PointGrid& grid,
                      Enough&& enough, bool& cut) {
  const PointCheck check(b, o, m);
  return rollout_points(b, o, m, check, grid, enough, cut);
}

double rollout_points(const MarginBoundary& b, const SafetyOptions& o, const Motion& m, PointGrid& grid) {
  bool cut = false;
  return rollout_points(b, o, m, grid, [](double) { return false; }, cut);
}

// The prediction's pieces over the horizon.
std::size_t people_pieces(const SafetyOptions& o, const PeopleView& p) {
  return static_cast<std::size_t>(std::ceil(o.horizon / p.step - 1e-9));
}

// The robot's positions (x, y) at the prediction steps 0, step, 2 step, ... (the last at the horizon).
void robot_track(const SafetyOptions& o, const Motion& m, const PeopleView& p, std::vector<double>& robot) {
  const std::size_t pieces = people_pieces(o, p);
  double th = 0;
  robot.resize(2 * (pieces + 1));
  for (std::size_t k = 0; k <= pieces; ++k) {
    motion_pose(m, std::min(static_cast<double>(k) * p.step, o.horizon), robot[2 * k], robot[2 * k + 1], th);
  }
}

void rollout_people(const Footprint& fp, const SafetyOptions& o, const std::vector<double>& robot,
                    const PeopleView& p, CollisionTimes& out);

// Rollout: the command's arc against each person at their predicted positions, piece by piece between
// prediction steps (both moving linearly within a piece; the robot on the chord of its arc).
void rollout_people(const Footprint& fp, const SafetyOptions& o, const Motion& m, const PeopleView& p,
                    CollisionTimes& out) {
  if (p.tracks == 0) return;
  thread_local std::vector<double> robot;  // scratch: one allocation per thread, not per candidate
  robot_track(o, m, p, robot);
  rollout_people(fp, o, robot, p, out);
}

// The same along the robot's positions at the prediction steps (robot_track).
void rollout_people(const Footprint& fp, const SafetyOptions& o, const std::vector<double>& robot,
                    const PeopleView& p, CollisionTimes& out) {
  const std::size_t pieces = people_pieces(o, p);
  const double body = fp.reach();
  for (std::size_t i = 0; i < p.tracks; ++i) {
    const bool followed = p.followed[i] != 0;
    const double margin = followed ? o.margin : o.people_margin;
    double& slot = followed ? out.stop : out.people;
    double x0, y0, r0;
    person_at(p, i, 0, x0, y0, r0);
    const double rx0 = robot[0], ry0 = robot[1];
    {  // already within reach: unsafe if the command's motion (both pieces) brings the robot closer,
       // whatever its speed now; a command that keeps or opens the gap is not held against it
      const double dx = x0 - rx0, dy = y0 - ry0, reach = body + r0 + margin;
      if (dx * dx + dy * dy <= reach * reach) {
        const double ex = x0 - robot[2], ey = y0 - robot[3];
        if (pieces > 0 && ex * ex + ey * ey < dx * dx + dy * dy - 1e-12) slot = 0.0;
        if (!followed) out.gap = std::min(out.gap, norm2(dx, dy) - body - r0);
        continue;
      }
    }
    for (std::size_t k = 0; k < pieces; ++k) {
      const double t0 = static_cast<double>(k) * p.step;
      double x1, y1, r1;
      person_at(p, i, k + 1, x1, y1, r1);
      const double ax = robot[2 * k], ay = robot[2 * k + 1], bx = robot[2 * k + 2], by = robot[2 * k + 3];
      const double dx = x0 - ax, dy = y0 - ay, vx = (x1 - x0) - (bx - ax), vy = (y1 - y0) - (by - ay);
      if (!followed) {  // the least predicted gap, for ranking commands that are all unsafe
        const double a = vx * vx + vy * vy;
        const double s = a > 0 ? std::clamp(-(dx * vx + dy * vy) / a, 0.0, 1.0) : 0.0;
        const double ex = dx + s * vx, ey = dy + s * vy;
        out.gap = std::min(out.gap, std::sqrt(ex * ex + ey * ey) - body - std::max(r0, r1));
      }
      if (t0 < slot) {
        const double s = linear_onset(dx, dy, vx, vy, body + std::max(r0, r1) + margin);
        if (s >= 0) slot = std::min(slot, t0 + s * (std::min(static_cast<double>(k + 1) * p.step, o.horizon) - t0));
      }
      x0 = x1;
      y0 = y1;
      r0 = r1;
    }
  }
}

// Straight-line time to come within `reach` of a body at `d` (relative position) moving at `w`, the robot
// moving at u; +inf beyond the horizon. Already within reach: 0 only if the robot's motion brings it closer.
double linear_time(double dx, double dy, double ux, double uy, double wx, double wy, double reach, double horizon) {
  const double vx = wx - ux, vy = wy - uy;
  const double a = vx * vx + vy * vy, b = dx * vx + dy * vy, c = dx * dx + dy * dy - reach * reach;
  if (c <= 0) return ux * dx + uy * dy > 0 ? 0.0 : kInf;
  if (a <= 0) return kInf;
  const double disc = b * b - a * c;
  if (disc < 0) return kInf;
  const double t = (-b - std::sqrt(disc)) / a;
  return t >= 0 && t <= horizon ? t : kInf;
}

CollisionTimes vo_times(const Footprint& fp, const SafetyOptions& o, double v, double omega, const PointsView& pts,
                        const PeopleView& p) {
  CollisionTimes out;
  const double turn = omega * o.vo_turn_time;
  const double ux = v * std::cos(turn), uy = v * std::sin(turn);
  const double body = fp.reach();
  const double far = std::fabs(v) * o.horizon + body + o.margin, far2 = far * far;
  for (std::size_t i = 0; i < pts.count; ++i) {
    const double px = pts.xy[2 * i], py = pts.xy[2 * i + 1];
    if (px * px + py * py > far2) continue;
    out.stop = std::min(out.stop, linear_time(px, py, ux, uy, 0.0, 0.0, body + o.margin, o.horizon));
  }
  for (std::size_t i = 0; i < p.tracks; ++i) {
    double x0, y0, r0, x1, y1, r1;
    person_at(p, i, 0, x0, y0, r0);
    person_at(p, i, 1, x1, y1, r1);
    const double wx = p.steps > 1 ? (x1 - x0) / p.step : 0.0, wy = p.steps > 1 ? (y1 - y0) / p.step : 0.0;
    const bool followed = p.followed[i] != 0;
    const double t = linear_time(x0, y0, ux, uy, wx, wy, body + r0 + (followed ? o.margin : o.people_margin),
                                 o.horizon);
    double& slot = followed ? out.stop : out.people;
    slot = std::min(slot, t);
  }
  return out;
}

// The stopping requirement (s): the command holds for the reaction time, then the robot brakes at decel_max;
// a polygon also has to stop turning (at alpha_max: turning in place sweeps its corners), a disc does not.
double stop_time(const SafetyOptions& o, double v, double turning = 0.0) {
  return o.reaction + std::max(std::fabs(v) / (2.0 * o.decel_max), std::fabs(turning) / (2.0 * o.alpha_max));
}

// The largest speed (m/s) from which the robot stops (reaction, then decel_max) within `distance` m.
double stoppable_speed(const SafetyOptions& o, double distance) {
  if (!std::isfinite(distance)) return kInf;
  const double d = std::max(0.0, distance);
  return o.decel_max * (-o.reaction + std::sqrt(o.reaction * o.reaction + 2.0 * d / o.decel_max));
}

void check_call(double v, double omega, double v0, double omega0, double dt) {
  finite(v, "v");
  finite(omega, "omega");
  finite(v0, "v0");
  finite(omega0, "omega0");
  positive(dt, "dt");
}

}  // namespace

void check_people(const PeopleView& p) {
  if (p.tracks == 0) return;
  if (p.xy == nullptr || p.radius == nullptr || p.followed == nullptr) {
    throw std::invalid_argument("people: positions, radii and followed flags are required for " +
                                std::to_string(p.tracks) + " tracks");
  }
  if (p.steps == 0) throw std::invalid_argument("people: steps: expected at least one prediction per track, got 0");
  positive(p.step, "people step");
  for (std::size_t i = 0; i < 2 * p.tracks * p.steps; ++i) finite(p.xy[i], "people positions");
  for (std::size_t i = 0; i < p.tracks * p.steps; ++i) nonnegative(p.radius[i], "people radii");
}

void check_safety_options(const SafetyOptions& o) {
  if (o.mode != CheckMode::rollout && o.mode != CheckMode::velocity_obstacle && o.mode != CheckMode::none) {
    throw std::invalid_argument("mode: expected rollout, velocity_obstacle or none, got " +
                                std::to_string(static_cast<int>(o.mode)));
  }
  positive(o.horizon, "horizon");
  nonnegative(o.margin, "margin");
  nonnegative(o.people_margin, "people_margin");
  nonnegative(o.people_time, "people_time");
  if (o.people_time > o.horizon) {
    throw std::invalid_argument("people_time: " + std::to_string(o.people_time) + " s exceeds the horizon " +
                                std::to_string(o.horizon) + " s");
  }
  nonnegative(o.reaction, "reaction");
  positive(o.v_max, "v_max");
  positive(o.omega_max, "omega_max");
  positive(o.accel_max, "accel_max");
  positive(o.decel_max, "decel_max");
  positive(o.alpha_max, "alpha_max");
  positive(o.emergency_decel, "emergency_decel");
  if (o.emergency_decel < o.decel_max) {
    throw std::invalid_argument("emergency_decel: " + std::to_string(o.emergency_decel) +
                                " m/s² is below decel_max " + std::to_string(o.decel_max));
  }
  if (o.v_samples < 2) throw std::invalid_argument("v_samples: expected >= 2, got " + std::to_string(o.v_samples));
  if (o.omega_samples < 2) {
    throw std::invalid_argument("omega_samples: expected >= 2, got " + std::to_string(o.omega_samples));
  }
  nonnegative(o.vo_turn_time, "vo_turn_time");
  nonnegative(o.window_time, "window_time");
  nonnegative(o.stop_margin, "stop_margin");
  nonnegative(o.slowdown_margin, "slowdown_margin");
  if (!(std::isfinite(o.slowdown_ratio) && o.slowdown_ratio > 0 && o.slowdown_ratio <= 1)) {
    throw std::invalid_argument("slowdown_ratio: expected a value in (0, 1], got " + std::to_string(o.slowdown_ratio));
  }
  nonnegative(o.time_before_collision, "time_before_collision");
}

namespace {

CollisionTimes times_of(const MarginBoundary& b, const SafetyOptions& o, const Motion& m, const PointsView& points,
                        const PeopleView& people, PointGrid& grid) {
  if (o.mode == CheckMode::velocity_obstacle) return vo_times(b.footprint(), o, m.v1, m.w1, points, people);
  CollisionTimes out;
  out.stop = rollout_points(b, o, m, grid);
  rollout_people(b.footprint(), o, m, people, out);
  return out;
}

}  // namespace

CollisionTimes collision_times(const Footprint& fp, const SafetyOptions& o, double v, double omega,
                               const PointsView& points, const PeopleView& people) {
  const MarginBoundary b(fp, o.margin);
  thread_local PointGrid grid;
  grid.build(points, std::fabs(v) * o.horizon + fp.reach() + o.margin, kGridCell);
  return times_of(b, o, constant(v, omega), points, people, grid);
}

void limit_command(const SafetyOptions& o, double v, double omega, double v0, double omega0, double dt, double v_min,
                   double& v_out, double& omega_out) {
  double lo, hi;
  if (v0 >= 0) {
    hi = v0 + o.accel_max * dt;
    lo = v0 > o.decel_max * dt ? v0 - o.decel_max * dt : -o.accel_max * (dt - v0 / o.decel_max);
  } else {
    lo = v0 - o.accel_max * dt;
    hi = -v0 > o.decel_max * dt ? v0 + o.decel_max * dt : o.accel_max * (dt + v0 / o.decel_max);
  }
  const double top = std::min(hi, o.v_max), bottom = std::max(lo, std::min(v_min, 0.0));
  v_out = top >= bottom ? std::clamp(v, bottom, top) : (v0 > 0 ? lo : hi);  // beyond a limit: brake within decel
  const double wlo = omega0 - o.alpha_max * dt, whi = omega0 + o.alpha_max * dt;
  const double wtop = std::min(whi, o.omega_max), wbottom = std::max(wlo, -o.omega_max);
  omega_out = wtop >= wbottom ? std::clamp(omega, wbottom, wtop) : (omega0 > 0 ? wlo : whi);
}

namespace {

// What the search and its exhaustive reference share: the desired command's target, the window of
// targets (what the limits reach within window_time), each target's motion (reached at the limits
// and then held), its stopping requirement, its slack and its cost.
struct Window {
  const Footprint& fp;
  const SafetyOptions& o;
  double v, omega, v0, omega0, delay;
  double vlo = 0.0, vhi = 0.0, wlo = 0.0, whi = 0.0, tv0 = 0.0, tw0 = 0.0;

  Window(const Footprint& f, const SafetyOptions& opt, double v_, double omega_, double v0_, double omega0_, double dt,
         double v_min)
      : fp(f), o(opt), v(v_), omega(omega_), v0(v0_), omega0(omega0_), delay(std::max(0.0, opt.reaction - dt)) {
    const double w = std::max(o.window_time, dt);
    limit_command(o, -1e9, -1e9, v0, omega0, w, v_min, vlo, wlo);
    limit_command(o, 1e9, 1e9, v0, omega0, w, v_min, vhi, whi);
    tv0 = std::clamp(v, vlo, vhi);
    tw0 = std::clamp(omega, wlo, whi);
  }
  double target_v(int i) const { return vlo + (vhi - vlo) * i / (o.v_samples - 1); }
  double target_w(int j) const { return wlo + (whi - wlo) * j / (o.omega_samples - 1); }
  Motion motion(double tv, double tw) const {
    const double rate = std::fabs(tv) > std::fabs(v0) && tv * v0 >= 0 ? o.accel_max : o.decel_max;
    const double ramp = std::max(std::fabs(tv - v0) / rate, std::fabs(tw - omega0) / o.alpha_max);
    return at(v0, omega0, delay + 0.5 * ramp, tv, tw);
  }
  // How long (s) the robot needs before the points and the followed person: stop_time.
  double need(double cv, double cw) const { return stop_time(o, cv, fp.is_polygon() ? cw : 0.0); }
  // >= 0: safe; else how much too soon (s) the nearer of the two collisions comes.
  double slack(double cv, double cw, const CollisionTimes& t) const {
    return std::min(std::min(t.stop, o.horizon) - need(cv, cw), std::min(t.people, o.horizon) - o.people_time);
  }
  double cost(double cv, double cw) const {
    const double dv = (cv - v) / o.v_max, dw = (cw - omega) / o.omega_max;
    return dv * dv + dw * dw;
  }
  // The grid's points as far as the fastest target can reach.
  double reach() const {
    return std::max({std::fabs(vlo), std::fabs(vhi), std::fabs(v0)}) * o.horizon + fp.reach() + o.margin;
  }
};

// The ranking: a safe candidate (slack s >= 0) before any unsafe one, the cheaper first; of unsafe ones,
// the later collision first, then the wider predicted gap, then the nearer to the desired command.
// Whether the candidate (s, gap, cost) goes before the best so far (a candidate of equal rank does not).
bool ranks_before(double s, double gap, double c, bool best_safe, double best_slack, double best_gap, double best_cost) {
  if (s >= 0) return !best_safe || c < best_cost;
  if (best_safe) return false;
  if (std::fabs(s - best_slack) > kSlackTie) return s > best_slack;
  if (std::fabs(gap - best_gap) > kGapTie) return gap > best_gap;
  return c < best_cost;
}

// One target of the search and what is known of it. The people's times are computed whole (cheap); the
// points' walk may stop early, once what it found settles the question asked (`points` is then an upper
// bound of the whole walk's result, which is never more).
struct Candidate {
  double v = 0.0, w = 0.0, cost = 0.0, need = 0.0;
  Motion m;
  CollisionTimes people;  // the people's times (stop: the followed person's); VO: every time
  double points = kInf;   // the points' earliest contact: exact when `whole`
  bool walked = false, whole = false;

  CollisionTimes times() const {
    CollisionTimes t = people;
    t.stop = std::min(points, people.stop);
    return t;
  }
};

}  // namespace

CheckResult check_command(const Footprint& fp, const SafetyOptions& o, double v, double omega, double v0,
                          double omega0, double dt, double v_min, const PointsView& points, const PeopleView& people) {
  check_call(v, omega, v0, omega0, dt);
  finite(v_min, "v_min");
  CheckResult r;
  limit_command(o, v, omega, v0, omega0, dt, v_min, r.v, r.omega);
  if (o.mode == CheckMode::none) return r;
  const double horizon = o.horizon;
  const Window win(fp, o, v, omega, v0, omega0, dt, v_min);
  const MarginBoundary boundary(fp, o.margin);
  thread_local PointGrid grid;  // scratch: its buffers are kept from call to call
  grid.build(points, win.reach(), kGridCell);
  const bool vo = o.mode == CheckMode::velocity_obstacle;
  auto make = [&](double cv, double cw) {
    Candidate c;
    c.v = cv;
    c.w = cw;
    c.cost = win.cost(cv, cw);
    c.need = win.need(cv, cw);
    c.m = win.motion(cv, cw);
    if (vo) {
      c.people = vo_times(fp, o, cv, cw, points, people);
      c.walked = c.whole = true;
    } else {
      rollout_people(fp, o, c.m, people, c.people);
    }
    return c;
  };
  // The points' walk of candidate c, stopped once enough(t) holds for the earliest contact t so far.
  auto walk = [&](Candidate& c, auto&& enough) {
    bool cut = false;
    c.points = rollout_points(boundary, o, c.m, grid, enough, cut);
    c.walked = true;
    c.whole = !cut;
  };
  // Whether c is safe, walking its points only as far as that needs: unsafe once a contact comes sooner
  // than it needs (the whole walk's would come as soon or sooner). A safe one's times are whole.
  // `capped`: first a walk that looks no farther than the time c needs (kCapSlack beyond it; the
  // per-point bounds then skip most points): a contact it finds more than kCapSlack before that
  // shows c unsafe (the whole walk meets that point too, and its time differs at most by rounding
  // where the limits filter it: c.points keeps kCapSlack above it as its bound); anything else
  // (no such contact) is settled by the whole walk, whose times the answer needs anyway.
  double witness[2] = {0.0, 0.0};
  bool has_witness = false;
  auto safe = [&](Candidate& c, bool capped) {
    if (std::min(c.people.people, horizon) < o.people_time) return false;
    if (std::min(c.people.stop, horizon) < c.need) return false;
    if (capped && !c.walked) {
      const PointCheck check(boundary, o, c.m);
      const double cap = c.need + kCapSlack, soon = c.need - kCapSlack;
      // the point that showed the last target unsafe, first: it most often shows this one unsafe too
      double t = has_witness ? check(witness[0], witness[1], std::min(cap, horizon)) : kInf;
      if (!(t < soon)) {
        bool cut = false;
        t = rollout_points(boundary, o, c.m, check, grid, [&](double x) { return x < soon; }, cut, cap, witness);
      }
      if (t < soon) {
        has_witness = true;
        c.points = t + kCapSlack;
        c.walked = true;
        return false;
      }
    }
    if (!c.walked) walk(c, [&](double t) { return t < c.need; });
    return c.whole && win.slack(c.v, c.w, c.times()) >= 0;
  };
  Candidate desired = make(win.tv0, win.tw0);
  r.evaluated = 1;
  if (safe(desired, false)) {
    r.times = desired.times();
    return r;
  }
  r.passed = false;
  // The cheapest safe target is the answer (of equal costs the first in the grid's order, speeds
  // outer, turn rates inner): the targets by cost, until the first safe one.
  thread_local std::vector<Candidate> cands;
  thread_local std::vector<std::size_t> order;
  cands.clear();
  for (int i = 0; i < o.v_samples; ++i) {
    const double cv = win.target_v(i);
    for (int j = 0; j < o.omega_samples; ++j) {
      Candidate c;
      c.v = cv;
      c.w = win.target_w(j);
      c.cost = win.cost(c.v, c.w);
      cands.push_back(c);
    }
  }
  order.resize(cands.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cands[a].cost < cands[b].cost; });
  for (const std::size_t k : order) {
    Candidate& c = cands[k];
    c = make(c.v, c.w);
    ++r.evaluated;
    if (safe(c, true)) {
      r.times = c.times();
      limit_command(o, c.v, c.w, v0, omega0, dt, v_min, r.v, r.omega);
      return r;
    }
  }
  // None is safe: the least unsafe, by the ranking in the grid's order from the desired target. A
  // candidate whose slack cannot come within kSlackTie of the best so far (its points' walk stopped at
  // a contact early enough to show it) is not ranked before it whatever the rest of its walk finds.
  if (!desired.whole) walk(desired, [](double) { return false; });
  r.times = desired.times();
  double best_slack = win.slack(desired.v, desired.w, r.times), best_cost = desired.cost, best_gap = r.times.gap;
  double best_v = desired.v, best_w = desired.w;
  auto bound = [&](const Candidate& c, double t) {  // c's slack when its points' contact comes at t, or before
    return std::min(std::min(std::min(t, c.people.stop), horizon) - c.need,
                    std::min(c.people.people, horizon) - o.people_time);
  };
  for (Candidate& c : cands) {
    if (bound(c, c.points) - best_slack < -kSlackTie) continue;
    if (!c.whole) {
      const PointCheck check(boundary, o, c.m);
      if (has_witness) {  // the last contact found: its time, kCapSlack above for rounding, bounds c's slack
        const double t = check(witness[0], witness[1], horizon);
        if (bound(c, t + kCapSlack) - best_slack < -kSlackTie) continue;
      }
      bool cut = false;
      c.points = rollout_points(boundary, o, c.m, check, grid,
                                [&](double t) { return bound(c, t) - best_slack < -kSlackTie; }, cut, kInf, witness);
      c.walked = true;
      c.whole = !cut;
      has_witness = has_witness || c.points < kInf;
      if (!c.whole) continue;
    }
    const CollisionTimes t = c.times();
    const double s = win.slack(c.v, c.w, t);
    if (ranks_before(s, t.gap, c.cost, false, best_slack, best_gap, best_cost)) {
      best_slack = s;
      best_cost = c.cost;
      best_gap = t.gap;
      best_v = c.v;
      best_w = c.w;
      r.times = t;
    }
  }
  r.feasible = false;
  limit_command(o, best_v, best_w, v0, omega0, dt, v_min, r.v, r.omega);
  return r;
}

CheckResult check_command_exhaustive(const Footprint& fp, const SafetyOptions& o, double v, double omega, double v0,
                                     double omega0, double dt, double v_min, const PointsView& points,
                                     const PeopleView& people) {
  check_call(v, omega, v0, omega0, dt);
  finite(v_min, "v_min");
  CheckResult r;
  limit_command(o, v, omega, v0, omega0, dt, v_min, r.v, r.omega);
  if (o.mode == CheckMode::none) return r;
  const Window win(fp, o, v, omega, v0, omega0, dt, v_min);
  const MarginBoundary boundary(fp, o.margin);
  PointGrid grid;
  grid.build(points, win.reach(), kGridCell);
  r.times = times_of(boundary, o, win.motion(win.tv0, win.tw0), points, people, grid);
  r.evaluated = 1;
  double best_slack = win.slack(win.tv0, win.tw0, r.times);
  if (best_slack >= 0) return r;
  r.passed = false;
  double best_cost = win.cost(win.tv0, win.tw0), best_gap = r.times.gap, best_v = win.tv0, best_w = win.tw0;
  bool best_safe = false;
  for (int i = 0; i < o.v_samples; ++i) {
    const double cv = win.target_v(i);
    for (int j = 0; j < o.omega_samples; ++j) {
      const double cw = win.target_w(j);
      const CollisionTimes t = times_of(boundary, o, win.motion(cv, cw), points, people, grid);
      ++r.evaluated;
      const double s = win.slack(cv, cw, t), c = win.cost(cv, cw);
      if (ranks_before(s, t.gap, c, best_safe, best_slack, best_gap, best_cost)) {
        best_safe = s >= 0;
        best_slack = s;
        best_cost = c;
        best_gap = t.gap;
        best_v = cv;
        best_w = cw;
        r.times = t;
      }
    }
  }
  r.feasible = best_safe;
  limit_command(o, best_v, best_w, v0, omega0, dt, v_min, r.v, r.omega);
  return r;
}

MonitorResult monitor_command(const Footprint& fp, const SafetyOptions& o, double v, double omega, double v0,
                              double dt, const PointsView& points, const PeopleView& people) {
  check_call(v, omega, v0, 0.0, dt);
  MonitorResult r;
  r.v = v;
  r.omega = omega;
  if (v == 0.0) return r;  // turning in place or standing: nothing to run into (the disc)
  const double sign = v > 0 ? 1.0 : -1.0, speed = std::fabs(v);
  // Zones, in the direction of motion.
  bool stop = false, slow = false;
  for (std::size_t i = 0; i < points.count && !stop; ++i) {
    const double px = points.xy[2 * i], py = points.xy[2 * i + 1];
    if (sign * px <= 0) continue;
    const double c = fp.distance(px, py);
    stop = c < o.stop_margin;
    slow = slow || c < o.slowdown_margin;
  }
  for (std::size_t i = 0; i < people.tracks && !stop; ++i) {
    double x, y, rad;
    person_at(people, i, 0, x, y, rad);
    if (sign * x <= 0) continue;
    const double c = fp.distance(x, y) - rad;
    stop = c < o.stop_margin;
    slow = slow || (people.followed[i] == 0 && c < o.slowdown_margin);
  }
  // Approach: the time before collision of this command, on its exact arc.
  SafetyOptions ro = o;
  ro.mode = CheckMode::rollout;
  // Other people where they are now, as Nav2's monitor takes its sources (where they go is the check's);
  // the followed person as predicted (a person walking away ahead is no obstacle to slow for).
  CollisionTimes t = collision_times(fp, ro, v, omega, points, PeopleView{});
  thread_local std::vector<double> robot;  // scratch: where the robot is at each prediction step, once for all
  if (people.tracks > 0) robot_track(ro, constant(v, omega), people, robot);
  for (std::size_t i = 0; i < people.tracks; ++i) {
    const bool followed = people.followed[i] != 0;
    const PeopleView one{people.xy + 2 * i * people.steps, people.radius + i * people.steps, people.followed + i, 1,
                         followed ? people.steps : std::min<std::size_t>(people.steps, 1), people.step};
    CollisionTimes ti;  // collision_times without the points: the person's rollout alone
    rollout_people(fp, ro, robot, one, ti);
    t.stop = std::min(t.stop, ti.stop);
    t.people = std::min(t.people, ti.people);
  }
  r.time_to_collision = std::min(t.stop, t.people);
  const double d_stop = speed * t.stop, d_people = speed * t.people;
  double hard = std::min(stoppable_speed(o, d_stop), stoppable_speed(o, d_people));
  if (stop) hard = 0.0;
  const double comfort = r.time_to_collision < o.time_before_collision && o.time_before_collision > 0
                             ? std::min(d_stop, d_people) / o.time_before_collision
                             : kInf;
  const double cap = slow ? o.slowdown_ratio * o.v_max : kInf;
  double soft = std::min(hard, std::min(comfort, cap));
  if (soft < kCreep) soft = 0.0;  // the approach would creep toward the body for ever: stop
  MonitorAction why = stop ? MonitorAction::stop : MonitorAction::approach;
  if (!stop && cap <= std::min(hard, comfort)) why = MonitorAction::slowdown;
  if (speed <= soft) return r;
  const double braked = std::max(0.0, std::fabs(v0) - o.decel_max * dt);  // the most decel_max allows
  double out = std::max(soft, braked);
  r.action = why;
  if (out > hard + 1e-12) {  // decel_max cannot stop it in time: brake harder
    out = std::max(hard, std::max(0.0, std::fabs(v0) - o.emergency_decel * dt));
    r.action = MonitorAction::emergency;
  }
  r.v = sign * std::min(out, speed);
  return r;
}

}  // namespace atstar
