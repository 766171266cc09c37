#include "atstar/window.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "atstar/detail/hypot_compare.hpp"

namespace atstar {

namespace {

// floor and ceil of a value well inside the int range, as ints (std::floor's results, fewer instructions).
inline int floor_int(double v) {
  const int t = static_cast<int>(v);
  return t - (v < t ? 1 : 0);
}
inline int ceil_int(double v) {
  const int t = static_cast<int>(v);
  return t + (v > t ? 1 : 0);
}

// Block, in row r, every cell whose square comes closer than `radius` (cells)
// to the point (pr, pc) in cell units; cells [c_min, c_max] only.
template <class Block>
void spans_near(double pr, double pc, double radius, int rows, int c_min, int c_max, Block&& block) {
  // No row or column within reach (this also keeps the indices below well inside the int range).
  if (pc + radius + 1.5 < c_min || pc - radius - 1.5 > c_max || pr + radius + 1.5 < 0 || pr - radius - 1.5 > rows - 1) {
    return;
  }
  const int r0 = std::max(0, floor_int(pr - radius - 0.5));
  const int r1 = std::min(rows - 1, ceil_int(pr + radius + 0.5));
  const double r2 = radius * radius;
  for (int r = r0; r <= r1; ++r) {
    const double dy = std::max(std::fabs(pr - r) - 0.5, 0.0);
    if (dy >= radius) continue;
    const double w = std::sqrt(r2 - dy * dy);
    // Squares [c - 0.5, c + 0.5] that meet the open interval (pc - w, pc + w).
    const int c0 = std::max(c_min, floor_int(pc - w - 0.5) + 1);
    const int c1 = std::min(c_max, ceil_int(pc + w + 0.5) - 1);
    if (c0 <= c1) block(r, c0, c1);
  }
}

}  // namespace

void check_window_options(const WindowOptions& o) {
  if (o.cells < 3) throw std::invalid_argument("cells: " + std::to_string(o.cells) + " must be at least 3");
  check_finite_positive(o.cell, "cell");
  check_finite_positive(o.inflation, "inflation");
  check_finite_positive(o.robot_radius, "robot_radius");
  if (o.robot_radius > o.inflation) {
    throw std::invalid_argument("robot_radius: " + std::to_string(o.robot_radius) + " exceeds the inflation " +
                                std::to_string(o.inflation) + " (radius plus margin)");
  }
  check_grid_shape(o.cells, o.cells, "window");
}

double rasterize_window(const double* xy, std::size_t count, const WindowOptions& o,
                        Eigen::Ref<GridU8, 0, Eigen::OuterStride<>> out) {
  check_window_options(o);
  const int n = o.cells, mid = n / 2;
  if (out.rows() != n || out.cols() != n) {
    throw std::invalid_argument("out: shape " + std::to_string(out.rows()) + "x" + std::to_string(out.cols()) +
                                " is not the window's " + std::to_string(n) + "x" + std::to_string(n));
  }
  out.setOnes();
  const double inflation = o.inflation / o.cell, own = o.robot_radius / o.cell;
  // The robot's neighbourhood, where only contact blocks: cells within `inflation` of its centre,
  // as a mask of the rows mid - reach .. mid + reach and the columns 0 .. reach.
  const int reach = static_cast<int>(std::floor(inflation));
  const int zone_cols = std::min(n - 1, reach) + 1;
  thread_local std::vector<std::uint8_t> zone;
  zone.assign(static_cast<std::size_t>(2 * reach + 1) * static_cast<std::size_t>(zone_cols), 0);
  auto in_zone = [&](int r, int c) -> std::uint8_t& {
    return zone[static_cast<std::size_t>(r - mid + reach) * static_cast<std::size_t>(zone_cols) + c];
  };
  for (int r = std::max(0, mid - reach); r <= std::min(n - 1, mid + reach); ++r)
    for (int c = 0; c < zone_cols; ++c) in_zone(r, c) = std::hypot(r - mid, c) <= inflation ? 1 : 0;
  detail::NearestDistance nearest_point;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = xy[2 * i], y = xy[2 * i + 1];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    nearest_point.add(x, y);
    spans_near(y / o.cell + mid, x / o.cell, inflation, n, 0, n - 1, [&](int r, int c0, int c1) {
      std::uint8_t* row = &out(r, 0);
      for (int c = c0; c <= c1; ++c) row[c] = 0;  // a few cells: cheaper than calling memset
    });
  }
  // Clear the margin around the robot: there, a cell is blocked only by a point within its radius.
  for (int r = std::max(0, mid - reach); r <= std::min(n - 1, mid + reach); ++r)
    for (int c = 0; c < zone_cols; ++c)
      if (in_zone(r, c)) out(r, c) = 1;
  const double nearest = nearest_point.value();
  const detail::RadiusTest touching_range((reach + 1.0) * o.cell + o.robot_radius + o.cell);
  for (std::size_t i = 0; i < count; ++i) {
    const double x = xy[2 * i], y = xy[2 * i + 1];
    if (!std::isfinite(x) || !std::isfinite(y) || touching_range.at_least(x, y)) {
      continue;  // too far to touch the neighbourhood
    }
    spans_near(y / o.cell + mid, x / o.cell, own, n, 0, zone_cols - 1, [&](int r, int c0, int c1) {
      if (r < mid - reach || r > mid + reach) return;
      for (int c = c0; c <= c1; ++c)
        if (in_zone(r, c)) out(r, c) = 0;
    });
  }
  // The robot's own cell is where the robot is: blocked only by contact with its disc.
  out(mid, 0) = nearest >= o.robot_radius ? 1 : 0;
  return nearest;
}

}  // namespace atstar
