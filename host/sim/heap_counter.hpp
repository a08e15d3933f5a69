// Heap allocation counter for `walkreach sim` (metrics.json heap_allocations): counts calls
// to malloc, calloc, realloc, aligned_alloc, posix_memalign and operator new while
// enabled. The interposing definitions are compiled only when the build has no sanitizer
// (AddressSanitizer interposes the same functions); available() says which.
#pragma once

#include <cstdint>

namespace walkreach::host {

struct HeapCounter {
  static bool available();
  static void enable(bool on);      // counts only while on (thread-unsafe by design: the sim is single-threaded)
  static std::uint64_t count();     // allocations seen while enabled since the last reset
  static void reset();
};

}  // namespace walkreach::host
