#include "atstar/types.hpp"

#include <cmath>
#include <stdexcept>

namespace atstar {

std::string to_string(const Cell& cell) {
  return "(" + std::to_string(cell.row) + ", " + std::to_string(cell.col) + ")";
}

void check_grid_shape(Eigen::Index rows, Eigen::Index cols, const char* name) {
  if (rows <= 0 || cols <= 0) {
    throw std::invalid_argument(std::string(name) + ": grid is empty (shape " + std::to_string(rows) + "x" +
                                std::to_string(cols) + "); it needs at least one row and one column");
  }
  if (static_cast<std::int64_t>(rows) * static_cast<std::int64_t>(cols) > kMaxGridCells) {
    throw std::invalid_argument(std::string(name) + ": grid of shape " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " has more than 2^31 - 1 cells, the most atstar indexes");
  }
}

void check_endpoint(const Cell& cell, const FreeRef& free, const char* name) {
  if (!in_bounds(cell, free.rows(), free.cols())) {
    throw std::out_of_range(std::string(name) + " " + to_string(cell) + " is outside the grid of shape " +
                            std::to_string(free.rows()) + "x" + std::to_string(free.cols()));
  }
  if (free(cell.row, cell.col) == 0) {
    throw std::invalid_argument(std::string(name) + " " + to_string(cell) +
                                " is an obstacle cell; it must be walkable (nonzero in free)");
  }
}

void check_finite_positive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw std::invalid_argument(std::string(name) + ": " + std::to_string(v) + " must be a finite number > 0");
  }
}

}  // namespace atstar
