// PreparedGrid (JPS+ jump table, components, landmark heuristics): every
// search on it has the cost of the plain search, on hand-made and random
// grids, with and without landmarks and with tiny jump caps (so that long
// jumps continue across table entries).

#include "atstar/prepared_grid.hpp"

#include <cmath>
#include <ostream>
#include <random>
#include <stdexcept>
#include <vector>

#include "atstar/astar.hpp"
#include "check.hpp"
#include "grid_helpers.hpp"

using atstar::AStar;
using atstar::AStarOptions;
using atstar::Cell;
using atstar::GridU8;
using atstar::PreparedGrid;
using atstar::SearchStatus;


namespace {

double packed(std::uint64_t g) { return static_cast<double>(g >> 32) + static_cast<double>(g & 0xffffffffu) * std::sqrt(2.0); }

}  // namespace

TEST(open_grid_is_one_jump_and_table_values) {
  const GridU8 g = test::grid_from({
      ".....",
      ".....",
      ".....",
  });
  const PreparedGrid p(g, 0);
  // East from (0, 0): 4 walkable cells, then the edge.
  CHECK_EQ(p.jump(0, 1), -4);
  // South-east from (0, 0): 2 diagonal steps, then the edge.
  CHECK_EQ(p.jump(0, 5), -2);
  AStar a;
  const auto st = a.search(p, Cell{0, 0}, Cell{2, 4});
  CHECK(st.status == SearchStatus::kFound);
  CHECK_NEAR(st.cost, 2 + 2 * std::sqrt(2.0), 1e-12);
  CHECK(test::valid_path(g, a.path(), Cell{0, 0}, Cell{2, 4}));
}

TEST(forced_neighbour_is_a_jump_point) {
  const GridU8 g = test::grid_from({
      "..#..",
      ".....",
      ".....",
  });
  const PreparedGrid p(g, 0);
  // Moving east along row 1 from (1, 0): (1, 3) has the walkable side cell
  // (0, 3) with (0, 2) blocked behind it: a jump point 3 cells away.
  CHECK_EQ(p.jump(1 * 5 + 0, 1), 3);
}

TEST(components_answer_unreachable_at_once) {
  const GridU8 g = test::grid_from({
      "..#..",
      "..#..",
      "###..",
      ".#...",
  });
  const PreparedGrid p(g, 4);
  CHECK_EQ(p.components(), 3);
  CHECK(p.component(0) == p.component(5));
  CHECK(p.component(0) != p.component(3));
  CHECK_EQ(p.component(2), -1);
  AStar a;
  const auto st = a.search(p, Cell{0, 0}, Cell{3, 4});
  CHECK(st.status == SearchStatus::kUnreachable);
  CHECK_EQ(st.expansions, 0);
  // (3, 0) touches (2, 1)... only diagonally past obstacles: its own component.
  CHECK(a.search(p, Cell{3, 0}, Cell{3, 2}).status == SearchStatus::kUnreachable);
}

TEST(landmark_distances_are_exact) {
  std::mt19937 rng(7);
  const GridU8 g = test::random_grid(rng, 30, 40, 0.25);
  const PreparedGrid p(g, 5);
  CHECK(p.landmark_count() >= 1 && p.landmark_count() <= 5);
  AStar a;
  for (int k = 0; k < p.landmark_count(); ++k) {
    const Cell l = p.landmark(k);
    for (int cell = 0; cell < 30 * 40; cell += 7) {
      const Cell c{cell / 40, cell % 40};
      if (g(c.row, c.col) == 0) continue;
      const std::uint64_t d = p.landmark_distance(cell, k);
      const auto st = a.search(g, l, c);
      if (st.status != SearchStatus::kFound) {
        CHECK(d == PreparedGrid::kFar);
        continue;
      }
      CHECK_NEAR(packed(d), st.cost, 1e-9);
    }
  }
}

TEST(random_grids_match_the_plain_search) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> side(1, 60);
  std::uniform_real_distribution<double> density(0.0, 0.45);
  AStar plain, fast;
  int found = 0, unreachable = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = side(rng), cols = side(rng);
    GridU8 g = test::random_grid(rng, rows, cols, density(rng));
    const int landmarks = trial % 3 == 0 ? 0 : trial % 3 == 1 ? 2 : 8;
    const int cap = trial % 4 == 0 ? 2 : trial % 4 == 1 ? 3 : trial % 4 == 2 ? 7 : 32767;
    const PreparedGrid p(g, landmarks, cap);
    for (int q = 0; q < 6; ++q) {
      const Cell s{std::uniform_int_distribution<int>(0, rows - 1)(rng), std::uniform_int_distribution<int>(0, cols - 1)(rng)};
      const Cell t{std::uniform_int_distribution<int>(0, rows - 1)(rng), std::uniform_int_distribution<int>(0, cols - 1)(rng)};
      if (g(s.row, s.col) == 0 || g(t.row, t.col) == 0) continue;
      const auto a = plain.search(g, s, t);
      const auto b = fast.search(p, s, t);
      CHECK(a.status == b.status);
      if (a.status != SearchStatus::kFound) {
        ++unreachable;
        continue;
      }
      ++found;
      CHECK_NEAR(b.cost, a.cost, 1e-9 * (1 + a.cost));
      CHECK_NEAR(atstar::path_length(fast.path()), a.cost, 1e-9 * (1 + a.cost));
      CHECK(test::valid_path(g, fast.path(), s, t));
    }
  }
  CHECK(found > 500);
  CHECK(unreachable > 30);
}

TEST(long_jumps_continue_across_entries) {
  // A corridor far longer than the cap: straight and diagonal jumps chain.
  GridU8 g = GridU8::Ones(40, 90);
  for (int c = 10; c < 80; ++c) g(20, c) = 0;
  for (const int cap : {2, 3, 5, 32767}) {
    const PreparedGrid p(g, 0, cap);
    AStar plain, fast;
    for (const auto& q : std::vector<std::pair<Cell, Cell>>{{{0, 0}, {39, 89}}, {{0, 0}, {0, 89}}, {{39, 0}, {0, 89}},
                                                             {{19, 5}, {21, 85}}, {{5, 0}, {5, 89}}, {{0, 3}, {39, 42}}}) {
      const auto a = plain.search(g, q.first, q.second);
      const auto b = fast.search(p, q.first, q.second);
      CHECK(b.status == SearchStatus::kFound);
      CHECK_NEAR(b.cost, a.cost, 1e-9);
      CHECK(test::valid_path(g, fast.path(), q.first, q.second));
    }
  }
}

TEST(other_modes_search_the_copy) {
  std::mt19937 rng(3);
  const GridU8 g = test::random_grid(rng, 25, 25, 0.2);
  const PreparedGrid p(g);
  AStarOptions four;
  four.diagonal = false;
  AStarOptions cut;
  cut.corner_cutting = true;
  AStar a, b;
  for (int i = 0; i < 25; ++i) {
    const Cell s{i, 0}, t{24 - i, 24};
    if (g(s.row, s.col) == 0 || g(t.row, t.col) == 0) continue;
    for (const AStarOptions& o : {four, cut}) {
      const auto x = a.search(g, s, t, o);
      const auto y = b.search(p, s, t, o);
      CHECK(x.status == y.status);
      CHECK_NEAR(x.cost, y.cost, 1e-12);
      CHECK_EQ(a.path(), b.path());
    }
  }
}

TEST(errors) {
  const GridU8 g = test::grid_from({"..", "#."});
  CHECK_THROWS(PreparedGrid(g, -1), std::invalid_argument, "landmarks");
  CHECK_THROWS(PreparedGrid(g, 65), std::invalid_argument, "landmarks");
  CHECK_THROWS(PreparedGrid(g, 1, 1), std::invalid_argument, "jump_cap");
  CHECK_THROWS(PreparedGrid(GridU8(0, 3)), std::invalid_argument, "empty");
  const PreparedGrid p(g);
  AStar a;
  CHECK_THROWS(a.search(p, Cell{1, 0}, Cell{0, 0}), std::invalid_argument, "start");
  CHECK_THROWS(a.search(p, Cell{0, 0}, Cell{2, 0}), std::out_of_range, "goal");
  CHECK(a.search(p, Cell{0, 0}, Cell{0, 0}).status == SearchStatus::kFound);
  CHECK_EQ(a.path().size(), std::size_t{1});
}

ATSTAR_TEST_MAIN
