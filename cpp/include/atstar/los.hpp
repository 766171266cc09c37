#pragma once
/// \file los.hpp
/// Line-of-sight heading (ALGORITHM.md section 5, paper eq. 7) and the
/// skeleton's connection candidates (section 8.2).

#include <cstddef>
#include <vector>

#include "atstar/frames.hpp"
#include "atstar/types.hpp"

namespace atstar {

/// The lookahead point: walking the points from the first, the first point at
/// distance `lookahead` (cells) from `origin`, interpolated on the segment
/// that crosses the circle; a path that never leaves the circle gives its
/// last point, one that starts outside it gives its first.
/// \throws std::invalid_argument for no points or a lookahead that is not
///         finite and > 0.
Point los_point(const Point* points, std::size_t count, Point origin, double lookahead);

/// heading_between(origin, los_point(...)): the desired heading gamma (eq. 7).
double los_heading(const Point* points, std::size_t count, Point origin, double lookahead);

/// Connection candidates: skeleton cells whose centre lies within half a cell
/// of the circle of radius `lookahead` around `robot`, grouped into
/// 8-connected runs; each run gives the cell nearest the circle (ties: the
/// smaller row, then column). Sorted by heading from the robot, ascending.
/// \throws std::invalid_argument for a bad lookahead; std::out_of_range if
///         the robot lies outside the grid.
void connection_candidates(FreeRef skeleton, Cell robot, double lookahead, std::vector<Cell>& out);

/// \overload
std::vector<Cell> connection_candidates(FreeRef skeleton, Cell robot, double lookahead);

/// Throws std::invalid_argument unless `lookahead` is finite and > 0.
void check_lookahead(double lookahead);

}  // namespace atstar
