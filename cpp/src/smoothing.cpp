#include "atstar/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace atstar {

void inflection_points(const Cell* path, std::size_t count, std::vector<Cell>& out) {
  out.clear();
  if (count == 0) return;
  out.push_back(path[0]);
  for (std::size_t i = 1; i < count; ++i) {
    const int dr = path[i].row - path[i - 1].row, dc = path[i].col - path[i - 1].col;
    if (std::abs(dr) > 1 || std::abs(dc) > 1 || (dr == 0 && dc == 0)) {
      throw std::invalid_argument("path: cells " + to_string(path[i - 1]) + " and " + to_string(path[i]) +
                                  " at positions " + std::to_string(i - 1) + " and " + std::to_string(i) +
                                  " are not 8-adjacent");
    }
    if (i + 1 < count) {
      const int nr = path[i + 1].row - path[i].row, nc = path[i + 1].col - path[i].col;
      if (nr != dr || nc != dc) out.push_back(path[i]);
    }
  }
  if (count > 1) out.push_back(path[count - 1]);
}

namespace {

Point spline(Point p0, Point p1, Point p2, double t) {  // eq. 2
  const double a = 0.5 * (1 - t) * (1 - t), b = 0.5 * (1 + 2 * t - 2 * t * t), c = 0.5 * t * t;
  return Point{a * p0.row + b * p1.row + c * p2.row, a * p0.col + b * p1.col + c * p2.col};
}

Point mid(Point a, Point b) { return Point{0.5 * (a.row + b.row), 0.5 * (a.col + b.col)}; }

bool on_obstacle(const FreeRef& free, Point p) {
  const double r = std::floor(p.row + 0.5), c = std::floor(p.col + 0.5);
  if (r < 0 || c < 0 || r >= static_cast<double>(free.rows()) || c >= static_cast<double>(free.cols())) return true;
  return free(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) == 0;
}

// Append the samples of a straight run a -> b (b included, a excluded), at most one cell apart.
void line(Point a, Point b, std::vector<Point>& out) {
  const int k = std::max(1, static_cast<int>(std::ceil(distance(a, b))));
  for (int i = 1; i <= k; ++i) {
    const double t = static_cast<double>(i) / k;
    out.push_back(Point{a.row + t * (b.row - a.row), a.col + t * (b.col - a.col)});
  }
}

// Eq. 2 over control points q[0..n) with clamped (doubled) ends. `keep(j,
// first)` sees segment j's samples out[first..] and says whether they stand;
// if not, the segment becomes its control polyline.
template <class Keep>
void spline_over(const Point* q, std::size_t n, std::vector<Point>& out, Keep&& keep) {
  out.clear();
  if (n == 0) return;
  out.push_back(q[0]);
  if (n == 1) return;
  const std::size_t m = n + 2;
  auto control = [&](std::size_t j) { return q[std::min(n - 1, j == 0 ? 0 : j - 1)]; };
  for (std::size_t j = 0; j + 2 < m; ++j) {
    const Point p0 = control(j), p1 = control(j + 1), p2 = control(j + 2);
    const Point m0 = mid(p0, p1), m2 = mid(p1, p2);
    // |P'(t)| <= 2 max(|P1 - M0|, |M2 - P1|): this many intervals keep samples <= 1 cell apart.
    const double leg = std::max(distance(m0, p1), distance(p1, m2));
    const int k = std::max(1, static_cast<int>(std::ceil(2.0 * leg)));
    const std::size_t first = out.size();
    for (int i = 1; i <= k; ++i) out.push_back(spline(p0, p1, p2, static_cast<double>(i) / k));
    if (!keep(j, first)) {  // the polyline instead
      out.resize(first);
      line(m0, p1, out);
      line(p1, m2, out);
    }
  }
}

// The paper-literal curve (eq. 2) over a grid path's inflection points `q`: a curve segment
// keeps its polyline where a sample lies on an obstacle cell (the polyline runs along the
// path's own cells).
void spline_over_inflections(const std::vector<Point>& q, const FreeRef* free, std::vector<Point>& out) {
  spline_over(q.data(), q.size(), out, [&](std::size_t, std::size_t first) {
    if (!free) return true;
    for (std::size_t i = first; i < out.size(); ++i)
      if (on_obstacle(*free, out[i])) return false;
    return true;
  });
}

// The inflection points of a grid path as points (cell units).
void inflection_vertices(const Cell* path, std::size_t count, std::vector<Point>& out) {
  thread_local std::vector<Cell> q;  // per thread, keeps its capacity: no allocation on reuse
  inflection_points(path, count, q);
  out.resize(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) out[i] = to_point(q[i]);
}

}  // namespace

void smooth_path(const Cell* path, std::size_t count, const FreeRef* free, std::vector<Point>& out) {
  thread_local std::vector<Point> qp;
  inflection_vertices(path, count, qp);
  spline_over_inflections(qp, free, out);
}

std::vector<Point> smooth_path(const std::vector<Cell>& path, const FreeRef* free) {
  std::vector<Point> out;
  smooth_path(path.data(), path.size(), free, out);
  return out;
}

namespace {

// Eq. 2 over the vertices; with a puller, the clearance check of smooth_vertices.
void spline_vertices(const Point* vertices, std::size_t count, StringPuller* puller, double clearance,
                     std::vector<Point>& out) {
  check_clearance(clearance);
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(vertices[i].row) || !std::isfinite(vertices[i].col)) {
      throw std::invalid_argument("vertices[" + std::to_string(i) + "] is not a finite point");
    }
  }
  // Clearance of each control leg; the clamped ends add a zero-length leg at
  // both ends, whose segments are straight halves of the first and last leg.
  thread_local std::vector<double> legs;
  legs.assign(count + 1, clearance);
  if (puller)
    for (std::size_t i = 0; i + 1 < count; ++i) legs[i + 1] = puller->clearance(vertices[i], vertices[i + 1], clearance);
  spline_over(vertices, count, out, [&](std::size_t j, std::size_t first) {
    if (!puller || j == 0 || j + 1 == count) return true;  // no check, or a straight half-leg
    const double required = std::min(legs[j], legs[j + 1]);  // segment j rounds legs j and j + 1
    // The chords from the middle out: the curve strays farthest from its legs near the vertex.
    const std::size_t n = out.size() - first, middle = first + n / 2;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = k % 2 == 0 ? middle + k / 2 : middle - 1 - k / 2;
      if (i < first || i >= out.size()) continue;
      if (!puller->clear(out[i - 1], out[i], required)) return false;
    }
    return true;
  });
}

}  // namespace

void smooth_vertices_checked(const Point* vertices, std::size_t count, StringPuller& puller, double clearance,
                             std::vector<Point>& out) {
  spline_vertices(vertices, count, &puller, clearance, out);
}

void smooth_vertices(const Point* vertices, std::size_t count, const FreeRef* free, double clearance,
                     std::vector<Point>& out) {
  thread_local StringPuller puller;
  if (free) puller.reset(*free);
  spline_vertices(vertices, count, free ? &puller : nullptr, clearance, out);
}

void shape_path(const Cell* path, std::size_t count, const FreeRef* free, PathMode mode, double clearance,
                std::size_t via, std::vector<Point>& vertices, std::vector<Point>& smoothed, StringPuller* puller) {
  if (mode == PathMode::kGrid) {  // the inflection points once, for the vertices and the curve
    inflection_vertices(path, count, vertices);
    spline_over_inflections(vertices, free, smoothed);
    return;
  }
  if (!free) throw std::invalid_argument("free: string pulling (path_mode pulled) needs the grid");
  thread_local StringPuller own;
  StringPuller& p = puller ? *puller : own;
  p.reset(*free);
  if (via > 0 && via + 1 < count) {  // pulled in two legs that meet at path[via]
    thread_local std::vector<Point> second;
    p.pull(path, via + 1, clearance, vertices);
    p.pull(path + via, count - via, clearance, second);
    vertices.insert(vertices.end(), second.begin() + 1, second.end());
  } else {
    p.pull(path, count, clearance, vertices);
  }
  smooth_vertices_checked(vertices.data(), vertices.size(), p, clearance, smoothed);
}

}  // namespace atstar
