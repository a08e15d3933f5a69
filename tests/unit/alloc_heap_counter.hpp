// Counts heap allocations in a window, by interposing malloc, calloc, realloc,
// aligned_alloc, posix_memalign and every operator new. Include in exactly one test
// binary (it defines those functions). Not usable with AddressSanitizer, which interposes
// them itself.
#pragma once

#include <cstddef>
#include <cstdint>

namespace walkreach::testing {

struct HeapCounter {
  // Starts counting (resets the count).
  static void begin();
  // Stops counting; returns the allocations seen since begin().
  static std::uint64_t end();
};

}  // namespace walkreach::testing
