#include "atstar/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "atstar/arc.hpp"
#include "atstar/types.hpp"

namespace atstar {

namespace {

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Whether the closed segments p0-p1 and q0-q1 share a point.
bool segments_meet(const double* p0, const double* p1, const double* q0, const double* q1) {
  const double d1 = cross(q1[0] - q0[0], q1[1] - q0[1], p0[0] - q0[0], p0[1] - q0[1]);
  const double d2 = cross(q1[0] - q0[0], q1[1] - q0[1], p1[0] - q0[0], p1[1] - q0[1]);
  const double d3 = cross(p1[0] - p0[0], p1[1] - p0[1], q0[0] - p0[0], q0[1] - p0[1]);
  const double d4 = cross(p1[0] - p0[0], p1[1] - p0[1], q1[0] - p0[0], q1[1] - p0[1]);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  // collinear or touching: an end point on the other segment
  auto on = [](const double* a, const double* b, const double* c, double d) {  // c on segment a-b, d = cross
    return d == 0.0 && std::min(a[0], b[0]) <= c[0] && c[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= c[1] &&
           c[1] <= std::max(a[1], b[1]);
  };
  return on(q0, q1, p0, d1) || on(q0, q1, p1, d2) || on(p0, p1, q0, d3) || on(p0, p1, q1, d4);
}

}  // namespace

void check_footprint(const FootprintView& f) {
  if (f.vertex_count == 0) {
    check_finite_positive(f.radius, "footprint radius");
    return;
  }
  const std::size_t n = f.vertex_count;
  if (n < 3 || f.vertices == nullptr) {
    throw std::invalid_argument("footprint polygon: expected at least 3 vertices (x, y), got " + std::to_string(n));
  }
  for (std::size_t i = 0; i < 2 * n; ++i) {
    if (!std::isfinite(f.vertices[i])) {
      throw std::invalid_argument("footprint polygon: vertex " + std::to_string(i / 2) + " is not finite");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool neighbours = j == i + 1 || (i == 0 && j == n - 1);
      if (neighbours) continue;
      if (segments_meet(f.vertices + 2 * i, f.vertices + 2 * ((i + 1) % n), f.vertices + 2 * j,
                        f.vertices + 2 * ((j + 1) % n))) {
        throw std::invalid_argument("footprint polygon: edges " + std::to_string(i) + " and " + std::to_string(j) +
                                    " cross or touch (the polygon must be simple)");
      }
    }
  }
  double area2 = 0.0;  // twice the signed area (shoelace)
  for (std::size_t i = 0; i < n; ++i) {
    const double* a = f.vertices + 2 * i;
    const double* b = f.vertices + 2 * ((i + 1) % n);
    area2 += cross(a[0], a[1], b[0], b[1]);
  }
  if (!(std::abs(area2) > 1e-12)) throw std::invalid_argument("footprint polygon: its area is zero");
  // The base origin strictly inside (even-odd rule, as Footprint::distance) and off the boundary.
  bool inside = false;
  double d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double* a = f.vertices + 2 * i;
    const double* b = f.vertices + 2 * ((i + 1) % n);
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double t = std::clamp((-a[0] * ex - a[1] * ey) / std::max(ex * ex + ey * ey, 1e-24), 0.0, 1.0);
    d2 = std::min(d2, (a[0] + t * ex) * (a[0] + t * ex) + (a[1] + t * ey) * (a[1] + t * ey));
    if ((a[1] > 0.0) != (b[1] > 0.0) && 0.0 < ex * (-a[1]) / (b[1] - a[1]) + a[0]) inside = !inside;
  }
  if (!inside || !(d2 > 0.0)) {
    throw std::invalid_argument(
        "footprint polygon: the base origin (0, 0) must lie inside the polygon, off its boundary (the robot turns "
        "about it: give the vertices in the base frame)");
  }
}

Footprint::Footprint(const FootprintView& f) {
  check_footprint(f);
  if (f.vertex_count == 0) {
    radius_ = reach_ = f.radius;
    return;
  }
  const std::size_t n = f.vertex_count;
  edges_.reserve(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* a = f.vertices + 2 * i;
    const double* b = f.vertices + 2 * ((i + 1) % n);
    edges_.insert(edges_.end(), {a[0], a[1], b[0], b[1]});
    reach_ = std::max(reach_, std::hypot(a[0], a[1]));
  }
}

double Footprint::distance(double x, double y) const {
  if (edges_.empty()) return std::hypot(x, y) - radius_;
  if (std::isnan(x) || std::isnan(y)) return std::nan("");
  double d2 = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (std::size_t e = 0; e < edges_.size(); e += 4) {
    const double ax = edges_[e], ay = edges_[e + 1], bx = edges_[e + 2], by = edges_[e + 3];
    const double ex = bx - ax, ey = by - ay;
    const double len2 = std::max(ex * ex + ey * ey, 1e-24);
    const double t = std::clamp(((x - ax) * ex + (y - ay) * ey) / len2, 0.0, 1.0);
    const double dx = ax + t * ex - x, dy = ay + t * ey - y;
    d2 = std::min(d2, dx * dx + dy * dy);
    if ((ay > y) != (by > y) && x < ex * (y - ay) / (by - ay) + ax) inside = !inside;  // even-odd rule
  }
  const double d = std::sqrt(d2);
  return inside && d > 0.0 ? -d : d;
}

}  // namespace atstar

namespace atstar {

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kInf = std::numeric_limits<double>::infinity();

// How far a point turns, in the direction `sign` (+1 counter-clockwise), from the direction u to the
// direction w (both about the same centre), as a "diamond angle" in [0, 4): not the angle, but in the
// same order, without a trigonometric call (the least one is turned into radians once).
double diamond(double ux, double uy, double wx, double wy, double sign) {
  const double x = ux * wx + uy * wy, y = sign * (ux * wy - uy * wx);
  if (y >= 0) return x >= 0 ? y / (x + y + 1e-300) : 1.0 - x / (y - x);
  return x < 0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

// The angle (rad, in [0, 2 pi)) of the same turn.
double turned(double ux, double uy, double wx, double wy, double sign) {
  double a = std::atan2(sign * (ux * wy - uy * wx), ux * wx + uy * wy);
  if (a < 0) a += kTwoPi;
  return a;
}

}  // namespace

MarginBoundary::MarginBoundary(const Footprint& fp, double margin) : footprint_(&fp), margin_(margin) {
  if (!(std::isfinite(margin) && margin >= 0)) {
    throw std::invalid_argument("margin: expected a finite value >= 0, got " + std::to_string(margin));
  }
  const std::vector<double>& e = fp.edges();
  if (fp.is_polygon()) {
    circle_radius_ = margin;
    xlo_ = ylo_ = kInf;
    xhi_ = yhi_ = -kInf;
    for (std::size_t k = 0; k < e.size(); k += 4) {
      const double ax = e[k], ay = e[k + 1], bx = e[k + 2], by = e[k + 3];
      xlo_ = std::min(xlo_, ax);
      xhi_ = std::max(xhi_, ax);
      ylo_ = std::min(ylo_, ay);
      yhi_ = std::max(yhi_, ay);
      const double len = std::hypot(bx - ax, by - ay);
      if (!(len > 0)) continue;
      const double nx = (by - ay) / len * margin, ny = -(bx - ax) / len * margin;  // a normal, margin long
      segments_.insert(segments_.end(), {ax + nx, ay + ny, bx + nx, by + ny});
      if (margin > 0) {
        segments_.insert(segments_.end(), {ax - nx, ay - ny, bx - nx, by - ny});
        circles_.insert(circles_.end(), {ax, ay});
      }
    }
    // An offset segment strictly inside the polygon lies inside "within the margin": a point from
    // outside crosses the boundary before it, so it is never the first contact. A convex polygon holds
    // a segment whose ends it holds; this keeps each edge's inner side out of the search for a convex
    // base wider than twice the margin (the usual robot).
    bool convex = true;
    double turn = 0.0;
    for (std::size_t k = 0; k < e.size(); k += 4) {
      const std::size_t j = (k + 4) % e.size();
      const double c = (e[k + 2] - e[k]) * (e[j + 3] - e[j + 1]) - (e[k + 3] - e[k + 1]) * (e[j + 2] - e[j]);
      if (c != 0.0) {
        if (turn != 0.0 && (c > 0) != (turn > 0)) convex = false;
        turn = c;
      }
    }
    if (convex) {
      std::vector<double> kept;
      for (std::size_t k = 0; k < segments_.size(); k += 4) {
        const bool inside = fp.distance(segments_[k], segments_[k + 1]) < 0 && fp.distance(segments_[k + 2], segments_[k + 3]) < 0;
        if (!inside) kept.insert(kept.end(), segments_.begin() + static_cast<std::ptrdiff_t>(k),
                                 segments_.begin() + static_cast<std::ptrdiff_t>(k + 4));
      }
      segments_.swap(kept);
    }
  } else {
    circle_radius_ = fp.radius() + margin;
    circles_ = {0.0, 0.0};
    xlo_ = ylo_ = -fp.radius();
    xhi_ = yhi_ = fp.radius();
  }
  xlo_ -= margin;
  ylo_ -= margin;
  xhi_ += margin;
  yhi_ += margin;
}

SweptFootprint::SweptFootprint(const MarginBoundary& b, double v, double omega) : b_(&b), v_(v), omega_(omega) {
  const Footprint& fp = *b.footprint_;
  straight_ = std::fabs(omega) <= kStraightOmega || std::fabs(v / omega) > kStraightRadius;
  if (straight_) return;
  cy_ = v / omega;
  // A point comes within reach only at a distance from the centre between the footprint's nearest
  // (0 when the centre lies within the margin) and farthest, margin included.
  const double near = std::max(0.0, fp.distance(0.0, cy_) - b.margin_);
  double far = 0.0;
  if (fp.is_polygon()) {
    const std::vector<double>& e = fp.edges();
    for (std::size_t k = 0; k < e.size(); k += 4) far = std::max(far, std::hypot(e[k], e[k + 1] - cy_));
  } else {
    far = std::fabs(cy_) + fp.radius();
  }
  far += b.margin_;
  ring_lo2_ = near * near;
  ring_hi2_ = far * far;
}

double SweptFootprint::contact_time(double px, double py, double limit) const {
  if (!(limit >= 0) || (v_ == 0.0 && omega_ == 0.0)) return kInf;
  return straight_ ? line_time(px, py, limit) : circle_time(px, py, limit);
}

double SweptFootprint::circle_time(double px, double py, double limit) const {
  const double ux = px, uy = py - cy_;  // the point about the centre of rotation
  const double rho2 = ux * ux + uy * uy;
  if (rho2 < ring_lo2_ || rho2 > ring_hi2_) return kInf;
  const double reach = std::fabs(omega_) * limit;  // the most the point turns (rad)
  // so it travels rho x reach at most: farther than that from the footprint's box, it stays out
  const double bx = std::max({b_->xlo_ - px, 0.0, px - b_->xhi_}), by = std::max({b_->ylo_ - py, 0.0, py - b_->yhi_});
  if (bx * bx + by * by > rho2 * reach * reach) return kInf;
  const double sign = omega_ > 0 ? -1.0 : 1.0;  // fixed points turn against the robot
  double best = kInf, end_x = 0.0, end_y = 0.0;  // the least turn (diamond angle) and where it ends
  auto take = [&](double wx, double wy) {
    const double a = diamond(ux, uy, wx, wy, sign);
    if (a < best) {
      best = a;
      end_x = wx;
      end_y = wy;
    }
  };
  for (std::size_t k = 0; k < b_->segments_.size(); k += 4) {
    const double fx = b_->segments_[k], fy = b_->segments_[k + 1] - cy_;
    const double dx = b_->segments_[k + 2] - b_->segments_[k], dy = b_->segments_[k + 3] - b_->segments_[k + 1];
    const double a = dx * dx + dy * dy, b = fx * dx + fy * dy, c = fx * fx + fy * fy - rho2;
    // |f + lambda d|^2 - rho^2 = a lambda^2 + 2 b lambda + c: a root in [0, 1] needs the ends on two
    // sides of the circle, or both outside with the nearest point between them inside it
    const double c1 = a + 2.0 * b + c;
    if (c < 0 && c1 < 0) continue;
    if (c > 0 && c1 > 0 && (b >= 0 || b <= -a)) continue;
    const double disc = b * b - a * c;
    if (disc < 0 || !(a > 0)) continue;
    const double root = std::sqrt(disc);
    for (const double lambda : {(-b - root) / a, (-b + root) / a}) {
      if (lambda >= 0.0 && lambda <= 1.0) take(fx + lambda * dx, fy + lambda * dy);
    }
  }
  const double r = b_->circle_radius_, rho = std::sqrt(rho2);
  const double outer2 = (rho + r) * (rho + r), inner2 = (rho - r) * (rho - r);
  for (std::size_t k = 0; k < b_->circles_.size(); k += 2) {
    const double ex = b_->circles_[k], ey = b_->circles_[k + 1] - cy_;
    const double d2 = ex * ex + ey * ey;
    if (d2 > outer2 || d2 < inner2 || !(d2 > 0)) continue;  // the two circles do not meet
    const double d = std::sqrt(d2);
    const double along = (rho2 - r * r + d2) / (2.0 * d);
    const double h = std::sqrt(std::max(0.0, rho2 - along * along));
    const double cx = ex / d, cyy = ey / d;
    take(along * cx - h * cyy, along * cyy + h * cx);
    take(along * cx + h * cyy, along * cyy - h * cx);
  }
  if (best == kInf) return kInf;
  const double a = turned(ux, uy, end_x, end_y, sign);
  return a <= reach ? a / std::fabs(omega_) : kInf;
}

double SweptFootprint::line_time(double px, double py, double limit) const {
  // The point slides along -x at v (the robot drives along +x): q(s) = (px - sigma' s, py), s the travel.
  if (v_ == 0.0) return kInf;  // a turn slower than kStraightOmega in place: nothing moves
  const double sigma = v_ > 0 ? -1.0 : 1.0;
  const double travel = std::fabs(v_) * limit;
  if (py < b_->ylo_ || py > b_->yhi_) return kInf;
  if (sigma < 0 ? (px < b_->xlo_ || px - travel > b_->xhi_) : (px > b_->xhi_ || px + travel < b_->xlo_)) return kInf;
  double best = kInf;
  for (std::size_t k = 0; k < b_->segments_.size(); k += 4) {
    const double ax = b_->segments_[k], ay = b_->segments_[k + 1];
    const double dx = b_->segments_[k + 2] - ax, dy = b_->segments_[k + 3] - ay;
    if (dy == 0.0) continue;  // parallel to the motion: its ends' circles and the other edges meet the point first
    const double lambda = (py - ay) / dy;
    if (lambda < 0.0 || lambda > 1.0) continue;
    const double s = sigma * (ax + lambda * dx - px);
    if (s >= 0.0 && s <= travel) best = std::min(best, s);
  }
  const double r = b_->circle_radius_;
  for (std::size_t k = 0; k < b_->circles_.size(); k += 2) {
    const double dy = py - b_->circles_[k + 1];
    if (std::fabs(dy) > r) continue;
    const double half = std::sqrt(r * r - dy * dy);
    for (const double x : {b_->circles_[k] - half, b_->circles_[k] + half}) {
      const double s = sigma * (x - px);
      if (s >= 0.0 && s <= travel) best = std::min(best, s);
    }
  }
  return best < kInf ? best / std::fabs(v_) : kInf;
}

}  // namespace atstar
