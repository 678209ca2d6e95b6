// SPDX-License-Identifier: MIT
// Replaces the global operator new to count heap allocations (see alloc_counter.h). Kept in
// its own translation unit so that the compiler never pairs these with inlined callers.
#include "alloc_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> gAllocations{0};
}

namespace rkg::test {
long allocationCount() { return gAllocations.load(std::memory_order_relaxed); }
}  // namespace rkg::test

#if RKG_COUNT_ALLOCATIONS
void* operator new(std::size_t n) {
  gAllocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif
