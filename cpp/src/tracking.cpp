#include "atstar/tracking.hpp"

#include "atstar/detail/hypot_compare.hpp"
#include "atstar/frames.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace atstar {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Cluster centre = centroid + this x body radius along the viewing ray.
constexpr double kBodyOffset = 2.0 / kPi;
// A camera bearing confirms a cluster inside its angular span widened by this (radians).
constexpr double kBearingSlack = 2.0 * kPi / 180.0;
// A track older than this (s) must be re-acquired by a confirmed or moving cluster.
constexpr double kStale = 0.5;
// Measurement noise (m): a cluster's centre, and a detector's relative range error; bearings (radians).
constexpr double kClusterSigma = 0.05;
constexpr double kDetectorRangeSigma = 0.05;
constexpr double kDetectorBearingSigma = 1.0 * kPi / 180.0;
constexpr double kBearingSigma = 1.0 * kPi / 180.0;
// After a gap, an unconfirmed cluster is taken only within gate_min + this (m/s) x the gap of the
// prediction: how far a person who keeps their pace drifts from a constant-velocity prediction.
constexpr double kUnconfirmed = 0.5;
// Above this speed (m/s) the track is a walking person, whom a static cluster cannot be.
constexpr double kWalking = 0.4;


// numpy's pairwise summation of n values `stride` doubles apart (npy_pairwise_sum).
double pairwise_sum(const double* a, std::size_t n, std::size_t stride) {
  if (n < 8) {
    double res = 0.0;
    for (std::size_t i = 0; i < n; ++i) res += a[i * stride];
    return res;
  }
  if (n <= 128) {
    double r[8];
    for (std::size_t j = 0; j < 8; ++j) r[j] = a[j * stride];
    std::size_t i = 8;
    for (; i < n - (n % 8); i += 8)
      for (std::size_t j = 0; j < 8; ++j) r[j] += a[(i + j) * stride];
    double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) res += a[i * stride];
    return res;
  }
  std::size_t n2 = n / 2;
  n2 -= n2 % 8;
  return pairwise_sum(a, n2, stride) + pairwise_sum(a + n2 * stride, n - n2, stride);
}

// The sum of one segment as numpy's add.reduceat forms it: the first value plus the pairwise sum of the rest.
double reduceat_sum(const double* a, std::size_t n, std::size_t stride) {
  return n == 1 ? a[0] : a[0] + pairwise_sum(a + stride, n - 1, stride);
}

// Points of one set indexed by square cells a little larger than `gap`, so that all points within
// `gap` of a query point lie in the query's cell or one of its 8 neighbours. Only the points that can
// be near the query box are kept.
class NearSet {
 public:
  NearSet(const double* pts, std::size_t n, double gap, double x0, double y0, double x1, double y1) : gap_(gap) {
    if (n == 0 || !(x0 <= x1) || !(y0 <= y1)) return;
    cell_ = gap * (1.0 + 1e-9);
    double w = (x1 - x0) / cell_ + 3.0, h = (y1 - y0) / cell_ + 3.0;
    while (w * h > 4e6) {  // a very wide box: coarser cells (more candidates, still every near point)
      cell_ *= 2.0;
      w = (x1 - x0) / cell_ + 3.0;
      h = (y1 - y0) / cell_ + 3.0;
    }
    // Cells a little wider than the gap: two points within the gap differ by less than one cell on each
    // axis, the rounding of (x - x0) / cell included, so they lie in the same or in neighbouring cells.
    inv_cell_ = 1.0 / cell_;
    x0_ = x0 - cell_;
    y0_ = y0 - cell_;
    nx_ = static_cast<long>(w);
    ny_ = static_cast<long>(h);
    offset_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
    thread_local std::vector<long> cell_of;  // scratch, per thread: keeps its capacity between scans
    cell_of.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      const long c = cell_index(pts[2 * i], pts[2 * i + 1]);
      if (c < 0) continue;
      cell_of[i] = c;
      ++offset_[static_cast<std::size_t>(c) + 1];
    }
    for (std::size_t c = 1; c < offset_.size(); ++c) offset_[c] += offset_[c - 1];
    pts_.resize(2 * offset_.back());
    thread_local std::vector<std::size_t> fill;
    fill.assign(offset_.begin(), offset_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (cell_of[i] < 0) continue;
      const std::size_t k = fill[static_cast<std::size_t>(cell_of[i])]++;
      pts_[2 * k] = pts[2 * i];
      pts_[2 * k + 1] = pts[2 * i + 1];
    }
  }

  // Some point lies within `gap` of (x, y) (Euclidean distance as numpy's hypot).
  bool near(double x, double y) const {
    if (pts_.empty() || !std::isfinite(x) || !std::isfinite(y)) return false;
    const double fx = std::floor((x - x0_) * inv_cell_), fy = std::floor((y - y0_) * inv_cell_);
    if (!(fx >= 0 && fx < static_cast<double>(nx_) && fy >= 0 && fy < static_cast<double>(ny_))) return false;
    const long cx = static_cast<long>(fx), cy = static_cast<long>(fy);
    const std::size_t own = static_cast<std::size_t>(cy * nx_ + cx);
    if (any_within(x, y, offset_[own], offset_[own + 1])) return true;  // the likeliest cell first
    for (long gy = std::max(0L, cy - 1); gy <= std::min(ny_ - 1, cy + 1); ++gy) {
      const long row = gy * nx_;
      // the three cells of a row are consecutive in pts_; the own cell is done
      const std::size_t lo = offset_[static_cast<std::size_t>(row + std::max(0L, cx - 1))];
      const std::size_t hi = offset_[static_cast<std::size_t>(row + std::min(nx_ - 1, cx + 1) + 1)];
      if (gy != cy) {
        if (any_within(x, y, lo, hi)) return true;
      } else if (any_within(x, y, lo, offset_[own]) || any_within(x, y, offset_[own + 1], hi)) {
        return true;
      }
    }
    return false;
  }

 private:
  bool any_within(double x, double y, std::size_t lo, std::size_t hi) const {
    for (std::size_t k = lo; k < hi; ++k)
      if (gap_.within(x - pts_[2 * k], y - pts_[2 * k + 1])) return true;
    return false;
  }

  long cell_index(double x, double y) const {
    const double fx = std::floor((x - x0_) * inv_cell_), fy = std::floor((y - y0_) * inv_cell_);
    if (!(fx >= 0 && fx < static_cast<double>(nx_) && fy >= 0 && fy < static_cast<double>(ny_))) return -1;  // also NaN
    return static_cast<long>(fy) * nx_ + static_cast<long>(fx);
  }

  detail::RadiusTest gap_;
  double cell_ = 1.0, inv_cell_ = 1.0, x0_ = 0.0, y0_ = 0.0;
  long nx_ = 0, ny_ = 0;
  std::vector<std::size_t> offset_;
  std::vector<double> pts_;
};

// Per cluster: at least half of its points lie within `gap` of `other`'s.
void overlaps(const double* xy, const Clusters& c, const double* other, std::size_t other_count, double gap,
              double box[4], std::vector<std::uint8_t>& out) {
  out.assign(c.size(), 0);
  if (other_count == 0 || c.size() == 0) return;
  const NearSet set(other, other_count, gap, box[0], box[1], box[2], box[3]);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto a = static_cast<std::size_t>(c.start[i]), b = static_cast<std::size_t>(c.stop[i]);
    const std::size_t n = b - a, need = (n + 1) / 2;  // at least half: 2 hits >= n
    std::size_t hits = 0, misses = 0;
    for (std::size_t k = a; k < b && hits < need && misses <= n - need; ++k) {
      if (set.near(xy[2 * k], xy[2 * k + 1])) {
        ++hits;
      } else {
        ++misses;
      }
    }
    out[i] = hits >= need ? 1 : 0;
  }
}

void check_segments(const ScanSegment* segs, std::size_t count, std::size_t n) {
  for (std::size_t k = 0; k < count; ++k) {
    const bool ok = k == 0 ? segs[0].begin == 0 : segs[k].begin > segs[k - 1].begin;
    if (!ok || segs[k].begin > n || (segs[k].begin == n && n > 0)) {
      throw std::invalid_argument("segments: segment " + std::to_string(k) + " begins at point " +
                                  std::to_string(segs[k].begin) + "; begins must increase from 0 within the " +
                                  std::to_string(n) + " points");
    }
    if (!std::isfinite(segs[k].origin_x) || !std::isfinite(segs[k].origin_y)) {
      throw std::invalid_argument("segments: segment " + std::to_string(k) + "'s origin is not finite");
    }
  }
}

void fill_clusters(const double* xy, std::size_t n, double gap, double body_radius, const ScanSegment* segs,
                   std::size_t seg_count, const double* old, std::size_t old_count, const double* previous,
                   std::size_t previous_count, Clusters& out) {
  check_finite_positive(gap, "gap");
  check_finite_positive(body_radius, "body_radius");
  const ScanSegment whole;
  if (seg_count == 0) {
    segs = &whole;
    seg_count = 1;
  }
  check_segments(segs, seg_count, n);
  out.start.clear();
  out.stop.clear();
  out.centre.clear();
  out.width.clear();
  out.span.clear();
  out.is_static.clear();
  out.foreground.clear();
  out.continues.clear();
  if (n == 0) return;
  out.start.push_back(0);
  const detail::RadiusTest chain(gap);
  std::size_t next_seg = 1;
  for (std::size_t i = 1; i < n; ++i) {
    const bool new_laser = next_seg < seg_count && segs[next_seg].begin == i;
    if (new_laser) ++next_seg;
    if (new_laser || chain.beyond(xy[2 * i] - xy[2 * i - 2], xy[2 * i + 1] - xy[2 * i - 1])) {
      out.stop.push_back(static_cast<std::int64_t>(i));
      out.start.push_back(static_cast<std::int64_t>(i));
    }
  }
  out.stop.push_back(static_cast<std::int64_t>(n));
  const double offset = kBodyOffset * body_radius;
  double box[4] = {kInf, kInf, -kInf, -kInf};  // the points' bounding box
  for (std::size_t k = 0; k < n; ++k) {
    box[0] = std::min(box[0], xy[2 * k]);
    box[1] = std::min(box[1], xy[2 * k + 1]);
    box[2] = std::max(box[2], xy[2 * k]);
    box[3] = std::max(box[3], xy[2 * k + 1]);
  }
  std::size_t seg = 0;
  for (std::size_t i = 0; i < out.start.size(); ++i) {
    const auto a = static_cast<std::size_t>(out.start[i]), b = static_cast<std::size_t>(out.stop[i]);
    while (seg + 1 < seg_count && segs[seg + 1].begin <= a) ++seg;  // the laser this cluster is of
    const std::size_t seg_begin = segs[seg].begin, seg_end = seg + 1 < seg_count ? segs[seg + 1].begin : n;
    const double ox = segs[seg].origin_x, oy = segs[seg].origin_y;
    const double count = static_cast<double>(b - a);
    const double cx = reduceat_sum(xy + 2 * a, b - a, 2) / count, cy = reduceat_sum(xy + 2 * a + 1, b - a, 2) / count;
    const double rx = cx - ox, ry = cy - oy;
    const double dist = std::max(std::hypot(rx, ry), 1e-9);
    out.centre.push_back(cx + rx / dist * offset);
    out.centre.push_back(cy + ry / dist * offset);
    out.width.push_back(std::hypot(xy[2 * (b - 1)] - xy[2 * a], xy[2 * (b - 1) + 1] - xy[2 * a + 1]));
    double lo = kInf, hi = -kInf;
    for (std::size_t k = a; k < b; ++k) {
      const double bearing = std::atan2(xy[2 * k + 1], xy[2 * k]);
      lo = std::min(lo, bearing);
      hi = std::max(hi, bearing);
    }
    out.span.push_back(lo);
    out.span.push_back(hi);
    // (range(k) > range(j) of the ranges from the laser, and kInf > range(j), without std::hypot where the
    // squares decide: detail::hypot_greater)
    auto farther = [&](std::size_t k, std::size_t j) {
      return detail::hypot_greater(xy[2 * k] - ox, xy[2 * k + 1] - oy, xy[2 * j] - ox, xy[2 * j + 1] - oy);
    };
    auto finite = [&](std::size_t j) { return detail::hypot_finite(xy[2 * j] - ox, xy[2 * j + 1] - oy); };
    const bool before = a > seg_begin ? farther(a - 1, a) : finite(a);
    const bool after = b < seg_end ? farther(b, b - 1) : finite(b - 1);
    out.foreground.push_back(before && after ? 1 : 0);
  }
  overlaps(xy, out, old, old_count, gap, box, out.is_static);
  overlaps(xy, out, previous, previous_count, gap, box, out.continues);
}

}  // namespace

Clusters cluster_points(const double* xy, std::size_t count, double gap, double body_radius, double origin_x,
                        double origin_y, const double* old, std::size_t old_count, const double* previous,
                        std::size_t previous_count) {
  ScanSegment one;
  one.origin_x = origin_x;
  one.origin_y = origin_y;
  return cluster_segments(xy, count, gap, body_radius, &one, 1, old, old_count, previous, previous_count);
}

Clusters cluster_segments(const double* xy, std::size_t count, double gap, double body_radius,
                          const ScanSegment* segments, std::size_t segment_count, const double* old,
                          std::size_t old_count, const double* previous, std::size_t previous_count) {
  Clusters out;
  fill_clusters(xy, count, gap, body_radius, segments, segment_count, old, old_count, previous, previous_count, out);
  return out;
}

void cluster_segments_into(const double* xy, std::size_t count, double gap, double body_radius,
                           const ScanSegment* segments, std::size_t segment_count, const double* old,
                           std::size_t old_count, const double* previous, std::size_t previous_count, Clusters& out) {
  fill_clusters(xy, count, gap, body_radius, segments, segment_count, old, old_count, previous, previous_count, out);
}

void assign_least_cost(const double* cost, std::size_t rows, std::size_t cols, std::vector<long>& out) {
  out.assign(rows, -1);
  if (rows == 0 || cols == 0) return;
  // The Hungarian method with potentials (Kuhn-Munkres, O(n^2 m)) on a square matrix padded with a
  // large finite cost; forbidden (+inf) pairs cost `big`, and assignments of cost >= big are dropped.
  const std::size_t n = std::max(rows, cols);
  double finite_max = 0.0;
  for (std::size_t k = 0; k < rows * cols; ++k)
    if (std::isfinite(cost[k])) finite_max = std::max(finite_max, std::fabs(cost[k]));
  const double big = 2.0 * (finite_max + 1.0) * static_cast<double>(n) + 1.0;
  auto at = [&](std::size_t r, std::size_t c) {
    if (r >= rows || c >= cols) return big;
    const double v = cost[r * cols + c];
    return std::isfinite(v) ? v : big;
  };
  // 1-based arrays of the classic formulation
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0), minv(n + 1);
  std::vector<std::size_t> p(n + 1, 0), way(n + 1, 0);
  std::vector<char> used(n + 1);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = kInf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = at(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {  // ties: the lowest column (deterministic)
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  for (std::size_t j = 1; j <= n; ++j) {
    const std::size_t r = p[j] - 1, c = j - 1;
    if (p[j] == 0 || r >= rows || c >= cols) continue;
    if (std::isfinite(cost[r * cols + c])) out[r] = static_cast<long>(c);
  }
}


void check_tracker_options(const TrackerOptions& o) {
  check_finite_positive(o.cluster_gap, "cluster_gap");
  check_finite_positive(o.person_radius, "person_radius");
  check_finite_positive(o.person_max_width, "person_max_width");
  check_finite_positive(o.detector_gate, "detector_gate");
  check_finite_positive(o.gate_min, "gate_min");
  if (!std::isfinite(o.gate_growth) || o.gate_growth < 0.0) {
    throw std::invalid_argument("gate_growth: " + std::to_string(o.gate_growth) + " must be a finite number >= 0");
  }
  check_finite_positive(o.gate_max, "gate_max");
  check_finite_positive(o.accel_noise, "accel_noise");
  check_finite_positive(o.coast_time, "coast_time");
  check_finite_positive(o.lost_timeout, "lost_timeout");
  check_finite_positive(o.people_timeout, "people_timeout");
  check_finite_positive(o.tentative_timeout, "tentative_timeout");
  check_finite_positive(o.leg_width, "leg_width");
  check_finite_positive(o.leg_pair_distance, "leg_pair_distance");
  check_finite_positive(o.legs_width, "legs_width");
  check_finite_positive(o.leg_radius, "leg_radius");
  check_finite_positive(o.mahalanobis_gate, "mahalanobis_gate");
  if (o.confirm_hits < 1) {
    throw std::invalid_argument("confirm_hits: " + std::to_string(o.confirm_hits) + " must be at least 1");
  }
  if (!std::isfinite(o.confirm_travel) || o.confirm_travel < 0.0) {
    throw std::invalid_argument("confirm_travel: " + std::to_string(o.confirm_travel) + " must be a finite number >= 0");
  }
}

namespace {

// Measurement noise (m) of the others' candidates: a body-sized cluster, a leg pair or both legs seen
// as one, a lone leg (the body's centre lies up to a leg's spacing from it).
constexpr double kLegsSigma = 0.08;
constexpr double kLegSigma = 0.12;
// A tentative track this close (m) to the followed person, or to an older track, is the same person.
constexpr double kSamePerson = 0.35;
// Another person's track seen within this (s) can claim a candidate from the followed person.
constexpr double kRecent = 0.3;
// The middle of a body (m either side of its centre) where a laser must see past a detection for it to
// be a false positive.
constexpr double kThrough = 0.2;
// The detector's votes for the followed person fade with this time constant (s); a track with at least
// kMinVotes and kSwitchVotes more than the followed track takes over the followed identity.
constexpr double kVoteTime = 3.0;
constexpr double kMinVotes = 2.5;
constexpr double kSwitchVotes = 1.5;
// A return this far in bearing (radians) from a cluster's end is its neighbour (several beams of any
// laser of 0.25-1 degree resolution); farther, the beams between returned nothing.
constexpr double kAdjacent = 2.0 * kPi / 180.0;
// The followed person's detection must fit their prediction within this Mahalanobis distance squared
// (chi-square, 2 degrees of freedom, 99.9 %): a detector's false positive that passes its appearance
// score is not taken for them.
constexpr double kTargetGate = 13.82;

void predict(Track& t, double dt, const TrackerOptions& o) {
  double f[4][4] = {{1, 0, dt, 0}, {0, 1, 0, dt}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  if (t.age > 0) f[2][2] = f[3][3] = std::exp(-dt / o.coast_time);  // unseen: the speed fades
  const double a2 = o.accel_noise * o.accel_noise;
  const double q_pp = a2 * (std::pow(dt, 4.0) / 4), q_pv = a2 * (std::pow(dt, 3.0) / 2), q_vv = a2 * (dt * dt);
  double x[4], fp[4][4];
  for (int i = 0; i < 4; ++i) {
    x[i] = 0.0;
    for (int k = 0; k < 4; ++k) x[i] += f[i][k] * t.x[k];
    for (int j = 0; j < 4; ++j) {
      fp[i][j] = 0.0;
      for (int k = 0; k < 4; ++k) fp[i][j] += f[i][k] * t.p[k][j];
    }
  }
  for (int i = 0; i < 4; ++i) {
    t.x[i] = x[i];
    for (int j = 0; j < 4; ++j) {
      double v = 0.0;
      for (int k = 0; k < 4; ++k) v += fp[i][k] * f[j][k];
      t.p[i][j] = v;
    }
  }
  // Q: the white-acceleration model on each axis, (px, vx) and (py, vy).
  t.p[0][0] += q_pp;
  t.p[0][2] += q_pv;
  t.p[2][0] += q_pv;
  t.p[2][2] += q_vv;
  t.p[1][1] += q_pp;
  t.p[1][3] += q_pv;
  t.p[3][1] += q_pv;
  t.p[3][3] += q_vv;
}

// A new track at (zx, zy) with measurement covariance r, standing still, velocity uncertain (1 m/s).
void start(Track& t, double zx, double zy, const double r[2][2]) {
  t.x[0] = zx;
  t.x[1] = zy;
  t.x[2] = t.x[3] = 0.0;
  for (auto& row : t.p) std::fill(row, row + 4, 0.0);
  t.p[0][0] = r[0][0];
  t.p[1][1] = r[1][1];
  t.p[2][2] = t.p[3][3] = 1.0;
  t.birth[0] = zx;
  t.birth[1] = zy;
}

void position_update(Track& t, double zx, double zy, const double r[2][2]) {
  // H = [I 0]: S = P[:2, :2] + R, K = P[:, :2] S^-1.
  const double s00 = t.p[0][0] + r[0][0], s01 = t.p[0][1] + r[0][1], s10 = t.p[1][0] + r[1][0],
               s11 = t.p[1][1] + r[1][1];
  const double det = s00 * s11 - s01 * s10;
  const double i00 = s11 / det, i01 = -s01 / det, i10 = -s10 / det, i11 = s00 / det;
  double k[4][2];
  for (int i = 0; i < 4; ++i) {
    k[i][0] = t.p[i][0] * i00 + t.p[i][1] * i10;
    k[i][1] = t.p[i][0] * i01 + t.p[i][1] * i11;
  }
  const double y0 = zx - t.x[0], y1 = zy - t.x[1];
  for (int i = 0; i < 4; ++i) t.x[i] += k[i][0] * y0 + k[i][1] * y1;
  double p[4][4];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) p[i][j] = t.p[i][j] - (k[i][0] * t.p[0][j] + k[i][1] * t.p[1][j]);  // (I - K H) P
  std::copy(&p[0][0], &p[0][0] + 16, &t.p[0][0]);
}

void bearing_update(Track& t, double bearing_odom, const double pose[3]) {
  const double dx = t.x[0] - pose[0], dy = t.x[1] - pose[1];
  const double d2 = std::max(dx * dx + dy * dy, 1e-6);
  const double h[4] = {-dy / d2, dx / d2, 0.0, 0.0};
  const double residual = std::remainder(bearing_odom - std::atan2(dy, dx), 2.0 * kPi);
  double ph[4];  // P H^T
  for (int i = 0; i < 4; ++i) ph[i] = t.p[i][0] * h[0] + t.p[i][1] * h[1];
  const double s = h[0] * ph[0] + h[1] * ph[1] + kBearingSigma * kBearingSigma;
  double k[4];
  for (int i = 0; i < 4; ++i) {
    k[i] = ph[i] / s;
    t.x[i] += k[i] * residual;
  }
  double hp[4];  // H P
  for (int j = 0; j < 4; ++j) hp[j] = h[0] * t.p[0][j] + h[1] * t.p[1][j];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) t.p[i][j] -= k[i] * hp[j];
}

// Just lost: coast only on a velocity the filter is sure of (speed above 2 sigma).
void forget_unsure_velocity(Track& t) {
  const double sigma = std::sqrt(std::max(t.p[2][2] + t.p[3][3], 0.0) / 2);
  if (std::hypot(t.x[2], t.x[3]) < 2.0 * sigma) t.x[2] = t.x[3] = 0.0;
}

// A detector's position (robot frame) as a measurement in the odometry frame: its range and bearing errors.
void detector_noise(double detx, double dety, double yaw, double r[2][2]) {
  const double rng = std::max(std::hypot(detx, dety), 0.1);
  const double b = std::atan2(dety, detx) + yaw;
  const double ux = std::cos(b), uy = std::sin(b), vx = -uy, vy = ux;
  const double sr = (kDetectorRangeSigma * rng) * (kDetectorRangeSigma * rng);
  const double sb = (kDetectorBearingSigma * rng) * (kDetectorBearingSigma * rng);
  r[0][0] = ux * ux * sr + vx * vx * sb;
  r[0][1] = ux * uy * sr + vx * vy * sb;
  r[1][0] = uy * ux * sr + vy * vx * sb;
  r[1][1] = uy * uy * sr + vy * vy * sb;
}

// The Mahalanobis distance squared of (zx, zy) from track t's predicted position, the measurement's
// covariance (r00, r01; r01, r11) added; +infinity when the innovation covariance is singular.
double mahalanobis2(const Track& t, double zx, double zy, double r00, double r01, double r11) {
  const double y0 = zx - t.x[0], y1 = zy - t.x[1];
  const double s00 = t.p[0][0] + r00, s01 = t.p[0][1] + r01, s11 = t.p[1][1] + r11;
  const double det = s00 * s11 - s01 * s01;
  return det > 0 ? (s11 * y0 * y0 - 2.0 * s01 * y0 * y1 + s00 * y1 * y1) / det : kInf;
}

// Where the points of one step stand as people: which laser each cluster is of, raw centroids, and
// the body centre of a cluster or of two clusters taken together (a leg pair).
struct PersonGeometry {
  const double* xy;
  std::size_t n;
  const Clusters& cl;
  const ScanSegment* segs;
  std::size_t seg_count;
  const TrackerOptions& o;

  std::size_t laser_of(std::size_t i) const {
    std::size_t s = 0;
    const auto a = static_cast<std::size_t>(cl.start[i]);
    while (s + 1 < seg_count && segs[s + 1].begin <= a) ++s;
    return s;
  }
  void centroid(std::size_t i, double& x, double& y) const {
    const auto a = static_cast<std::size_t>(cl.start[i]), b = static_cast<std::size_t>(cl.stop[i]);
    double sx = 0, sy = 0;
    for (std::size_t k = a; k < b; ++k) {
      sx += xy[2 * k];
      sy += xy[2 * k + 1];
    }
    x = sx / static_cast<double>(b - a);
    y = sy / static_cast<double>(b - a);
  }
  bool leg(std::size_t i) const { return cl.width[i] <= o.leg_width; }
  // The clusters strictly between lo and hi (the same laser) are the background seen through the gap
  // between two legs: each of their points lies beyond the line through the legs' centroids, along its
  // beam, by more than a leg's radius. True when there are none.
  bool seen_between(std::size_t lo, std::size_t hi) const {
    const auto a = static_cast<std::size_t>(cl.stop[lo]), b = static_cast<std::size_t>(cl.start[hi]);
    if (a >= b) return true;
    const ScanSegment& s = segs[laser_of(lo)];
    double ax, ay, bx, by;
    centroid(lo, ax, ay);
    centroid(hi, bx, by);
    ax -= s.origin_x;
    ay -= s.origin_y;
    const double ex = bx - s.origin_x - ax, ey = by - s.origin_y - ay;
    const double across = ax * ey - ay * ex;
    for (std::size_t k = a; k < b; ++k) {
      const double qx = xy[2 * k] - s.origin_x, qy = xy[2 * k + 1] - s.origin_y;
      const double den = qx * ey - qy * ex;
      if (den == 0.0) return false;
      const double t = across / den;  // the beam meets the line at t x q
      if (!(t > 0.0) || !(std::hypot(qx, qy) * (1.0 - t) > o.leg_radius)) return false;
    }
    return true;
  }
  // The leg-like cluster beside i, or -1: on either side the first leg-like cluster of the same laser
  // (not `taken`) with its centroid within leg_pair_distance of i's, either next to i in beam order or
  // with only the background seen between the legs in between (seen_between: beams that pass between
  // a walking person's legs return from behind them); the nearer of the two sides.
  long partner(std::size_t i, const std::vector<std::uint8_t>* taken) const {
    if (!leg(i)) return -1;
    double cx, cy;
    centroid(i, cx, cy);
    long best = -1;
    double best_d = o.leg_pair_distance;
    const std::size_t own = laser_of(i);
    const ScanSegment& s = segs[own];
    const double ri = std::hypot(cx - s.origin_x, cy - s.origin_y);
    // a centroid within leg_pair_distance of i's lies within this bearing of it (clusters run in bearing)
    const double reach = ri > o.leg_pair_distance ? std::asin(o.leg_pair_distance / ri) : kPi;
    // (the bearing test |remainder(atan2(j) - atan2(i), 2 pi)| > reach, by the cosine where it is certain)
    const detail::BearingApart apart(cx - s.origin_x, cy - s.origin_y, reach, std::cos(reach));
    const detail::RadiusTest pair(o.leg_pair_distance);
    const long count = static_cast<long>(cl.size());
    for (long step : {-1L, 1L}) {
      for (long j = static_cast<long>(i) + step; j >= 0 && j < count; j += step) {
        const auto u = static_cast<std::size_t>(j);
        if (laser_of(u) != own) break;
        double x, y;
        centroid(u, x, y);
        if (apart.beyond(x - s.origin_x, y - s.origin_y)) break;
        if (!seen_between(std::min(i, u), std::max(i, u))) break;
        if (leg(u) && !(taken != nullptr && (*taken)[u]) && pair.within(x - cx, y - cy)) {
          const double d = std::hypot(x - cx, y - cy);
          if (d <= best_d) {
            best_d = d;
            best = j;
          }
          break;
        }
      }
    }
    return best;
  }
  // The body centre (robot frame) of cluster i, or of clusters i and j (j = -1: i alone): a cluster
  // wider than legs_width, or one not in the foreground (a body partly hidden by what is nearer), is a
  // body (its centre as clustering put it); legs are where their centres are.
  void centre(std::size_t i, long j, double& x, double& y) const {
    if (j < 0 && (cl.width[i] > o.legs_width || !foreground(i, i))) {  // a body (perhaps partly hidden)
      x = cl.centre[2 * i];
      y = cl.centre[2 * i + 1];
      return;
    }
    double ax, ay;
    centroid(i, ax, ay);
    if (j >= 0) {
      double bx, by;
      centroid(static_cast<std::size_t>(j), bx, by);
      ax = 0.5 * (ax + bx);
      ay = 0.5 * (ay + by);
    }
    const ScanSegment& s = segs[laser_of(i)];
    const double rx = ax - s.origin_x, ry = ay - s.origin_y, d = std::max(std::hypot(rx, ry), 1e-9);
    const double off = 2.0 / kPi * o.leg_radius;
    x = ax + rx / d * off;
    y = ay + ry / d * off;
  }
  // Clusters lo..hi (adjacent) in the foreground: the points just before and after them are farther.
  bool foreground(std::size_t lo, std::size_t hi) const {
    const std::size_t s = laser_of(lo);
    const std::size_t begin = segs[s].begin, end = s + 1 < seg_count ? segs[s + 1].begin : n;
    const auto a = static_cast<std::size_t>(cl.start[lo]), b = static_cast<std::size_t>(cl.stop[hi]);
    const double ox = segs[s].origin_x, oy = segs[s].origin_y;
    // (range(k) > range(j) and kInf > range(j) of the ranges from the laser: detail::hypot_greater)
    auto farther = [&](std::size_t k, std::size_t j) {
      return detail::hypot_greater(xy[2 * k] - ox, xy[2 * k + 1] - oy, xy[2 * j] - ox, xy[2 * j + 1] - oy);
    };
    auto finite = [&](std::size_t j) { return detail::hypot_finite(xy[2 * j] - ox, xy[2 * j + 1] - oy); };
    // a neighbour counts only when it is the next return in bearing: past a gap of no returns (open
    // space, beyond the range) the body stands before nothing (|remainder(atan2(k) - atan2(end), 2 pi)|
    // <= kAdjacent, by the cosine where it is certain: detail::BearingApart)
    static const double cos_adjacent = std::cos(kAdjacent);
    auto beside = [&](std::size_t k, std::size_t end_point) {
      const detail::BearingApart apart(xy[2 * end_point] - ox, xy[2 * end_point + 1] - oy, kAdjacent, cos_adjacent);
      return apart.within(xy[2 * k] - ox, xy[2 * k + 1] - oy);
    };
    const bool before = a > begin && beside(a - 1, a) ? farther(a - 1, a) : finite(a);
    const bool after = b < end && beside(b, b - 1) ? farther(b, b - 1) : finite(b - 1);
    return before && after;
  }
};

}  // namespace

Tracker::Tracker(const TrackerOptions& options) : options_(options) {
  check_tracker_options(options_);
  reset();
}

void Tracker::reset() {
  tracks_.clear();
  followed_ = -1;
  next_id_ = 0;
  ever_seen_ = false;
  previous_.clear();
  people_.clear();
}

const double* Tracker::state() const {
  static const double zeros[4] = {0, 0, 0, 0};
  return followed_ >= 0 ? tracks_[static_cast<std::size_t>(followed_)].x : zeros;
}

const double* Tracker::covariance() const {
  static const double zeros[16] = {};
  return followed_ >= 0 ? &tracks_[static_cast<std::size_t>(followed_)].p[0][0] : zeros;
}

bool Tracker::follow(std::int64_t id) {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (tracks_[i].id != id) continue;
    if (followed_ != static_cast<long>(i)) previous_.clear();
    followed_ = static_cast<long>(i);
    tracks_[i].confirmed = true;
    ever_seen_ = ever_seen_ || tracks_[i].hits > 0;
    return true;
  }
  return false;
}

void Tracker::unfollow() {
  followed_ = -1;
  previous_.clear();
}

std::optional<TrackEstimate> Tracker::update(const double* xy, std::size_t count, const ScanSegment* segments,
                                             std::size_t segment_count, const double pose[3], double dt,
                                             std::optional<double> bearing, const double* detection,
                                             const double* old, std::size_t old_count, const double* others,
                                             std::size_t other_count) {
  static const ScanSegment whole;
  step_ = Step{xy, count, segment_count == 0 ? &whole : segments, segment_count == 0 ? 1 : segment_count, pose,
               std::cos(pose[2]), std::sin(pose[2]), dt};
  for (Track& t : tracks_) {
    t.seen = false;
    t.still = false;
    t.first = t.last = t.gap_first = t.gap_last = 0;
  }
  const Track* before = followed_track();
  const bool was_seen = before != nullptr && before->age == 0.0;
  for (Track& t : tracks_) {
    predict(t, dt, options_);
    t.age += dt;
  }
  previous_here_.clear();
  for (std::size_t k = 0; k + 1 < previous_.size(); k += 2) {  // last step's person points, seen from here
    const double dx = previous_[k] - pose[0], dy = previous_[k + 1] - pose[1];
    previous_here_.push_back(dx * step_.c + dy * step_.s);
    previous_here_.push_back(-dx * step_.s + dy * step_.c);
  }
  fill_clusters(xy, count, options_.cluster_gap, options_.person_radius, segments, segment_count, old, old_count,
                previous_here_.data(), previous_here_.size() / 2, clusters_);
  describe_clusters();
  const Followed mine = associate_followed(bearing, detection, was_seen);
  gather_candidates(mine.rejected, detection, others, other_count);
  associate_others();
  const bool seen = reidentify() || mine.seen;
  prune();
  return report(seen);
}

Track* Tracker::followed_track() { return followed_ >= 0 ? &tracks_[static_cast<std::size_t>(followed_)] : nullptr; }

void Tracker::describe_clusters() {
  const TrackerOptions& o = options_;
  const Clusters& cl = clusters_;
  const PersonGeometry geo{step_.xy, step_.count, cl, step_.segs, step_.seg_count, o};
  const std::size_t n = cl.size();
  taken_.assign(n, 0);
  // Per cluster, as one person's body: its leg partner, the body's centre, in the foreground and static
  // with the partner (a leg seen beside the other is no fragment past an edge).
  partner_.assign(n, -1);
  body_.resize(2 * n);
  fg_.assign(n, 0);
  static_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const long j = geo.partner(i, nullptr);
    partner_[i] = j;
    geo.centre(i, j, body_[2 * i], body_[2 * i + 1]);
    if (j < 0) {
      fg_[i] = cl.foreground[i] || geo.foreground(i, i);
      static_[i] = cl.is_static[i];
    } else {
      const auto u = static_cast<std::size_t>(j);
      fg_[i] = geo.foreground(std::min(i, u), std::max(i, u)) ? 1 : 0;
      static_[i] = cl.is_static[i] && cl.is_static[u] ? 1 : 0;
    }
  }
  // A candidate another person's recent confirmed track explains better (a smaller Mahalanobis
  // distance, within the gate) than the followed person's prediction is theirs: someone crossing in
  // front of the followed person does not take over their identity.
  claimed_.assign(n, 0);
  const Track* f = followed_track();
  if (f == nullptr || tracks_.size() <= 1) return;
  const double r2 = kLegsSigma * kLegsSigma;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(cl.width[i] <= o.person_max_width)) continue;
    const double zx = step_.odom_x(body_[2 * i], body_[2 * i + 1]), zy = step_.odom_y(body_[2 * i], body_[2 * i + 1]);
    const double mine = mahalanobis2(*f, zx, zy, r2, 0.0, r2);
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
      const Track& t = tracks_[k];
      if (static_cast<long>(k) == followed_ || !t.confirmed || t.age > kRecent) continue;
      const double theirs = mahalanobis2(t, zx, zy, r2, 0.0, r2);
      if (theirs <= o.mahalanobis_gate && theirs < mine) {
        claimed_[i] = 1;
        break;
      }
    }
  }
}

long Tracker::nearest_track(double zx, double zy, bool others_only) const {
  long near = -1;
  double best = options_.detector_gate;
  const detail::RadiusTest gate(options_.detector_gate);  // farther never beats `best`
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    if (others_only && static_cast<long>(k) == followed_) continue;
    if (!gate.within(tracks_[k].x[0] - zx, tracks_[k].x[1] - zy)) continue;
    const double d = std::hypot(tracks_[k].x[0] - zx, tracks_[k].x[1] - zy);
    if (d <= best) {
      best = d;
      near = static_cast<long>(k);
    }
  }
  return near;
}

void Tracker::acquire(double zx, double zy, const double r[2][2]) {
  // A new followed track at an odometry-frame point: an existing track of someone there is taken over
  // (their identity and motion kept), else a new one starts.
  const long near = nearest_track(zx, zy, false);
  Track* f;
  if (near >= 0) {
    followed_ = near;
    f = followed_track();
    position_update(*f, zx, zy, r);
  } else {
    tracks_.emplace_back();
    followed_ = static_cast<long>(tracks_.size()) - 1;
    f = &tracks_.back();
    f->id = next_id_++;
    start(*f, zx, zy, r);
  }
  f->confirmed = true;
}

void Tracker::measure_followed(std::size_t i) {
  // The followed person's measurement from cluster i: with the leg beside it when it is one of a pair.
  const double cluster_r[2][2] = {{kClusterSigma * kClusterSigma, 0.0}, {0.0, kClusterSigma * kClusterSigma}};
  const long j = partner_[i];
  const double px = body_[2 * i], py = body_[2 * i + 1];
  taken_[i] = 1;
  if (j >= 0) taken_[static_cast<std::size_t>(j)] = 1;
  const double zx = step_.odom_x(px, py), zy = step_.odom_y(px, py);
  Track* f = followed_track();
  if (f == nullptr) {
    acquire(zx, zy, cluster_r);
    f = followed_track();
  } else {
    position_update(*f, zx, zy, cluster_r);
  }
  const std::size_t lo = j >= 0 ? std::min<std::size_t>(i, static_cast<std::size_t>(j)) : i;
  const std::size_t hi = j >= 0 ? std::max<std::size_t>(i, static_cast<std::size_t>(j)) : i;
  f->first = clusters_.start[lo];
  f->last = clusters_.stop[hi];
  f->gap_first = clusters_.stop[lo];  // the background seen between the legs is not theirs
  f->gap_last = clusters_.start[hi];
}

bool Tracker::seen_past(double px, double py) const {
  // A detection the laser sees past: some laser's returns across the middle of a body there (within
  // kThrough m either side of it, where a person's legs would be) all lie beyond it by more than
  // person_radius, at least three of them. Nobody stands there: a detector's false positive.
  const Step& st = step_;
  for (std::size_t g = 0; g < st.seg_count; ++g) {
    const double ox = st.segs[g].origin_x, oy = st.segs[g].origin_y;
    const double b = std::atan2(py - oy, px - ox), r = std::hypot(px - ox, py - oy);
    if (r <= kThrough) continue;
    const double half = std::asin(std::min(1.0, kThrough / r));
    const std::size_t lo = st.segs[g].begin, hi = g + 1 < st.seg_count ? st.segs[g + 1].begin : st.count;
    int beyond = 0;
    bool blocked = false;
    for (std::size_t k = lo; k < hi && !blocked; ++k) {
      const double qx = st.xy[2 * k] - ox, qy = st.xy[2 * k + 1] - oy;
      if (std::fabs(std::remainder(std::atan2(qy, qx) - b, 2.0 * kPi)) > half) continue;
      if (std::hypot(qx, qy) > r + options_.person_radius) {
        ++beyond;
      } else {
        blocked = true;
      }
    }
    if (!blocked && beyond >= 3) return true;
  }
  return false;
}

Tracker::Followed Tracker::associate_followed(std::optional<double> bearing, const double* detection,
                                              bool was_seen) {
  const TrackerOptions& o = options_;
  const Step& st = step_;
  const double* pose = st.pose;
  const Clusters& cl = clusters_;
  const std::size_t n = cl.size();
  auto person = [&](std::size_t i) { return cl.width[i] <= o.person_max_width; };
  auto distance_to = [&](std::size_t i, double x, double y) {
    return std::hypot(body_[2 * i] - x, body_[2 * i + 1] - y);
  };
  Followed out;
  Track* f = followed_track();
  bool camera = bearing.has_value();  // the camera's bearing counts (not the bearing of a false sighting)
  if (detection != nullptr && f != nullptr) {
    // A detector errs (false positives that pass its appearance score): a detection farther than
    // gate_max from the person's prediction is not them. The track coasts on; should the person
    // really be that far, the track is dropped after lost_timeout and the next detection starts anew.
    // The camera's bearing of that sighting is the same false sighting: dropped with it.
    // Nearer than gate_max, it must also fit the prediction's uncertainty (the Mahalanobis gate, with
    // the detector's range and bearing errors), unless it is within gate_min of the prediction.
    const double dx = f->x[0] - pose[0], dy = f->x[1] - pose[1];
    const double predx = st.c * dx + st.s * dy, predy = -st.s * dx + st.c * dy;
    const double miss = std::hypot(detection[0] - predx, detection[1] - predy);
    bool fits = miss <= o.gate_min;
    if (!fits && miss <= o.gate_max) {
      double r[2][2];
      detector_noise(detection[0], detection[1], pose[2], r);
      fits = mahalanobis2(*f, st.odom_x(detection[0], detection[1]), st.odom_y(detection[0], detection[1]), r[0][0],
                          r[0][1], r[1][1]) <= kTargetGate;
    }
    if (!fits) {
      out.rejected = detection;
      detection = nullptr;
      camera = false;
    }
  }
  if (out.rejected != nullptr && seen_past(out.rejected[0], out.rejected[1])) out.rejected = nullptr;
  // The detector's votes for who the followed person is fade with time; a detection of them that the
  // followed track took votes for it, one it refused votes for the track it falls on (gather_candidates).
  const double fade = std::exp(-st.dt / kVoteTime);
  for (Track& t : tracks_) t.votes *= fade;
  if (detection != nullptr && f != nullptr) f->votes += 1.0;
  long chosen = -1;
  bool seen = false;
  if (detection != nullptr) {
    const double detx = detection[0], dety = detection[1];
    double best = kInf;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = distance_to(i, detx, dety);
      if (person(i) && d <= o.detector_gate && d < best) {
        best = d;
        chosen = static_cast<long>(i);
      }
    }
    if (chosen >= 0) {
      measure_followed(static_cast<std::size_t>(chosen));
    } else {  // the detector's own position: its range and bearing errors
      double r[2][2];
      detector_noise(detx, dety, pose[2], r);
      if (f == nullptr) {
        acquire(st.odom_x(detx, dety), st.odom_y(detx, dety), r);
      } else {
        position_update(*f, st.odom_x(detx, dety), st.odom_y(detx, dety), r);
      }
    }
    seen = true;
  } else {
    auto confirmed = [&](std::size_t i) {
      return camera && cl.span[2 * i] - kBearingSlack <= *bearing && *bearing <= cl.span[2 * i + 1] + kBearingSlack;
    };
    if (f != nullptr) {
      const double dx = f->x[0] - pose[0], dy = f->x[1] - pose[1];
      const double predx = st.c * dx + st.s * dy, predy = -st.s * dx + st.c * dy;
      const double age = f->age;
      const double gate = std::min(o.gate_min + o.gate_growth * age, o.gate_max);
      const bool walking = std::hypot(f->x[2], f->x[3]) > kWalking;
      double best = kInf, best_confirmed = kInf;
      long any = -1, any_confirmed = -1;
      for (std::size_t i = 0; i < n; ++i) {
        const double d = distance_to(i, predx, predy);
        bool ok = person(i) && d <= gate && (!claimed_[i] || confirmed(i));
        // a walking person is not where something stood a while ago, unless it is them, stopping
        if (walking) ok = ok && (!static_[i] || cl.continues[i]);
        if (age > kStale) {
          // After a gap: the camera's confirmation, or a moving body in the open near where the
          // person's own motion would have taken them. The wide gate is for confirmed clusters
          // only: a face of a box that the robot has just come round is not where obstacles were a
          // while ago either, and 2 m from the prediction it was taken for the person standing
          // behind the box, whose phantom velocity the robot then chased.
          ok = ok && (confirmed(i) || (fg_[i] && !static_[i] && d <= o.gate_min + kUnconfirmed * age));
        } else {  // a fragment seen past an edge is a wall's end, unless it is the person going behind it
          ok = ok && (confirmed(i) || fg_[i] || cl.continues[i]);
        }
        if (!ok) continue;
        if (d < best) {
          best = d;
          any = static_cast<long>(i);
        }
        if (confirmed(i) && d < best_confirmed) {
          best_confirmed = d;
          any_confirmed = static_cast<long>(i);
        }
      }
      chosen = any_confirmed >= 0 ? any_confirmed : any;  // confirmed clusters first
    } else if (camera) {
      double best = kInf;
      for (std::size_t i = 0; i < n; ++i) {
        if (!(person(i) && confirmed(i))) continue;
        const double d = std::hypot(body_[2 * i], body_[2 * i + 1]);
        if (d < best) {
          best = d;
          chosen = static_cast<long>(i);
        }
      }
    }
    if (chosen >= 0) {
      measure_followed(static_cast<std::size_t>(chosen));
      seen = true;
    } else if (camera && f != nullptr) {
      bearing_update(*f, *bearing + pose[2], pose);
      seen = true;
    }
  }
  f = followed_track();  // acquire may have made one
  if (f != nullptr) {
    if (seen) {
      f->age = 0.0;
      f->seen = true;
      ++f->hits;
      ever_seen_ = true;
    } else if (was_seen) {
      forget_unsure_velocity(*f);
    }
  }
  out.seen = seen;
  return out;
}

void Tracker::add_detection(double detx, double dety, std::size_t laser_candidates) {
  // A detection of someone: it marks the laser candidate within detector_gate of it as detected, or
  // is a candidate of its own (its range and bearing errors), unless the laser sees past it.
  const double zx = step_.odom_x(detx, dety), zy = step_.odom_y(detx, dety);
  long near = -1;
  double best = options_.detector_gate;
  const detail::RadiusTest gate(options_.detector_gate);  // farther never beats `best`
  for (std::size_t k = 0; k < laser_candidates; ++k) {
    if (!gate.within(cand_[k].x - zx, cand_[k].y - zy)) continue;
    const double d = std::hypot(cand_[k].x - zx, cand_[k].y - zy);
    if (d <= best) {
      best = d;
      near = static_cast<long>(k);
    }
  }
  if (near >= 0) {
    cand_[static_cast<std::size_t>(near)].detected = true;
    return;
  }
  if (seen_past(detx, dety)) return;  // a false positive: nobody there
  double r[2][2];
  detector_noise(detx, dety, step_.pose[2], r);
  PersonCandidate q;
  q.x = zx;
  q.y = zy;
  q.r00 = r[0][0];
  q.r01 = r[0][1];
  q.r11 = r[1][1];
  q.foreground = q.detected = true;
  cand_.push_back(q);
}

void Tracker::gather_candidates(const double* rejected, const double* target, const double* others,
                                std::size_t other_count) {
  // Everyone else: candidates from the clusters the followed person left and from the detections.
  const TrackerOptions& o = options_;
  const Clusters& cl = clusters_;
  const PersonGeometry geo{step_.xy, step_.count, cl, step_.segs, step_.seg_count, o};
  const std::size_t n = cl.size();
  cand_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (taken_[i] || !(cl.width[i] <= o.person_max_width)) continue;
    const long mate = geo.partner(i, &taken_);  // one before i was offered it already
    const long j = mate > static_cast<long>(i) ? mate : -1;
    double px, py;
    geo.centre(i, j, px, py);
    const std::size_t hi = j >= 0 ? static_cast<std::size_t>(j) : i;
    const double sigma = cl.width[i] > o.legs_width ? kClusterSigma : (j >= 0 || cl.width[i] > o.leg_width) ? kLegsSigma
                                                                                                           : kLegSigma;
    PersonCandidate q;
    q.x = step_.odom_x(px, py);
    q.y = step_.odom_y(px, py);
    q.r00 = q.r11 = sigma * sigma;
    q.is_static = cl.is_static[i] && cl.is_static[hi];
    q.foreground = geo.foreground(i, hi);
    q.laser = true;
    q.first = cl.start[i];
    q.last = cl.stop[hi];
    cand_.push_back(q);
    taken_[i] = 1;
    if (j >= 0) taken_[hi] = 1;
  }
  const std::size_t laser_candidates = cand_.size();
  if (rejected != nullptr) {
    // The detector says this is the followed person, their track disagrees: a vote for the track it
    // falls on (the followed track may have locked onto someone else: the detector's appearance score
    // outvotes it over a few frames), and a detection of someone all the same.
    const long near = nearest_track(step_.odom_x(rejected[0], rejected[1]), step_.odom_y(rejected[0], rejected[1]),
                                    true);
    if (near >= 0) tracks_[static_cast<std::size_t>(near)].votes += 1.0;
    add_detection(rejected[0], rejected[1], laser_candidates);
  }
  for (std::size_t k = 0; k < other_count; ++k) {
    const double dx = others[2 * k], dy = others[2 * k + 1];
    if (!std::isfinite(dx) || !std::isfinite(dy)) continue;
    if (target != nullptr && detail::RadiusTest(o.detector_gate).within(dx - target[0], dy - target[1])) {
      continue;  // the followed person's own detection, given twice
    }
    add_detection(dx, dy, laser_candidates);
  }
}

void Tracker::associate_others() {
  // One global assignment of the others' tracks to the candidates: Mahalanobis distance, gated.
  const TrackerOptions& o = options_;
  const std::size_t m = cand_.size();
  rows_.clear();
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (static_cast<long>(i) != followed_) rows_.push_back(i);
  cost_.assign(rows_.size() * m, kInf);
  const detail::RadiusTest gate(o.gate_max);
  for (std::size_t a = 0; a < rows_.size(); ++a) {
    const Track& t = tracks_[rows_[a]];
    for (std::size_t k = 0; k < m; ++k) {
      const PersonCandidate& q = cand_[k];
      if (gate.beyond(q.x - t.x[0], q.y - t.x[1])) continue;
      const double d2 = mahalanobis2(t, q.x, q.y, q.r00, q.r01, q.r11);
      if (d2 <= o.mahalanobis_gate) cost_[a * m + k] = d2;
    }
  }
  assign_least_cost(cost_.data(), rows_.size(), m, assign_);
  used_.assign(m, 0);
  for (std::size_t a = 0; a < rows_.size(); ++a) {
    Track& t = tracks_[rows_[a]];
    const long k = assign_[a];
    if (k < 0) {
      if (t.age <= step_.dt + 1e-12) forget_unsure_velocity(t);  // just lost
      continue;
    }
    const PersonCandidate& q = cand_[static_cast<std::size_t>(k)];
    used_[static_cast<std::size_t>(k)] = 1;
    const double r[2][2] = {{q.r00, q.r01}, {q.r01, q.r11}};
    position_update(t, q.x, q.y, r);
    t.age = 0.0;
    t.seen = true;
    ++t.hits;
    t.first = q.first;
    t.last = q.last;
    t.still = q.laser && q.is_static;
    if (q.detected && q.laser && ++t.detected >= 2) t.confirmed = true;  // the detector and the laser agree, twice
    if (q.laser && !q.is_static) ++t.moving;  // where nothing stood static_after s ago
    if (t.moving >= o.confirm_hits && !q.is_static &&
        std::hypot(t.x[0] - t.birth[0], t.x[1] - t.birth[1]) >= o.confirm_travel) {
      t.confirmed = true;  // it moved through the open: a person
    }
  }
  for (std::size_t k = 0; k < m; ++k) {  // births: detected, or a laser candidate moving in the open
    const PersonCandidate& q = cand_[k];
    if (used_[k] || !(q.detected || (q.laser && !q.is_static && q.foreground))) continue;
    Track t;
    t.id = next_id_++;
    const double r[2][2] = {{q.r00, q.r01}, {q.r01, q.r11}};
    start(t, q.x, q.y, r);
    t.hits = 1;
    t.moving = q.laser && !q.is_static ? 1 : 0;
    t.detected = q.detected && q.laser ? 1 : 0;
    t.still = q.laser && q.is_static;
    t.seen = true;
    t.first = q.first;
    t.last = q.last;
    tracks_.push_back(t);
  }
}

bool Tracker::reidentify() {
  // A track seen this step (twice at least: a detector's alone too, for a person beyond the laser's
  // range) that the detector has called the followed person clearly more often, lately, than the
  // followed track becomes the followed person: a first detection that was a false positive, or a
  // lock on someone else, is mended within a few frames.
  const Track* f = followed_track();
  long best = -1;
  double most = f != nullptr ? f->votes + kSwitchVotes : 0.0;
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    const Track& t = tracks_[k];
    if (static_cast<long>(k) == followed_ || t.hits < 2 || !t.seen) continue;
    if (t.votes >= kMinVotes && t.votes > most) {
      most = t.votes;
      best = static_cast<long>(k);
    }
  }
  if (best < 0) return false;
  followed_ = best;
  previous_.clear();
  ever_seen_ = true;
  return true;
}

void Tracker::prune() {
  // Deaths: the followed person after lost_timeout, the others after people_timeout (tentative ones
  // after tentative_timeout). Duplicates: any track within kSamePerson of the followed person, and a
  // tentative track within it of an older track (confirmed first, then more measurements, then the
  // lower id), are the same person.
  const TrackerOptions& o = options_;
  std::size_t keep = 0;
  long kept_followed = -1;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    const bool is_followed = static_cast<long>(i) == followed_;
    bool dead = is_followed ? t.age > o.lost_timeout
                            : t.age > (t.confirmed ? o.people_timeout : o.tentative_timeout);
    for (std::size_t j = 0; j < tracks_.size() && !dead && !is_followed; ++j) {
      if (j == i) continue;
      const Track& u = tracks_[j];
      const bool u_followed = static_cast<long>(j) == followed_;
      const bool older = u.confirmed != t.confirmed ? u.confirmed : (u.hits > t.hits || (u.hits == t.hits && u.id < t.id));
      dead = (u_followed || (!t.confirmed && older)) && std::hypot(t.x[0] - u.x[0], t.x[1] - u.x[1]) < kSamePerson;
    }
    if (dead) continue;
    if (is_followed) kept_followed = static_cast<long>(keep);
    if (keep != i) tracks_[keep] = tracks_[i];
    ++keep;
  }
  tracks_.resize(keep);
  followed_ = kept_followed;
}

std::optional<TrackEstimate> Tracker::report(bool seen) {
  // Everyone in the robot frame, the followed person first.
  const Step& st = step_;
  const double c = st.c, s = st.s;
  people_.clear();
  auto add = [&](const Track& t, bool is_followed) {
    PersonEstimate e;
    e.id = t.id;
    const double dx = t.x[0] - st.pose[0], dy = t.x[1] - st.pose[1];
    e.x = c * dx + s * dy;
    e.y = -s * dx + c * dy;
    e.vx = c * t.x[2] + s * t.x[3];
    e.vy = -s * t.x[2] + c * t.x[3];
    // R^T P R with R the robot's rotation: the covariance in the robot's axes
    const double pxx = t.p[0][0], pxy = t.p[0][1], pyy = t.p[1][1];
    e.cxx = c * c * pxx + 2 * c * s * pxy + s * s * pyy;
    e.cxy = -c * s * pxx + (c * c - s * s) * pxy + c * s * pyy;
    e.cyy = s * s * pxx - 2 * c * s * pxy + c * c * pyy;
    e.confirmed = t.confirmed;
    e.followed = is_followed;
    e.seen = t.seen;
    e.still = t.still;
    e.age = t.age;
    e.first = t.first;
    e.last = t.last;
    people_.push_back(e);
  };
  const Track* f = followed_track();
  if (f != nullptr) add(*f, true);
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (static_cast<long>(i) != followed_) add(tracks_[i], false);

  previous_.clear();
  if (f == nullptr) return std::nullopt;
  TrackEstimate e;
  const PersonEstimate& me = people_.front();
  e.x = me.x;
  e.y = me.y;
  e.vx = me.vx;
  e.vy = me.vy;
  e.seen = seen;
  e.age = f->age;
  e.id = f->id;
  if (f->seen && f->last > f->first) {
    e.first = f->first;
    e.last = f->last;
    e.gap_first = f->gap_first;
    e.gap_last = f->gap_last;
    for (auto k = static_cast<std::size_t>(e.first); k < static_cast<std::size_t>(e.last); ++k) {
      if (f->gap_first <= static_cast<std::int64_t>(k) && static_cast<std::int64_t>(k) < f->gap_last) continue;
      previous_.push_back(st.odom_x(st.xy[2 * k], st.xy[2 * k + 1]));
      previous_.push_back(st.odom_y(st.xy[2 * k], st.xy[2 * k + 1]));
    }
  }
  return e;
}

std::size_t predict_bodies(const double* xy, const double* velocity, const std::uint8_t* confirmed,
                           const std::uint8_t* seen, const std::uint8_t* still, const std::uint8_t* followed,
                           std::size_t count, const double* first, const double* times, std::size_t steps,
                           std::vector<double>& out) {
  out.clear();
  std::size_t taken = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if ((confirmed[i] != 0 || (seen[i] != 0 && still[i] == 0)) && followed[i] == 0) ++taken;
  }
  if (taken == 0) return 0;
  const std::size_t rows = taken + (first != nullptr ? 1 : 0);
  out.resize(rows * steps * 2);
  std::size_t row = 0;
  auto put = [&](double x, double y, double vx, double vy) {
    double* o = out.data() + row * steps * 2;
    for (std::size_t k = 0; k < steps; ++k) {
      double px = vx * times[k], py = vy * times[k];  // two roundings, as numpy's multiply then add
      px += x;
      py += y;
      o[2 * k] = px;
      o[2 * k + 1] = py;
    }
    ++row;
  };
  if (first != nullptr) put(first[0], first[1], first[2], first[3]);
  for (std::size_t i = 0; i < count; ++i) {
    if (!((confirmed[i] != 0 || (seen[i] != 0 && still[i] == 0)) && followed[i] == 0)) continue;
    const bool moving = confirmed[i] != 0;  // a tentative track stands until it moves
    put(xy[2 * i], xy[2 * i + 1], moving ? velocity[2 * i] : 0.0, moving ? velocity[2 * i + 1] : 0.0);
  }
  return rows;
}

}  // namespace atstar
