// Unit tests of the heading-penalised A* over (cell, direction) states: exact
// costs and paths on hand-made grids, its cost against an independent
// Dijkstra over the same states on seeded random grids, weight 0 against plain
// A*, less turning for a larger weight, thrown errors.

#include "atstar/heading_astar.hpp"

#include <cmath>
#include <optional>
#include <queue>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "check.hpp"
#include "grid_helpers.hpp"

using atstar::AStar;
using atstar::Cell;
using atstar::GridU8;
using atstar::HeadingAStar;
using atstar::HeadingAStarOptions;
using atstar::SearchStatus;

namespace {

const double kSqrt2 = std::sqrt(2.0);
const double kPi = std::acos(-1.0);

HeadingAStarOptions weighted(double w, bool corner_cutting = false) {
  HeadingAStarOptions o;
  o.weight = w;
  o.corner_cutting = corner_cutting;
  return o;
}

// Independent reference: Dijkstra with doubles over (cell, last move) states;
// headings from atan2, the change between two moves from their cross and dot products.
double dijkstra_states(const GridU8& g, Cell s, Cell t, std::optional<double> prev, double w, bool corner_cutting) {
  const int rows = static_cast<int>(g.rows()), cols = static_cast<int>(g.cols());
  auto ok = [&](int r, int c) { return r >= 0 && c >= 0 && r < rows && c < cols && g(r, c) != 0; };
  std::vector<std::pair<int, int>> moves;
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc)
      if (dr != 0 || dc != 0) moves.push_back({dr, dc});
  auto change = [&](int j, int k) {
    const double dot = moves[j].first * moves[k].first + moves[j].second * moves[k].second;
    const double cross = moves[j].first * moves[k].second - moves[j].second * moves[k].first;
    return std::atan2(std::fabs(cross), dot);
  };
  auto first = [&](int k) {
    if (!prev) return 0.0;
    const double d = std::atan2(moves[k].first, moves[k].second) - *prev;
    return std::fabs(std::atan2(std::sin(d), std::cos(d)));
  };
  const int m = static_cast<int>(moves.size());
  std::vector<double> dist(static_cast<std::size_t>(rows * cols * (m + 1)), INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  const int s0 = (s.row * cols + s.col) * (m + 1) + m;
  dist[static_cast<std::size_t>(s0)] = 0;
  pq.push({0.0, s0});
  while (!pq.empty()) {
    auto [d, n] = pq.top();
    pq.pop();
    if (d > dist[static_cast<std::size_t>(n)]) continue;
    const int cell = n / (m + 1), j = n % (m + 1), r = cell / cols, c = cell % cols;
    if (r == t.row && c == t.col) return d;
    for (int k = 0; k < m; ++k) {
      const int dr = moves[k].first, dc = moves[k].second, nr = r + dr, nc = c + dc;
      if (!ok(nr, nc)) continue;
      const bool diag = dr != 0 && dc != 0;
      if (diag && !corner_cutting && (!ok(r + dr, c) || !ok(r, c + dc))) continue;
      const double step = (diag ? kSqrt2 : 1.0) + w * (j == m ? first(k) : change(j, k));
      const std::size_t next = static_cast<std::size_t>((nr * cols + nc) * (m + 1) + k);
      if (d + step < dist[next]) {
        dist[next] = d + step;
        pq.push({d + step, static_cast<int>(next)});
      }
    }
  }
  return INFINITY;
}

Cell random_free_cell(std::mt19937& rng, const GridU8& g) {
  std::uniform_int_distribution<int> row(0, static_cast<int>(g.rows()) - 1), col(0, static_cast<int>(g.cols()) - 1);
  for (;;) {
    const Cell c{row(rng), col(rng)};
    if (g(c.row, c.col)) return c;
  }
}

int direction_changes(const std::vector<Cell>& p) {
  int n = 0;
  for (std::size_t i = 2; i < p.size(); ++i)
    if (p[i].row - p[i - 1].row != p[i - 1].row - p[i - 2].row || p[i].col - p[i - 1].col != p[i - 1].col - p[i - 2].col)
      ++n;
  return n;
}

}  // namespace

TEST(straight_ahead_costs_its_length) {
  const GridU8 g = test::open_grid(5, 9);
  HeadingAStar a;
  const auto st = a.search(g, {2, 0}, {2, 8}, 0.0, weighted(4.0));
  CHECK(st.status == SearchStatus::kFound);
  CHECK_NEAR(st.cost, 8.0, 1e-12);
  CHECK_NEAR(st.turning, 0.0, 0);
  CHECK_EQ(a.path().size(), 9u);
  for (std::size_t i = 0; i < a.path().size(); ++i) CHECK(a.path()[i] == (Cell{2, static_cast<std::int32_t>(i)}));
}

TEST(one_turn_instead_of_a_staircase) {
  // (0, 0) -> (3, 9) heading east: 6 straight moves east, then 3 diagonal ones
  // (one turn of pi/4) costs 6 + 3 sqrt 2 + w pi/4; a diagonal first move costs
  // the same turn against the heading and another to straighten.
  const GridU8 g = test::open_grid(4, 10);
  HeadingAStar a;
  const double w = 2.0;
  const auto st = a.search(g, {0, 0}, {3, 9}, 0.0, weighted(w));
  CHECK_NEAR(st.cost, 6 + 3 * kSqrt2 + w * kPi / 4, 1e-12);
  CHECK_NEAR(st.length, 6 + 3 * kSqrt2, 1e-12);
  CHECK_NEAR(st.turning, kPi / 4, 1e-12);
  CHECK_EQ(direction_changes(a.path()), 1);
  // Heading south-east already: diagonal first, then east, one turn.
  const auto se = a.search(g, {0, 0}, {3, 9}, kPi / 4, weighted(w));
  CHECK_NEAR(se.cost, 6 + 3 * kSqrt2 + w * kPi / 4, 1e-12);
  CHECK(a.path()[1] == (Cell{1, 1}));
  // Heading west: the first move pays for turning round (3 pi / 4 to south-east, or pi to east).
  const auto back = a.search(g, {0, 0}, {3, 9}, kPi, weighted(w));
  CHECK_NEAR(back.cost, 6 + 3 * kSqrt2 + w * kPi, 1e-12);
}

TEST(round_a_pillar) {
  // Heading east from (1, 0) to (1, 2) behind a pillar at (1, 1). Without
  // corner cutting: north, east, east, south (length 4, turning pi/2 x 3).
  // With it: north-east, south-east (length 2 sqrt 2, turning pi/4 + pi/2).
  const GridU8 g = test::grid_from({"...", ".#.", "..."});
  HeadingAStar a;
  auto st = a.search(g, {1, 0}, {1, 2}, 0.0, weighted(1.0));
  CHECK_NEAR(st.cost, 4 + 3 * kPi / 2, 1e-12);
  // Round the top or the bottom cost the same: the state reached by the smaller direction
  // index (north, 0, before south, 2) is expanded first.
  CHECK_EQ(a.path(), (std::vector<Cell>{{1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}}));
  st = a.search(g, {1, 0}, {1, 2}, 0.0, weighted(1.0, true));
  CHECK_NEAR(st.cost, 2 * kSqrt2 + 3 * kPi / 4, 1e-12);
  CHECK_NEAR(st.turning, 3 * kPi / 4, 1e-12);
  CHECK_EQ(a.path(), (std::vector<Cell>{{1, 0}, {2, 1}, {1, 2}}));  // arriving north-east (4) before south-east (5)
}

TEST(weight_zero_is_plain_astar) {
  std::mt19937 rng(33);
  AStar plain;
  HeadingAStar a;
  int found = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const GridU8 g = test::random_grid(rng, 4 + trial % 17, 3 + trial % 13, 0.3);
    if (g.sum() < 2) continue;
    const Cell s = random_free_cell(rng, g), t = random_free_cell(rng, g);
    const std::optional<double> prev = std::uniform_real_distribution<double>(-4, 4)(rng);
    for (const bool cut : {false, true}) {
      atstar::AStarOptions o;
      o.corner_cutting = cut;
      const auto ref = plain.search(g, s, t, o);
      const auto st = a.search(g, s, t, prev, weighted(0.0, cut));
      CHECK(st.status == ref.status);
      if (ref.status != SearchStatus::kFound) continue;
      ++found;
      CHECK_NEAR(st.cost, ref.cost, 1e-9);
      CHECK_NEAR(st.length, ref.cost, 1e-9);
      CHECK(test::valid_path(g, a.path(), s, t, true, cut));
    }
  }
  CHECK(found > 300);
}

TEST(optimal_against_dijkstra_over_states) {
  std::mt19937 rng(3301);
  HeadingAStar a;
  int found = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const GridU8 g = test::random_grid(rng, 3 + trial % 9, 3 + trial % 7, 0.25);
    if (g.sum() < 2) continue;
    const Cell s = random_free_cell(rng, g), t = random_free_cell(rng, g);
    std::optional<double> prev;
    if (trial % 4) prev = std::uniform_real_distribution<double>(-3.2, 3.2)(rng);
    const double w = std::uniform_real_distribution<double>(0.0, 6.0)(rng);
    const bool cut = trial % 5 == 0;
    const double ref = dijkstra_states(g, s, t, prev, w, cut);
    const auto st = a.search(g, s, t, prev, weighted(w, cut));
    if (!std::isfinite(ref)) {
      CHECK(st.status == SearchStatus::kUnreachable);
      CHECK(a.path().empty());
      continue;
    }
    ++found;
    CHECK(st.status == SearchStatus::kFound);
    CHECK_NEAR(st.cost, ref, 1e-9);
    CHECK(test::valid_path(g, a.path(), s, t, true, cut));
    // The reported cost is the path's own: length + w x its turning.
    CHECK_NEAR(atstar::path_length(a.path()) + w * atstar::path_turning(a.path(), prev), st.cost, 1e-9);
    CHECK_NEAR(st.length + w * st.turning, st.cost, 1e-9);
  }
  CHECK(found > 250);
}

TEST(larger_weight_never_turns_more) {
  // The optimum's total turning is non-increasing in the weight: for w1 < w2
  // with optima (L1, A1), (L2, A2), L1 + w1 A1 <= L2 + w1 A2 and L2 + w2 A2 <=
  // L1 + w2 A1 give (w2 - w1)(A2 - A1) <= 0. The number of direction changes
  // is not monotone (one turn of 3 pi/4 may give way to two of pi/4): it is
  // counted, not checked.
  std::mt19937 rng(3302);
  HeadingAStar a;
  const double weights[] = {0.0, 0.1, 0.3, 1.0, 3.0, 10.0};
  int changed = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const GridU8 g = test::random_grid(rng, 8 + trial % 13, 8 + trial % 11, 0.2);
    if (g.sum() < 2) continue;
    const Cell s = random_free_cell(rng, g), t = random_free_cell(rng, g);
    const double prev = std::uniform_real_distribution<double>(-3.2, 3.2)(rng);
    double last_turning = INFINITY, last_length = 0;
    int last_changes = 1 << 30;
    for (const double w : weights) {
      const auto st = a.search(g, s, t, prev, weighted(w));
      if (st.status != SearchStatus::kFound) break;
      CHECK(st.turning <= last_turning + 1e-9);
      CHECK(st.length >= last_length - 1e-9);  // and the path never gets shorter
      const int changes = direction_changes(a.path());
      changed += changes < last_changes && last_changes != (1 << 30);
      last_turning = st.turning;
      last_length = st.length;
      last_changes = changes;
    }
  }
  CHECK(changed > 50);  // the weight did change paths
}

TEST(same_input_same_path_and_reuse) {
  std::mt19937 rng(3303);
  const GridU8 g = test::random_grid(rng, 30, 30, 0.2);
  const GridU8 small = test::open_grid(3, 3);
  const Cell s = random_free_cell(rng, g), t = random_free_cell(rng, g);
  HeadingAStar a;
  const auto first = a.search(g, s, t, 0.5, weighted(1.5));
  const std::vector<Cell> path = a.path();
  a.search(small, {0, 0}, {2, 2}, std::nullopt, weighted(1.5));
  CHECK_EQ(a.path(), (std::vector<Cell>{{0, 0}, {1, 1}, {2, 2}}));
  const auto again = a.search(g, s, t, 0.5, weighted(1.5));
  CHECK_EQ(a.path(), path);
  CHECK_EQ(again.expansions, first.expansions);
  const auto once = atstar::heading_astar(g, s, t, 0.5, weighted(1.5));
  CHECK_EQ(once.path, path);
}

TEST(status_unreachable_limit_and_start_is_goal) {
  const GridU8 wall = test::grid_from({"..#..", "..#..", "..#.."});
  HeadingAStar a;
  CHECK(a.search(wall, {0, 0}, {0, 4}, 0.0).status == SearchStatus::kUnreachable);
  CHECK(a.path().empty());
  HeadingAStarOptions o;
  o.max_expansions = 2;
  CHECK(a.search(test::open_grid(20, 20), {0, 0}, {19, 19}, 0.0, o).status == SearchStatus::kLimit);
  const auto st = a.search(wall, {1, 1}, {1, 1}, 1.0);
  CHECK(st.status == SearchStatus::kFound);
  CHECK_NEAR(st.cost, 0.0, 0);
  CHECK_EQ(a.path(), (std::vector<Cell>{{1, 1}}));
}

TEST(errors_name_the_argument) {
  const GridU8 g = test::grid_from({"..#", "..."});
  HeadingAStar a;
  CHECK_THROWS(a.search(g, {0, 2}, {1, 1}, 0.0), std::invalid_argument, "start (0, 2) is an obstacle");
  CHECK_THROWS(a.search(g, {0, 0}, {0, 2}, 0.0), std::invalid_argument, "goal (0, 2) is an obstacle");
  CHECK_THROWS(a.search(g, {5, 0}, {1, 1}, 0.0), std::out_of_range, "start (5, 0) is outside");
  CHECK_THROWS(a.search(g, {0, 0}, {1, 1}, NAN), std::invalid_argument, "prev_heading");
  CHECK_THROWS(a.search(g, {0, 0}, {1, 1}, 0.0, weighted(-1.0)), std::invalid_argument, "weight: -1");
  CHECK_THROWS(a.search(g, {0, 0}, {1, 1}, 0.0, weighted(INFINITY)), std::invalid_argument, "weight");
  CHECK_THROWS(a.search(GridU8(0, 3), {0, 0}, {0, 0}, 0.0), std::invalid_argument, "free: grid is empty");
  CHECK_THROWS(atstar::path_turning({{0, 0}, {2, 0}}, 0.0), std::invalid_argument, "not 8-adjacent");
}

ATSTAR_TEST_MAIN
