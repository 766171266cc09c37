#pragma once
// Turns a fuzzer's byte string into a grid and a few numbers.

#include <cstddef>
#include <cstdint>

#include "atstar/types.hpp"

struct FuzzInput {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t pos = 0;
  std::uint8_t byte() { return pos < size ? data[pos++] : 0; }
  std::int32_t small(int lo, int hi) { return lo + static_cast<std::int32_t>(byte() % (hi - lo + 1)); }
  // rows x cols with one bit per cell from the remaining bytes
  atstar::GridU8 grid(int rows, int cols) {
    atstar::GridU8 g(rows, cols);
    std::uint8_t bits = 0;
    for (int i = 0; i < rows * cols; ++i) {
      if (i % 8 == 0) bits = byte();
      g(i / cols, i % cols) = (bits >> (i % 8)) & 1;
    }
    return g;
  }
};
