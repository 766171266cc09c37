#include "atstar/prepared_grid.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "atstar/detail/moves.hpp"

namespace atstar {

namespace {

using detail::kDc;
using detail::direction_index;
using detail::kDiagonal;
using detail::kDr;
using detail::kStraight;
using detail::packed_less;
using detail::packed_value;

}  // namespace

PreparedGrid::PreparedGrid(FreeRef free, int landmarks, int jump_cap) {
  check_grid_shape(free.rows(), free.cols(), "free");
  if (landmarks < 0 || landmarks > 64) {
    throw std::invalid_argument("landmarks: expected 0..64, got " + std::to_string(landmarks));
  }
  if (jump_cap < 2 || jump_cap > 32767) {
    throw std::invalid_argument("jump_cap: expected 2..32767, got " + std::to_string(jump_cap));
  }
  cap_ = static_cast<std::int16_t>(jump_cap);
  step_ = jump_cap / 2;
  rows_ = static_cast<std::int32_t>(free.rows());
  cols_ = static_cast<std::int32_t>(free.cols());
  free_.resize(rows_, cols_);
  for (std::int32_t r = 0; r < rows_; ++r)
    for (std::int32_t c = 0; c < cols_; ++c) free_(r, c) = free(r, c) != 0 ? 1 : 0;
  build_table();
  build_components();
  build_landmarks(landmarks);
}

void PreparedGrid::build_table() {
  const std::size_t n = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  table_.assign(n, Entry{});
  // The grid with a border of obstacles: no bounds checks below.
  const std::int32_t pw = cols_ + 2;
  std::vector<std::uint8_t> pad(static_cast<std::size_t>(rows_ + 2) * static_cast<std::size_t>(pw), 0);
  for (std::int32_t r = 0; r < rows_; ++r)
    for (std::int32_t c = 0; c < cols_; ++c) pad[static_cast<std::size_t>(r + 1) * pw + static_cast<std::size_t>(c + 1)] = free_(r, c);
  auto walkable = [&](std::int32_t r, std::int32_t c) {
    return pad[static_cast<std::size_t>(r + 1) * pw + static_cast<std::size_t>(c + 1)] != 0;
  };
  // One more cell in front of a jump whose value from the next cell is v.
  const std::int16_t cap = cap_;
  auto extend = [cap](std::int16_t v) -> std::int16_t {
    if (v == cap) return cap;
    if (v > 0) return v + 1 < cap ? static_cast<std::int16_t>(v + 1) : cap;
    return -v + 1 < cap ? static_cast<std::int16_t>(v - 1) : cap;
  };
  // Bit k of hits[cell]: the straight jump from the cell in direction k ends
  // at a jump point (not at an obstacle or the edge).
  std::vector<std::uint8_t> hits(n, 0);

  // Each cell's value follows from the next cell's along the direction, so
  // the cells are visited against the direction.
  auto sweep = [&](int k, auto&& step) {
    const int dr = kDr[k], dc = kDc[k];
    for (std::int32_t i = 0; i < rows_; ++i) {
      const std::int32_t r = dr > 0 ? rows_ - 1 - i : i;
      for (std::int32_t j = 0; j < cols_; ++j) {
        const std::int32_t c = dc > 0 ? cols_ - 1 - j : j;
        step(r, c, dr, dc, static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c));
      }
    }
  };
  for (int k = 0; k < 4; ++k) {
    sweep(k, [&](std::int32_t r, std::int32_t c, int dr, int dc, std::size_t cell) {
      const std::int32_t xr = r + dr, xc = c + dc;  // the next cell
      std::int16_t v = 0;
      bool hit = false;
      if (walkable(xr, xc)) {
        // Forced neighbour at x: a side cell walkable while the side cell one
        // step back (beside this cell) is blocked; no corner cutting.
        const int sr = dc, sc = dr;  // a unit vector across the direction
        const bool forced = (walkable(xr + sr, xc + sc) && !walkable(r + sr, c + sc)) ||
                            (walkable(xr - sr, xc - sc) && !walkable(r - sr, c - sc));
        if (forced) {
          v = 1;
          hit = true;
        } else {
          const std::size_t next = cell + static_cast<std::size_t>(static_cast<std::ptrdiff_t>(dr) * cols_ + dc);
          v = extend(table_[next].d[k]);
          hit = (hits[next] >> k) & 1;
        }
      }
      table_[cell].d[k] = v;
      hits[cell] = static_cast<std::uint8_t>(hits[cell] | (hit << k));
    });
  }
  for (int k = 4; k < 8; ++k) {
    sweep(k, [&](std::int32_t r, std::int32_t c, int dr, int dc, std::size_t cell) {
      std::int16_t v = 0;  // 0: the diagonal step itself is not allowed
      if (walkable(r + dr, c + dc) && walkable(r + dr, c) && walkable(r, c + dc)) {
        const std::size_t next = cell + static_cast<std::size_t>(static_cast<std::ptrdiff_t>(dr) * cols_ + dc);
        // x is a jump point when a straight jump from it along either
        // component direction ends at one.
        const bool jump_point = ((hits[next] >> direction_index(0, dc)) & 1) || ((hits[next] >> direction_index(dr, 0)) & 1);
        v = jump_point ? 1 : extend(table_[next].d[k]);
      }
      table_[cell].d[k] = v;
    });
  }
}

// Without corner cutting a diagonal move needs both side cells, so two cells
// are connected exactly when they are 4-connected.
void PreparedGrid::build_components() {
  const std::size_t n = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  component_.assign(n, -1);
  std::vector<std::int32_t> stack;
  components_ = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (component_[seed] >= 0 || free_.data()[seed] == 0) continue;
    const std::int32_t label = components_++;
    component_[seed] = label;
    stack.push_back(static_cast<std::int32_t>(seed));
    while (!stack.empty()) {
      const std::int32_t m = stack.back();
      stack.pop_back();
      const std::int32_t r = m / cols_, c = m % cols_;
      for (int k = 0; k < 4; ++k) {
        const std::int32_t nr = r + kDr[k], nc = c + kDc[k];
        if (static_cast<std::uint32_t>(nr) >= static_cast<std::uint32_t>(rows_) ||
            static_cast<std::uint32_t>(nc) >= static_cast<std::uint32_t>(cols_) || free_(nr, nc) == 0)
          continue;
        const std::size_t x = static_cast<std::size_t>(nr) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(nc);
        if (component_[x] >= 0) continue;
        component_[x] = label;
        stack.push_back(static_cast<std::int32_t>(x));
      }
    }
  }
}

void PreparedGrid::build_landmarks(int count) {
  landmarks_.clear();
  distance_.clear();
  landmark_count_ = 0;
  if (count == 0 || components_ == 0) return;
  const std::size_t n = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  // The largest component (the first of equal size) and its first cell.
  std::vector<std::int64_t> sizes(static_cast<std::size_t>(components_), 0);
  for (std::size_t i = 0; i < n; ++i)
    if (component_[i] >= 0) ++sizes[static_cast<std::size_t>(component_[i])];
  std::int32_t largest = 0;
  for (std::int32_t k = 1; k < components_; ++k)
    if (sizes[static_cast<std::size_t>(k)] > sizes[static_cast<std::size_t>(largest)]) largest = k;
  std::int32_t seed = 0;
  while (component_[static_cast<std::size_t>(seed)] != largest) ++seed;

  // Exact Dijkstra (octile moves, no corner cutting) from `source` into g.
  // With only two move costs, no heap is needed: nodes are settled in order
  // of distance, so the entries reached by straight moves are made in
  // increasing order, and so are those reached by diagonal moves. Two FIFO
  // queues, one per move cost, hold them; the smaller of the two heads
  // (compared exactly) is the next to settle.
  struct Item {
    std::uint64_t g;
    std::int32_t node;
  };
  std::vector<std::uint64_t> g(n);
  std::vector<std::uint8_t> closed(n);
  std::vector<Item> fifo[2];
  std::size_t head[2] = {0, 0};
  auto take_front = [&](int i) {
    const Item item = fifo[i][head[i]++];
    if (head[i] > 4096 && 2 * head[i] > fifo[i].size()) {  // drop the consumed front now and then
      fifo[i].erase(fifo[i].begin(), fifo[i].begin() + static_cast<std::ptrdiff_t>(head[i]));
      head[i] = 0;
    }
    return item;
  };
  auto dijkstra = [&](std::int32_t source) {
    std::fill(g.begin(), g.end(), kFar);
    std::fill(closed.begin(), closed.end(), 0);
    for (int i = 0; i < 2; ++i) {
      fifo[i].clear();
      head[i] = 0;
    }
    g[static_cast<std::size_t>(source)] = 0;
    fifo[0].push_back(Item{0, source});
    for (;;) {
      const bool has0 = head[0] < fifo[0].size(), has1 = head[1] < fifo[1].size();
      if (!has0 && !has1) break;
      const int from = !has0 ? 1 : !has1 ? 0 : packed_less(fifo[1][head[1]].g, fifo[0][head[0]].g) ? 1 : 0;
      const Item item = take_front(from);
      const std::size_t m = static_cast<std::size_t>(item.node);
      if (closed[m] || item.g != g[m]) continue;  // settled already, or a stale entry
      closed[m] = 1;
      const std::int32_t r = item.node / cols_, c = item.node % cols_;
      for (int k = 0; k < 8; ++k) {
        const std::int32_t nr = r + kDr[k], nc = c + kDc[k];
        if (static_cast<std::uint32_t>(nr) >= static_cast<std::uint32_t>(rows_) ||
            static_cast<std::uint32_t>(nc) >= static_cast<std::uint32_t>(cols_) || free_(nr, nc) == 0)
          continue;
        const bool diag = k >= 4;
        if (diag && (free_(nr, c) == 0 || free_(r, nc) == 0)) continue;
        const std::size_t x = static_cast<std::size_t>(nr) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(nc);
        if (closed[x]) continue;
        const std::uint64_t gx = item.g + (diag ? kDiagonal : kStraight);
        if (g[x] != kFar && !packed_less(gx, g[x])) continue;
        g[x] = gx;
        fifo[diag ? 1 : 0].push_back(Item{gx, static_cast<std::int32_t>(x)});
      }
    }
  };
  // Farthest-first placement: each landmark is the cell of the component
  // farthest from the landmarks before it (the first: farthest from the seed).
  auto farthest = [&](const std::vector<double>& d) {
    std::size_t best = n;
    for (std::size_t i = 0; i < n; ++i)
      if (component_[i] == largest && (best == n || d[i] > d[best])) best = i;
    return best;
  };
  std::vector<double> nearest(n, 0.0);  // distance to the nearest landmark so far
  dijkstra(seed);
  for (std::size_t i = 0; i < n; ++i) nearest[i] = g[i] == kFar ? 0.0 : packed_value(g[i]);
  const std::size_t stride = static_cast<std::size_t>(count);
  distance_.assign(n * stride, kFar);
  for (int k = 0; k < count; ++k) {
    const std::size_t next = farthest(nearest);
    if (k > 0 && nearest[next] <= 0.0) break;  // every cell of the component is a landmark already
    const std::int32_t cell = static_cast<std::int32_t>(next);
    landmarks_.push_back(Cell{cell / cols_, cell % cols_});
    dijkstra(cell);
    for (std::size_t i = 0; i < n; ++i) distance_[i * stride + static_cast<std::size_t>(k)] = g[i];
    for (std::size_t i = 0; i < n; ++i) {
      const double d = g[i] == kFar ? 0.0 : packed_value(g[i]);
      if (k == 0 || d < nearest[i]) nearest[i] = d;
    }
  }
  landmark_count_ = static_cast<int>(landmarks_.size());
  const std::size_t placed = landmarks_.size();
  if (placed < stride) {  // fewer than asked: close the gaps (each value moves to a lower index)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < placed; ++k) distance_[i * placed + k] = distance_[i * stride + k];
    distance_.resize(n * placed);
    distance_.shrink_to_fit();
  }
}

std::int32_t PreparedGrid::jump_length(std::int32_t cell, int k) const {
  const std::int32_t stride = kDr[k] * cols_ + kDc[k];
  std::int32_t total = 0;
  for (;;) {
    const std::int16_t v = jump(cell, k);
    if (v != cap_) return v > 0 ? total + v : v - total;
    total += step_;
    cell += step_ * stride;
  }
}

int PreparedGrid::best_landmarks(std::int32_t start, std::int32_t goal, int out[2]) const {
  if (landmark_count_ == 0 || landmark_distance(goal, 0) == kFar) return 0;
  detail::Pair best[2] = {{0, 0}, {0, 0}};
  int found = 0;
  for (int k = 0; k < landmark_count_; ++k) {
    const detail::Pair b = detail::abs_difference(landmark_distance(start, k), landmark_distance(goal, k));
    if (found == 0 || detail::pair_less(best[0], b)) {
      if (found > 0) {
        best[1] = best[0];
        out[1] = out[0];
      }
      best[0] = b;
      out[0] = k;
      found = found < 2 ? found + 1 : 2;
    } else if (found == 1 || detail::pair_less(best[1], b)) {
      best[1] = b;
      out[1] = k;
      found = 2;
    }
  }
  return found;
}

std::size_t PreparedGrid::memory_bytes() const {
  return table_.size() * sizeof(Entry) + static_cast<std::size_t>(free_.size()) +
         component_.size() * sizeof(std::int32_t) + distance_.size() * sizeof(std::uint64_t) +
         landmarks_.size() * sizeof(Cell);
}

}  // namespace atstar
