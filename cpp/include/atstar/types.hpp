#pragma once
/// \file types.hpp
/// Grid and cell types shared by every atstar algorithm.
///
/// Conventions (drawn once in README.md):
///  - A grid is a row-major matrix; element (row, col) is cell (row, col).
///    Row 0 is the first row of the array; "north" means row - 1.
///  - Walkable cells are nonzero (true / 1), obstacles are zero.
///  - Every algorithm takes grids as `Eigen::Ref<const ...>` with a run-time
///    outer stride, so a C-contiguous numpy array maps in without a copy.

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace atstar {

/// Row-major grid of walkable flags (nonzero = walkable), one byte per cell.
using GridU8 = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Row-major grid of doubles (per-cell cost multipliers, distances).
using GridF64 = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Read-only view of a walkable-flag grid (no copy for row-major inputs).
using FreeRef = Eigen::Ref<const GridU8, 0, Eigen::OuterStride<>>;
/// Read-only view of a cost-multiplier grid.
using CostRef = Eigen::Ref<const GridF64, 0, Eigen::OuterStride<>>;

/// A grid cell: (row, col), zero-based.
struct Cell {
  std::int32_t row = 0;
  std::int32_t col = 0;

  friend bool operator==(const Cell& a, const Cell& b) { return a.row == b.row && a.col == b.col; }
  friend bool operator!=(const Cell& a, const Cell& b) { return !(a == b); }
};
// A buffer of Cells is laid out exactly like a C-contiguous (n, 2) int32 array.
static_assert(sizeof(Cell) == 2 * sizeof(std::int32_t), "Cell must be two packed int32");

/// "(row, col)" for error messages.
std::string to_string(const Cell& cell);

/// True when `cell` lies inside a grid of `rows` x `cols`.
inline bool in_bounds(const Cell& cell, Eigen::Index rows, Eigen::Index cols) {
  return cell.row >= 0 && cell.col >= 0 && cell.row < rows && cell.col < cols;
}

/// Largest number of cells a grid may have: node indices are 32-bit.
constexpr std::int64_t kMaxGridCells = 2147483647;  // 2^31 - 1

/// Throws std::invalid_argument unless `grid` is non-empty and small enough to
/// index with 32 bits. `name` is the argument's name, used in the message.
void check_grid_shape(Eigen::Index rows, Eigen::Index cols, const char* name);

/// Throws std::out_of_range when `cell` lies outside `free`, std::invalid_argument when it is an obstacle;
/// `name` is the argument's name ("start", "goal"), used in the message.
void check_endpoint(const Cell& cell, const FreeRef& free, const char* name);

/// Throws std::invalid_argument unless `v` is finite and > 0; `name` is the option's name.
void check_finite_positive(double v, const char* name);

}  // namespace atstar
