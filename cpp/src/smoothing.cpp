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

}  // namespace

void smooth_path(const Cell* path, std::size_t count, const FreeRef* free, std::vector<Point>& out) {
  out.clear();
  if (count == 0) return;
  thread_local std::vector<Cell> q;  // per thread, keeps its capacity: no allocation on reuse
  inflection_points(path, count, q);
  out.push_back(to_point(q.front()));
  if (q.size() == 1) return;
  // Control polygon with clamped (doubled) ends.
  const std::size_t m = q.size() + 2;
  auto control = [&](std::size_t j) { return to_point(q[std::min(q.size() - 1, j == 0 ? 0 : j - 1)]); };
  for (std::size_t j = 0; j + 2 < m; ++j) {
    const Point p0 = control(j), p1 = control(j + 1), p2 = control(j + 2);
    const Point m0 = mid(p0, p1), m2 = mid(p1, p2);
    // |P'(t)| <= 2 max(|P1 - M0|, |M2 - P1|): this many intervals keep samples <= 1 cell apart.
    const double leg = std::max(distance(m0, p1), distance(p1, m2));
    const int k = std::max(1, static_cast<int>(std::ceil(2.0 * leg)));
    const std::size_t first = out.size();
    bool blocked = false;
    for (int i = 1; i <= k; ++i) {
      const Point p = spline(p0, p1, p2, static_cast<double>(i) / k);
      if (free && on_obstacle(*free, p)) blocked = true;
      out.push_back(p);
    }
    if (blocked) {  // the raw polyline instead: it runs along the path's own cells
      out.resize(first);
      line(m0, p1, out);
      line(p1, m2, out);
    }
  }
}

std::vector<Point> smooth_path(const std::vector<Cell>& path, const FreeRef* free) {
  std::vector<Point> out;
  smooth_path(path.data(), path.size(), free, out);
  return out;
}

}  // namespace atstar
