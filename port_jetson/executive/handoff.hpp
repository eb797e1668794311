#pragma once
// Handoff between the executive's threads without allocation: LatestValue keeps the newest copy
// of a small value behind a lock held only for the copy; SpscRing is a fixed-capacity
// single-producer single-consumer queue whose producer never waits (a full ring drops and counts).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>

namespace dodge::onboard {

template <typename T>
class LatestValue {
 public:
  void publish(const T& value) {
    std::lock_guard<std::mutex> lock(mutex_);
    value_ = value;
    ++version_;
  }
  // False while nothing was published.
  bool read(T& out) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (version_ == 0) return false;
    out = value_;
    return true;
  }
  std::uint64_t version() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return version_;
  }

 private:
  mutable std::mutex mutex_;
  T value_{};
  std::uint64_t version_ = 0;
};

template <typename T, std::size_t N>
class SpscRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two");

 public:
  // Producer: the slot to fill, or nullptr when the ring is full (the item is dropped).
  T* begin_push() {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= N) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return nullptr;
    }
    return &slots_[head & (N - 1)];
  }
  void end_push() { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }
  bool push(const T& value) {
    T* slot = begin_push();
    if (slot == nullptr) return false;
    *slot = value;
    end_push();
    return true;
  }

  // Consumer: the oldest item, or nullptr when empty; pop() releases it.
  const T* front() const {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[tail & (N - 1)];
  }
  void pop() { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::array<T, N> slots_{};
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace dodge::onboard
