#include "atstar/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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
