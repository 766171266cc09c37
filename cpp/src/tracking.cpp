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
    auto range = [&](std::size_t k) { return std::hypot(xy[2 * k] - ox, xy[2 * k + 1] - oy); };
    const bool before = (a > seg_begin ? range(a - 1) : kInf) > range(a);
    const bool after = (b < seg_end ? range(b) : kInf) > range(b - 1);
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
}

Tracker::Tracker(const TrackerOptions& options) : options_(options) {
  check_tracker_options(options_);
  reset();
}

void Tracker::reset() {
  has_state_ = false;
  std::fill(x_, x_ + 4, 0.0);
  for (auto& row : p_) std::fill(row, row + 4, 0.0);
  age_ = 0.0;
  ever_seen_ = false;
  previous_.clear();
}

void Tracker::predict(double dt) {
  double f[4][4] = {{1, 0, dt, 0}, {0, 1, 0, dt}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  if (age_ > 0) f[2][2] = f[3][3] = std::exp(-dt / options_.coast_time);  // unseen: the speed fades
  const double a2 = options_.accel_noise * options_.accel_noise;
  const double q_pp = a2 * (std::pow(dt, 4.0) / 4), q_pv = a2 * (std::pow(dt, 3.0) / 2), q_vv = a2 * (dt * dt);
  double x[4], fp[4][4];
  for (int i = 0; i < 4; ++i) {
    x[i] = 0.0;
    for (int k = 0; k < 4; ++k) x[i] += f[i][k] * x_[k];
    for (int j = 0; j < 4; ++j) {
      fp[i][j] = 0.0;
      for (int k = 0; k < 4; ++k) fp[i][j] += f[i][k] * p_[k][j];
    }
  }
  for (int i = 0; i < 4; ++i) {
    x_[i] = x[i];
    for (int j = 0; j < 4; ++j) {
      double v = 0.0;
      for (int k = 0; k < 4; ++k) v += fp[i][k] * f[j][k];
      p_[i][j] = v;
    }
  }
  // Q: the white-acceleration model on each axis, (px, vx) and (py, vy).
  p_[0][0] += q_pp;
  p_[0][2] += q_pv;
  p_[2][0] += q_pv;
  p_[2][2] += q_vv;
  p_[1][1] += q_pp;
  p_[1][3] += q_pv;
  p_[3][1] += q_pv;
  p_[3][3] += q_vv;
}

void Tracker::position_update(double zx, double zy, const double r[2][2]) {
  if (!has_state_) {
    has_state_ = true;
    x_[0] = zx;
    x_[1] = zy;
    x_[2] = x_[3] = 0.0;
    for (auto& row : p_) std::fill(row, row + 4, 0.0);
    p_[0][0] = r[0][0];
    p_[1][1] = r[1][1];
    p_[2][2] = p_[3][3] = 1.0;
    return;
  }
  // H = [I 0]: S = P[:2, :2] + R, K = P[:, :2] S^-1.
  const double s00 = p_[0][0] + r[0][0], s01 = p_[0][1] + r[0][1], s10 = p_[1][0] + r[1][0], s11 = p_[1][1] + r[1][1];
  const double det = s00 * s11 - s01 * s10;
  const double i00 = s11 / det, i01 = -s01 / det, i10 = -s10 / det, i11 = s00 / det;
  double k[4][2];
  for (int i = 0; i < 4; ++i) {
    k[i][0] = p_[i][0] * i00 + p_[i][1] * i10;
    k[i][1] = p_[i][0] * i01 + p_[i][1] * i11;
  }
  const double y0 = zx - x_[0], y1 = zy - x_[1];
  for (int i = 0; i < 4; ++i) x_[i] += k[i][0] * y0 + k[i][1] * y1;
  double p[4][4];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) p[i][j] = p_[i][j] - (k[i][0] * p_[0][j] + k[i][1] * p_[1][j]);  // (I - K H) P
  std::copy(&p[0][0], &p[0][0] + 16, &p_[0][0]);
}

void Tracker::bearing_update(double bearing_odom, const double pose[3]) {
  const double dx = x_[0] - pose[0], dy = x_[1] - pose[1];
  const double d2 = std::max(dx * dx + dy * dy, 1e-6);
  const double h[4] = {-dy / d2, dx / d2, 0.0, 0.0};
  const double residual = std::remainder(bearing_odom - std::atan2(dy, dx), 2.0 * kPi);
  double ph[4];  // P H^T
  for (int i = 0; i < 4; ++i) ph[i] = p_[i][0] * h[0] + p_[i][1] * h[1];
  const double s = h[0] * ph[0] + h[1] * ph[1] + kBearingSigma * kBearingSigma;
  double k[4];
  for (int i = 0; i < 4; ++i) {
    k[i] = ph[i] / s;
    x_[i] += k[i] * residual;
  }
  double hp[4];  // H P
  for (int j = 0; j < 4; ++j) hp[j] = h[0] * p_[0][j] + h[1] * p_[1][j];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) p_[i][j] -= k[i] * hp[j];
}

std::optional<TrackEstimate> Tracker::update(const double* xy, std::size_t count, const ScanSegment* segments,
                                             std::size_t segment_count, const double pose[3], double dt,
                                             std::optional<double> bearing, const double* detection,
                                             const double* old, std::size_t old_count) {
  const TrackerOptions& o = options_;
  const double c = std::cos(pose[2]), s = std::sin(pose[2]);
  // Robot frame -> odometry frame and back.
  auto odom_x = [&](double x, double y) { return pose[0] + (c * x - s * y); };
  auto odom_y = [&](double x, double y) { return pose[1] + (s * x + c * y); };
  const bool was_seen = has_state_ && age_ == 0.0;
  if (has_state_) {
    predict(dt);
    age_ += dt;
  }
  previous_here_.clear();
  for (std::size_t k = 0; k + 1 < previous_.size(); k += 2) {  // last step's person points, seen from here
    const double dx = previous_[k] - pose[0], dy = previous_[k + 1] - pose[1];
    previous_here_.push_back(dx * c + dy * s);
    previous_here_.push_back(-dx * s + dy * c);
  }
  fill_clusters(xy, count, o.cluster_gap, o.person_radius, segments, segment_count, old, old_count,
                previous_here_.data(), previous_here_.size() / 2, clusters_);
  const Clusters& cl = clusters_;
  const std::size_t n = cl.size();
  auto person = [&](std::size_t i) { return cl.width[i] <= o.person_max_width; };
  auto distance_to = [&](std::size_t i, double x, double y) {
    return std::hypot(cl.centre[2 * i] - x, cl.centre[2 * i + 1] - y);
  };
  const double cluster_r[2][2] = {{kClusterSigma * kClusterSigma, 0.0}, {0.0, kClusterSigma * kClusterSigma}};
  long chosen = -1;
  bool seen = false;
  bool camera = bearing.has_value();  // the camera's bearing counts (not the bearing of a false sighting)
  if (detection != nullptr && has_state_) {
    // A detector errs (false positives that pass its appearance score): a detection farther than
    // gate_max from the person's prediction is not them. The track coasts on; should the person
    // really be that far, the track is dropped after lost_timeout and the next detection starts anew.
    // The camera's bearing of that sighting is the same false sighting: dropped with it.
    const double dx = x_[0] - pose[0], dy = x_[1] - pose[1];
    const double predx = c * dx + s * dy, predy = -s * dx + c * dy;
    if (std::hypot(detection[0] - predx, detection[1] - predy) > o.gate_max) {
      detection = nullptr;
      camera = false;
    }
  }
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
      const double px = cl.centre[2 * chosen], py = cl.centre[2 * chosen + 1];
      position_update(odom_x(px, py), odom_y(px, py), cluster_r);
    } else {  // the detector's own position: its range and bearing errors
      const double rng = std::max(std::hypot(detx, dety), 0.1);
      const double b = std::atan2(dety, detx) + pose[2];
      const double ux = std::cos(b), uy = std::sin(b), vx = -uy, vy = ux;
      const double sr = (kDetectorRangeSigma * rng) * (kDetectorRangeSigma * rng);
      const double sb = (kDetectorBearingSigma * rng) * (kDetectorBearingSigma * rng);
      const double r[2][2] = {{ux * ux * sr + vx * vx * sb, ux * uy * sr + vx * vy * sb},
                              {uy * ux * sr + vy * vx * sb, uy * uy * sr + vy * vy * sb}};
      position_update(odom_x(detx, dety), odom_y(detx, dety), r);
    }
    seen = true;
  } else {
    auto confirmed = [&](std::size_t i) {
      return camera && cl.span[2 * i] - kBearingSlack <= *bearing && *bearing <= cl.span[2 * i + 1] + kBearingSlack;
    };
    if (has_state_) {
      const double dx = x_[0] - pose[0], dy = x_[1] - pose[1];
      const double predx = c * dx + s * dy, predy = -s * dx + c * dy;
      const double gate = std::min(o.gate_min + o.gate_growth * age_, o.gate_max);
      const bool walking = std::hypot(x_[2], x_[3]) > kWalking;
      double best = kInf, best_confirmed = kInf;
      long any = -1, any_confirmed = -1;
      for (std::size_t i = 0; i < n; ++i) {
        const double d = distance_to(i, predx, predy);
        bool ok = person(i) && d <= gate;
        // a walking person is not where something stood a while ago, unless it is them, stopping
        if (walking) ok = ok && (!cl.is_static[i] || cl.continues[i]);
        if (age_ > kStale) {
          // After a gap: the camera's confirmation, or a moving body in the open near where the
          // person's own motion would have taken them. The wide gate is for confirmed clusters
          // only: a face of a box that the robot has just come round is not where obstacles were a
          // while ago either, and 2 m from the prediction it was taken for the person standing
          // behind the box, whose phantom velocity the robot then chased.
          ok = ok && (confirmed(i) || (cl.foreground[i] && !cl.is_static[i] && d <= o.gate_min + kUnconfirmed * age_));
        } else {  // a fragment seen past an edge is a wall's end, unless it is the person going behind it
          ok = ok && (confirmed(i) || cl.foreground[i] || cl.continues[i]);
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
        const double d = std::hypot(cl.centre[2 * i], cl.centre[2 * i + 1]);
        if (d < best) {
          best = d;
          chosen = static_cast<long>(i);
        }
      }
    }
    if (chosen >= 0) {
      const double px = cl.centre[2 * chosen], py = cl.centre[2 * chosen + 1];
      position_update(odom_x(px, py), odom_y(px, py), cluster_r);
      seen = true;
    } else if (camera && has_state_) {
      bearing_update(*bearing + pose[2], pose);
      seen = true;
    }
  }
  if (seen) {
    age_ = 0.0;
    ever_seen_ = true;
  } else if (was_seen && has_state_) {  // just lost: coast only on a velocity the filter is sure of
    const double sigma = std::sqrt(std::max(p_[2][2] + p_[3][3], 0.0) / 2);
    if (std::hypot(x_[2], x_[3]) < 2.0 * sigma) x_[2] = x_[3] = 0.0;
  }
  if (!has_state_) return std::nullopt;
  if (age_ > o.lost_timeout) {
    has_state_ = false;
    return std::nullopt;
  }
  TrackEstimate e;
  const double dx = x_[0] - pose[0], dy = x_[1] - pose[1];
  e.x = c * dx + s * dy;
  e.y = -s * dx + c * dy;
  e.vx = c * x_[2] + s * x_[3];
  e.vy = -s * x_[2] + c * x_[3];
  e.seen = seen;
  e.age = age_;
  previous_.clear();
  if (chosen >= 0) {
    e.first = cl.start[static_cast<std::size_t>(chosen)];
    e.last = cl.stop[static_cast<std::size_t>(chosen)];
    for (auto k = static_cast<std::size_t>(e.first); k < static_cast<std::size_t>(e.last); ++k) {
      previous_.push_back(odom_x(xy[2 * k], xy[2 * k + 1]));
      previous_.push_back(odom_y(xy[2 * k], xy[2 * k + 1]));
    }
  }
  return e;
}

}  // namespace atstar
