// Heap allocation counter for the Linux builds: interposes malloc, calloc, realloc,
// aligned_alloc, posix_memalign and every operator new, and counts the calls while
// counting is on. Used by the allocation tests (tests/*/..._alloc_test.cpp) and by
// `walkreach sim` (metrics.json heap_allocations) and walkreach-controller (its tick loop,
// printed in the summary). Link wr_heap_counter into exactly the
// binaries that count: the library defines those functions for the whole binary. In
// sanitizer builds (AddressSanitizer interposes the same functions) nothing is
// interposed and available() is false.
#pragma once

#include <cstdint>

namespace walkreach::linux_support {

struct HeapCounter {
  static bool available();
  static void begin();            // reset and start counting
  static std::uint64_t end();     // stop; allocations since begin()
  static void enable(bool on);    // pause / resume without resetting
  static std::uint64_t count();   // allocations counted so far
  static void reset();
};

}  // namespace walkreach::linux_support
