#include "hal/linux/monotonic_clock.hpp"

#include <ctime>

namespace walkreach::linux_support {

std::uint64_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ull + static_cast<std::uint64_t>(ts.tv_nsec) / 1000ull;
}

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void sleep_until_us(std::uint64_t t_us) {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(t_us / 1000000ull);
  deadline.tv_nsec = static_cast<long>((t_us % 1000000ull) * 1000ull);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != 0) {
  }
}

}  // namespace walkreach::linux_support
