#pragma once
// Helpers shared by the C++ tests: grids drawn as text, seeded random grids.

#include <cstdint>
#include <cstdlib>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "atstar/types.hpp"

namespace atstar {
// Found by argument-dependent lookup from the CHECK_EQ messages.
inline std::ostream& operator<<(std::ostream& os, const std::vector<Cell>& path) {
  for (const Cell& c : path) os << "(" << c.row << "," << c.col << ")";
  return os;
}
}  // namespace atstar

namespace test {

// A grid with every cell walkable.
inline atstar::GridU8 open_grid(int rows, int cols) {
  atstar::GridU8 g(rows, cols);
  g.setOnes();
  return g;
}

// '.' (or any character but '#') is walkable, '#' is an obstacle.
inline atstar::GridU8 grid_from(const std::vector<std::string>& rows) {
  atstar::GridU8 g(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.at(0).size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c)
      g(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c] == '#' ? 0 : 1;
  return g;
}

inline atstar::GridU8 random_grid(std::mt19937& rng, int rows, int cols, double obstacle_density) {
  std::bernoulli_distribution blocked(obstacle_density);
  atstar::GridU8 g(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) g(r, c) = blocked(rng) ? 0 : 1;
  return g;
}

// A path is valid when it runs start..goal through walkable cells by legal moves.
inline bool valid_path(const atstar::GridU8& g, const std::vector<atstar::Cell>& p, atstar::Cell s, atstar::Cell t,
                       bool diagonal = true, bool corner_cutting = false) {
  if (p.empty() || p.front() != s || p.back() != t) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!atstar::in_bounds(p[i], g.rows(), g.cols()) || g(p[i].row, p[i].col) == 0) return false;
    if (i == 0) continue;
    const int dr = p[i].row - p[i - 1].row, dc = p[i].col - p[i - 1].col;
    if (std::abs(dr) > 1 || std::abs(dc) > 1 || (dr == 0 && dc == 0)) return false;
    if (dr != 0 && dc != 0) {
      if (!diagonal) return false;
      if (!corner_cutting && (g(p[i - 1].row + dr, p[i - 1].col) == 0 || g(p[i - 1].row, p[i - 1].col + dc) == 0))
        return false;
    }
  }
  return true;
}

}  // namespace test
