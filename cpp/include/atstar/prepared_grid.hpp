#pragma once
/// \file prepared_grid.hpp
/// A static map copied once and indexed for many exact searches.
///
/// On a map that does not change between queries, three things can be
/// computed once and then serve every query (all of them keep the result
/// exactly optimal; the rules are those of the default search: 8-connected,
/// octile costs, no corner cutting):
///
///  - A jump table (JPS+: Harabor & Grastien 2014). For each cell and each of
///    the 8 directions, how far a jump point search jump from that cell goes:
///    to the next jump point, or how many cells are walkable before it ends.
///    A search then finds each successor with one table read instead of a
///    scan. The goal is not part of the table: the search checks it against
///    the ranges the table gives, so one table serves every query.
///  - Connected components, so that a query between two components is
///    answered "unreachable" at once instead of by exhausting a component.
///  - Landmark distances (differential heuristics, the "ALT" family: Goldberg
///    & Harrelson 2005; Sturtevant et al. 2009). The exact shortest distances
///    from a few landmark cells, placed farthest-first in the largest
///    component. By the triangle inequality |d(L, n) - d(L, goal)| is a lower
///    bound on d(n, goal); the search takes the largest of it (for the two
///    landmarks that bound the query best) and the octile distance. This
///    heuristic is consistent, so A* stays optimal, and it is far tighter than
///    the octile distance around obstacles: mazes and cluttered maps need many
///    times fewer expansions.
///
/// Distances are exact packed move counts (straight, diagonal), as in the
/// search itself. Memory: 21 + 8 x landmarks bytes per cell (16 table, 4
/// component, 1 grid copy); 85 bytes per cell with the default 8 landmarks.
/// Building costs one Dijkstra search over the largest component per
/// landmark, plus one.
///
/// A PreparedGrid is immutable once built: any number of AStar workspaces,
/// in any threads, may search it at the same time.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "atstar/types.hpp"

namespace atstar {

class PreparedGrid {
 public:
  /// Copy `free` (nonzero = walkable) and build the index with up to
  /// `landmarks` landmarks (0: none; fewer when the largest component has
  /// fewer cells). `jump_cap` (tests only) lowers the largest distance a table
  /// entry holds, to exercise the continuation of long jumps on small grids.
  /// \throws std::invalid_argument if the grid is empty or has more than
  ///         2^31 - 1 cells, if landmarks is not in [0, 64], or jump_cap not in [2, 32767].
  explicit PreparedGrid(FreeRef free, int landmarks = 8, int jump_cap = 32767);

  std::int32_t rows() const { return rows_; }
  std::int32_t cols() const { return cols_; }
  /// The copy of the walkable flags (0 or 1).
  FreeRef free() const { return FreeRef(free_); }
  /// Bytes held by the index (grid copy, table, components, landmark distances).
  std::size_t memory_bytes() const;

  /// Jump table entry of `cell` (row * cols + col) in direction `k` (the
  /// direction order of detail/moves.hpp: N, E, S, W, NE, SE, SW, NW). A value
  /// v in [1, jump_cap) is the distance of the next jump point; v <= 0 means
  /// -v cells are walkable (and no jump point) before the jump ends; jump_cap
  /// means the next jump_cap / 2 cells are walkable and hold no jump point:
  /// read on from the cell that far away (jump_length does).
  std::int16_t jump(std::int32_t cell, int k) const { return table_[static_cast<std::size_t>(cell)].d[k]; }
  /// The whole jump from `cell` in direction `k`, continuations followed: the
  /// distance of the jump point (> 0), or minus the number of walkable cells
  /// before the jump ends (<= 0).
  std::int32_t jump_length(std::int32_t cell, int k) const;
  /// Address of a cell's table entries (for prefetching).
  const void* entry(std::int32_t cell) const { return &table_[static_cast<std::size_t>(cell)]; }

  /// Component label of a walkable cell (cells reach each other exactly when
  /// their labels are equal); -1 for obstacles.
  std::int32_t component(std::int32_t cell) const { return component_[static_cast<std::size_t>(cell)]; }
  /// Number of components.
  std::int32_t components() const { return components_; }

  /// Landmarks placed (<= the number asked for).
  int landmark_count() const { return landmark_count_; }
  /// Cell of landmark k.
  Cell landmark(int k) const { return landmarks_[static_cast<std::size_t>(k)]; }
  /// Exact distance from landmark k to `cell` as packed move counts
  /// (straight << 32 | diagonal), or kFar when the cell is not in the landmarks' component.
  std::uint64_t landmark_distance(std::int32_t cell, int k) const {
    return distance_[static_cast<std::size_t>(cell) * static_cast<std::size_t>(landmark_count_) +
                     static_cast<std::size_t>(k)];
  }
  /// The (up to) two landmarks that bound a query best, by the largest
  /// |d(L, start) - d(L, goal)| (ties: the smaller index), into `out`; returns
  /// how many (0 when the goal is outside the landmarks' component).
  int best_landmarks(std::int32_t start, std::int32_t goal, int out[2]) const;
  /// Pointer to the landmark distances of a cell (landmark_count() values).
  const std::uint64_t* landmark_distances(std::int32_t cell) const {
    return distance_.data() + static_cast<std::size_t>(cell) * static_cast<std::size_t>(landmark_count_);
  }
  static constexpr std::uint64_t kFar = ~std::uint64_t{0};

 private:
  struct Entry {
    std::int16_t d[8];
  };
  void build_table();
  void build_components();
  void build_landmarks(int count);

  GridU8 free_;
  std::vector<Entry> table_;
  std::vector<std::int32_t> component_;
  std::vector<std::uint64_t> distance_;  // cell-major: landmark_count_ values per cell
  std::vector<Cell> landmarks_;
  std::int32_t rows_ = 0;
  std::int32_t cols_ = 0;
  std::int32_t components_ = 0;
  int landmark_count_ = 0;
  std::int16_t cap_ = 32767;
  std::int32_t step_ = 16384;
};

}  // namespace atstar
