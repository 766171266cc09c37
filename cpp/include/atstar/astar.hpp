#pragma once
/// \file astar.hpp
/// Optimal grid A* (ALGORITHM.md section 3) with a reusable workspace.
///
/// Move costs are in cells: a straight move costs 1, a diagonal sqrt(2). With a
/// cost-multiplier grid a move costs its step length times the multiplier of
/// the cell it enters. The heuristic is octile (Manhattan when 4-connected),
/// admissible and consistent because every multiplier is >= 1, so every result
/// is an optimal path.
///
/// Speed (all modes stay exactly optimal):
///  - Ties on f are broken toward larger g (smaller h), then toward the smaller
///    cell index, so the same input always gives the same path and the large
///    plateaus of equal f in open space are not expanded cell by cell.
///  - Uniform-cost searches keep g as exact integer counts of straight and
///    diagonal moves, so equal-cost paths compare exactly equal.
///  - Uniform-cost 8-connected searches without corner cutting use Jump Point
///    Search (Harabor & Grastien 2011, in the no-corner-cutting form); the path
///    still comes back cell by cell.
///  - The workspace marks nodes with generation stamps: a repeated query on a
///    grid of the same size allocates nothing and clears nothing.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "atstar/types.hpp"

namespace atstar {

/// Options of a search. Defaults follow ALGORITHM.md section 3.
struct AStarOptions {
  /// 8-connected when true, 4-connected when false.
  bool diagonal = true;
  /// When false (default), a diagonal move needs both side-adjacent cells walkable.
  bool corner_cutting = false;
  /// Use Jump Point Search where it applies (8-connected, no corner cutting,
  /// no cost grid). Same optimal cost; off gives plain A* for comparison.
  bool jump_points = true;
};

/// Outcome of a search: a failed search is a status, not an exception.
enum class SearchStatus : int {
  kFound = 0,        ///< a path was found
  kUnreachable = 1,  ///< the goal is not reachable from the start
};

/// Summary of one search (the path itself is in AStar::path()).
struct SearchStats {
  SearchStatus status = SearchStatus::kUnreachable;
  /// Path cost in cells (weighted by the cost grid if one was given); 0 when unreachable.
  double cost = 0.0;
  /// Nodes taken off the open list and expanded (jump points under JPS).
  std::int64_t expansions = 0;
};

/// A self-contained result, for one-off calls.
struct AStarResult {
  SearchStatus status = SearchStatus::kUnreachable;
  std::vector<Cell> path;  ///< start..goal inclusive; empty when unreachable
  double cost = 0.0;
  std::int64_t expansions = 0;
};

/// A* search workspace. Reuse one object for repeated queries: after the first
/// query on a grid size it allocates nothing (the path buffer keeps its
/// capacity) and does no O(rows x cols) clearing.
///
/// Not safe for concurrent use from two threads; use one object per thread.
class AStar {
 public:
  AStar() = default;

  /// Search from `start` to `goal` over `free` (nonzero = walkable).
  /// \throws std::invalid_argument if the grid is empty or too large, or if
  ///         start or goal is an obstacle cell.
  /// \throws std::out_of_range if start or goal lies outside the grid.
  SearchStats search(FreeRef free, Cell start, Cell goal, const AStarOptions& options = {});

  /// As above, with per-cell cost multipliers (same shape as `free`, finite, >= 1).
  /// \throws std::invalid_argument additionally for a cost grid of the wrong
  ///         shape or with a NaN, infinite or < 1 value (the message names the cell).
  SearchStats search(FreeRef free, CostRef cost, Cell start, Cell goal, const AStarOptions& options = {});

  /// The path of the last successful search, start..goal inclusive (empty if unreachable).
  const std::vector<Cell>& path() const { return path_; }
  /// Statistics of the last search.
  const SearchStats& last() const { return last_; }
  /// Searches run by this workspace.
  std::int64_t queries() const { return queries_; }
  /// Expansions summed over all searches of this workspace.
  std::int64_t total_expansions() const { return total_expansions_; }

 private:
  struct Node {
    std::uint32_t stamp;   // 2*gen: seen (open), 2*gen+1: closed; anything else: untouched
    std::int32_t parent;   // node index of the predecessor (jump point under JPS)
    std::uint64_t g;       // exact packed counts (uniform cost) or the bits of a double (weighted)
  };
  struct Entry {
    double f;
    double h;
    std::int32_t node;
  };

  void prepare(Eigen::Index rows, Eigen::Index cols);
  void push(double f, double h, std::int32_t node);
  Entry pop();
  void build_path(std::int32_t goal, bool jump_segments);
  SearchStats finish(SearchStats stats);

  struct View;
  SearchStats run_uniform(const View& grid, std::int32_t start, std::int32_t goal, bool diagonal, bool corner_cutting);
  SearchStats run_jps(const View& grid, std::int32_t start, std::int32_t goal);
  SearchStats run_weighted(const View& grid, const CostRef& cost, std::int32_t start, std::int32_t goal, bool diagonal,
                           bool corner_cutting);
  std::int32_t jump_straight(const View& grid, std::int32_t r, std::int32_t c, int dr, int dc, std::int32_t goal) const;
  std::int32_t jump_diagonal(const View& grid, std::int32_t r, std::int32_t c, int dr, int dc, std::int32_t goal) const;

  std::vector<Node> nodes_;
  std::vector<Entry> heap_;
  std::vector<Cell> path_;
  std::int32_t cols_ = 0;
  std::uint32_t gen_ = 0;
  SearchStats last_;
  std::int64_t queries_ = 0;
  std::int64_t total_expansions_ = 0;
};

/// One-off search with a temporary workspace (see AStar::search).
AStarResult astar(FreeRef free, Cell start, Cell goal, const AStarOptions& options = {});
/// One-off search with cost multipliers (see AStar::search).
AStarResult astar(FreeRef free, CostRef cost, Cell start, Cell goal, const AStarOptions& options = {});

/// Octile length of a cell path in cells: each step costs 1 (straight) or
/// sqrt(2) (diagonal). An empty or one-cell path has length 0.
/// \throws std::invalid_argument if two consecutive cells are not 8-adjacent.
double path_length(const Cell* cells, std::size_t count);
/// \overload
inline double path_length(const std::vector<Cell>& path) { return path_length(path.data(), path.size()); }

}  // namespace atstar
