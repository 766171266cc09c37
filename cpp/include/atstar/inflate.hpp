#pragma once
/// \file inflate.hpp
/// Exact Euclidean distance to the nearest obstacle and obstacle inflation,
/// as a costmap's inflation layer does (Felzenszwalb & Huttenlocher's
/// linear-time squared distance transform, rows then columns).

#include "atstar/types.hpp"

namespace atstar {

/// Squared Euclidean distance, in cells, from every cell centre to the nearest
/// obstacle cell centre (0 on obstacles; +infinity when there is none).
/// Cells outside the grid are not obstacles.
/// \throws std::invalid_argument for an empty grid or a shape mismatch.
void obstacle_distance_squared(FreeRef free, Eigen::Ref<GridF64, 0, Eigen::OuterStride<>> out);

/// Walkable cells farther than `radius` cells from every obstacle cell
/// (distance measured between cell centres): obstacles grown by an exact
/// Euclidean radius. radius 0 leaves the grid as it is.
/// \throws std::invalid_argument for a radius that is not finite and >= 0.
void inflate(FreeRef free, double radius, Eigen::Ref<GridU8, 0, Eigen::OuterStride<>> out);

}  // namespace atstar
