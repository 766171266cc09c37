// Distance transform and inflation against brute force.

#include "atstar/inflate.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "check.hpp"
#include "grid_helpers.hpp"

using namespace atstar;

TEST(distance_matches_brute_force) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 30), cols = 1 + static_cast<int>(rng() % 30);
    const GridU8 g = test::random_grid(rng, rows, cols, 0.02 + 0.3 * (trial % 4) / 3.0);
    GridF64 d2(rows, cols);
    obstacle_distance_squared(g, d2);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        double best = std::numeric_limits<double>::infinity();
        for (int rr = 0; rr < rows; ++rr)
          for (int cc = 0; cc < cols; ++cc)
            if (!g(rr, cc)) best = std::min(best, double((rr - r) * (rr - r) + (cc - c) * (cc - c)));
        CHECK_EQ(d2(r, c), best);
      }
  }
}

TEST(inflate_exact_radius) {
  GridU8 g(9, 9);
  g.setOnes();
  g(4, 4) = 0;
  GridU8 out(9, 9);
  inflate(g, 2.0, out);
  // cells within distance 2 of (4, 4) are blocked: 13 cells of the disc
  CHECK_EQ(int((out.array() == 0).count()), 13);
  CHECK_EQ(int(out(4, 6)), 0);
  CHECK_EQ(int(out(5, 6)), 1);  // sqrt(5) > 2
  inflate(g, 0.0, out);
  CHECK(out == g);
  CHECK_THROWS(inflate(g, -1.0, out), std::invalid_argument, "radius");
  CHECK_THROWS(inflate(g, NAN, out), std::invalid_argument, "radius");
  GridU8 all(3, 4);
  all.setOnes();
  GridU8 out2(3, 4);
  inflate(all, 5.0, out2);
  CHECK(out2 == all);  // no obstacle: nothing to grow
}

ATSTAR_TEST_MAIN
