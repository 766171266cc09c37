#include "atstar/heading_astar.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "atstar/detail/moves.hpp"

namespace atstar {

namespace {

using detail::kDc;
using detail::kDr;
using detail::kSqrt2;

constexpr double kPi = 3.14159265358979323846;
constexpr int kStartSlot = 8;  // the direction slot of the start state: no move yet
constexpr int kSlots = 9;

// |wrap(a)| for an angle difference a (radians), in [0, pi].
double abs_wrapped(double a) { return std::fabs(std::remainder(a, 2.0 * kPi)); }

// Window heading of move direction k (atan2(d_row, d_col)).
double move_angle(int k) { return std::atan2(static_cast<double>(kDr[k]), static_cast<double>(kDc[k])); }

// |heading change| from move direction j to k: a multiple of pi/4.
struct TurnTable {
  double turn[8][8];
  TurnTable() {
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) turn[j][k] = abs_wrapped(move_angle(k) - move_angle(j));
  }
};
const TurnTable& turns() {
  static const TurnTable table;
  return table;
}

void check_prev_heading(const std::optional<double>& prev_heading) {
  if (prev_heading && !std::isfinite(*prev_heading)) {
    throw std::invalid_argument("prev_heading: " + std::to_string(*prev_heading) + " is not a finite angle (radians)");
  }
}

// Octile distance in cells.
double octile(std::int32_t r0, std::int32_t c0, std::int32_t r1, std::int32_t c1) {
  const double dr = std::abs(r1 - r0), dc = std::abs(c1 - c0);
  return dr < dc ? (dc - dr) + dr * kSqrt2 : (dr - dc) + dc * kSqrt2;
}

}  // namespace

HeadingSearchStats HeadingAStar::search(FreeRef free, Cell start, Cell goal, std::optional<double> prev_heading,
                                        const HeadingAStarOptions& options) {
  check_grid_shape(free.rows(), free.cols(), "free");
  if (static_cast<std::int64_t>(free.rows()) * static_cast<std::int64_t>(free.cols()) > kMaxHeadingCells) {
    throw std::invalid_argument("free: grid of shape " + std::to_string(free.rows()) + "x" +
                                std::to_string(free.cols()) + " has more than " + std::to_string(kMaxHeadingCells) +
                                " cells, the most the heading-penalised search indexes (9 states a cell)");
  }
  check_endpoint(start, free, "start");
  check_endpoint(goal, free, "goal");
  check_prev_heading(prev_heading);
  if (!std::isfinite(options.weight) || options.weight < 0.0) {
    throw std::invalid_argument("weight: " + std::to_string(options.weight) +
                                " must be a finite number >= 0 (cells per radian of heading change)");
  }
  const std::int32_t rows = static_cast<std::int32_t>(free.rows()), cols = static_cast<std::int32_t>(free.cols());
  const std::size_t states = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) * kSlots;
  if (nodes_.size() != states || rows_ != rows) {
    nodes_.reset(states);
    rows_ = rows;
    cols_ = cols;
    gen_ = 0;
  }
  if (++gen_ >= (1u << 30)) {  // stamps would wrap: clear once every 2^30 queries
    for (Node& node : nodes_) node.stamp = 0;
    gen_ = 1;
  }
  const std::uint32_t open = 2 * gen_, closed = 2 * gen_ + 1;
  const std::int64_t limit = options.max_expansions > 0 ? options.max_expansions : INT64_MAX;
  const double w = options.weight;
  const TurnTable& table = turns();
  double first[8];  // the first move's heading change against prev_heading
  for (int k = 0; k < 8; ++k) first[k] = prev_heading ? abs_wrapped(move_angle(k) - *prev_heading) : 0.0;
  const std::uint8_t* data = free.data();
  const Eigen::Index stride = free.outerStride();
  auto walkable = [&](std::int32_t r, std::int32_t c) {
    return static_cast<std::uint32_t>(r) < static_cast<std::uint32_t>(rows) &&
           static_cast<std::uint32_t>(c) < static_cast<std::uint32_t>(cols) && data[r * stride + c] != 0;
  };
  // Heap order: smallest f, then larger g, then smaller state index.
  auto worse = [](const Entry& a, const Entry& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.state > b.state;
  };

  HeadingSearchStats stats;
  path_.clear();
  open_.clear();
  const std::int32_t s = (start.row * cols + start.col) * kSlots + kStartSlot;
  nodes_[static_cast<std::size_t>(s)] = Node{open, -1, 0.0};
  open_.push_back(Entry{octile(start.row, start.col, goal.row, goal.col), 0.0, s});
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), worse);
    const Entry e = open_.back();
    open_.pop_back();
    Node& node = nodes_[static_cast<std::size_t>(e.state)];
    if (node.stamp == closed || e.g != node.g) continue;  // a stale entry
    node.stamp = closed;
    ++stats.expansions;
    const std::int32_t cell = e.state / kSlots, dir = e.state % kSlots;
    const std::int32_t r = cell / cols, c = cell % cols;
    if (r == goal.row && c == goal.col) {
      stats.status = SearchStatus::kFound;
      stats.cost = e.g;
      for (std::int32_t n = e.state; n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent) {
        const std::int32_t m = n / kSlots;
        path_.push_back(Cell{m / cols, m % cols});
      }
      std::reverse(path_.begin(), path_.end());
      stats.length = path_length(path_);
      stats.turning = path_turning(path_, prev_heading);
      break;
    }
    if (stats.expansions >= limit) {
      stats.status = SearchStatus::kLimit;
      break;
    }
    if ((stats.expansions & 4095) == 0 && interrupt_ && interrupt_()) {
      stats.status = SearchStatus::kInterrupted;
      break;
    }
    for (int k = 0; k < 8; ++k) {
      const std::int32_t nr = r + kDr[k], nc = c + kDc[k];
      if (!walkable(nr, nc)) continue;
      const bool diag = k >= 4;
      if (diag && !options.corner_cutting && (!walkable(r + kDr[k], c) || !walkable(r, c + kDc[k]))) continue;
      const std::int32_t m = (nr * cols + nc) * kSlots + k;
      Node& next = nodes_[static_cast<std::size_t>(m)];
      if (next.stamp == closed) continue;
      const double turn = dir == kStartSlot ? first[k] : table.turn[dir][k];
      const double gm = e.g + (diag ? kSqrt2 : 1.0) + w * turn;
      if (next.stamp == open && !(gm < next.g)) continue;
      next = Node{open, e.state, gm};
      open_.push_back(Entry{gm + octile(nr, nc, goal.row, goal.col), gm, m});
      std::push_heap(open_.begin(), open_.end(), worse);
    }
  }
  last_ = stats;
  return stats;
}

HeadingAStarResult heading_astar(FreeRef free, Cell start, Cell goal, std::optional<double> prev_heading,
                                 const HeadingAStarOptions& options) {
  HeadingAStar search;
  HeadingAStarResult out;
  out.stats = search.search(free, start, goal, prev_heading, options);
  out.path = search.path();
  return out;
}

double path_turning(const std::vector<Cell>& path, std::optional<double> prev_heading) {
  check_prev_heading(prev_heading);
  double total = 0.0;
  int before = -1;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int dr = path[i].row - path[i - 1].row, dc = path[i].col - path[i - 1].col;
    if (std::abs(dr) > 1 || std::abs(dc) > 1 || (dr == 0 && dc == 0)) {
      throw std::invalid_argument("path: cells " + to_string(path[i - 1]) + " and " + to_string(path[i]) +
                                  " at positions " + std::to_string(i - 1) + " and " + std::to_string(i) +
                                  " are not 8-adjacent");
    }
    const int k = detail::direction_index(dr, dc);
    if (before >= 0) {
      total += turns().turn[before][k];
    } else if (prev_heading) {
      total += abs_wrapped(move_angle(k) - *prev_heading);
    }
    before = k;
  }
  return total;
}

}  // namespace atstar
