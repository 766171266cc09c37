#pragma once
// Straight-line scans for Jump Point Search, 64 cells at a time (internal to
// the core).
//
// For every line of cells (a row, or a column) and both directions along it,
// an "event" bit marks each cell where a straight jump must stop: the cell is
// blocked, or it has a forced neighbour (a side cell walkable while the side
// cell one step back is blocked; no corner cutting). A scan is then one word
// load, a mask and a bit search per 64 cells.
//
// The words are built lazily for 64 x 64 blocks of the grid, at most once per
// block and query (stamped with the query's generation, never cleared): rows
// by packing bytes, columns by transposing the block's 64 x 64 bit matrix.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "atstar/detail/zeroed_array.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace atstar::detail {

class JumpWords {
 public:
  /// Size the tables for a rows x cols grid (drops all contents).
  void reset(std::int32_t rows, std::int32_t cols) {
    rows_ = rows;
    cols_ = cols;
    words_per_row_ = (cols + 63) / 64;
    words_per_col_ = (rows + 63) / 64;
    row_lines_.reset(static_cast<std::size_t>(rows) * static_cast<std::size_t>(words_per_row_));
    col_lines_.reset(static_cast<std::size_t>(cols) * static_cast<std::size_t>(words_per_col_));
    stamps_.reset(static_cast<std::size_t>(words_per_row_) * static_cast<std::size_t>(words_per_col_));
  }

  /// Start a query on `data` (row-major bytes, nonzero = walkable) with a
  /// generation stamp that differs from every earlier query's.
  void begin(const std::uint8_t* data, std::ptrdiff_t stride, std::uint32_t gen) {
    data_ = data;
    stride_ = stride;
    gen_ = gen;
  }

  /// Forget every stamp (when the generation counter wraps).
  void clear_stamps() {
    for (std::uint32_t& s : stamps_) s = 0;
  }

  // Each scan starts at a cell inside the grid and returns the position along
  // the line of the first event cell from the start (inclusive) that is
  // walkable, i.e. a jump point or the goal (`goal` is its position on this
  // line, or -1), or -1 when the first event is a blocked cell or the edge.

  /// Along row r toward larger columns, from column c.
  std::int32_t east(std::int32_t r, std::int32_t c, std::int32_t goal) {
    return forward([&](std::int32_t k) { return row_line(r, k); }, words_per_row_, c, goal);
  }
  /// Along row r toward smaller columns, from column c.
  std::int32_t west(std::int32_t r, std::int32_t c, std::int32_t goal) {
    return backward([&](std::int32_t k) { return row_line(r, k); }, c, goal);
  }
  /// Along column c toward larger rows, from row r.
  std::int32_t south(std::int32_t r, std::int32_t c, std::int32_t goal) {
    return forward([&](std::int32_t k) { return col_line(c, k); }, words_per_col_, r, goal);
  }
  /// Along column c toward smaller rows, from row r.
  std::int32_t north(std::int32_t r, std::int32_t c, std::int32_t goal) {
    return backward([&](std::int32_t k) { return col_line(c, k); }, r, goal);
  }

 private:
  struct Line {
    std::uint64_t free;  // walkable cells
    std::uint64_t pos;   // events moving toward larger positions
    std::uint64_t neg;   // events moving toward smaller positions
  };

  static std::uint64_t up_to(int bit) {  // bits 0..bit
    return bit == 63 ? ~std::uint64_t{0} : (std::uint64_t{1} << (bit + 1)) - 1;
  }

  // Scan a line (words line(0) .. line(words - 1)) toward larger positions from `start`.
  template <class LineOf>
  static std::int32_t forward(LineOf&& line_of, std::int32_t words, std::int32_t start, std::int32_t goal) {
    std::int32_t k = start >> 6;
    const Line* line = line_of(k);
    std::uint64_t ev = line->pos & (~std::uint64_t{0} << (start & 63));
    if (goal >= start && (goal >> 6) == k) ev |= std::uint64_t{1} << (goal & 63);
    while (ev == 0) {
      if (++k == words) return -1;
      line = line_of(k);
      ev = line->pos;
      if (goal >= 0 && (goal >> 6) == k) ev |= std::uint64_t{1} << (goal & 63);
    }
    const int bit = __builtin_ctzll(ev);
    return ((line->free >> bit) & 1) ? k * 64 + bit : -1;
  }

  // Scan a line toward smaller positions from `start`.
  template <class LineOf>
  static std::int32_t backward(LineOf&& line_of, std::int32_t start, std::int32_t goal) {
    std::int32_t k = start >> 6;
    const Line* line = line_of(k);
    std::uint64_t ev = line->neg & up_to(start & 63);
    if (goal >= 0 && goal <= start && (goal >> 6) == k) ev |= std::uint64_t{1} << (goal & 63);
    while (ev == 0) {
      if (k-- == 0) return -1;
      line = line_of(k);
      ev = line->neg;
      if (goal >= 0 && (goal >> 6) == k) ev |= std::uint64_t{1} << (goal & 63);
    }
    const int bit = 63 - __builtin_clzll(ev);
    return ((line->free >> bit) & 1) ? k * 64 + bit : -1;
  }

  const Line* row_line(std::int32_t r, std::int32_t k) {
    ensure(r >> 6, k);
    return &row_lines_[static_cast<std::size_t>(r) * static_cast<std::size_t>(words_per_row_) +
                       static_cast<std::size_t>(k)];
  }
  const Line* col_line(std::int32_t c, std::int32_t k) {
    ensure(k, c >> 6);
    return &col_lines_[static_cast<std::size_t>(c) * static_cast<std::size_t>(words_per_col_) +
                       static_cast<std::size_t>(k)];
  }
  void ensure(std::int32_t br, std::int32_t bc) {
    std::uint32_t& stamp =
        stamps_[static_cast<std::size_t>(br) * static_cast<std::size_t>(words_per_row_) + static_cast<std::size_t>(bc)];
    if (stamp != gen_) {
      build(br, bc);
      stamp = gen_;
    }
  }

  bool cell(std::int32_t r, std::int32_t c) const {
    return static_cast<std::uint32_t>(r) < static_cast<std::uint32_t>(rows_) &&
           static_cast<std::uint32_t>(c) < static_cast<std::uint32_t>(cols_) && data_[r * stride_ + c] != 0;
  }

  // Bit i set when byte i of p[0..n) is nonzero (n <= 64); reads only p[0..n).
  static std::uint64_t pack(const std::uint8_t* p, int n) {
    std::uint64_t bits = 0;
    int i = 0;
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    for (; i + 16 <= n; i += 16) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i));
      const unsigned zeros = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero)));
      bits |= static_cast<std::uint64_t>(~zeros & 0xffffu) << i;
    }
#endif
    for (; i < n; ++i) bits |= static_cast<std::uint64_t>(p[i] != 0) << i;
    return bits;
  }

  // In-place transpose of a 64 x 64 bit matrix: bit j of m[i] <-> bit i of m[j].
  static void transpose(std::uint64_t m[64]) {
    std::uint64_t mask = 0x00000000ffffffffull;
    for (int width = 32; width != 0; width >>= 1, mask ^= mask << width) {
      for (int i = 0; i < 64; i = (i + width + 1) & ~width) {
        const std::uint64_t t = ((m[i] >> width) ^ m[i + width]) & mask;
        m[i] ^= t << width;
        m[i + width] ^= t;
      }
    }
  }

  void build(std::int32_t br, std::int32_t bc) {
    const std::int32_t r0 = 64 * br, c0 = 64 * bc;
    const int nr = std::min(64, rows_ - r0), nc = std::min(64, cols_ - c0);
    // Rows r0 - 1 .. r0 + 64 at columns c0 .. c0 + 63, and the cells just
    // left (c0 - 1) and right (c0 + 64) of them; 0 outside the grid.
    std::uint64_t w[66], left = 0, right = 0, left_out[2], right_out[2];
    for (int i = 0; i < 66; ++i) {
      const std::int32_t r = r0 - 1 + i;
      const bool inside = static_cast<std::uint32_t>(r) < static_cast<std::uint32_t>(rows_);
      w[i] = inside ? pack(data_ + r * stride_ + c0, nc) : 0;
      const std::uint64_t l = cell(r, c0 - 1), rt = cell(r, c0 + 64);
      if (i == 0 || i == 65) {
        left_out[i == 65] = l;
        right_out[i == 65] = rt;
      } else {
        left |= l << (i - 1);
        right |= rt << (i - 1);
      }
    }
    const std::uint64_t prev_left = left_out[0], next_left = left_out[1];
    const std::uint64_t prev_right = right_out[0], next_right = right_out[1];
    // Cell left / right of row r0 - 1 + k (k = 0..65, the index into w).
    auto left_of = [&](int k) -> std::uint64_t { return k == 0 ? prev_left : k == 65 ? next_left : (left >> (k - 1)) & 1; };
    auto right_of = [&](int k) -> std::uint64_t {
      return k == 0 ? prev_right : k == 65 ? next_right : (right >> (k - 1)) & 1;
    };
    for (int i = 0; i < nr; ++i) {
      // Side rows a (r - 1) and b (r + 1); the side cell one step back is
      // column c - 1 moving east and c + 1 moving west.
      const std::uint64_t a = w[i], s = w[i + 1], b = w[i + 2];
      const std::uint64_t east = (a & ~((a << 1) | left_of(i))) | (b & ~((b << 1) | left_of(i + 2)));
      const std::uint64_t west = (a & ~((a >> 1) | (right_of(i) << 63))) | (b & ~((b >> 1) | (right_of(i + 2) << 63)));
      Line& line = row_lines_[static_cast<std::size_t>(r0 + i) * static_cast<std::size_t>(words_per_row_) +
                              static_cast<std::size_t>(bc)];
      line.free = s;
      line.pos = ~s | east;
      line.neg = ~s | west;
    }
    // Columns: transpose the block's rows. t[j] holds column c0 + j, bit i = row r0 + i.
    std::uint64_t t[64];
    std::copy(w + 1, w + 65, t);
    transpose(t);
    const std::uint64_t above = w[0], below = w[65];  // rows r0 - 1 and r0 + 64
    for (int j = 0; j < nc; ++j) {
      const std::uint64_t x = j == 0 ? left : t[j - 1];       // column c - 1
      const std::uint64_t y = j + 1 == 64 ? right : t[j + 1];  // column c + 1 (0 past the grid's edge)
      const std::uint64_t x_above = j == 0 ? prev_left : (above >> (j - 1)) & 1;
      const std::uint64_t x_below = j == 0 ? next_left : (below >> (j - 1)) & 1;
      const std::uint64_t y_above = j + 1 == 64 ? prev_right : (above >> (j + 1)) & 1;
      const std::uint64_t y_below = j + 1 == 64 ? next_right : (below >> (j + 1)) & 1;
      const std::uint64_t south = (x & ~((x << 1) | x_above)) | (y & ~((y << 1) | y_above));
      const std::uint64_t north = (x & ~((x >> 1) | (x_below << 63))) | (y & ~((y >> 1) | (y_below << 63)));
      const std::uint64_t s = t[j];
      Line& line = col_lines_[static_cast<std::size_t>(c0 + j) * static_cast<std::size_t>(words_per_col_) +
                              static_cast<std::size_t>(br)];
      line.free = s;
      line.pos = ~s | south;
      line.neg = ~s | north;
    }
  }

  ZeroedArray<Line> row_lines_, col_lines_;
  ZeroedArray<std::uint32_t> stamps_;
  const std::uint8_t* data_ = nullptr;
  std::ptrdiff_t stride_ = 0;
  std::int32_t rows_ = 0, cols_ = 0;
  std::int32_t words_per_row_ = 0, words_per_col_ = 0;
  std::uint32_t gen_ = 0;
};

}  // namespace atstar::detail
