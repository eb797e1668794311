#include "support/allocation_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_operator_new{0};
std::atomic<long> g_malloc_family{0};

void note_malloc() {
  if (g_counting.load(std::memory_order_relaxed)) g_malloc_family.fetch_add(1, std::memory_order_relaxed);
}
void note_new() {
  if (g_counting.load(std::memory_order_relaxed)) g_operator_new.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// Link-time wrappers: with -Wl,--wrap=malloc every call of malloc in the linked objects goes to
// __wrap_malloc, and __real_malloc is the C library's.
extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void __real_free(void* p);
void* __real_aligned_alloc(std::size_t alignment, std::size_t size);
int __real_posix_memalign(void** p, std::size_t alignment, std::size_t size);

void* __wrap_malloc(std::size_t size) {
  note_malloc();
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  note_malloc();
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  note_malloc();
  return __real_realloc(p, size);
}
void __wrap_free(void* p) { __real_free(p); }
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size) {
  note_malloc();
  return __real_aligned_alloc(alignment, size);
}
int __wrap_posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  note_malloc();
  return __real_posix_memalign(p, alignment, size);
}
}

namespace {
void* counted_new(std::size_t size) {
  note_new();
  if (size == 0) size = 1;
  void* p = __real_malloc(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* counted_new_aligned(std::size_t size, std::size_t alignment) {
  note_new();
  if (size == 0) size = 1;
  void* p = nullptr;
  if (__real_posix_memalign(&p, alignment < sizeof(void*) ? sizeof(void*) : alignment, size) != 0)
    throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  note_new();
  return __real_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  note_new();
  return __real_malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return counted_new_aligned(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return counted_new_aligned(size, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { __real_free(p); }
void operator delete[](void* p) noexcept { __real_free(p); }
void operator delete(void* p, std::size_t) noexcept { __real_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __real_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __real_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __real_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __real_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __real_free(p); }

namespace dodge::test {

AllocationScope::AllocationScope() {
  g_operator_new = 0;
  g_malloc_family = 0;
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  g_counting = true;
}

AllocationCounts AllocationScope::stop() {
  g_counting = false;
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  stopped_ = true;
  AllocationCounts counts;
  counts.operator_new = g_operator_new.load();
  counts.malloc_family = g_malloc_family.load();
  return counts;
}

AllocationScope::~AllocationScope() {
  if (!stopped_) stop();
}

}  // namespace dodge::test
