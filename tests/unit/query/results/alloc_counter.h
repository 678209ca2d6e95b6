// SPDX-License-Identifier: MIT
// Heap-allocation counting for tests that check a hot path allocates nothing. Off under
// AddressSanitizer, which provides operator new itself.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define RKG_COUNT_ALLOCATIONS 0
#else
#define RKG_COUNT_ALLOCATIONS 1
#endif

namespace rkg::test {
/// Calls of the global operator new so far (always 0 when counting is off).
long allocationCount();
}  // namespace rkg::test
