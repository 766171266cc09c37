#include "atstar/inflate.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace atstar {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// 1-D squared distance transform of f (lower envelope of parabolas).
void dt1d(const double* f, int n, double* d, std::vector<int>& v, std::vector<double>& z) {
  v.assign(static_cast<std::size_t>(n), 0);
  z.assign(static_cast<std::size_t>(n) + 1, 0.0);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s;
    for (;;) {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s <= z[static_cast<std::size_t>(k)] && k > 0) {
        --k;
      } else {
        break;
      }
    }
    if (s <= z[static_cast<std::size_t>(k)]) {  // k == 0: the new parabola replaces the first
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = kInf;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[q] = kInf;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    d[q] = static_cast<double>(q - p) * (q - p) + f[p];
  }
}

}  // namespace

void obstacle_distance_squared(FreeRef free, Eigen::Ref<GridF64, 0, Eigen::OuterStride<>> out) {
  check_grid_shape(free.rows(), free.cols(), "free");
  if (out.rows() != free.rows() || out.cols() != free.cols()) {
    throw std::invalid_argument("out: shape differs from the shape of free");
  }
  const int rows = static_cast<int>(free.rows()), cols = static_cast<int>(free.cols());
  std::vector<double> f(static_cast<std::size_t>(std::max(rows, cols))), d(f.size());
  std::vector<int> v;
  std::vector<double> z;
  for (int r = 0; r < rows; ++r) {  // along rows
    for (int c = 0; c < cols; ++c) f[static_cast<std::size_t>(c)] = free(r, c) ? kInf : 0.0;
    dt1d(f.data(), cols, d.data(), v, z);
    for (int c = 0; c < cols; ++c) out(r, c) = d[static_cast<std::size_t>(c)];
  }
  for (int c = 0; c < cols; ++c) {  // then along columns
    for (int r = 0; r < rows; ++r) f[static_cast<std::size_t>(r)] = out(r, c);
    dt1d(f.data(), rows, d.data(), v, z);
    for (int r = 0; r < rows; ++r) out(r, c) = d[static_cast<std::size_t>(r)];
  }
}

void inflate(FreeRef free, double radius, Eigen::Ref<GridU8, 0, Eigen::OuterStride<>> out) {
  if (!std::isfinite(radius) || radius < 0) {
    throw std::invalid_argument("radius: " + std::to_string(radius) + " must be a finite number of cells >= 0");
  }
  check_grid_shape(free.rows(), free.cols(), "free");
  if (out.rows() != free.rows() || out.cols() != free.cols()) {
    throw std::invalid_argument("out: shape differs from the shape of free");
  }
  GridF64 d2(free.rows(), free.cols());
  obstacle_distance_squared(free, d2);
  const double r2 = radius * radius + 1e-9;
  for (Eigen::Index r = 0; r < free.rows(); ++r)
    for (Eigen::Index c = 0; c < free.cols(); ++c) out(r, c) = (free(r, c) != 0 && d2(r, c) > r2) ? 1 : 0;
}

}  // namespace atstar
