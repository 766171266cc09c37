#pragma once
// Comparisons of std::hypot(dx, dy) with a fixed radius, decided from
// dx * dx + dy * dy wherever the sum is certain and by std::hypot itself only
// near the boundary (internal to the core). The results are those of the
// plain std::hypot comparison, NaN included: the sum's rounding error (a few
// units in the last place) is far inside the 1e-12 relative band.

#include <cmath>

namespace atstar::detail {

class RadiusTest {
 public:
  explicit RadiusTest(double radius)
      : r_(radius), lo_(radius * radius * (1.0 - 1e-12)), hi_(radius * radius * (1.0 + 1e-12)) {
    // Tiny radii: squares may underflow, so always ask std::hypot.
    if (!(radius > 1e-100 && radius < 1e100)) lo_ = -1.0, hi_ = HUGE_VAL;
  }

  /// std::hypot(dx, dy) <= radius.
  bool within(double dx, double dy) const {
    const double q = dx * dx + dy * dy;
    if (q <= lo_) return true;
    if (q >= hi_) return false;
    return std::hypot(dx, dy) <= r_;
  }

  /// std::hypot(dx, dy) > radius.
  bool beyond(double dx, double dy) const {
    const double q = dx * dx + dy * dy;
    if (q <= lo_) return false;
    if (q >= hi_) return true;
    return std::hypot(dx, dy) > r_;
  }

  /// std::hypot(dx, dy) >= radius.
  bool at_least(double dx, double dy) const {
    const double q = dx * dx + dy * dy;
    if (q <= lo_) return false;
    if (q >= hi_) return true;
    return std::hypot(dx, dy) >= r_;
  }

 private:
  double r_, lo_, hi_;
};

// A running nearest distance: farther(x, y) is true only when std::hypot(x, y) > the distance last
// set, for certain (its square beyond the set distance's square by more than their rounding); false
// otherwise (std::hypot must say). Nothing set: never farther.
class NearerThan {
 public:
  void set(double d) { bound_ = d > 1e-100 && d < 1e100 ? d * d * (1.0 + 1e-12) : HUGE_VAL; }
  bool farther(double x, double y) const { return x * x + y * y > bound_; }

 private:
  double bound_ = HUGE_VAL;
};

// The smallest std::hypot(x, y) over points, computing std::hypot only for
// points whose squared distance could beat the current minimum.
class NearestDistance {
 public:
  void add(double x, double y) {
    if (nearer_.farther(x, y)) return;  // farther than the nearest so far, for certain
    const double d = std::hypot(x, y);
    if (d < best_) {
      best_ = d;
      nearer_.set(d);
    }
  }
  double value() const { return best_; }

 private:
  double best_ = HUGE_VAL;
  NearerThan nearer_;
};

// std::hypot(ax, ay) > std::hypot(bx, by), decided from the squared sums wherever they differ by
// more than their rounding (a relative 1e-12 band) and by std::hypot itself otherwise, and for sums
// that may underflow or overflow. NaN compares as std::hypot does (false).
inline bool hypot_greater(double ax, double ay, double bx, double by) {
  const double qa = ax * ax + ay * ay, qb = bx * bx + by * by;
  if (qb > 1e-200 && qb < 1e200 && qa < 1e200) {
    if (qa > qb * (1.0 + 1e-12)) return true;
    if (qa < qb * (1.0 - 1e-12)) return false;
  }
  return std::hypot(ax, ay) > std::hypot(bx, by);
}

// std::hypot(x, y) < +infinity: any finite pair short of overflow without std::hypot.
inline bool hypot_finite(double x, double y) {
  if (std::fabs(x) < 1e300 && std::fabs(y) < 1e300) return true;
  return std::hypot(x, y) < HUGE_VAL;
}

// Whether the bearing of q differs from that of p by more than `limit` (radians): the test
// std::fabs(std::remainder(std::atan2(qy, qx) - std::atan2(py, px), 2 pi)) > limit — decided from the
// cosine of the angle between p and q (dot / (|p| |q|) against cos(limit), which `cos_limit` gives to
// within 1e-12) where it lies more than 1e-9 from cos(limit), and by the atan2 test itself nearer the
// limit, for vectors of length outside (1e-6, 1e6) and for limits not inside (1e-6, pi - 1e-6). The
// atan2 test's rounding (about 1e-15 rad) is far inside that margin (at least 1e-9 rad of angle).
class BearingApart {
 public:
  static constexpr double kMargin = 1e-9;

  BearingApart(double px, double py, double limit, double cos_limit) : px_(px), py_(py), limit_(limit) {
    pp_ = px * px + py * py;
    fast_ = limit > 1e-6 && limit < kTwoPi / 2 - 1e-6 && pp_ > 1e-12 && pp_ < 1e12;
    apart_ = cos_limit - kMargin;
    close_ = cos_limit + kMargin;
  }

  bool beyond(double qx, double qy) const {
    const int s = side(qx, qy);
    return s != 0 ? s > 0 : std::fabs(difference(qx, qy)) > limit_;
  }

  /// The opposite question as the atan2 test asks it: |remainder(...)| <= limit (false for NaN).
  bool within(double qx, double qy) const {
    const int s = side(qx, qy);
    return s != 0 ? s < 0 : std::fabs(difference(qx, qy)) <= limit_;
  }

  /// What the cosine decides where it is certain: 1 the bearings are more than the limit apart,
  /// -1 within it, 0 undecided (near the limit, a tiny or huge vector, NaN: the atan2 test decides).
  int side(double qx, double qy) const {
    if (!fast_) return 0;
    const double qq = qx * qx + qy * qy;
    if (!(qq > 1e-12 && qq < 1e12)) return 0;
    const double n = std::sqrt(pp_ * qq), dot = px_ * qx + py_ * qy;
    if (dot < apart_ * n) return 1;
    if (dot > close_ * n) return -1;
    return 0;
  }

  /// The atan2 test's bearing difference, remainder(atan2(qy, qx) - atan2(py, px), 2 pi) (the reference).
  double difference(double qx, double qy) const {
    return std::remainder(std::atan2(qy, qx) - std::atan2(py_, px_), kTwoPi);
  }

 private:
  static constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
  double px_, py_, limit_, pp_ = 0.0, apart_ = 1.0, close_ = 1.0;
  bool fast_ = false;
};

}  // namespace atstar::detail
