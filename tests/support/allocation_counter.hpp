#pragma once
// Counts heap allocations so tests can prove the core allocates nothing after construction.
// Global operator new/delete are replaced, and malloc/calloc/realloc/aligned_alloc/
// posix_memalign are wrapped at link time (-Wl,--wrap=...), so an allocation by Eigen, by the
// standard library or by core code is counted however it is made.
#include <Eigen/Core>
#include <catch2/catch.hpp>

namespace dodge::test {

struct AllocationCounts {
  long operator_new = 0;  // calls of any global operator new
  long malloc_family = 0; // calls of malloc, calloc, realloc, aligned_alloc, posix_memalign
  long total() const { return operator_new + malloc_family; }
};

// Counts allocations made on any thread between construction and stop().
// Also forbids Eigen heap use (EIGEN_RUNTIME_NO_MALLOC): in a debug build Eigen then asserts.
class AllocationScope {
 public:
  AllocationScope();
  ~AllocationScope();
  AllocationCounts stop();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;

 private:
  bool stopped_ = false;
};

}  // namespace dodge::test

// REQUIRE_NO_ALLOCATIONS({ code; }): the code makes no heap allocation. Put no Catch2 assertion
// inside the block (Catch itself allocates); assert on the results after it.
#define REQUIRE_NO_ALLOCATIONS(...)                                   \
  do {                                                                \
    ::dodge::test::AllocationCounts dodge_counts_;                     \
    {                                                                 \
      ::dodge::test::AllocationScope dodge_scope_;                     \
      __VA_ARGS__;                                                    \
      dodge_counts_ = dodge_scope_.stop();                            \
    }                                                                 \
    INFO("operator new calls: " << dodge_counts_.operator_new          \
         << ", malloc-family calls: " << dodge_counts_.malloc_family); \
    REQUIRE(dodge_counts_.total() == 0);                              \
  } while (false)
