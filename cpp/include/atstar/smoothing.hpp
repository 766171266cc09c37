#pragma once
/// \file smoothing.hpp
/// Quadratic B-spline smoothing of a cell path (ALGORITHM.md section 4, paper eq. 2).

#include <cstddef>
#include <vector>

#include "atstar/frames.hpp"
#include "atstar/types.hpp"

namespace atstar {

/// The path's inflection points: its start, each cell where the move
/// direction changes, and its end (one point for a one-cell path).
void inflection_points(const Cell* path, std::size_t count, std::vector<Cell>& out);

/// Smooth a cell path into points in cell units.
///
/// Over the inflection points Q0..Qm, with Q0 and Qm doubled (clamped ends),
/// every three consecutive control points P0, P1, P2 give the segment
/// P(t) = (1-t)^2/2 P0 + (1 + 2t - 2t^2)/2 P1 + t^2/2 P2, t in [0, 1] (eq. 2),
/// which runs from the midpoint of P0P1 to the midpoint of P1P2; so the curve
/// starts at the path's start and ends at its goal. Each segment is sampled
/// with samples at most one cell apart. With `free`, a segment with a sample
/// on an obstacle cell (the cell nearest the sample) is replaced by the raw
/// polyline midpoint(P0P1) -> P1 -> midpoint(P1P2), sampled the same way.
/// \throws std::invalid_argument if consecutive path cells are not 8-adjacent.
void smooth_path(const Cell* path, std::size_t count, const FreeRef* free, std::vector<Point>& out);

/// \overload
std::vector<Point> smooth_path(const std::vector<Cell>& path, const FreeRef* free = nullptr);

}  // namespace atstar
