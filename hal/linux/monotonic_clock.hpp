// Linux support shared by the Linux-side programs (firmware/app, the virtual drives, the
// SocketCAN backend, host tools): CLOCK_MONOTONIC time and absolute sleeps. No heap.
#pragma once

#include <cstdint>

namespace walkreach::linux_support {

std::uint64_t monotonic_us();  // [us] CLOCK_MONOTONIC
double monotonic_s();          // [s]  CLOCK_MONOTONIC
// Sleeps until CLOCK_MONOTONIC reaches t_us (absolute; restarted after signals).
void sleep_until_us(std::uint64_t t_us);

}  // namespace walkreach::linux_support
