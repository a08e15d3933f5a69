// Zero heap allocations in the WPG path (README "Firmware rules, enforced"): model
// computation, init, and 4000 ticks of walking with start, velocity
// changes, a stop, a restart and a forced QP fallback, inside the counted window. (Preview
// control moved to firmware/filter/: tests/filter/filter_alloc_test.cpp counts it.)
#include <gtest/gtest.h>

#include <cstdio>

#include "firmware/wpg/wpg.hpp"
#include "hal/linux/heap_counter.hpp"

namespace walkreach::wpg {
namespace {

TEST(WpgAllocation, zero_allocations_over_4000_wpg_ticks) {
  static WpgModel model;
  static WpgData data;
  WpgOutput out;
  int ok_ticks = 0;
  linux_support::HeapCounter::begin();
  const bool model_ok = init_model(WpgConfig{}, model) == Status::ok;
  const bool init_ok = init(model, data) == Status::ok;
  request_start(data);
  for (int k = 0; k < 4000; ++k) {
    const WpgInput in{k < 1500 ? 0.3 : 0.1, k > 2000 ? 0.05 : 0.0, k > 1000 ? 0.2 : 0.0};
    if (k == 2500) request_stop(data, 1);
    if (k == 3200) request_start(data);
    if (k == 3800) data.cy(1) += 3.0;  // forced fallback
    if (tick(model, data, in, out) == WpgStatus::ok) ++ok_ticks;
  }
  const std::uint64_t allocations = linux_support::HeapCounter::end();
  std::printf("heap allocations over 4000 WPG ticks: %llu (%d ok ticks)\n",
              static_cast<unsigned long long>(allocations), ok_ticks);
  EXPECT_TRUE(model_ok && init_ok);
  EXPECT_GE(ok_ticks, 3790);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace walkreach::wpg
