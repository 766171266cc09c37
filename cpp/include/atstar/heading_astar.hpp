#pragma once
/// \file heading_astar.hpp
/// A* over (cell, direction) states with a heading-change penalty: the cost
/// of a path is its length plus `weight` x every change of direction along
/// it, the first move's against the robot's current heading. This is how the
/// field prices turning (the rotation penalty of robot-soccer path planners,
/// the change penalty of Nav2's Smac planners), the `heading_penalty` baseline.
///
/// Moves are the 8 grid moves (no corner cutting unless asked): a straight
/// move costs 1 cell, a diagonal sqrt(2). A move in direction k after a move
/// in direction j costs its length + weight x |angle(k) - angle(j)| (radians,
/// a multiple of pi/4 up to pi); the first move costs its length + weight x
/// |wrap(angle(k) - prev_heading)|, nothing extra without a previous heading.
/// Directions are window headings, atan2(d_row, d_col). The heuristic is the
/// octile distance (every turn penalty is >= 0): consistent, so the returned
/// path has the least cost. Ties on f are broken toward larger g, then toward
/// the smaller state index (cell x 9 + direction): the same input always gives
/// the same path.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "atstar/astar.hpp"
#include "atstar/detail/zeroed_array.hpp"
#include "atstar/types.hpp"

namespace atstar {

/// Options of a heading-penalised search.
struct HeadingAStarOptions {
  /// Cells of path length one radian of heading change costs (>= 0, finite).
  double weight = 1.0;
  /// When false (default), a diagonal move needs both side-adjacent cells walkable.
  bool corner_cutting = false;
  /// Stop with SearchStatus::kLimit after this many expansions (0: no limit).
  std::int64_t max_expansions = 0;
};

/// Summary of one heading-penalised search.
struct HeadingSearchStats {
  SearchStatus status = SearchStatus::kUnreachable;
  /// Length + weight x total heading change of the path (cells); 0 when unreachable.
  double cost = 0.0;
  /// Octile length of the path in cells.
  double length = 0.0;
  /// Sum of |heading change| over the path's moves, the first against the previous heading (radians).
  double turning = 0.0;
  /// States (cell, direction) taken off the open list and expanded.
  std::int64_t expansions = 0;
};

/// Workspace of the heading-penalised search. Reuse one object for repeated
/// queries: on a grid of the same size it allocates nothing but the path and
/// open list's growth, and clears nothing (generation stamps). It reads the
/// grid in place (no copy). Not safe for concurrent use: one object per thread.
class HeadingAStar {
 public:
  HeadingAStar() = default;

  /// Search from `start` to `goal` over `free` (nonzero = walkable).
  /// `prev_heading` (radians, window frame) is the robot's current heading, which
  /// the first move is priced against; nullopt prices the first move as any other
  /// first move (no extra cost).
  /// \throws std::invalid_argument if the grid is empty or has more than
  ///         kMaxHeadingCells cells, if start or goal is an obstacle cell, if
  ///         prev_heading is not finite, or if options.weight is negative or not finite.
  /// \throws std::out_of_range if start or goal lies outside the grid.
  HeadingSearchStats search(FreeRef free, Cell start, Cell goal, std::optional<double> prev_heading,
                            const HeadingAStarOptions& options = {});

  /// A check called every 4096 expansions; returning true stops the search
  /// with SearchStatus::kInterrupted (the Python bindings use it for Ctrl-C).
  void set_interrupt(std::function<bool()> check) { interrupt_ = std::move(check); }

  /// The path of the last successful search, start..goal inclusive (empty otherwise).
  const std::vector<Cell>& path() const { return path_; }
  /// Statistics of the last search.
  const HeadingSearchStats& last() const { return last_; }

  /// Largest grid the search indexes: 9 states a cell, 32-bit state indices.
  static constexpr std::int64_t kMaxHeadingCells = 2147483647 / 9;

 private:
  struct Node {
    std::uint32_t stamp;  // 2 * gen: open, 2 * gen + 1: closed; anything else: untouched
    std::int32_t parent;  // state index of the predecessor (-1 at the start)
    double g;
  };
  struct Entry {
    double f;
    double g;
    std::int32_t state;
  };

  detail::ZeroedArray<Node> nodes_;
  std::vector<Entry> open_;
  std::vector<Cell> path_;
  std::int32_t rows_ = 0, cols_ = 0;
  std::uint32_t gen_ = 0;
  HeadingSearchStats last_;
  std::function<bool()> interrupt_;
};

/// One-off heading-penalised search with a temporary workspace; the path is
/// start..goal inclusive, empty when none was found.
struct HeadingAStarResult {
  HeadingSearchStats stats;
  std::vector<Cell> path;
};
/// \copydoc HeadingAStar::search
HeadingAStarResult heading_astar(FreeRef free, Cell start, Cell goal, std::optional<double> prev_heading,
                                 const HeadingAStarOptions& options = {});

/// The sum of |heading change| along a cell path (radians): between consecutive
/// moves, and the first move against `prev_heading` when given. A path of fewer
/// than two cells turns 0.
/// \throws std::invalid_argument if two consecutive cells are not 8-adjacent or
///         prev_heading is not finite.
double path_turning(const std::vector<Cell>& path, std::optional<double> prev_heading);

}  // namespace atstar
