#include "atstar/thinning.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace atstar {

namespace {

// Bit i of a neighbourhood code is P(i+2): P2 = N, P3 = NE, P4 = E, P5 = SE,
// P6 = S, P7 = SW, P8 = W, P9 = NW (clockwise from north, north = row - 1).
constexpr int kP2 = 0, kP4 = 2, kP6 = 4, kP8 = 6;

// Zhang-Suen: a walkable P1 is deleted when 2 <= B <= 6 (eq. 8), A = 1
// (eq. 9), and P2*P4*P6 = P4*P6*P8 = 0 in sub-iteration 1 (eqs. 10, 11) or
// P2*P4*P8 = P2*P6*P8 = 0 in sub-iteration 2 (eqs. 13, 14).
std::array<std::array<std::uint8_t, 256>, 2> make_tables() {
  std::array<std::array<std::uint8_t, 256>, 2> t{};
  for (int code = 0; code < 256; ++code) {
    auto p = [code](int bit) { return (code >> bit) & 1; };
    int b = 0, a = 0;
    for (int i = 0; i < 8; ++i) {
      b += p(i);
      a += (p(i) == 0 && p((i + 1) % 8) == 1) ? 1 : 0;  // 0 -> 1 in P2, P3, ..., P9, P2
    }
    const bool common = b >= 2 && b <= 6 && a == 1;
    t[0][static_cast<std::size_t>(code)] =
        common && p(kP2) * p(kP4) * p(kP6) == 0 && p(kP4) * p(kP6) * p(kP8) == 0 ? 1 : 0;
    t[1][static_cast<std::size_t>(code)] =
        common && p(kP2) * p(kP4) * p(kP8) == 0 && p(kP2) * p(kP6) * p(kP8) == 0 ? 1 : 0;
  }
  return t;
}

const std::array<std::array<std::uint8_t, 256>, 2>& tables() {
  static const auto t = make_tables();
  return t;
}

inline unsigned code_at(const std::uint8_t* p, std::ptrdiff_t s) {
  return static_cast<unsigned>(p[-s]) | static_cast<unsigned>(p[-s + 1]) << 1 | static_cast<unsigned>(p[1]) << 2 |
         static_cast<unsigned>(p[s + 1]) << 3 | static_cast<unsigned>(p[s]) << 4 |
         static_cast<unsigned>(p[s - 1]) << 5 | static_cast<unsigned>(p[-1]) << 6 |
         static_cast<unsigned>(p[-s - 1]) << 7;
}

}  // namespace

const std::uint8_t* zhang_suen_table(int sub) {
  if (sub != 0 && sub != 1) throw std::invalid_argument("sub: expected 0 or 1, got " + std::to_string(sub));
  return tables()[static_cast<std::size_t>(sub)].data();
}

KeepKind keep_kind(Cell cell, Eigen::Index rows, Eigen::Index cols) {
  const bool vertical_edge = cell.row == 0 || cell.row == rows - 1;
  const bool horizontal_edge = cell.col == 0 || cell.col == cols - 1;
  if (vertical_edge && horizontal_edge) return KeepKind::kCorner;
  if (vertical_edge || horizontal_edge) return KeepKind::kEdge;
  return KeepKind::kInner;
}

void modify_for_keep(GridU8Ref free, GridU8Ref protect, const Cell* keep, std::size_t count) {
  const Eigen::Index rows = free.rows(), cols = free.cols();
  if (protect.rows() != rows || protect.cols() != cols) {
    throw std::invalid_argument("protect: shape " + std::to_string(protect.rows()) + "x" +
                                std::to_string(protect.cols()) + " differs from the shape of free, " +
                                std::to_string(rows) + "x" + std::to_string(cols));
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!in_bounds(keep[i], rows, cols)) {
      throw std::out_of_range("keep[" + std::to_string(i) + "] " + to_string(keep[i]) +
                              " is outside the grid of shape " + std::to_string(rows) + "x" + std::to_string(cols));
    }
  }
  protect.setZero();
  auto inside = [&](Eigen::Index r, Eigen::Index c) { return r >= 0 && c >= 0 && r < rows && c < cols; };
  // Eq. 15: every kept cell and its 8 neighbours become walkable.
  for (std::size_t i = 0; i < count; ++i)
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc)
        if (inside(keep[i].row + dr, keep[i].col + dc)) free(keep[i].row + dr, keep[i].col + dc) = 1;
  // What must stay on the skeleton: a corner or edge cell itself, an inner cell's ring.
  for (std::size_t i = 0; i < count; ++i) {
    const Cell k = keep[i];
    if (keep_kind(k, rows, cols) != KeepKind::kInner) {
      protect(k.row, k.col) = 1;
      continue;
    }
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc)
        if (dr != 0 || dc != 0) protect(k.row + dr, k.col + dc) = 1;
  }
  // Eqs. 16-18: the new obstacle of each kept cell (never on a protected cell).
  for (std::size_t i = 0; i < count; ++i) {
    const Cell k = keep[i];
    Eigen::Index r = -1, c = -1;
    switch (keep_kind(k, rows, cols)) {
      case KeepKind::kCorner:  // eq. 16 (the paper's "= 1" is a typo for 0, ALGORITHM.md section 7)
        r = k.row == 0 ? 1 : k.row - 1;
        c = k.col == 0 ? 1 : k.col - 1;
        break;
      case KeepKind::kEdge:  // eq. 17: the inward perpendicular neighbour
        if (k.row == 0 && rows > 1) {
          r = 1, c = k.col;
        } else if (k.row == rows - 1 && rows > 1) {
          r = rows - 2, c = k.col;
        } else if (k.col == 0 && cols > 1) {
          r = k.row, c = 1;
        } else if (k.col == cols - 1 && cols > 1) {
          r = k.row, c = cols - 2;
        }
        break;
      case KeepKind::kInner:  // eq. 18: a one-cell hole; Zhang-Suen keeps the ring around it
        r = k.row, c = k.col;
        break;
    }
    if (inside(r, c) && protect(r, c) == 0) free(r, c) = 0;
  }
}

void Thinning::thin(FreeRef free, GridU8Ref out, const Cell* keep, std::size_t count, const ThinningOptions& options) {
  check_grid_shape(free.rows(), free.cols(), "free");
  if (out.rows() != free.rows() || out.cols() != free.cols()) {
    throw std::invalid_argument("out: shape " + std::to_string(out.rows()) + "x" + std::to_string(out.cols()) +
                                " differs from the shape of free, " + std::to_string(free.rows()) + "x" +
                                std::to_string(free.cols()));
  }
  rows_ = static_cast<std::int32_t>(free.rows());
  cols_ = static_cast<std::int32_t>(free.cols());
  stride_ = cols_ + 2;
  const std::size_t padded = static_cast<std::size_t>(rows_ + 2) * static_cast<std::size_t>(stride_);
  image_.assign(padded, 0);
  fixed_.assign(padded, 0);
  blocked_.resize(padded);

  const std::uint8_t* src = free.data();
  Eigen::Index src_stride = free.outerStride();
  if (count > 0) {
    modified_ = free;
    protect_.resize(rows_, cols_);
    modify_for_keep(modified_, protect_, keep, count);
    src = modified_.data();
    src_stride = cols_;
    for (std::int32_t r = 0; r < rows_; ++r)
      for (std::int32_t c = 0; c < cols_; ++c)
        fixed_[static_cast<std::size_t>((r + 1) * stride_ + c + 1)] = protect_(r, c);
  }
  for (std::int32_t r = 0; r < rows_; ++r) {
    const std::uint8_t* row = src + r * src_stride;
    std::uint8_t* dst = image_.data() + (r + 1) * stride_ + 1;
    for (std::int32_t c = 0; c < cols_; ++c) dst[c] = row[c] != 0 ? 1 : 0;
  }
  if (options.fixed_border) {
    for (std::int32_t c = 0; c < cols_; ++c) {
      fixed_[static_cast<std::size_t>(stride_ + c + 1)] = 1;
      fixed_[static_cast<std::size_t>(rows_ * stride_ + c + 1)] = 1;
    }
    for (std::int32_t r = 0; r < rows_; ++r) {
      fixed_[static_cast<std::size_t>((r + 1) * stride_ + 1)] = 1;
      fixed_[static_cast<std::size_t>((r + 1) * stride_ + cols_)] = 1;
    }
  }

  // kAuto: the bitwise method was the fastest on every map of
  // benchmarks/thinning.py, from 50x50 windows to 1024x1024 maps.
  const ThinningMethod method = options.method == ThinningMethod::kAuto ? ThinningMethod::kBitwise : options.method;
  sub_iterations_ = 0;
  evaluations_ = 0;
  switch (method) {
    case ThinningMethod::kFullScan:
      run_full_scan();
      break;
    case ThinningMethod::kBitwise:
      run_bitwise();
      break;
    default:
      run_contour();
  }

  for (std::int32_t r = 0; r < rows_; ++r) {
    const std::uint8_t* row = image_.data() + (r + 1) * stride_ + 1;
    for (std::int32_t c = 0; c < cols_; ++c) out(r, c) = row[c];
  }
}

void Thinning::run_full_scan() {
  // The definition: every walkable cell, every sub-iteration, until a whole
  // pass (both sub-iterations) deletes nothing.
  const auto& t = tables();
  const std::ptrdiff_t s = stride_;
  std::uint8_t* img = image_.data();
  for (bool changed = true; changed;) {
    changed = false;
    for (int sub = 0; sub < 2; ++sub) {
      deleted_.clear();
      for (std::int32_t r = 1; r <= rows_; ++r)
        for (std::int32_t c = 1; c <= cols_; ++c) {
          const std::int32_t i = r * stride_ + c;
          if (!img[i] || fixed_[static_cast<std::size_t>(i)]) continue;
          ++evaluations_;
          if (t[static_cast<std::size_t>(sub)][code_at(img + i, s)]) deleted_.push_back(i);
        }
      for (const std::int32_t i : deleted_) img[i] = 0;
      changed = changed || !deleted_.empty();
      ++sub_iterations_;
    }
  }
}

void Thinning::run_contour() {
  const auto& t = tables();
  const std::ptrdiff_t s = stride_;
  std::uint8_t* img = image_.data();

  // `blocked_` marks the cells that may not be queued: obstacles, padding,
  // fixed cells, deleted cells and cells already queued. One byte answers
  // "queue this neighbour?" when a cell is deleted.
  for (std::size_t i = 0; i < blocked_.size(); ++i) blocked_[i] = static_cast<std::uint8_t>((img[i] ^ 1) | fixed_[i]);

  // Candidates: walkable cells that one of the two tables deletes as they
  // stand. Any other cell can only become deletable when a neighbour goes,
  // and is queued then. A candidate that the current table keeps stays
  // queued only if the other table would delete it as it stands. Only cells
  // with an obstacle among their 8 neighbours can be deleted: rows are
  // screened for those first (a loop the compiler vectorises).
  list_.clear();
  near_.assign(static_cast<std::size_t>(stride_), 0);
  for (std::int32_t r = 1; r <= rows_; ++r) {
    const std::uint8_t* up = img + (r - 1) * s;
    const std::uint8_t* mid = img + r * s;
    const std::uint8_t* down = img + (r + 1) * s;
    std::uint8_t* col_any_obstacle = near_.data();
    for (std::int32_t c = 0; c < stride_; ++c) col_any_obstacle[c] = static_cast<std::uint8_t>((up[c] & mid[c] & down[c]) ^ 1);
    for (std::int32_t c = 1; c <= cols_; ++c) {
      if (!(col_any_obstacle[c - 1] | col_any_obstacle[c] | col_any_obstacle[c + 1])) continue;
      const std::int32_t i = r * stride_ + c;
      if (blocked_[static_cast<std::size_t>(i)]) continue;
      const unsigned code = code_at(img + i, s);
      if (t[0][code] | t[1][code]) {
        list_.push_back(i);
        blocked_[static_cast<std::size_t>(i)] = 1;
      }
    }
  }
  int sub = 0;
  while (!list_.empty()) {
    deleted_.clear();
    next_.clear();
    const auto& table = t[static_cast<std::size_t>(sub)];
    const auto& other = t[static_cast<std::size_t>(sub ^ 1)];
    for (const std::int32_t i : list_) {
      const unsigned code = code_at(img + i, s);
      if (table[code]) {
        deleted_.push_back(i);
      } else if (other[code]) {
        next_.push_back(i);  // the other sub-iteration may delete it as it stands
      } else {
        blocked_[static_cast<std::size_t>(i)] = 0;  // neither can: wait for a neighbour to go
      }
    }
    evaluations_ += static_cast<std::int64_t>(list_.size());
    for (const std::int32_t i : deleted_) img[i] = 0;  // decided on the image as it was: now apply
    for (const std::int32_t i : deleted_) {
      for (const std::ptrdiff_t d : {-s - 1, -s, -s + 1, std::ptrdiff_t{-1}, std::ptrdiff_t{1}, s - 1, s, s + 1}) {
        const std::size_t n = static_cast<std::size_t>(i + d);
        if (!blocked_[n]) {  // deleted cells stay blocked: they were queued
          blocked_[n] = 1;
          next_.push_back(static_cast<std::int32_t>(n));
        }
      }
    }
    std::swap(list_, next_);
    ++sub_iterations_;
    sub ^= 1;
  }
}


// Zhang-Suen on bit planes: bit j of word k of a row is padded column
// 64k + j. For each word, the eight neighbour planes P2..P9 are shifts of the
// rows above, at and below; then, per cell lane:
//   A = 1   exactly one 0 -> 1 transition in P2, P3, ..., P9, P2;
//   B >= 2  given A = 1 the walkable neighbours form one run, so B >= 2
//           exactly when two circularly adjacent neighbours are both walkable;
//   B <= 6  likewise, when two adjacent neighbours are both obstacles;
// and the two products of the sub-iteration (eqs. 10-11 or 13-14).
// A row is evaluated only if it or a row beside it changed in the last two
// sub-iterations: otherwise its cells were all kept by this same table
// before, with the same neighbourhoods.
void Thinning::run_bitwise() {
  const std::int32_t prow = rows_ + 2;
  const std::int32_t words = (stride_ + 63) / 64;
  const std::size_t n = static_cast<std::size_t>(prow) * static_cast<std::size_t>(words);
  bits_.assign(n, 0);
  fixed_bits_.assign(n, 0);
  deletions_.assign(n, 0);
  row_changed_.assign(static_cast<std::size_t>(prow), 0);
  for (std::int32_t r = 1; r <= rows_; ++r) {
    const std::uint8_t* src = image_.data() + r * stride_;
    const std::uint8_t* fix = fixed_.data() + r * stride_;
    std::uint64_t* dst = bits_.data() + static_cast<std::size_t>(r) * words;
    std::uint64_t* fdst = fixed_bits_.data() + static_cast<std::size_t>(r) * words;
    for (std::int32_t c = 1; c <= cols_; ++c) {
      dst[c >> 6] |= static_cast<std::uint64_t>(src[c]) << (c & 63);
      fdst[c >> 6] |= static_cast<std::uint64_t>(fix[c]) << (c & 63);
    }
  }
  // Sub-iteration k is "recent" for a row that changed at k - 1 or k - 2;
  // row_changed_ starts at 0 and sub-iterations count from 1, so every row
  // is evaluated in the first two.
  int idle = 0;  // consecutive sub-iterations without a deletion
  for (std::int32_t k = 1; idle < 2; ++k) {
    const int sub = (k - 1) & 1;
    bool any = false;
    for (std::int32_t r = 1; r <= rows_; ++r) {
      std::uint64_t* del = deletions_.data() + static_cast<std::size_t>(r) * words;
      const std::int32_t recent = std::max(row_changed_[static_cast<std::size_t>(r - 1)],
                                           std::max(row_changed_[static_cast<std::size_t>(r)],
                                                    row_changed_[static_cast<std::size_t>(r + 1)]));
      if (k > 2 && recent < k - 2) {
        for (std::int32_t w = 0; w < words; ++w) del[w] = 0;
        continue;
      }
      const std::uint64_t* up = bits_.data() + static_cast<std::size_t>(r - 1) * words;
      const std::uint64_t* mid = up + words;
      const std::uint64_t* down = mid + words;
      const std::uint64_t* fix = fixed_bits_.data() + static_cast<std::size_t>(r) * words;
      for (std::int32_t w = 0; w < words; ++w) {
        const std::uint64_t m = mid[w];
        if (!m) {
          del[w] = 0;
          continue;
        }
        evaluations_ += 64;
        auto east = [&](const std::uint64_t* row) {  // neighbour at column + 1
          return (row[w] >> 1) | (w + 1 < words ? row[w + 1] << 63 : 0);
        };
        auto west = [&](const std::uint64_t* row) {  // neighbour at column - 1
          return (row[w] << 1) | (w > 0 ? row[w - 1] >> 63 : 0);
        };
        const std::uint64_t p2 = up[w], p3 = east(up), p4 = east(mid), p5 = east(down);
        const std::uint64_t p6 = down[w], p7 = west(down), p8 = west(mid), p9 = west(up);
        const std::uint64_t p[9] = {p2, p3, p4, p5, p6, p7, p8, p9, p2};
        std::uint64_t one = 0, two = 0, ones_pair = 0, zeros_pair = 0;
        for (int i = 0; i < 8; ++i) {
          const std::uint64_t rise = ~p[i] & p[i + 1];
          two |= one & rise;
          one |= rise;
          ones_pair |= p[i] & p[i + 1];
          zeros_pair |= ~(p[i] | p[i + 1]);
        }
        const std::uint64_t products = sub == 0 ? ~(p2 & p4 & p6) & ~(p4 & p6 & p8) : ~(p2 & p4 & p8) & ~(p2 & p6 & p8);
        del[w] = m & ~fix[w] & one & ~two & ones_pair & zeros_pair & products;
      }
    }
    for (std::int32_t r = 1; r <= rows_; ++r) {
      std::uint64_t* row = bits_.data() + static_cast<std::size_t>(r) * words;
      const std::uint64_t* del = deletions_.data() + static_cast<std::size_t>(r) * words;
      std::uint64_t changed = 0;
      for (std::int32_t w = 0; w < words; ++w) {
        row[w] &= ~del[w];
        changed |= del[w];
      }
      if (changed) {
        row_changed_[static_cast<std::size_t>(r)] = k;
        any = true;
      }
    }
    ++sub_iterations_;
    idle = any ? 0 : idle + 1;
  }
  for (std::int32_t r = 1; r <= rows_; ++r) {
    std::uint8_t* dst = image_.data() + r * stride_;
    const std::uint64_t* src = bits_.data() + static_cast<std::size_t>(r) * words;
    for (std::int32_t c = 1; c <= cols_; ++c) dst[c] = static_cast<std::uint8_t>((src[c >> 6] >> (c & 63)) & 1);
  }
}

GridU8 thin(FreeRef free, const std::vector<Cell>& keep, const ThinningOptions& options) {
  check_grid_shape(free.rows(), free.cols(), "free");
  GridU8 out(free.rows(), free.cols());
  Thinning t;
  t.thin(free, out, keep.data(), keep.size(), options);
  return out;
}

}  // namespace atstar
