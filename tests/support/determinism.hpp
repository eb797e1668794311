#pragma once
// Determinism helper: run a computation twice from identical state and compare what it
// recorded byte for byte. The callable builds its own state (so both runs start equal) and
// records every output it wants compared into a ByteRecorder.
#include <Eigen/Core>
#include <cstddef>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include <catch2/catch.hpp>

namespace dodge::test {

class ByteRecorder {
 public:
  // Scalars and enums; Eigen matrices below. Structs are not accepted: padding is not data.
  template <typename T,
            typename = std::enable_if_t<std::is_arithmetic<T>::value || std::is_enum<T>::value>>
  void add(const T& value) {
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <typename Derived>
  void add(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) add(static_cast<double>(m(i, j)));
  }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  std::vector<unsigned char> bytes_;
};

// Index of the first differing byte, or -1 when a and b are identical (sizes included).
inline long first_difference(const ByteRecorder& a, const ByteRecorder& b) {
  const auto& x = a.bytes();
  const auto& y = b.bytes();
  const std::size_t n = x.size() < y.size() ? x.size() : y.size();
  for (std::size_t i = 0; i < n; ++i)
    if (x[i] != y[i]) return static_cast<long>(i);
  return x.size() == y.size() ? -1 : static_cast<long>(n);
}

template <typename Run>
long run_twice_first_difference(Run&& run) {
  ByteRecorder first, second;
  run(first);
  run(second);
  return first_difference(first, second);
}

}  // namespace dodge::test

// REQUIRE_DETERMINISTIC([&](dodge::test::ByteRecorder& rec) { ...; rec.add(out); }): the callable
// records the same bytes on two runs, and recorded something.
#define REQUIRE_DETERMINISTIC(callable)                                          \
  do {                                                                           \
    ::dodge::test::ByteRecorder dodge_a_, dodge_b_;                               \
    auto&& dodge_run_ = (callable);                                              \
    dodge_run_(dodge_a_);                                                        \
    dodge_run_(dodge_b_);                                                        \
    REQUIRE_FALSE(dodge_a_.bytes().empty());                                     \
    const long dodge_at_ = ::dodge::test::first_difference(dodge_a_, dodge_b_);   \
    INFO("first differing byte: " << dodge_at_ << " of " << dodge_a_.bytes().size()); \
    REQUIRE(dodge_at_ == -1);                                                    \
  } while (false)
