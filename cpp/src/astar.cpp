#include "atstar/astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <climits>
#include <cstring>
#include <stdexcept>
#include <string>

#include "atstar/detail/moves.hpp"

#if defined(__GNUC__)
#define ATSTAR_INLINE __attribute__((always_inline))
#else
#define ATSTAR_INLINE
#endif

namespace atstar {

namespace {

using detail::diagonal_count;
using detail::kDc;
using detail::kDiagonal;
using detail::direction_index;
using detail::kDr;
using detail::kSqrt2;
using detail::kStraight;
using detail::packed_less;
using detail::packed_value;
using detail::straight_count;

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

// Bucket width of the Jump Point Searches' open list: 2^25 / kFixedStraight,
// about 1/39 of a straight move (1024 buckets span 26 cells of f).
constexpr int kFixedBucketShift = 25;

// Octile distance for |row difference| a and |column difference| b, fixed point.
inline std::uint64_t octile_fixed(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
  return (hi - lo) * detail::kFixedStraight + lo * detail::kFixedDiagonal;
}
// A packed distance (counts of straight and diagonal moves) in fixed point.
inline std::uint64_t packed_fixed(std::uint64_t packed) {
  return static_cast<std::uint64_t>(straight_count(packed)) * detail::kFixedStraight +
         static_cast<std::uint64_t>(diagonal_count(packed)) * detail::kFixedDiagonal;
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

void AStar::prepare(const View& grid, Cell goal) {
  const std::size_t n = static_cast<std::size_t>(grid.rows) * static_cast<std::size_t>(grid.cols);
  if (nodes_.size() != n || rows_ != grid.rows) {
    nodes_.reset(n);
    nodes4_.clear();  // reallocated by the next 4-connected search
    rows_ = grid.rows;
    cols_ = grid.cols;
    cols_reciprocal_ = cols_ > 1 ? ~std::uint64_t{0} / static_cast<std::uint64_t>(cols_) + 1 : 0;
    jump_.reset(grid.rows, grid.cols);
    gen_ = 0;
  }
  ++gen_;
  if (gen_ >= (1u << 28)) {  // stamps would wrap: clear once every 2^28 queries
    for (Node& node : nodes_) node.tag = 0;
    for (Node4& node : nodes4_) node.tag = 0;
    jump_.clear_stamps();
    gen_ = 1;
  }
  jump_.begin(grid.data, grid.stride, gen_, goal.row, goal.col);
  open_.clear();
  bucket_now_.clear();
  bucket_next_.clear();
  path_.clear();
}

void AStar::build_path4(std::int32_t goal) {
  path_.clear();
  std::int32_t n = goal;
  for (;;) {
    path_.push_back(Cell{n / cols_, n % cols_});
    if (nodes4_[static_cast<std::size_t>(n)].g == 0) break;  // the start
    const int move = static_cast<int>(nodes4_[static_cast<std::size_t>(n)].tag & 3u);
    n -= kDr[move] * cols_ + kDc[move];
  }
  std::reverse(path_.begin(), path_.end());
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

bool AStar::halt(SearchStats& stats) const {
  if (stats.expansions >= limit_) {
    stats.status = SearchStatus::kLimit;
    return true;
  }
  if ((stats.expansions & 4095) == 0 && interrupt_ && interrupt_()) {
    stats.status = SearchStatus::kInterrupted;
    return true;
  }
  return false;
}

SearchStats AStar::finish(SearchStats stats) {
  ++queries_;
  total_expansions_ += stats.expansions;
  last_ = stats;
  return stats;
}

AStar::View AStar::begin_query(FreeRef free, Cell start, Cell goal, const AStarOptions& options) {
  check_grid_shape(free.rows(), free.cols(), "free");
  check_endpoint(start, free, "start");
  check_endpoint(goal, free, "goal");
  const View view{free.data(), free.outerStride(), static_cast<std::int32_t>(free.rows()),
                  static_cast<std::int32_t>(free.cols())};
  prepare(view, goal);
  limit_ = options.max_expansions > 0 ? options.max_expansions : INT64_MAX;
  return view;
}

SearchStats AStar::search(FreeRef free, Cell start, Cell goal, const AStarOptions& options) {
  const View view = begin_query(free, start, goal, options);
  const std::int32_t s = start.row * cols_ + start.col;
  const std::int32_t t = goal.row * cols_ + goal.col;
  if (!options.diagonal) return finish(run_four(view, s, t));
  if (!options.corner_cutting && options.jump_points) return finish(run_jps_online(view, s, t));
  return finish(run_uniform(view, s, t, options.corner_cutting));
}

SearchStats AStar::search(const PreparedGrid& grid, Cell start, Cell goal, const AStarOptions& options) {
  if (!options.diagonal || options.corner_cutting || !options.jump_points) return search(grid.free(), start, goal, options);
  const View view = begin_query(grid.free(), start, goal, options);
  return finish(run_jps_table(view, grid, start.row * cols_ + start.col, goal.row * cols_ + goal.col));
}

SearchStats AStar::search(FreeRef free, CostRef cost, Cell start, Cell goal, const AStarOptions& options) {
  const View view = begin_query(free, start, goal, options);
  check_cost(free, cost);
  const std::int32_t s = start.row * cols_ + start.col;
  const std::int32_t t = goal.row * cols_ + goal.col;
  return finish(run_weighted(view, cost, s, t, options.diagonal, options.corner_cutting));
}

// 8-connected, uniform cost, plain A* (also the corner-cutting mode).
SearchStats AStar::run_uniform(const View& grid, std::int32_t start, std::int32_t goal, bool corner_cutting) {
  const std::uint32_t open = (2 * gen_) << 3, closed = (2 * gen_ + 1) << 3;
  const std::int32_t gr = goal / cols_, gc = goal % cols_;

  SearchStats stats;
  nodes_[static_cast<std::size_t>(start)] = Node{open, -1, 0};
  {
    const double h = packed_value(octile_packed(start / cols_, start % cols_, gr, gc));
    open_.push(detail::make_entry(detail::f_key(h), static_cast<float>(h), start));
  }
  while (!open_.empty()) {
    const detail::QueueEntry e = open_.pop();
    Node& node = nodes_[static_cast<std::size_t>(e.node())];
    if ((node.tag & ~7u) == closed) continue;  // a stale duplicate entry
    node.tag = closed | (node.tag & 7u);
    ++stats.expansions;
    if (e.node() == goal) {
      stats.status = SearchStatus::kFound;
      stats.cost = packed_value(node.g);
      build_path(goal, false);
      return stats;
    }
    if (halt(stats)) return stats;
    const std::int32_t r = e.node() / cols_, c = e.node() % cols_;
    const std::uint64_t g = node.g;
    for (int k = 0; k < 8; ++k) {
      const std::int32_t nr = r + kDr[k], nc = c + kDc[k];
      if (!grid.free(nr, nc)) continue;
      const bool diag = k >= 4;
      if (diag && !corner_cutting && (!grid.free(r + kDr[k], c) || !grid.free(r, c + kDc[k]))) continue;
      const std::int32_t m = nr * cols_ + nc;
      Node& next = nodes_[static_cast<std::size_t>(m)];
      if ((next.tag & ~7u) == closed) continue;
      const std::uint64_t gm = g + (diag ? kDiagonal : kStraight);
      if ((next.tag & ~7u) == open && !packed_less(gm, next.g)) continue;
      next = Node{open, e.node(), gm};
      const std::uint64_t hm = octile_packed(nr, nc, gr, gc);
      open_.push(detail::make_entry(detail::f_key(packed_value(gm + hm)), static_cast<float>(packed_value(hm)), m));
    }
  }
  return stats;
}

// 4-connected, uniform cost: f = g + Manhattan grows by exactly 0 or 2 per
// move, so two buckets (f and f + 2) hold the whole open list. A bucket is
// sorted when it becomes current (smallest h, i.e. largest g, last); a move
// that keeps f has a smaller h than anything left in the bucket, so pushing
// it on the back keeps the order.
SearchStats AStar::run_four(const View& grid, std::int32_t start, std::int32_t goal) {
  if (nodes4_.size() != nodes_.size()) nodes4_.reset(nodes_.size());
  const std::uint32_t open = (2 * gen_) << 2, closed = (2 * gen_ + 1) << 2;
  const std::int32_t gr = goal / cols_, gc = goal % cols_;
  auto key = [](std::uint64_t h, std::int32_t node) { return (h << 32) | static_cast<std::uint32_t>(node); };

  SearchStats stats;
  nodes4_[static_cast<std::size_t>(start)] = Node4{open, 0};
  const std::int64_t h0 = std::abs(start / cols_ - gr) + std::abs(start % cols_ - gc);
  std::int64_t f = h0;
  bucket_now_.push_back(key(static_cast<std::uint64_t>(h0), start));
  for (;;) {
    if (bucket_now_.empty()) {
      if (bucket_next_.empty()) break;
      std::swap(bucket_now_, bucket_next_);
      std::sort(bucket_now_.begin(), bucket_now_.end(), std::greater<std::uint64_t>());
      f += 2;
    }
    const std::uint64_t top = bucket_now_.back();
    bucket_now_.pop_back();
    const std::int32_t n = static_cast<std::int32_t>(top & 0xffffffffu);
    Node4& node = nodes4_[static_cast<std::size_t>(n)];
    if ((node.tag & ~3u) == closed) continue;
    node.tag = closed | (node.tag & 3u);
    ++stats.expansions;
    if (n == goal) {
      stats.status = SearchStatus::kFound;
      stats.cost = static_cast<double>(node.g);
      build_path4(goal);
      return stats;
    }
    if (halt(stats)) return stats;
    const std::int32_t r = n / cols_, c = n % cols_;
    const std::uint32_t gm = node.g + 1;
    // Neighbours in decreasing index order (S, E, W, N): pushed on the back of
    // the current bucket, equal keys then pop in increasing index order, the
    // same total order (f, h, index) as the other searches.
    for (const int k : {2, 1, 3, 0}) {
      const std::int32_t nr = r + kDr[k], nc = c + kDc[k];
      if (!grid.free(nr, nc)) continue;
      const std::int32_t m = nr * cols_ + nc;
      Node4& next = nodes4_[static_cast<std::size_t>(m)];
      const std::uint32_t stamp = next.tag & ~3u;
      if (stamp == closed || (stamp == open && next.g <= gm)) continue;
      next = Node4{open | static_cast<std::uint32_t>(k), gm};
      const std::int64_t hm = std::abs(nr - gr) + std::abs(nc - gc);
      const std::uint64_t entry = key(static_cast<std::uint64_t>(hm), m);
      if (gm + hm == f) {
        bucket_now_.push_back(entry);
      } else {
        bucket_next_.push_back(entry);
      }
    }
  }
  return stats;
}

// Jump Point Search with a jump function and a heuristic (the PreparedGrid's
// table and landmarks). Costs are fixed-point integers (detail::kFixedStraight
// per straight move, detail::kFixedDiagonal per diagonal) whose order is
// exact; the open list is the bucket queue, ordered by f, then the float of
// h, then the node.
template <class Jump, class Prefetch, class Heuristic>
SearchStats AStar::run_jps(const View& grid, std::int32_t start, std::int32_t goal, Jump&& jump, Prefetch&& prefetch,
                           Heuristic&& heuristic) {
  using detail::kFixedDiagonal;
  using detail::kFixedStraight;
  const std::uint32_t open = (2 * gen_) << 3, closed = (2 * gen_ + 1) << 3;

  SearchStats stats;
  nodes_[static_cast<std::size_t>(start)] = Node{open, -1, 0};
  detail::QueueEntry e;
  {
    std::int32_t sr, sc;
    split(start, sr, sc);
    const std::uint64_t h = heuristic(sr, sc, start);
    e = detail::make_entry(h, static_cast<float>(static_cast<std::int64_t>(h)), start);
  }
  detail::BucketQueue& queue = fixed_open_;
  queue.clear(kFixedBucketShift, e.key);
  auto stale = [&](std::int32_t m) { return (nodes_[static_cast<std::size_t>(m)].tag & ~7u) == closed; };
  // The entry to expand next. A successor with the f of the node being
  // expanded has a smaller h than every entry of that f left in the queue (its
  // g is larger), so the best such successor would be popped next anyway: it
  // is expanded at once instead of going through the queue.
  bool have_next = true;
  int dirs_r[8], dirs_c[8];
  for (;;) {
    if (!have_next && !queue.pop(e, stale)) break;
    have_next = false;
    Node& node = nodes_[static_cast<std::size_t>(e.node())];
    if ((node.tag & ~7u) == closed) continue;
    node.tag = closed | (node.tag & 7u);
    ++stats.expansions;
    if (e.node() == goal) {
      stats.status = SearchStatus::kFound;
      build_path(goal, true);
      stats.cost = path_length(path_);
      return stats;
    }
    if (halt(stats)) return stats;
    std::int32_t r, c;
    split(e.node(), r, c);
    const std::uint64_t g = node.g;
    const int came = static_cast<int>(node.tag & 7u);  // index of the move direction from the parent

    // Pruned successors: the natural direction(s) and, after a straight move,
    // the forced ones. Moving along +dc from the parent, a side cell s is
    // forced when it is walkable while the cell behind it (beside the parent)
    // is blocked: the parent cannot reach s, nor the diagonal past s, as
    // cheaply without passing through this cell. Diagonal moves have no
    // forced neighbours when corners may not be cut.
    int count = 0;
    auto add = [&](int dr, int dc) {
      dirs_r[count] = dr;
      dirs_c[count++] = dc;
    };
    if (node.parent < 0) {
      for (int k = 0; k < 8; ++k) add(kDr[k], kDc[k]);
    } else {
      const int dr = kDr[came], dc = kDc[came];
      if (dr != 0 && dc != 0) {
        add(0, dc);
        add(dr, 0);
        add(dr, dc);
      } else if (dc != 0) {
        add(0, dc);
        for (const int side : {-1, 1}) {
          if (grid.free(r + side, c) && !grid.free(r + side, c - dc)) {
            add(side, 0);
            add(side, dc);
          }
        }
      } else {
        add(dr, 0);
        for (const int side : {-1, 1}) {
          if (grid.free(r, c + side) && !grid.free(r - dr, c + side)) {
            add(0, side);
            add(dr, side);
          }
        }
      }
    }
    // Jump in every direction first, prefetching each jump point's record,
    // then relax them: the scans hide the latency of the record loads.
    std::int32_t found[8], found_r[8], found_c[8];
    int found_dir[8];
    int nfound = 0;
    for (int k = 0; k < count; ++k) {
      const int dr = dirs_r[k], dc = dirs_c[k];
      std::int32_t jr, jc;
      if (!jump(r, c, dr, dc, jr, jc)) continue;
      const std::int32_t j = jr * cols_ + jc;
      __builtin_prefetch(&nodes_[static_cast<std::size_t>(j)]);
      found[nfound] = j;
      found_r[nfound] = jr;
      found_c[nfound] = jc;
      found_dir[nfound++] = direction_index(dr, dc);
    }
    std::uint64_t best_key = 0, best_tie = 0;
    for (int k = 0; k < nfound; ++k) {
      const std::int32_t j = found[k];
      Node& next = nodes_[static_cast<std::size_t>(j)];
      if ((next.tag & ~7u) == closed) continue;
      const std::int32_t jr = found_r[k], jc = found_c[k];
      const std::uint32_t steps = static_cast<std::uint32_t>(std::max(std::abs(jr - r), std::abs(jc - c)));
      const bool diag = found_dir[k] >= 4;
      const std::uint64_t gj = g + steps * (diag ? kFixedDiagonal : kFixedStraight);
      if ((next.tag & ~7u) == open && gj >= next.g) continue;
      next = Node{open | static_cast<std::uint32_t>(found_dir[k]), e.node(), gj};
      prefetch(j);  // what expanding j will read
      const std::uint64_t hj = heuristic(jr, jc, j);
      const std::uint64_t key = gj + hj, tie = detail::tie_key(static_cast<float>(static_cast<std::int64_t>(hj)), j);
      if (key == e.key && (!have_next || tie < best_tie)) {
        if (have_next) queue.push(best_key, best_tie);
        best_key = key;
        best_tie = tie;
        have_next = true;
      } else {
        queue.push(key, tie);
      }
    }
    if (have_next) {
      e.key = best_key;
      e.tie = best_tie;
    }
  }
  return stats;
}

// Jump Point Search on the array (no corner cutting). Straight jumps are
// scans of the event words; a diagonal jump steps cell by cell (each step
// needs both side cells walkable) and stops where a straight scan from the
// cell, in either component direction, finds a jump point (or at the goal).
//
// Costs are fixed-point integers as in run_jps, and the queue orders by the
// same keys (f, then the float of h, then the node), so this search expands
// what run_jps with the same scans would, in the same order. The code is
// specialised per arrival direction, so that every scan and step has
// constant directions.
//

SearchStats AStar::run_jps_online(const View& grid, std::int32_t start, std::int32_t goal) {
  using detail::kFixedDiagonal;
  using detail::kFixedStraight;
  const std::uint32_t open = (2 * gen_) << 3, closed = (2 * gen_ + 1) << 3;
  std::int32_t gr, gc;
  split(goal, gr, gc);
  const std::int32_t cols = cols_;
  Node* const nodes = nodes_.begin();
  detail::JumpWords& words = jump_;
  const std::uint8_t* const data = grid.data;
  const std::ptrdiff_t stride = grid.stride;
  const std::int32_t rows = grid.rows;
  auto octile = [](std::uint32_t a, std::uint32_t b) { return octile_fixed(a, b); };
  auto distance = [](std::int32_t a, std::int32_t b) { return static_cast<std::uint32_t>(a > b ? a - b : b - a); };

  SearchStats stats;
  nodes[start] = Node{open, -1, 0};
  detail::QueueEntry e;
  {
    std::int32_t sr, sc;
    split(start, sr, sc);
    const std::uint64_t h = octile(distance(sr, gr), distance(sc, gc));
    e = detail::make_entry(h, static_cast<float>(static_cast<std::int64_t>(h)), start);
  }
  detail::BucketQueue& queue = fixed_open_;
  queue.clear(kFixedBucketShift, e.key);
  // The entry to expand next. A successor with the f of the node being
  // expanded has a smaller h than every entry of that f left in the queue (its
  // g is larger), so the best such successor would be popped next anyway: it
  // is expanded at once instead of going through the queue.
  bool have_next = false;
  std::uint64_t best_key = 0, best_tie = 0;  // as two words, never copied as one (store forwarding)
  // The node being expanded: index n at (r, c), cost g, |r - gr| and |c - gc|.
  std::int32_t n = start, r = 0, c = 0;
  std::uint32_t ar = 0, ac = 0;
  std::uint64_t g = 0;
  detail::JumpWords::Block* here = nullptr;  // the words' block of (r, c)

  // Record jump point j at (jr, jc), reached from n in direction `dir` at
  // cost gj; it lies ar2 rows and ac2 columns from the goal, in block b of
  // the words, whose marks say without touching the record whether the node
  // is closed or has a record to compare with.
  auto relax = [&](detail::JumpWords::Block& b, std::int32_t jr, std::int32_t jc, std::int32_t j, std::uint64_t gj,
                   std::uint32_t dir, std::uint32_t ar2, std::uint32_t ac2) ATSTAR_INLINE {
    const std::uint64_t bit = std::uint64_t{1} << (jc & 63);
    if (b.closed[jr & 63] & bit) return;
    std::uint64_t& seen = b.seen[jr & 63];
    Node& next = nodes[j];
    if ((seen & bit) && gj >= next.g) return;
    seen |= bit;
    next = Node{open | dir, n, gj};
    const std::uint64_t hj = octile(ar2, ac2);
    const std::uint64_t key = gj + hj, tie = detail::tie_key(static_cast<float>(static_cast<std::int64_t>(hj)), j);
    if (key == e.key && (!have_next || tie < best_tie)) {
      if (have_next) queue.push(best_key, best_tie);
      best_key = key;
      best_tie = tie;
      have_next = true;
    } else {
      queue.push(key, tie);
    }
  };
  // Straight jumps from (r, c) along the row (DC = +-1) and along the column (DR = +-1).
  auto along_row = [&](auto dc_) ATSTAR_INLINE {
    constexpr int dc = decltype(dc_)::value;
    const std::int32_t p = words.along_row(*here, r, c, dc);
    if (p < 0) return;
    const std::uint32_t steps = static_cast<std::uint32_t>(dc > 0 ? p - c : c - p);
    relax(words.block_of(r, p), r, p, n + (p - c), g + steps * kFixedStraight, dc > 0 ? 1u : 3u, ar, distance(p, gc));
  };
  auto along_col = [&](auto dr_) ATSTAR_INLINE {
    constexpr int dr = decltype(dr_)::value;
    const std::int32_t p = words.along_col(*here, r, c, dr);
    if (p < 0) return;
    const std::uint32_t steps = static_cast<std::uint32_t>(dr > 0 ? p - r : r - p);
    relax(words.block_of(p, c), p, c, n + (p - r) * cols, g + steps * kFixedStraight, dr > 0 ? 2u : 0u, distance(p, gr), ac);
  };
  // Diagonal jump from (r, c): each step needs the cell and both side cells
  // walkable; it stops where a straight scan from the cell, along either
  // component, finds a jump point, or at the goal.
  auto diagonal = [&](auto dr_, auto dc_) ATSTAR_INLINE {
    constexpr int dr = decltype(dr_)::value, dc = decltype(dc_)::value;
    // Steps until the edge, and until the goal when it lies on this diagonal.
    std::int32_t limit = std::min(dr > 0 ? rows - 1 - r : r, dc > 0 ? cols - 1 - c : c);
    const std::int32_t to_goal = dr * (gr - r);
    const bool goal_ahead = to_goal > 0 && to_goal == dc * (gc - c) && to_goal <= limit;
    if (goal_ahead) limit = to_goal;
    const std::ptrdiff_t step = dr * stride + dc;
    const std::uint8_t* cell = data + r * stride + c;
    std::int32_t x = r, y = c;
    for (std::int32_t k = 1; k <= limit; ++k) {
      cell += step;
      x += dr;
      y += dc;
      // The cell and both side cells, (x - dr, y) and (x, y - dc).
      if (!cell[0] || !cell[-dr * stride] || !cell[-dc]) return;
      detail::JumpWords::Block& b = words.block_of(x, y);
      if (k == limit && goal_ahead) {
        relax(b, x, y, n + k * static_cast<std::int32_t>(step), g + static_cast<std::uint32_t>(k) * kFixedDiagonal,
              static_cast<std::uint32_t>(direction_index(dr, dc)), 0, 0);
        return;
      }
      if (words.along_row(b, x, y, dc) >= 0 || words.along_col(b, x, y, dr) >= 0) {
        relax(b, x, y, n + k * static_cast<std::int32_t>(step), g + static_cast<std::uint32_t>(k) * kFixedDiagonal,
              static_cast<std::uint32_t>(direction_index(dr, dc)), distance(x, gr), distance(y, gc));
        return;
      }
    }
  };
  // After a diagonal move: both straight jumps first, their records
  // prefetched while the diagonal jump runs, then recorded.
  auto after_diagonal = [&](auto dr_, auto dc_) ATSTAR_INLINE {
    constexpr int dr = decltype(dr_)::value, dc = decltype(dc_)::value;
    const std::int32_t p = words.along_row(*here, r, c, dc);
    const std::int32_t q = words.along_col(*here, r, c, dr);
    const std::int32_t jp = p >= 0 ? n + (p - c) : n, jq = q >= 0 ? n + (q - r) * cols : n;
    __builtin_prefetch(&nodes[jp]);
    __builtin_prefetch(&nodes[jq]);
    diagonal(dr_, dc_);
    if (p >= 0) {
      relax(words.block_of(r, p), r, p, jp, g + static_cast<std::uint32_t>(dc > 0 ? p - c : c - p) * kFixedStraight,
            dc > 0 ? 1u : 3u, ar, distance(p, gc));
    }
    if (q >= 0) {
      relax(words.block_of(q, c), q, c, jq, g + static_cast<std::uint32_t>(dr > 0 ? q - r : r - q) * kFixedStraight,
            dr > 0 ? 2u : 0u, distance(q, gr), ac);
    }
  };
  // Forced neighbours after a straight move: the side cell is walkable while
  // the side cell one step back (beside the parent) is blocked.
  auto forced_row = [&](std::int32_t side, int dc) ATSTAR_INLINE {  // moving along the row
    const std::int32_t x = r + side;
    if (static_cast<std::uint32_t>(x) >= static_cast<std::uint32_t>(rows)) return false;
    const std::uint8_t* p = data + x * stride + c;
    return p[0] != 0 && p[-dc] == 0;
  };
  auto forced_col = [&](std::int32_t side, int dr) ATSTAR_INLINE {  // moving along the column
    const std::int32_t y = c + side;
    if (static_cast<std::uint32_t>(y) >= static_cast<std::uint32_t>(cols)) return false;
    const std::uint8_t* p = data + r * stride + y;
    return p[0] != 0 && p[-dr * stride] == 0;
  };
  using M = std::integral_constant<int, -1>;
  using P = std::integral_constant<int, 1>;
  auto stale = [&](std::int32_t m) { return (nodes[m].tag & ~7u) == closed; };
  for (;;) {
    Node& node = nodes[e.node()];
    if ((node.tag & ~7u) == closed) {
      if (!queue.pop(e, stale)) break;
      continue;
    }
    node.tag = closed | (node.tag & 7u);
    ++stats.expansions;
    if (e.node() == goal) {
      stats.status = SearchStatus::kFound;
      build_path(goal, true);
      stats.cost = path_length(path_);
      return stats;
    }
    if (halt(stats)) return stats;
    n = e.node();
    split(n, r, c);
    ar = distance(r, gr);
    ac = distance(c, gc);
    here = &words.block_of(r, c);
    here->closed[r & 63] |= std::uint64_t{1} << (c & 63);
    g = node.g;

    // Pruned successors: the natural direction(s) and, after a straight move,
    // the forced ones. Moving along +dc from the parent, a side cell s is
    // forced when it is walkable while the cell behind it (beside the parent)
    // is blocked: the parent cannot reach s, nor the diagonal past s, as
    // cheaply without passing through this cell. Diagonal moves have no
    // forced neighbours when corners may not be cut. The order of the
    // successors does not matter: each goes to its own cell, and the one
    // expanded next is the best of them by its key.
    have_next = false;
    switch (node.parent < 0 ? 8u : node.tag & 7u) {  // the move direction from the parent
      case 0:  // north
        along_col(M{});
        if (forced_col(-1, -1)) along_row(M{}), diagonal(M{}, M{});
        if (forced_col(1, -1)) along_row(P{}), diagonal(M{}, P{});
        break;
      case 2:  // south
        along_col(P{});
        if (forced_col(-1, 1)) along_row(M{}), diagonal(P{}, M{});
        if (forced_col(1, 1)) along_row(P{}), diagonal(P{}, P{});
        break;
      case 1:  // east
        along_row(P{});
        if (forced_row(-1, 1)) along_col(M{}), diagonal(M{}, P{});
        if (forced_row(1, 1)) along_col(P{}), diagonal(P{}, P{});
        break;
      case 3:  // west
        along_row(M{});
        if (forced_row(-1, -1)) along_col(M{}), diagonal(M{}, M{});
        if (forced_row(1, -1)) along_col(P{}), diagonal(P{}, M{});
        break;
      case 4:  // north-east
        after_diagonal(M{}, P{});
        break;
      case 5:  // south-east
        after_diagonal(P{}, P{});
        break;
      case 6:  // south-west
        after_diagonal(P{}, M{});
        break;
      case 7:  // north-west
        after_diagonal(M{}, M{});
        break;
      default:  // the start: every direction
        along_col(M{});
        along_row(P{});
        along_col(P{});
        along_row(M{});
        diagonal(M{}, P{});
        diagonal(P{}, P{});
        diagonal(P{}, M{});
        diagonal(M{}, M{});
        break;
    }
    if (have_next) {
      e.key = best_key;
      e.tie = best_tie;
    } else if (!queue.pop(e, stale)) {
      break;
    }
  }
  return stats;
}

// JPS on a PreparedGrid: each jump is one table read (or a few, past int16
// distances) and the goal is checked against the range the table gives, so
// the successors are exactly those of the scans above.
SearchStats AStar::run_jps_table(const View& grid, const PreparedGrid& table, std::int32_t start, std::int32_t goal) {
  std::int32_t gr, gc;
  split(goal, gr, gc);
  const std::int32_t cols = cols_;
  if (table.component(start) != table.component(goal)) return SearchStats{};  // unreachable, known at once
  int use[2];
  const int used = table.best_landmarks(start, goal, use);
  std::uint64_t goal_d[2] = {0, 0};
  for (int i = 0; i < used; ++i) goal_d[i] = table.landmark_distance(goal, use[i]);
  // max(octile, |d(L, n) - d(L, goal)|) over the chosen landmarks, in fixed
  // point: consistent, exact.
  for (int i = 0; i < used; ++i) goal_d[i] = packed_fixed(goal_d[i]);
  auto heuristic = [&](std::int32_t r, std::int32_t c, std::int32_t n) {
    std::uint64_t h = octile_fixed(static_cast<std::uint32_t>(std::abs(r - gr)), static_cast<std::uint32_t>(std::abs(c - gc)));
    const std::uint64_t* d = used > 0 ? table.landmark_distances(n) : nullptr;
    for (int i = 0; i < used; ++i) {
      const std::uint64_t a = packed_fixed(d[use[i]]), b = goal_d[i];
      const std::uint64_t diff = a > b ? a - b : b - a;
      if (diff > h) h = diff;
    }
    return h;
  };
  // Does the straight jump from n in direction k reach a cell `d` ahead (the goal)?
  auto reaches = [&](std::int32_t n, int k, std::int32_t d) {
    const std::int32_t v = table.jump_length(n, k);
    return d <= (v > 0 ? v : -v);
  };
  return run_jps(grid, start, goal, [&](std::int32_t r, std::int32_t c, int dr, int dc, std::int32_t& jr, std::int32_t& jc) {
    const int k = direction_index(dr, dc);
    const std::int32_t n = r * cols + c;
    const std::int32_t v = table.jump_length(n, k);
    const std::int32_t reach = v > 0 ? v : -v;  // cells (steps) the jump can go
    if (dr == 0 || dc == 0) {
      // Distance of the goal when it lies ahead on this line.
      const std::int32_t to_goal = dc != 0 ? (gr == r ? dc * (gc - c) : 0) : (gc == c ? dr * (gr - r) : 0);
      std::int32_t d;
      if (to_goal > 0 && to_goal <= reach) {
        d = to_goal;
      } else if (v > 0) {
        d = v;
      } else {
        return false;
      }
      jr = r + d * dr;
      jc = c + d * dc;
      return true;
    }
    const std::int32_t jump_at = v > 0 ? v : 0;  // steps to the jump point (0: none)
    // The goal's row or column is crossed after min(a, b) steps; there the
    // diagonal cell is a jump point if a straight jump from it reaches the goal.
    const std::int32_t a = dr * (gr - r), b = dc * (gc - c);
    if (a > 0 && b > 0) {
      const std::int32_t steps = a < b ? a : b;
      if (steps <= reach && (steps < jump_at || jump_at == 0)) {
        const std::int32_t xr = r + steps * dr, xc = c + steps * dc;
        const std::int32_t x = xr * cols + xc;
        if (a == b || (a < b ? reaches(x, direction_index(0, dc), b - a) : reaches(x, direction_index(dr, 0), a - b))) {
          jr = xr;
          jc = xc;
          return true;
        }
      }
    }
    if (jump_at == 0) return false;
    jr = r + jump_at * dr;
    jc = c + jump_at * dc;
    return true;
  }, [&](std::int32_t j) {
    __builtin_prefetch(table.entry(j));
  }, heuristic);
}

SearchStats AStar::run_weighted(const View& grid, const CostRef& cost, std::int32_t start, std::int32_t goal,
                                bool diagonal, bool corner_cutting) {
  const std::uint32_t open = (2 * gen_) << 3, closed = (2 * gen_ + 1) << 3;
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
    open_.push(detail::make_entry(detail::f_key(h), static_cast<float>(h), start));
  }
  while (!open_.empty()) {
    const detail::QueueEntry e = open_.pop();
    Node& node = nodes_[static_cast<std::size_t>(e.node())];
    if ((node.tag & ~7u) == closed) continue;
    node.tag = closed | (node.tag & 7u);
    ++stats.expansions;
    const double g = bits_double(node.g);
    if (e.node() == goal) {
      stats.status = SearchStatus::kFound;
      stats.cost = g;
      build_path(goal, false);
      return stats;
    }
    if (halt(stats)) return stats;
    const std::int32_t r = e.node() / cols_, c = e.node() % cols_;
    for (int k = 0; k < directions; ++k) {
      const std::int32_t nr = r + kDr[k], nc = c + kDc[k];
      if (!grid.free(nr, nc)) continue;
      const bool diag = k >= 4;
      if (diag && !corner_cutting && (!grid.free(r + kDr[k], c) || !grid.free(r, c + kDc[k]))) continue;
      const std::int32_t m = nr * cols_ + nc;
      Node& next = nodes_[static_cast<std::size_t>(m)];
      if ((next.tag & ~7u) == closed) continue;
      const double gm = g + (diag ? kSqrt2 : 1.0) * cost_data[nr * cost_stride + nc];
      if ((next.tag & ~7u) == open && !(gm < bits_double(next.g))) continue;
      next = Node{open, e.node(), double_bits(gm)};
      const double hm = heuristic(nr, nc);
      open_.push(detail::make_entry(detail::f_key(gm + hm), static_cast<float>(hm), m));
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
