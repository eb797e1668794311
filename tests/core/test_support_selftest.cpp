// The test support must itself be able to fail: an allocation is counted, a difference found.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <memory>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/determinism.hpp"

using dodge::test::AllocationScope;

namespace {
// Keep the optimiser from removing allocations whose results are unused.
void* volatile g_sink;
}

TEST_CASE("the allocation counter sees operator new") {
  AllocationScope scope;
  auto p = std::make_unique<int>(3);
  g_sink = p.get();
  const auto counts = scope.stop();
  REQUIRE(counts.operator_new == 1);
}

TEST_CASE("the allocation counter sees malloc and calloc") {
  AllocationScope scope;
  void* a = std::malloc(32);
  void* b = std::calloc(4, 8);
  g_sink = a;
  g_sink = b;
  const auto counts = scope.stop();
  std::free(a);
  std::free(b);
  REQUIRE(counts.malloc_family == 2);
}

TEST_CASE("the allocation counter sees a std::vector growing") {
  AllocationScope scope;
  std::vector<double> v;
  for (int i = 0; i < 100; ++i) v.push_back(i);
  g_sink = v.data();
  const auto counts = scope.stop();
  REQUIRE(counts.total() >= 1);
}

TEST_CASE("the allocation counter counts nothing for stack work") {
  double sum = 0.0;
  REQUIRE_NO_ALLOCATIONS({
    Eigen::Matrix<double, 9, 9> m = Eigen::Matrix<double, 9, 9>::Identity();
    for (int i = 0; i < 10; ++i) m = m * 1.01;
    sum = m.trace();
  });
  REQUIRE(sum > 9.0);
}

TEST_CASE("the determinism helper finds a difference") {
  int calls = 0;
  const long at = dodge::test::run_twice_first_difference([&](dodge::test::ByteRecorder& rec) {
    rec.add(1.0);
    rec.add(static_cast<double>(calls++));  // differs on the second run
  });
  REQUIRE(at >= 8);  // inside the second double
  REQUIRE(at < 16);
  const long same = dodge::test::run_twice_first_difference(
      [](dodge::test::ByteRecorder& rec) { rec.add(Eigen::Vector3d(1, 2, 3)); });
  REQUIRE(same == -1);
}
