// Real-time set-up (hal/linux/realtime.hpp).
#include "hal/linux/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>

// The static memory's bounds, from the GNU linker (ld(1), "PROVIDE"): the start of .data
// and the end of .bss. Weak: a link without them skips the static memory.
extern "C" {
extern char __data_start __attribute__((weak));
extern char _end __attribute__((weak));
}

namespace walkreach::linux_support {

const char* name(RealtimeStatus s) {
  switch (s) {
    case RealtimeStatus::ok: return "ok";
    case RealtimeStatus::no_priority: return "no_priority";
    case RealtimeStatus::no_lock: return "no_lock";
  }
  return "unknown";
}

namespace {

// Writes one byte of every page in [begin, end) back to itself: volatile, so neither the
// read nor the write is elided.
void touch_pages(char* begin, char* end, std::size_t page) {
  for (char* p = begin; p < end; p += page) {
    volatile char* v = p;
    *v = *v;
  }
}

__attribute__((noinline)) void touch_stack(std::size_t page) {
  constexpr std::size_t kReserve = 512 * 1024;
  volatile char reserve[kReserve];
  for (std::size_t i = 0; i < kReserve; i += page) reserve[i] = 0;
  static_cast<void>(reserve[0]);  // a volatile read: the writes are a use
}

}  // namespace

RealtimeStatus enter_realtime(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) return RealtimeStatus::no_priority;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return RealtimeStatus::no_lock;
  const long page = sysconf(_SC_PAGESIZE);
  const std::size_t step = page > 0 ? static_cast<std::size_t>(page) : 4096;
  if (&__data_start != nullptr && &_end != nullptr && &__data_start < &_end) touch_pages(&__data_start, &_end, step);
  touch_stack(step);
  return RealtimeStatus::ok;
}

}  // namespace walkreach::linux_support
