#pragma once
// A fixed-size array of trivially copyable T whose storage comes zeroed from
// calloc. For large sizes the OS maps zero pages lazily, so a search on a huge
// grid makes resident only the pages it touches (a 20000 x 20000 grid's node
// array is 6.4 GB of address space, a few MB of memory for a short search).

#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>

namespace atstar::detail {

template <class T>
class ZeroedArray {
  static_assert(std::is_trivially_copyable<T>::value, "ZeroedArray holds trivially copyable types");

 public:
  ZeroedArray() = default;
  ZeroedArray(const ZeroedArray&) = delete;
  ZeroedArray& operator=(const ZeroedArray&) = delete;
  ~ZeroedArray() { std::free(data_); }

  /// Drop the contents and hold `n` zeroed elements.
  void reset(std::size_t n) {
    std::free(data_);
    data_ = nullptr;
    size_ = 0;
    if (n == 0) return;
    data_ = static_cast<T*>(std::calloc(n, sizeof(T)));
    if (!data_) throw std::bad_alloc();
    size_ = n;
  }
  void clear() { reset(0); }

  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace atstar::detail
