#include "allocation_counter.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define ARM_COUNT_C_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ARM_COUNT_C_ALLOCATIONS 0
#endif
#endif
#ifndef ARM_COUNT_C_ALLOCATIONS
#define ARM_COUNT_C_ALLOCATIONS 1
#endif

namespace {

thread_local int64_t tl_allocations = 0;
thread_local size_t tl_largest = 0;
thread_local int tl_counting = 0;

inline void noteAllocation(size_t size) {
  if (tl_counting == 0) return;
  ++tl_allocations;
  tl_largest = std::max(tl_largest, size);
}

}  // namespace

#if ARM_COUNT_C_ALLOCATIONS
// glibc's own allocator entry points, which the interposed malloc family forwards to.
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void __libc_free(void* pointer);

void* malloc(size_t size) {
  noteAllocation(size);
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  noteAllocation(count * size);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) {
  noteAllocation(size);
  return __libc_realloc(pointer, size);
}
void free(void* pointer) { __libc_free(pointer); }
void* memalign(size_t alignment, size_t size) {
  noteAllocation(size);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  noteAllocation(size);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  noteAllocation(size);
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"

namespace {
void* allocate(size_t size) { return std::malloc(size == 0 ? 1 : size); }
void* allocateAligned(size_t size, std::align_val_t alignment) {
  return std::aligned_alloc(static_cast<size_t>(alignment), size == 0 ? 1 : size);
}
}  // namespace
#else
// The malloc family counts itself above; here operator new does.
namespace {
void* allocate(size_t size) {
  noteAllocation(size);
  return std::malloc(size == 0 ? 1 : size);
}
void* allocateAligned(size_t size, std::align_val_t alignment) {
  noteAllocation(size);
  void* p = nullptr;
  return posix_memalign(&p, static_cast<size_t>(alignment), size == 0 ? 1 : size) == 0 ? p : nullptr;
}
}  // namespace
#endif

void* operator new(size_t size) {
  void* p = allocate(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](size_t size) { return operator new(size); }
void* operator new(size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new[](size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new(size_t size, std::align_val_t alignment) {
  void* p = allocateAligned(size, alignment);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](size_t size, std::align_val_t alignment) { return operator new(size, alignment); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { std::free(p); }

namespace arm::test {

CountAllocations::CountAllocations() : start_(tl_allocations), outer_largest_(tl_largest) {
  tl_largest = 0;
  ++tl_counting;
}
CountAllocations::~CountAllocations() {
  --tl_counting;
  tl_largest = std::max(tl_largest, outer_largest_);
}
int64_t CountAllocations::count() const { return tl_allocations - start_; }
size_t CountAllocations::largest() const { return tl_largest; }

}  // namespace arm::test
