#include "atstar/los.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace atstar {

void check_lookahead(double lookahead) {
  if (!std::isfinite(lookahead) || !(lookahead > 0.0)) {
    throw std::invalid_argument("lookahead: " + std::to_string(lookahead) + " must be a finite number of cells > 0");
  }
}

Point los_point(const Point* points, std::size_t count, Point origin, double lookahead) {
  check_lookahead(lookahead);
  if (count == 0) throw std::invalid_argument("points: the path is empty");
  if (distance(points[0], origin) >= lookahead) return points[0];
  for (std::size_t i = 1; i < count; ++i) {
    if (distance(points[i], origin) < lookahead) continue;
    // |d0 + s v| = lookahead with |d0| < lookahead: the one root in (0, 1].
    const Point a = points[i - 1], b = points[i];
    const double d0r = a.row - origin.row, d0c = a.col - origin.col;
    const double vr = b.row - a.row, vc = b.col - a.col;
    const double vv = vr * vr + vc * vc, dv = d0r * vr + d0c * vc;
    const double cc = d0r * d0r + d0c * d0c - lookahead * lookahead;
    const double s = std::clamp((-dv + std::sqrt(std::max(0.0, dv * dv - vv * cc))) / vv, 0.0, 1.0);
    return Point{a.row + s * vr, a.col + s * vc};
  }
  return points[count - 1];
}

double los_heading(const Point* points, std::size_t count, Point origin, double lookahead) {
  return heading_between(origin, los_point(points, count, origin, lookahead));
}

void connection_candidates(FreeRef skeleton, Cell robot, double lookahead, std::vector<Cell>& out) {
  check_lookahead(lookahead);
  check_grid_shape(skeleton.rows(), skeleton.cols(), "skeleton");
  if (!in_bounds(robot, skeleton.rows(), skeleton.cols())) {
    throw std::out_of_range("robot " + to_string(robot) + " is outside the grid of shape " +
                            std::to_string(skeleton.rows()) + "x" + std::to_string(skeleton.cols()));
  }
  out.clear();
  const int reach = static_cast<int>(std::ceil(lookahead + 0.5));
  const int r0 = std::max(0, robot.row - reach), r1 = std::min<int>(static_cast<int>(skeleton.rows()) - 1, robot.row + reach);
  const int c0 = std::max(0, robot.col - reach), c1 = std::min<int>(static_cast<int>(skeleton.cols()) - 1, robot.col + reach);
  // Cells on the ring, in row-major order. Scratch buffers are per thread and
  // keep their capacity: repeated calls allocate nothing.
  thread_local std::vector<Cell> ring;
  thread_local std::vector<int> group;
  thread_local std::vector<std::size_t> stack;
  ring.clear();
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      if (!skeleton(r, c)) continue;
      const double d = std::hypot(r - robot.row, c - robot.col);
      if (std::fabs(d - lookahead) <= 0.5) ring.push_back(Cell{r, c});
    }
  // 8-connected runs (the ring is short: a quadratic grouping is fine).
  group.assign(ring.size(), -1);
  int groups = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (group[i] >= 0) continue;
    group[i] = groups;
    stack.assign(1, i);
    while (!stack.empty()) {
      const std::size_t a = stack.back();
      stack.pop_back();
      for (std::size_t b = 0; b < ring.size(); ++b) {
        if (group[b] >= 0) continue;
        if (std::abs(ring[a].row - ring[b].row) <= 1 && std::abs(ring[a].col - ring[b].col) <= 1) {
          group[b] = groups;
          stack.push_back(b);
        }
      }
    }
    ++groups;
  }
  for (int g = 0; g < groups; ++g) {
    double best = 1e300;
    Cell pick{};
    for (std::size_t i = 0; i < ring.size(); ++i) {  // row-major: the first of equals is the smaller (row, col)
      if (group[i] != g) continue;
      const double err = std::fabs(std::hypot(ring[i].row - robot.row, ring[i].col - robot.col) - lookahead);
      if (err < best) {
        best = err;
        pick = ring[i];
      }
    }
    out.push_back(pick);
  }
  const Point origin = to_point(robot);
  std::sort(out.begin(), out.end(), [&](const Cell& a, const Cell& b) {  // std::sort: no allocation
    const double ha = heading_between(origin, to_point(a)), hb = heading_between(origin, to_point(b));
    if (ha != hb) return ha < hb;
    return a.row != b.row ? a.row < b.row : a.col < b.col;
  });
}

std::vector<Cell> connection_candidates(FreeRef skeleton, Cell robot, double lookahead) {
  std::vector<Cell> out;
  connection_candidates(skeleton, robot, lookahead, out);
  return out;
}

}  // namespace atstar
