#pragma once
// FixedVector<T, N>: a vector with compile-time capacity N and no heap. The one container core
// uses. Growth is checked: push_back returns false when full and changes nothing.
#include <cassert>
#include <cstddef>

namespace dodge {

template <typename T, int N>
class FixedVector {
  static_assert(N > 0, "FixedVector needs a positive capacity");

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  static constexpr int capacity() { return N; }
  int size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }

  // Appends a copy of value; false (and no change) when the vector is full.
  bool push_back(const T& value) {
    if (size_ == N) return false;
    items_[size_++] = value;
    return true;
  }
  // Removes the last element; false when empty.
  bool pop_back() {
    if (size_ == 0) return false;
    --size_;
    return true;
  }
  // Removes element i keeping the order of the others; false when i is out of range.
  bool erase_at(int i) {
    if (i < 0 || i >= size_) return false;
    for (int k = i + 1; k < size_; ++k) items_[k - 1] = items_[k];
    --size_;
    return true;
  }
  // Sets the size to n (new elements are value-initialised); false when n is outside [0, N].
  bool resize(int n) {
    if (n < 0 || n > N) return false;
    for (int k = size_; k < n; ++k) items_[k] = T{};
    size_ = n;
    return true;
  }
  void clear() { size_ = 0; }

  T& operator[](int i) {
    assert(i >= 0 && i < size_);
    return items_[i];
  }
  const T& operator[](int i) const {
    assert(i >= 0 && i < size_);
    return items_[i];
  }
  T& back() {
    assert(size_ > 0);
    return items_[size_ - 1];
  }
  const T& back() const {
    assert(size_ > 0);
    return items_[size_ - 1];
  }

  iterator begin() { return items_; }
  iterator end() { return items_ + size_; }
  const_iterator begin() const { return items_; }
  const_iterator end() const { return items_ + size_; }
  T* data() { return items_; }
  const T* data() const { return items_; }

 private:
  T items_[N]{};
  int size_ = 0;
};

}  // namespace dodge
