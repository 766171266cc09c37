#pragma once
/// \file view_cone.hpp
/// Whether a point lies within a laser's field of view (Perception::build's test of the remembered
/// points), without an atan2 for the points that are clearly inside or outside.

#include <algorithm>
#include <cmath>

#include "atstar/frames.hpp"
#include "atstar/perception.hpp"

namespace atstar::detail {

/// The test as the bearing says it: the point's bearing from the laser, in the laser's frame, lies
/// within [lo, hi] of its field of view (heading_change from the middle at most half the width).
/// The reference: ViewCone::contains decides every point as this does.
inline bool in_view_by_bearing(const LaserView& w, double x, double y) {
  const double lo = std::min(w.fov_low, w.fov_high), hi = std::max(w.fov_low, w.fov_high);
  const double b = std::atan2(y - w.y, x - w.x) - w.yaw;
  return !(heading_change(b, (lo + hi) / 2) > (hi - lo) / 2);
}

/// One laser's field of view as a cone: the unit vector of its middle bearing (robot frame) and the
/// cosine of its half width. A point whose direction's cosine to the middle is more than kMargin
/// above or below that cosine (times its distance) is inside or outside whatever the rounding of
/// either test (the bearing test's angles are exact to about 1e-15 rad; kMargin in the cosine is at
/// least 1e-9 rad of angle at any width); the points nearer the edge, at the laser itself, and any
/// view the cone cannot say (a half width not in (0, pi), mounts and bearings beyond +-100 rad) take
/// the bearing test.
class ViewCone {
 public:
  static constexpr double kMargin = 1e-9;

  explicit ViewCone(const LaserView& w) : w_(w) {
    const double lo = std::fmin(w.fov_low, w.fov_high), hi = std::fmax(w.fov_low, w.fov_high);
    const double half = (hi - lo) / 2, mid = (lo + hi) / 2;
    fast_ = half > 0.0 && half < kPi - 1e-6 && std::fabs(w.yaw) <= 100.0 && std::fabs(lo) <= 100.0 &&
            std::fabs(hi) <= 100.0;
    ux_ = std::cos(w.yaw + mid);
    uy_ = std::sin(w.yaw + mid);
    const double c = std::cos(half);
    inside_ = c + kMargin;
    outside_ = c - kMargin;
  }

  bool contains(double x, double y) const {
    if (fast_) {
      const double dx = x - w_.x, dy = y - w_.y;
      const double n = std::sqrt(dx * dx + dy * dy);
      if (n > 1e-6 && n < 1e6) {
        const double dot = dx * ux_ + dy * uy_;
        if (dot > inside_ * n) return true;
        if (dot < outside_ * n) return false;
      }
    }
    return in_view_by_bearing(w_, x, y);
  }

 private:
  LaserView w_;
  double ux_ = 1.0, uy_ = 0.0, inside_ = 1.0, outside_ = 1.0;
  bool fast_ = false;
};

}  // namespace atstar::detail
