#pragma once
// The open list of Jump Point Search on an array (internal to the core): a
// bucket queue on fixed-point f (see kFixedStraight in moves.hpp).
//
// f never decreases from one pop to the next (consistent heuristic), and the
// f values of the entries waiting lie a few cells at most beyond the current
// one, so a key goes to the bucket (key >> shift) of a ring of kBuckets; a key
// beyond the ring waits in an overflow list until the ring reaches it. Each
// bucket is a vector (its entries contiguous when they are taken out); a
// bitmap finds the next non-empty bucket. A pop takes the entries of the
// smallest key of that bucket as the "level".
//
// Ties on f are ordered by QueueEntry::tie, smallest first. The level is
// sorted so that its back is the best. A child with the current f has a
// smaller tie than every entry left in the level (a larger g, so a smaller h),
// so it goes in within the last few positions. Entries are passed as their
// two words: an entry stored as two 8-byte halves and reloaded as one 16-byte
// value would stall on store forwarding.
//
// Every vector keeps its capacity: a query allocates only where it needs more
// room than an earlier query of the workspace did.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "atstar/detail/monotone_queue.hpp"

namespace atstar::detail {

class BucketQueue {
 public:
  static constexpr int kBuckets = 1024;

  /// Start a search: keys >> shift index the buckets, and no key pushed will
  /// be smaller than `first_key`.
  void clear(int shift, std::uint64_t first_key) {
    for (int w = 0; w < kBuckets / 64; ++w) {
      for (std::uint64_t bits = used_[w]; bits; bits &= bits - 1) buckets_[w * 64 + __builtin_ctzll(bits)].clear();
      used_[w] = 0;
    }
    level_size_ = 0;
    overflow_.clear();
    pending_ = 0;
    shift_ = shift;
    cur_ = first_key >> shift;
    last_ = ~std::uint64_t{0};
    overflow_min_ = ~std::uint64_t{0};
    if (buckets_.empty()) buckets_.resize(kBuckets);
  }
  /// Push an entry given as its two words (which keeps it in registers: an
  /// entry stored as two words and reloaded as one 16-byte value would stall
  /// on store forwarding).
  __attribute__((always_inline)) void push(std::uint64_t key, std::uint64_t tie) {
    if (key == last_) {  // keep the level's back the best
      if (level_size_ == level_.size()) level_.resize(2 * level_.size() + 64);
      QueueEntry* level = level_.data();
      std::size_t i = level_size_++;
      while (i > 0 && tie > level[i - 1].tie) {
        level[i] = level[i - 1];
        --i;
      }
      level[i].key = key;
      level[i].tie = tie;
      return;
    }
    ++pending_;
    const std::uint64_t b = key >> shift_;
    if (__builtin_expect(b - cur_ >= kBuckets, 0)) {
      overflow_.push_back(QueueEntry{key, tie});
      if (key < overflow_min_) overflow_min_ = key;
      return;
    }
    const std::uint32_t slot = static_cast<std::uint32_t>(b & (kBuckets - 1));
    std::vector<QueueEntry>& bucket = buckets_[slot];
    bucket.emplace_back();
    bucket.back().key = key;
    bucket.back().tie = tie;
    used_[slot >> 6] |= std::uint64_t{1} << (slot & 63);
  }

  /// Remove the best entry into `out`, or return false when the queue is
  /// empty. When a new level is formed, entries whose node `stale(node)` says
  /// is done already (a better entry of it was popped) are dropped.
  template <class Stale>
  bool pop(QueueEntry& out, Stale&& stale) {
    while (level_size_ == 0) {
      if (pending_ == 0) return false;
      refill(stale);
    }
    out = level_[--level_size_];
    return true;
  }
 private:
  // Distance (in buckets) from cur_ to the first non-empty bucket, or kBuckets.
  int first_used() const {
    const int start = static_cast<int>(cur_ & (kBuckets - 1));
    int word = start >> 6;
    std::uint64_t bits = used_[word] & (~std::uint64_t{0} << (start & 63));
    for (int scanned = 0; scanned <= kBuckets / 64; ++scanned) {
      if (bits != 0) {
        const int slot = word * 64 + __builtin_ctzll(bits);
        return (slot - start) & (kBuckets - 1);
      }
      word = (word + 1) & (kBuckets / 64 - 1);
      bits = used_[word];
    }
    return kBuckets;
  }
  // Move the overflow entries that fit in the ring from cur_ into their buckets.
  void drain_overflow() {
    std::size_t kept = 0;
    std::uint64_t min = ~std::uint64_t{0};
    for (const QueueEntry& e : overflow_) {
      const std::uint64_t b = e.key >> shift_;
      if (b - cur_ < kBuckets) {
        const std::uint32_t slot = static_cast<std::uint32_t>(b & (kBuckets - 1));
        buckets_[slot].push_back(e);
        used_[slot >> 6] |= std::uint64_t{1} << (slot & 63);
      } else {
        overflow_[kept++] = e;
        if (e.key < min) min = e.key;
      }
    }
    overflow_.resize(kept);
    overflow_min_ = min;
  }
  template <class Stale>
  void refill(Stale&& stale) {
    int d = first_used();
    if (!overflow_.empty() && (d == kBuckets || (overflow_min_ >> shift_) < cur_ + static_cast<std::uint64_t>(d))) {
      if (d == kBuckets) cur_ = overflow_min_ >> shift_;  // the ring is empty: restart it at the overflow
      drain_overflow();
      d = first_used();
    }
    cur_ += static_cast<std::uint64_t>(d);
    const std::uint32_t slot = static_cast<std::uint32_t>(cur_ & (kBuckets - 1));
    // The smallest key of the bucket becomes the level; the other keys stay.
    std::vector<QueueEntry>& bucket = buckets_[slot];
    QueueEntry* const items = bucket.data();
    const std::size_t count = bucket.size();
    std::uint64_t m = ~std::uint64_t{0};
    for (std::size_t i = 0; i < count; ++i) m = std::min(m, items[i].key);
    if (level_.size() < count) level_.resize(count + 64);
    QueueEntry* const level = level_.data();
    std::size_t n = 0, kept = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const QueueEntry e = items[i];
      if (e.key == m) {
        --pending_;
        if (!stale(e.node())) level[n++] = e;
      } else {
        items[kept++] = e;
      }
    }
    bucket.resize(kept);
    if (kept == 0) used_[slot >> 6] &= ~(std::uint64_t{1} << (slot & 63));
    last_ = m;
    level_size_ = n;
    // Sort the new level so that its back is the best (the smallest tie).
    if (n <= 32) {
      for (std::size_t i = 1; i < n; ++i) {
        const QueueEntry e = level[i];
        std::size_t j = i;
        while (j > 0 && e.tie > level[j - 1].tie) { level[j] = level[j - 1]; --j; }
        level[j] = e;
      }
    } else {
      std::sort(level, level + n, [](const QueueEntry& a, const QueueEntry& b) { return a.tie > b.tie; });
    }
  }
  std::vector<std::vector<QueueEntry>> buckets_;
  std::vector<QueueEntry> level_;  // level_size_ entries in use
  std::vector<QueueEntry> overflow_;
  std::size_t level_size_ = 0;
  std::uint64_t used_[kBuckets / 64] = {};  // bit per bucket: not empty
  std::size_t pending_ = 0;  // entries in the buckets and the overflow
  int shift_ = 0;
  std::uint64_t cur_ = 0;  // bucket number (key >> shift) of the last level
  std::uint64_t last_ = ~std::uint64_t{0};  // key of the current level
  std::uint64_t overflow_min_ = ~std::uint64_t{0};
};
}  // namespace atstar::detail
