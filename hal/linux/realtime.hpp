// Real-time set-up of a Linux-side control program (firmware/app, the virtual robot):
// SCHED_FIFO at a priority, memory locked, and the program's static memory and a stack
// reserve touched once before the loop. No heap.
#pragma once

namespace walkreach::linux_support {

enum class [[nodiscard]] RealtimeStatus {
  ok,
  no_priority,  // sched_setscheduler refused (needs root or CAP_SYS_NICE)
  no_lock,      // mlockall refused (RLIMIT_MEMLOCK)
};
const char* name(RealtimeStatus status);

// SCHED_FIFO `priority`, mlockall(MCL_CURRENT | MCL_FUTURE), then every page of the static
// memory (.data and .bss) written once (its own value back) and 512 KiB of stack touched.
// mlockall makes the pages resident, but under User-Mode Linux a resident page still costs
// a host-side fault the first time the process writes it: the walking controller's
// workspace first touched by the tick that takes a goal made that tick 0.66 s long
// (docs/can.md "Timing in UML"). On a native kernel the writes find the pages mapped.
// Call before any other thread starts.
RealtimeStatus enter_realtime(int priority);

}  // namespace walkreach::linux_support
