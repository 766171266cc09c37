#pragma once
// Helpers shared by the C++ tests: grids drawn as text, seeded random grids.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "atstar/types.hpp"

namespace test {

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

}  // namespace test
