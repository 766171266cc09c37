#include "atstar/astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace atstar {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

// Uniform-cost g values are packed counts: straight moves in the high 32 bits,
// diagonal moves in the low 32 bits. Adding packed values adds the counts.
constexpr std::uint64_t kStraight = std::uint64_t{1} << 32;
constexpr std::uint64_t kDiagonal = 1;

inline std::int64_t straight_count(std::uint64_t g) { return static_cast<std::int64_t>(g >> 32); }
inline std::int64_t diagonal_count(std::uint64_t g) { return static_cast<std::int64_t>(g & 0xffffffffu); }
inline double packed_value(std::uint64_t g) {
  return static_cast<double>(straight_count(g)) + static_cast<double>(diagonal_count(g)) * kSqrt2;
}

// Exact comparison s1 + d1*sqrt2 < s2 + d2*sqrt2 on packed counts.
inline bool packed_less(std::uint64_t g1, std::uint64_t g2) {
  const std::int64_t a = straight_count(g1) - straight_count(g2);
  const std::int64_t b = diagonal_count(g2) - diagonal_count(g1);  // want a < b*sqrt2
  __extension__ typedef unsigned __int128 U128;
  const U128 a2 = static_cast<U128>(a < 0 ? -a : a) * static_cast<U128>(a < 0 ? -a : a);
  const U128 b2 = 2 * static_cast<U128>(b < 0 ? -b : b) * static_cast<U128>(b < 0 ? -b : b);
  if (b >= 0) return a < 0 || a2 < b2;
  return a < 0 && a2 > b2;
}

// Octile distance between two cells as packed counts.
inline std::uint64_t octile_packed(std::int32_t r0, std::int32_t c0, std::int32_t r1, std::int32_t c1) {
  const std::uint32_t dr = static_cast<std::uint32_t>(std::abs(r1 - r0));
  const std::uint32_t dc = static_cast<std::uint32_t>(std::abs(c1 - c0));
  const std::uint32_t lo = dr < dc ? dr : dc;
  const std::uint32_t hi = dr < dc ? dc : dr;
  return (static_cast<std::uint64_t>(hi - lo) << 32) | lo;
}

inline std::uint64_t manhattan_packed(std::int32_t r0, std::int32_t c0, std::int32_t r1, std::int32_t c1) {
  return static_cast<std::uint64_t>(std::abs(r1 - r0) + std::abs(c1 - c0)) << 32;
}

inline std::uint64_t double_bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
inline double bits_double(std::uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

inline int sign(std::int32_t v) { return (v > 0) - (v < 0); }

// Neighbour order: 4 straight moves first, then the diagonals. Fixed, so ties
// between equal entries resolve the same way on every run.
constexpr int kDr[8] = {-1, 0, 1, 0, -1, 1, 1, -1};
constexpr int kDc[8] = {0, 1, 0, -1, 1, 1, -1, -1};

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

void check_cost(const FreeRef& free, const CostRef& cost) {
  if (cost.rows() != free.rows() || cost.cols() != free.cols()) {
    throw std::invalid_argument("cost: shape " + std::to_string(cost.rows()) + "x" + std::to_string(cost.cols()) +
                                " differs from the shape of free, " + std::to_string(free.rows()) + "x" +
                                std::to_string(free.cols()));
  }
  for (Eigen::Index r = 0; r < cost.rows(); ++r) {
    const double* row = cost.data() + r * cost.outerStride();
    for (Eigen::Index c = 0; c < cost.cols(); ++c) {
      const double v = row[c];
      if (!(v >= 1.0) || !std::isfinite(v)) {  // also catches NaN
        throw std::invalid_argument("cost: value " + std::to_string(v) + " at cell (" + std::to_string(r) + ", " +
                                    std::to_string(c) + ") is not a finite multiplier >= 1");
      }
    }
  }
}

}  // namespace

// Unchecked read access to the walkable grid; out-of-grid cells are obstacles.
struct AStar::View {
  const std::uint8_t* data;
  Eigen::Index stride;
  std::int32_t rows;
  std::int32_t cols;

  bool free(std::int32_t r, std::int32_t c) const {
    return static_cast<std::uint32_t>(r) < static_cast<std::uint32_t>(rows) &&
           static_cast<std::uint32_t>(c) < static_cast<std::uint32_t>(cols) && data[r * stride + c] != 0;
  }
};

void AStar::prepare(Eigen::Index rows, Eigen::Index cols) {
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (nodes_.size() != n) {
    nodes_.assign(n, Node{0, -1, 0});
    gen_ = 0;
  }
  cols_ = static_cast<std::int32_t>(cols);
  ++gen_;
  if (gen_ >= 0x7fffffffu) {  // stamps would wrap: clear once every 2^31 queries
    for (Node& node : nodes_) node.stamp = 0;
    gen_ = 1;
  }
  heap_.clear();
  path_.clear();
}

// Min-heap order: smaller f first; on equal f the smaller h (larger g); then
// the smaller node index. `worse(a, b)` is true when a comes after b.
namespace {
struct Worse {
  template <class E>
  bool operator()(const E& a, const E& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.h != b.h) return a.h > b.h;
    return a.node > b.node;
  }
};
}  // namespace

void AStar::push(double f, double h, std::int32_t node) {
  heap_.push_back(Entry{f, h, node});
  std::push_heap(heap_.begin(), heap_.end(), Worse{});
}

AStar::Entry AStar::pop() {
  std::pop_heap(heap_.begin(), heap_.end(), Worse{});
  Entry e = heap_.back();
  heap_.pop_back();
  return e;
}

void AStar::build_path(std::int32_t goal, bool jump_segments) {
  path_.clear();
  std::int32_t n = goal;
  while (n >= 0) {
    const std::int32_t p = nodes_[static_cast<std::size_t>(n)].parent;
    const std::int32_t r = n / cols_, c = n % cols_;
    path_.push_back(Cell{r, c});
    if (jump_segments && p >= 0) {
      // Jump points are joined by straight or diagonal runs: emit the cells between.
      const std::int32_t pr = p / cols_, pc = p % cols_;
      const int dr = sign(pr - r), dc = sign(pc - c);
      std::int32_t rr = r + dr, cc = c + dc;
      while (rr != pr || cc != pc) {
        path_.push_back(Cell{rr, cc});
        rr += dr;
        cc += dc;
      }
    }
    n = p;
  }
  std::reverse(path_.begin(), path_.end());
}

SearchStats AStar::finish(SearchStats stats) {
  ++queries_;
  total_expansions_ += stats.expansions;
  last_ = stats;
  return stats;
}

SearchStats AStar::search(FreeRef free, Cell start, Cell goal, const AStarOptions& options) {
  check_grid_shape(free.rows(), free.cols(), "free");
  check_endpoint(start, free, "start");
  check_endpoint(goal, free, "goal");
  prepare(free.rows(), free.cols());
  const View view{free.data(), free.outerStride(), static_cast<std::int32_t>(free.rows()),
                  static_cast<std::int32_t>(free.cols())};
  const std::int32_t s = start.row * cols_ + start.col;
  const std::int32_t t = goal.row * cols_ + goal.col;
  if (options.diagonal && !options.corner_cutting && options.jump_points) return finish(run_jps(view, s, t));
  return finish(run_uniform(view, s, t, options.diagonal, options.corner_cutting));
}

SearchStats AStar::search(FreeRef free, CostRef cost, Cell start, Cell goal, const AStarOptions& options) {
  check_grid_shape(free.rows(), free.cols(), "free");
  check_endpoint(start, free, "start");
  check_endpoint(goal, free, "goal");
  check_cost(free, cost);
  prepare(free.rows(), free.cols());
  const View view{free.data(), free.outerStride(), static_cast<std::int32_t>(free.rows()),
                  static_cast<std::int32_t>(free.cols())};
  const std::int32_t s = start.row * cols_ + start.col;
  const std::int32_t t = goal.row * cols_ + goal.col;
  return finish(run_weighted(view, cost, s, t, options.diagonal, options.corner_cutting));
}

SearchStats AStar::run_uniform(const View& grid, std::int32_t start, std::int32_t goal, bool diagonal,
                               bool corner_cutting) {
  const std::uint32_t open = 2 * gen_, closed = 2 * gen_ + 1;
  const std::int32_t gr = goal / cols_, gc = goal % cols_;
  const int directions = diagonal ? 8 : 4;
  auto heuristic = [&](std::int32_t r, std::int32_t c) {
    return diagonal ? octile_packed(r, c, gr, gc) : manhattan_packed(r, c, gr, gc);
  };

  SearchStats stats;
  nodes_[static_cast<std::size_t>(start)] = Node{open, -1, 0};
  {
    const double h = packed_value(heuristic(start / cols_, start % cols_));
    push(h, h, start);
  }
  while (!heap_.empty()) {
    const Entry e = pop();
    Node& node = nodes_[static_cast<std::size_t>(e.node)];
    if (node.stamp == closed) continue;  // a stale duplicate entry
    node.stamp = closed;
    ++stats.expansions;
    if (e.node == goal) {
      stats.status = SearchStatus::kFound;
      stats.cost = packed_value(node.g);
      build_path(goal, false);
      return stats;
    }
    const std::int32_t r = e.node / cols_, c = e.node % cols_;
    const std::uint64_t g = node.g;
    for (int k = 0; k < directions; ++k) {
      const std::int32_t nr = r + kDr[k], nc = c + kDc[k];
      if (!grid.free(nr, nc)) continue;
      const bool diag = k >= 4;
      if (diag && !corner_cutting && (!grid.free(r + kDr[k], c) || !grid.free(r, c + kDc[k]))) continue;
      const std::int32_t m = nr * cols_ + nc;
      Node& next = nodes_[static_cast<std::size_t>(m)];
      const std::uint64_t gm = g + (diag ? kDiagonal : kStraight);
      if (next.stamp == closed) continue;
      if (next.stamp == open && !packed_less(gm, next.g)) continue;
      next = Node{open, e.node, gm};
      const std::uint64_t hm = heuristic(nr, nc);
      push(packed_value(gm + hm), packed_value(hm), m);
    }
  }
  return stats;
}

// Straight jump from (r, c), the first cell after the parent, moving (dr, dc)
// with exactly one of them nonzero. Returns the jump point's index, or -1.
// No corner cutting: a cell is a jump point when a side cell is walkable while
// the side cell behind it (beside the parent) is blocked, because that side
// cell cannot then be reached diagonally from the parent.
std::int32_t AStar::jump_straight(const View& grid, std::int32_t r, std::int32_t c, int dr, int dc,
                                  std::int32_t goal) const {
  if (dc != 0) {
    for (;; c += dc) {
      if (!grid.free(r, c)) return -1;
      const std::int32_t n = r * cols_ + c;
      if (n == goal) return n;
      if ((grid.free(r - 1, c) && !grid.free(r - 1, c - dc)) || (grid.free(r + 1, c) && !grid.free(r + 1, c - dc)))
        return n;
    }
  }
  for (;; r += dr) {
    if (!grid.free(r, c)) return -1;
    const std::int32_t n = r * cols_ + c;
    if (n == goal) return n;
    if ((grid.free(r, c - 1) && !grid.free(r - dr, c - 1)) || (grid.free(r, c + 1) && !grid.free(r - dr, c + 1)))
      return n;
  }
}

// Diagonal jump to (r, c) = parent + (dr, dc). Each diagonal step needs both
// side cells walkable. A cell is a jump point when a straight jump from it, in
// either component direction, finds one.
std::int32_t AStar::jump_diagonal(const View& grid, std::int32_t r, std::int32_t c, int dr, int dc,
                                  std::int32_t goal) const {
  for (;; r += dr, c += dc) {
    if (!grid.free(r, c) || !grid.free(r - dr, c) || !grid.free(r, c - dc)) return -1;
    const std::int32_t n = r * cols_ + c;
    if (n == goal) return n;
    if (jump_straight(grid, r, c + dc, 0, dc, goal) >= 0 || jump_straight(grid, r + dr, c, dr, 0, goal) >= 0) return n;
  }
}

SearchStats AStar::run_jps(const View& grid, std::int32_t start, std::int32_t goal) {
  const std::uint32_t open = 2 * gen_, closed = 2 * gen_ + 1;
  const std::int32_t gr = goal / cols_, gc = goal % cols_;

  SearchStats stats;
  nodes_[static_cast<std::size_t>(start)] = Node{open, -1, 0};
  {
    const double h = packed_value(octile_packed(start / cols_, start % cols_, gr, gc));
    push(h, h, start);
  }
  int dirs_r[8], dirs_c[8];
  while (!heap_.empty()) {
    const Entry e = pop();
    Node& node = nodes_[static_cast<std::size_t>(e.node)];
    if (node.stamp == closed) continue;
    node.stamp = closed;
    ++stats.expansions;
    if (e.node == goal) {
      stats.status = SearchStatus::kFound;
      stats.cost = packed_value(node.g);
      build_path(goal, true);
      return stats;
    }
    const std::int32_t r = e.node / cols_, c = e.node % cols_;
    const std::uint64_t g = node.g;

    // Pruned successor directions (superset of the forced ones, which is safe).
    int count = 0;
    if (node.parent < 0) {
      for (int k = 0; k < 8; ++k) {
        dirs_r[count] = kDr[k];
        dirs_c[count++] = kDc[k];
      }
    } else {
      const std::int32_t pr = node.parent / cols_, pc = node.parent % cols_;
      const int dr = sign(r - pr), dc = sign(c - pc);
      if (dr != 0 && dc != 0) {
        dirs_r[0] = 0, dirs_c[0] = dc;
        dirs_r[1] = dr, dirs_c[1] = 0;
        dirs_r[2] = dr, dirs_c[2] = dc;
        count = 3;
      } else if (dc != 0) {
        dirs_r[0] = 0, dirs_c[0] = dc;
        dirs_r[1] = -1, dirs_c[1] = 0;
        dirs_r[2] = 1, dirs_c[2] = 0;
        dirs_r[3] = -1, dirs_c[3] = dc;
        dirs_r[4] = 1, dirs_c[4] = dc;
        count = 5;
      } else {
        dirs_r[0] = dr, dirs_c[0] = 0;
        dirs_r[1] = 0, dirs_c[1] = -1;
        dirs_r[2] = 0, dirs_c[2] = 1;
        dirs_r[3] = dr, dirs_c[3] = -1;
        dirs_r[4] = dr, dirs_c[4] = 1;
        count = 5;
      }
    }
    for (int k = 0; k < count; ++k) {
      const int dr = dirs_r[k], dc = dirs_c[k];
      const bool diag = dr != 0 && dc != 0;
      const std::int32_t j = diag ? jump_diagonal(grid, r + dr, c + dc, dr, dc, goal)
                                  : jump_straight(grid, r + dr, c + dc, dr, dc, goal);
      if (j < 0) continue;
      Node& next = nodes_[static_cast<std::size_t>(j)];
      if (next.stamp == closed) continue;
      const std::int32_t jr = j / cols_, jc = j % cols_;
      const std::uint32_t steps = static_cast<std::uint32_t>(std::max(std::abs(jr - r), std::abs(jc - c)));
      const std::uint64_t gj = g + (diag ? steps * kDiagonal : steps * kStraight);
      if (next.stamp == open && !packed_less(gj, next.g)) continue;
      next = Node{open, e.node, gj};
      const std::uint64_t hj = octile_packed(jr, jc, gr, gc);
      push(packed_value(gj + hj), packed_value(hj), j);
    }
  }
  return stats;
}

SearchStats AStar::run_weighted(const View& grid, const CostRef& cost, std::int32_t start, std::int32_t goal,
                                bool diagonal, bool corner_cutting) {
  const std::uint32_t open = 2 * gen_, closed = 2 * gen_ + 1;
  const std::int32_t gr = goal / cols_, gc = goal % cols_;
  const int directions = diagonal ? 8 : 4;
  const double* cost_data = cost.data();
  const Eigen::Index cost_stride = cost.outerStride();
  auto heuristic = [&](std::int32_t r, std::int32_t c) {
    return packed_value(diagonal ? octile_packed(r, c, gr, gc) : manhattan_packed(r, c, gr, gc));
  };

  SearchStats stats;
  nodes_[static_cast<std::size_t>(start)] = Node{open, -1, double_bits(0.0)};
  {
    const double h = heuristic(start / cols_, start % cols_);
    push(h, h, start);
  }
  while (!heap_.empty()) {
    const Entry e = pop();
    Node& node = nodes_[static_cast<std::size_t>(e.node)];
    if (node.stamp == closed) continue;
    node.stamp = closed;
    ++stats.expansions;
    const double g = bits_double(node.g);
    if (e.node == goal) {
      stats.status = SearchStatus::kFound;
      stats.cost = g;
      build_path(goal, false);
      return stats;
    }
    const std::int32_t r = e.node / cols_, c = e.node % cols_;
    for (int k = 0; k < directions; ++k) {
      const std::int32_t nr = r + kDr[k], nc = c + kDc[k];
      if (!grid.free(nr, nc)) continue;
      const bool diag = k >= 4;
      if (diag && !corner_cutting && (!grid.free(r + kDr[k], c) || !grid.free(r, c + kDc[k]))) continue;
      const std::int32_t m = nr * cols_ + nc;
      Node& next = nodes_[static_cast<std::size_t>(m)];
      if (next.stamp == closed) continue;
      const double gm = g + (diag ? kSqrt2 : 1.0) * cost_data[nr * cost_stride + nc];
      if (next.stamp == open && !(gm < bits_double(next.g))) continue;
      next = Node{open, e.node, double_bits(gm)};
      const double hm = heuristic(nr, nc);
      push(gm + hm, hm, m);
    }
  }
  return stats;
}

AStarResult astar(FreeRef free, Cell start, Cell goal, const AStarOptions& options) {
  AStar search;
  const SearchStats stats = search.search(free, start, goal, options);
  return AStarResult{stats.status, search.path(), stats.cost, stats.expansions};
}

AStarResult astar(FreeRef free, CostRef cost, Cell start, Cell goal, const AStarOptions& options) {
  AStar search;
  const SearchStats stats = search.search(free, cost, start, goal, options);
  return AStarResult{stats.status, search.path(), stats.cost, stats.expansions};
}

double path_length(const Cell* cells, std::size_t count) {
  std::int64_t straight = 0, diagonal = 0;
  for (std::size_t i = 1; i < count; ++i) {
    const int dr = std::abs(cells[i].row - cells[i - 1].row);
    const int dc = std::abs(cells[i].col - cells[i - 1].col);
    if (dr > 1 || dc > 1 || (dr == 0 && dc == 0)) {
      throw std::invalid_argument("path: cells " + to_string(cells[i - 1]) + " and " + to_string(cells[i]) +
                                  " at positions " + std::to_string(i - 1) + " and " + std::to_string(i) +
                                  " are not 8-adjacent");
    }
    if (dr + dc == 2) {
      ++diagonal;
    } else {
      ++straight;
    }
  }
  return static_cast<double>(straight) + static_cast<double>(diagonal) * kSqrt2;
}

}  // namespace atstar
