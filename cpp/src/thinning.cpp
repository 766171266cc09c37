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
  queued_.assign(padded, 0);
  misses_.assign(padded, 0);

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

  run(options.full_scan);

  for (std::int32_t r = 0; r < rows_; ++r) {
    const std::uint8_t* row = image_.data() + (r + 1) * stride_ + 1;
    for (std::int32_t c = 0; c < cols_; ++c) out(r, c) = row[c];
  }
}

void Thinning::run(bool full_scan) {
  const auto& t = tables();
  const std::ptrdiff_t s = stride_;
  std::uint8_t* img = image_.data();
  sub_iterations_ = 0;
  evaluations_ = 0;

  if (full_scan) {
    // The definition: every walkable cell, every sub-iteration, until a
    // whole pass (both sub-iterations) deletes nothing.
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
    return;
  }

  // Candidates: walkable cells that one of the two tables deletes as they
  // stand. Any other cell can only become deletable when a neighbour goes,
  // and is queued then.
  list_.clear();
  for (std::int32_t r = 1; r <= rows_; ++r)
    for (std::int32_t c = 1; c <= cols_; ++c) {
      const std::int32_t i = r * stride_ + c;
      if (!img[i] || fixed_[static_cast<std::size_t>(i)]) continue;
      const unsigned code = code_at(img + i, s);
      if (t[0][code] | t[1][code]) {
        list_.push_back(i);
        queued_[static_cast<std::size_t>(i)] = 1;
      }
    }
  int sub = 0;
  while (!list_.empty()) {
    deleted_.clear();
    const auto& table = t[static_cast<std::size_t>(sub)];
    for (const std::int32_t i : list_) {
      if (table[code_at(img + i, s)]) {
        deleted_.push_back(i);
      } else {
        ++misses_[static_cast<std::size_t>(i)];
      }
    }
    evaluations_ += static_cast<std::int64_t>(list_.size());
    for (const std::int32_t i : deleted_) img[i] = 0;  // decided on the image as it was: now apply
    for (const std::int32_t i : deleted_) {
      for (const std::ptrdiff_t d : {-s - 1, -s, -s + 1, std::ptrdiff_t{-1}, std::ptrdiff_t{1}, s - 1, s, s + 1}) {
        const std::size_t n = static_cast<std::size_t>(i + d);
        if (!img[n] || fixed_[n]) continue;  // the padding is 0, so it is never queued
        misses_[n] = 0;
        if (!queued_[n]) {
          queued_[n] = 1;
          list_.push_back(static_cast<std::int32_t>(n));
        }
      }
    }
    // Drop deleted cells and cells kept by both sub-iterations in a row with
    // an unchanged neighbourhood: they cannot change until a neighbour does.
    std::size_t kept = 0;
    for (const std::int32_t i : list_) {
      const std::size_t u = static_cast<std::size_t>(i);
      if (img[u] && misses_[u] < 2) {
        list_[kept++] = i;
      } else {
        queued_[u] = 0;
        misses_[u] = 0;
      }
    }
    list_.resize(kept);
    ++sub_iterations_;
    sub ^= 1;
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
