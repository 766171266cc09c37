#include "atstar/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace atstar {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// floor(v) as an index clamped to [lo, hi] (v may be huge or infinite).
inline int clamped_floor(double v, int lo, int hi) {
  const double f = std::floor(v);
  if (!(f > lo)) return lo;  // also NaN
  if (f >= hi) return hi;
  return static_cast<int>(f);
}

// One axis of a ray p(t) = p0 + t d in cell units: the parameter t at which it crosses the grid
// line k, always computed as (k - p0) * inv (inv = 1 / d), so that the line where the ray leaves a
// cell is the very same number as the line where it enters the next one.
struct Axis {
  double p0, d, inv;
  double at(double k) const { return (k - p0) * inv; }
  // [enter, exit] of the closed slab k <= p <= k + 1 (empty when enter > exit).
  double enter(double k) const { return d > 0 ? at(k) : d < 0 ? at(k + 1.0) : (k <= p0 && p0 <= k + 1.0 ? -kInf : kInf); }
  double exit(double k) const { return d > 0 ? at(k + 1.0) : d < 0 ? at(k) : (k <= p0 && p0 <= k + 1.0 ? kInf : -kInf); }
};

// The ray in map cell units: u along the map's x (columns), v along its y (v-band j is row
// rows - 1 - j). Cells are closed squares: touching an edge or a corner is a hit. Blocks of
// kBlock x kBlock cells without an obstacle are stepped over whole; whether a block is empty is
// read from the grid the first time a ray asks (`blocks`: 0 not read yet, 1 empty, 2 not empty).
constexpr int kBlock = 8;

class GridCaster {
 public:
  GridCaster(FreeRef obstacles, double u0, double v0, std::vector<std::uint8_t>& blocks)
      : data_(obstacles.data()), stride_(obstacles.outerStride()), rows_(static_cast<int>(obstacles.rows())),
        cols_(static_cast<int>(obstacles.cols())), block_rows_((rows_ + kBlock - 1) / kBlock),
        block_cols_((cols_ + kBlock - 1) / kBlock), u0_(u0), v0_(v0), blocks_(blocks) {
    blocks_.assign(static_cast<std::size_t>(block_rows_) * static_cast<std::size_t>(block_cols_), 0);
  }

  // Smallest t >= 0 (cells) at which the ray (du, dv) touches an obstacle square, within t <= t_max.
  double first_hit(double du, double dv, double t_max) const {
    const Axis u{u0_, du, 1.0 / du}, v{v0_, dv, 1.0 / dv};
    if (du == 0.0) {  // at most two columns, touched over the whole ray: the earlier hit of the two
      const int c = clamped_floor(u0_, -1, cols_);
      double best = kInf;
      for (int k = c - 1; k <= c; ++k) {
        if (k < 0 || k >= cols_ || !(k <= u0_ && u0_ <= k + 1.0)) continue;
        best = std::min(best, column(k, 0.0, t_max, v));
      }
      return best;
    }
    // Columns in the order the ray enters them; a column's cells are all entered no earlier than
    // the previous column's, so the first hit found is the nearest.
    const int step = du > 0 ? 1 : -1;
    int c = du > 0 ? clamped_floor(u0_, 0, cols_) - 1 : clamped_floor(u0_, -1, cols_ - 1) + 1;
    c = std::max(0, std::min(cols_ - 1, c));
    double enter = u.enter(c);
    while (c >= 0 && c < cols_) {
      if (enter > t_max) break;
      // The rest of this block's columns, if the bands the ray crosses there hold no obstacle.
      const int last = du > 0 ? std::min(cols_ - 1, (c / kBlock + 1) * kBlock - 1) : (c / kBlock) * kBlock;
      const double strip_exit = u.exit(last);
      const double sa = std::max(enter, 0.0), sb = std::min(strip_exit, t_max);
      if (sa <= sb && strip_empty(c / kBlock, sa, sb, v)) {
        enter = strip_exit;
        c = last + step;
        continue;
      }
      const double exit = u.exit(c);
      const double ta = std::max(enter, 0.0), tb = std::min(exit, t_max);
      if (ta <= tb) {  // not behind the origin
        const double t = column(c, ta, tb, v);
        if (t < kInf) return t;
      }
      enter = exit;  // the next column's entry: the same grid line
      c += step;
    }
    return kInf;
  }

 private:
  bool blocked(int col, int band) const { return data_[(rows_ - 1 - band) * stride_ + col] != 0; }

  // Block (block row of bands, block column) holds no obstacle.
  bool block_empty(int band_block, int col_block) const {
    std::uint8_t& state = blocks_[static_cast<std::size_t>(band_block) * block_cols_ + col_block];
    if (state == 0) {
      state = 1;
      const int b1 = std::min(rows_, (band_block + 1) * kBlock), c0 = col_block * kBlock;
      const int c1 = std::min(cols_, c0 + kBlock);
      for (int j = band_block * kBlock; j < b1 && state == 1; ++j)
        for (int c = c0; c < c1; ++c)
          if (blocked(c, j)) {
            state = 2;
            break;
          }
    }
    return state == 1;
  }

  // The bands the ray may touch for t in [ta, tb]: those between, and the next one on a side where
  // the ray ends within 1e-7 cells of a grid line (it may touch that band's edge). Farther from a
  // line than that, no rounding can make the slabs disagree. Returns false when there are none.
  bool band_range(double ta, double tb, const Axis& v, int& first, int& last) const {
    const double va = v0_ + ta * v.d, vb = std::isinf(tb) ? (v.d > 0 ? kInf : -kInf) : v0_ + tb * v.d;
    const double low = std::min(va, vb), high = std::max(va, vb);
    first = std::max(0, clamped_floor(low, -1, rows_) - (low - std::floor(low) < 1e-7 ? 1 : 0));
    last = std::min(rows_ - 1, clamped_floor(high, -1, rows_) + (std::floor(high) + 1.0 - high < 1e-7 ? 1 : 0));
    return first <= last;
  }

  bool strip_empty(int col_block, double ta, double tb, const Axis& v) const {
    int first = 0, last = -1;
    if (v.d == 0.0) {
      first = std::max(0, clamped_floor(v0_, -1, rows_) - 1);
      last = std::min(rows_ - 1, clamped_floor(v0_, -1, rows_));
    } else if (!band_range(ta, tb, v, first, last)) {
      return true;
    }
    for (int bb = first / kBlock; bb <= last / kBlock; ++bb)
      if (!block_empty(bb, col_block)) return false;
    return true;
  }

  // The first obstacle square of column c that the ray touches for t in [ta, tb], or +inf.
  double column(int c, double ta, double tb, const Axis& v) const {
    if (v.d == 0.0) {  // one band, or two when the ray runs along the line between them
      const int j = clamped_floor(v0_, -1, rows_);
      for (int k = j - 1; k <= j; ++k)
        if (k >= 0 && k < rows_ && k <= v0_ && v0_ <= k + 1.0 && blocked(c, k)) return ta;
      return kInf;
    }
    int first = 0, last = -1;
    if (!band_range(ta, tb, v, first, last)) return kInf;
    // Which of those bands the ray really touches is decided by the slabs, with the same
    // arithmetic as everywhere else; empty blocks are stepped over.
    const int step = v.d > 0 ? 1 : -1, col_block = c / kBlock;
    for (int j = v.d > 0 ? first : last; j >= first && j <= last;) {
      if (block_empty(j / kBlock, col_block)) {
        j = v.d > 0 ? (j / kBlock + 1) * kBlock : (j / kBlock) * kBlock - 1;
        continue;
      }
      if (blocked(c, j)) {
        const double enter = v.enter(j);
        if (enter <= tb && v.exit(j) >= ta) return std::max(ta, enter);
      }
      j += step;
    }
    return kInf;
  }

  const std::uint8_t* data_;
  Eigen::Index stride_;
  int rows_, cols_, block_rows_, block_cols_;
  double u0_, v0_;
  std::vector<std::uint8_t>& blocks_;
};

}  // namespace

void cast_rays(double ox, double oy, const double* angles, std::size_t count, const double* segments,
               std::size_t segment_count, const double* circles, std::size_t circle_count, double max_range,
               double* out) {
  // What does not depend on the ray, computed once (the same values numpy computes).
  struct Edge {
    double ax, ay, ex, ey, num_t;
  };
  struct Disc {
    double cx, cy, c;
  };
  thread_local std::vector<Edge> edges;  // per thread, keeps its capacity: no allocation per scan
  edges.resize(segment_count);
  for (std::size_t k = 0; k < segment_count; ++k) {
    const double* s = segments + 4 * k;
    Edge& e = edges[k];
    e.ax = s[0] - ox;
    e.ay = s[1] - oy;
    e.ex = s[2] - s[0];
    e.ey = s[3] - s[1];
    e.num_t = e.ax * e.ey - e.ay * e.ex;
  }
  thread_local std::vector<Disc> discs;
  discs.resize(circle_count);
  for (std::size_t k = 0; k < circle_count; ++k) {
    const double* c = circles + 3 * k;
    Disc& d = discs[k];
    d.cx = c[0] - ox;
    d.cy = c[1] - oy;
    d.c = d.cx * d.cx + d.cy * d.cy - c[2] * c[2];
  }
  for (std::size_t i = 0; i < count; ++i) {
    const double dx = std::cos(angles[i]), dy = std::sin(angles[i]);
    double best = kInf;
    for (const Edge& e : edges) {
      const double den = dx * e.ey - dy * e.ex;  // cross(d, e)
      const double size = std::fabs(den);
      if (!(size > 1e-12)) continue;  // parallel (or NaN)
      const double num_u = e.ax * dy - e.ay * dx;
      // t = num_t / den along the ray, u = num_u / den along the edge. Most pairs fail for certain
      // without dividing: a quotient whose sign or size is beyond doubt (the bounds leave room for
      // its rounding, and for underflow to -0); the rest is divided and tested as numpy did.
      const double st = den > 0 ? e.num_t : -e.num_t, su = den > 0 ? num_u : -num_u;
      if ((st < 0 && -st > size * 1e-280) || (su < 0 && -su > size * 1e-280) || su > size * (1.0 + 1e-15) ||
          st > size * best * (1.0 + 1e-15)) {
        continue;
      }
      const double t = e.num_t / den;
      if (!(t >= 0.0) || !(t < best)) continue;
      const double u = num_u / den;
      if (u >= 0.0 && u <= 1.0) best = t;
    }
    for (const Disc& d : discs) {
      const double b = dx * d.cx + dy * d.cy;
      const double disc = b * b - d.c;
      if (!(disc >= 0.0)) continue;
      const double root = std::sqrt(disc);
      const double t0 = b - root;
      const double t = t0 >= 0.0 ? t0 : b + root;  // from inside a circle: the exit
      if (t >= 0.0 && t < best) best = t;
    }
    out[i] = best <= max_range ? best : kInf;
  }
}

void check_map_pose(const MapPose& pose) {
  if (!std::isfinite(pose.resolution) || !(pose.resolution > 0.0)) {
    throw std::invalid_argument("resolution: " + std::to_string(pose.resolution) + " must be a finite number > 0");
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) {
    throw std::invalid_argument("map origin: (" + std::to_string(pose.x) + ", " + std::to_string(pose.y) + ", " +
                                std::to_string(pose.yaw) + ") must be finite (x, y, yaw)");
  }
}

void visible_fraction(double ox, double oy, const double* bodies, std::size_t body_count, const double* offsets,
                      std::size_t offset_count, const double* segments, std::size_t segment_count,
                      const double* circles, std::size_t circle_count, double max_range, double* out) {
  thread_local std::vector<double> angles, entry, hits;  // scratch, reused
  angles.assign(body_count * offset_count, 0.0);
  entry.assign(body_count * offset_count, -kInf);
  for (std::size_t k = 0; k < body_count; ++k) {
    const double cx = bodies[3 * k] - ox, cy = bodies[3 * k + 1] - oy, r = bodies[3 * k + 2];
    const double dist = std::hypot(cx, cy);
    if (!(dist > r) || !(dist <= max_range)) continue;  // entry stays -inf: never clear
    const double ux = cx / dist, uy = cy / dist;
    for (std::size_t j = 0; j < offset_count; ++j) {
      const double qx = cx - uy * offsets[j] * r, qy = cy + ux * offsets[j] * r;  // across the line of sight
      const double len = std::hypot(qx, qy);
      const double along = (qx * cx + qy * cy) / len;  // the centre's distance along the ray
      const double off2 = std::max(dist * dist - along * along, 0.0);
      angles[k * offset_count + j] = std::atan2(qy, qx);
      entry[k * offset_count + j] = along - std::sqrt(std::max(r * r - off2, 0.0));
    }
  }
  hits.resize(angles.size());
  cast_rays(ox, oy, angles.data(), angles.size(), segments, segment_count, circles, circle_count, max_range,
            hits.data());
  for (std::size_t k = 0; k < body_count; ++k) {
    std::size_t clear = 0;
    for (std::size_t j = 0; j < offset_count; ++j) {
      const std::size_t i = k * offset_count + j;
      if (entry[i] > -kInf && hits[i] >= entry[i] - 1e-9) ++clear;  // nothing met before the body's surface
    }
    out[k] = offset_count ? static_cast<double>(clear) / static_cast<double>(offset_count) : 0.0;
  }
}

void cast_rays_grid(double ox, double oy, const double* angles, std::size_t count, FreeRef obstacles,
                    const MapPose& pose, double max_range, double* out) {
  check_map_pose(pose);
  check_grid_shape(obstacles.rows(), obstacles.cols(), "obstacles");
  if (!std::isfinite(ox) || !std::isfinite(oy)) {
    throw std::invalid_argument("origin: (" + std::to_string(ox) + ", " + std::to_string(oy) + ") must be finite");
  }
  if (std::isnan(max_range) || max_range < 0.0) {
    throw std::invalid_argument("max_range: " + std::to_string(max_range) + " must be >= 0");
  }
  const double cs = std::cos(pose.yaw), sn = std::sin(pose.yaw), res = pose.resolution;
  const double wx = ox - pose.x, wy = oy - pose.y;
  thread_local std::vector<std::uint8_t> blocks;  // scratch, reused
  const GridCaster caster(obstacles, (cs * wx + sn * wy) / res, (-sn * wx + cs * wy) / res, blocks);
  const double t_max = max_range / res;
  for (std::size_t i = 0; i < count; ++i) {
    if (std::isnan(angles[i])) {
      out[i] = kInf;
      continue;
    }
    const double ca = std::cos(angles[i]), sa = std::sin(angles[i]);
    const double d = caster.first_hit(cs * ca + sn * sa, -sn * ca + cs * sa, t_max) * res;
    out[i] = d <= max_range ? d : kInf;
  }
}

double signed_clearance(double x, double y, const double* segments, const std::int32_t* polygon_ends,
                        std::size_t polygon_count, const double* circles, std::size_t circle_count) {
  double best = std::numeric_limits<double>::infinity();
  std::int32_t first = 0;
  for (std::size_t p = 0; p < polygon_count; ++p) {
    double d2 = std::numeric_limits<double>::infinity();
    bool inside = false;
    for (std::int32_t e = first; e < polygon_ends[p]; ++e) {
      const double* s = segments + 4 * static_cast<std::size_t>(e);
      const double ax = s[0], ay = s[1], bx = s[2], by = s[3];
      const double ex = bx - ax, ey = by - ay;
      const double len2 = std::max(ex * ex + ey * ey, 1e-24);
      const double t = std::clamp(((x - ax) * ex + (y - ay) * ey) / len2, 0.0, 1.0);
      const double dx = ax + t * ex - x, dy = ay + t * ey - y;
      d2 = std::min(d2, dx * dx + dy * dy);
      if ((ay > y) != (by > y) && x < (bx - ax) * (y - ay) / (by - ay) + ax) inside = !inside;
    }
    first = polygon_ends[p];
    const double d = std::sqrt(d2);
    best = std::min(best, inside ? -d : d);
  }
  for (std::size_t c = 0; c < circle_count; ++c) {
    const double* q = circles + 3 * c;
    best = std::min(best, std::hypot(q[0] - x, q[1] - y) - q[2]);
  }
  return best;
}

namespace {

// Squared distance between the segments p0-p1 and q0-q1 (0 when they cross).
double segment_distance2(double p0x, double p0y, double p1x, double p1y, double q0x, double q0y, double q1x,
                         double q1y) {
  auto cross = [](double ax, double ay, double bx, double by) { return ax * by - ay * bx; };
  const double rx = p1x - p0x, ry = p1y - p0y, sx = q1x - q0x, sy = q1y - q0y;
  const double den = cross(rx, ry, sx, sy);
  if (den != 0.0) {
    const double t = cross(q0x - p0x, q0y - p0y, sx, sy) / den, u = cross(q0x - p0x, q0y - p0y, rx, ry) / den;
    if (t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0) return 0.0;
  }
  // otherwise the nearest pair has an end point of one segment
  auto point2 = [](double px, double py, double ax, double ay, double bx, double by) {
    const double ex = bx - ax, ey = by - ay, len2 = ex * ex + ey * ey;
    const double t = len2 > 0.0 ? std::clamp(((px - ax) * ex + (py - ay) * ey) / len2, 0.0, 1.0) : 0.0;
    const double dx = ax + t * ex - px, dy = ay + t * ey - py;
    return dx * dx + dy * dy;
  };
  return std::min(std::min(point2(p0x, p0y, q0x, q0y, q1x, q1y), point2(p1x, p1y, q0x, q0y, q1x, q1y)),
                  std::min(point2(q0x, q0y, p0x, p0y, p1x, p1y), point2(q1x, q1y, p0x, p0y, p1x, p1y)));
}

}  // namespace

double swept_polygon_clearance(double x0, double y0, double x1, double y1, const double* segments,
                               const std::int32_t* polygon_ends, std::size_t polygon_count) {
  double best = std::numeric_limits<double>::infinity();
  std::int32_t first = 0;
  for (std::size_t p = 0; p < polygon_count; ++p) {
    double d2 = std::numeric_limits<double>::infinity(), start2 = d2;
    bool inside = false;
    for (std::int32_t e = first; e < polygon_ends[p]; ++e) {
      const double* s = segments + 4 * static_cast<std::size_t>(e);
      d2 = std::min(d2, segment_distance2(x0, y0, x1, y1, s[0], s[1], s[2], s[3]));
      start2 = std::min(start2, segment_distance2(x0, y0, x0, y0, s[0], s[1], s[2], s[3]));
      if ((s[1] > y0) != (s[3] > y0) && x0 < (s[2] - s[0]) * (y0 - s[1]) / (s[3] - s[1]) + s[0]) inside = !inside;
    }
    first = polygon_ends[p];
    best = std::min(best, inside ? -std::sqrt(start2) : std::sqrt(d2));
  }
  return best;
}

double grid_clearance(double x, double y, FreeRef obstacles, const MapPose& pose, double reach) {
  check_map_pose(pose);
  check_grid_shape(obstacles.rows(), obstacles.cols(), "obstacles");
  if (!std::isfinite(reach) || reach < 0) {
    throw std::invalid_argument("reach: " + std::to_string(reach) + " must be a finite distance >= 0 (m)");
  }
  // The point in map cell units: u along the map's x (columns), v along its y (rows counted from the bottom).
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double u = (c * (x - pose.x) + s * (y - pose.y)) / pose.resolution;
  const double v = (-s * (x - pose.x) + c * (y - pose.y)) / pose.resolution;
  const int rows = static_cast<int>(obstacles.rows()), cols = static_cast<int>(obstacles.cols());
  const double cells = reach / pose.resolution;
  // The cells within reach, as index ranges (empty when the point is far off the map or not finite).
  const int u0 = clamped_floor(u - cells, 0, cols), u1 = clamped_floor(u + cells, -1, cols - 1);
  const int v0 = clamped_floor(v - cells, 0, rows), v1 = clamped_floor(v + cells, -1, rows - 1);
  double best = cells;
  for (int vv = v0; vv <= v1; ++vv) {
    const int row = rows - 1 - vv;  // row 0 is the map's top
    const double dv = std::max({vv - v, 0.0, v - (vv + 1)});
    if (dv >= best) continue;
    for (int uu = u0; uu <= u1; ++uu) {
      if (!obstacles(row, uu)) continue;
      const double du = std::max({uu - u, 0.0, u - (uu + 1)});
      best = std::min(best, std::hypot(du, dv));
    }
  }
  return best * pose.resolution;
}

void closest_approach(const double* robot, std::size_t pieces, const double* bodies, std::size_t body_count,
                      const double* reach, double* distance, double* onset) {
  // numpy's _closest, operation for operation (this file is built without fused multiply-adds)
  for (std::size_t p = 0; p < pieces; ++p) {
    const double rx0 = robot[2 * p], ry0 = robot[2 * p + 1];
    const double rx1 = robot[2 * p + 2], ry1 = robot[2 * p + 3];
    const double* c0 = bodies + 2 * p * body_count;
    const double* c1 = c0 + 2 * body_count;
    for (std::size_t j = 0; j < body_count; ++j) {
      const double d0x = rx0 - c0[2 * j], d0y = ry0 - c0[2 * j + 1];
      const double dvx = (rx1 - rx0) - (c1[2 * j] - c0[2 * j]);
      const double dvy = (ry1 - ry0) - (c1[2 * j + 1] - c0[2 * j + 1]);
      const double a = dvx * dvx + dvy * dvy;
      const double b = d0x * dvx + d0y * dvy;
      const double c = d0x * d0x + d0y * d0y;
      const bool moving = a > 0;
      // np.clip is np.minimum(np.maximum(x, lo), hi): NaN passes through, as it does here
      const double tau = moving ? std::min(std::max(-b / a, 0.0), 1.0) : 0.0;
      const double dx = d0x + tau * dvx, dy = d0y + tau * dvy;
      const double r2 = reach[j] * reach[j];
      const double disc = std::max(b * b - a * (c - r2), 0.0);
      const double first = moving ? (-b - std::sqrt(disc)) / a : 0.0;
      const std::size_t at = p * body_count + j;
      distance[at] = std::sqrt(dx * dx + dy * dy);
      onset[at] = c <= r2 ? 0.0 : std::min(std::max(first, 0.0), 1.0);
    }
  }
}

}  // namespace atstar
