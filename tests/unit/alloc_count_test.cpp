// Zero heap allocations in the control path (README "Firmware rules, enforced"):
// 10,000 controller ticks against the mock HAL, with goal submissions (accepted and
// rejected), posture changes, a controlled stop and table parses (a table swap) inside
// the counted window.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "firmware/control/controller.hpp"
#include "firmware/control/tick_loop.hpp"
#include "firmware/model/hrp2_robot.hpp"
#include "firmware/tables/table.hpp"
#include "hal/mock/mock_hal.hpp"
#include "hal/linux/heap_counter.hpp"

namespace walkreach {
namespace {

TEST(AllocationCount, counter_sees_allocations) {
  // Explicit calls (not new-expressions, which the compiler may elide).
  linux_support::HeapCounter::begin();
  void* a = ::operator new(64);
  void* volatile b = std::malloc(32);
  const std::uint64_t seen = linux_support::HeapCounter::end();
  ::operator delete(a);
  std::free(b);
  EXPECT_EQ(seen, 2u);
}

TEST(AllocationCount, zero_allocations_over_10000_controller_ticks) {
  // Everything is set up before the window; the window holds only the control path.
  static hal::MockConfig mock_config;
  mock_config.joint_count = model::kHrp2JointCount;
  static hal::MockHal hal(mock_config);
  static control::ControllerConfig config;
  config.joint_count = model::kHrp2JointCount;
  for (int i = 0; i < config.joint_count; ++i) {
    config.velocity_limit[i] = 2.0;
    config.position_min[i] = -3.0;
    config.position_max[i] = 3.0;
  }
  static control::Controller controller;
  ASSERT_EQ(controller.configure(config), Status::ok);
  ASSERT_EQ(hal.configure(), hal::HalStatus::ok);

  std::vector<std::uint8_t> table(4096);
  {
    tables::TableWriter w(table.data(), table.size());
    ASSERT_EQ(w.add_f64(1, model::kHrp2HalfSitting, model::kHrp2JointCount), tables::TableStatus::ok);
    std::size_t n = 0;
    ASSERT_EQ(w.finish(tables::TableKind::primitives, 1, 42, "alloc test", n), tables::TableStatus::ok);
    table.resize(n);
  }
  static tables::TableView views[2];  // A/B

  static hal::SensorFrame sensors;
  static hal::JointCommand command;
  std::uint64_t now = 0;
  std::uint64_t ticks_run = 0;
  double zero[model::kHrp2JointCount] = {};

  // Every status is counted here and checked after the counted loop.
  std::uint64_t failed_calls = 0, refused_goals = 0;
  linux_support::HeapCounter::begin();
  if (control::first_tick(hal, 5000, now, sensors) != hal::HalStatus::ok) ++failed_calls;
  if (hal.activate() != hal::HalStatus::ok) ++failed_calls;
  if (controller.start(sensors) != Status::ok) ++failed_calls;
  // The tick loop every backend uses (firmware/control/tick_loop.hpp), with goals, posture
  // changes, table parses and a stop mixed in: none of it may allocate.
  struct Ticks : control::TickHooks {
    hal::MockHal* hal = nullptr;
    control::Controller* controller = nullptr;
    tables::TableView* views = nullptr;
    const std::vector<std::uint8_t>* table = nullptr;
    const double* zero = nullptr;
    std::uint64_t failed_calls = 0, refused_goals = 0, ticks_run = 0;
    bool control(const control::TickTime& t, hal::HalStatus, const hal::SensorFrame& s, hal::JointCommand& c) {
      const auto k = static_cast<int>(t.index);
      if (k % 500 == 0) {
        if (!hal->push_goal({2.0 + 0.0001 * k, 0.0, 0.2, static_cast<std::uint16_t>(k)})) ++failed_calls;
        if (!hal->push_goal({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.2, 1})) ++failed_calls;
      }
      hal::Goal goal;
      while (hal->poll_goal(goal))
        if (controller->submit_goal(goal) != control::GoalVerdict::accepted) ++refused_goals;
      if (k % 1000 == 0 &&
          controller->request_posture((k / 1000) % 2 ? zero : model::kHrp2HalfSitting, 1.0) != Status::ok)
        ++failed_calls;
      if (k % 250 == 0 && views[(k / 250) % 2].parse(table->data(), table->size()) != tables::TableStatus::ok)
        ++failed_calls;
      if (k == 9900) controller->stop();
      if (controller->tick(s, t.now_us, t.dt_us, c) != Status::ok) ++failed_calls;
      ++ticks_run;
      return true;
    }
  } ticks;
  ticks.hal = &hal;
  ticks.controller = &controller;
  ticks.views = views;
  ticks.table = &table;
  ticks.zero = zero;
  const control::TickLoopResult loop = control::run_ticks(hal, 10000, now, sensors, command, ticks);
  failed_calls += ticks.failed_calls + loop.late_ticks + loop.wait_errors + loop.read_errors + loop.write_errors;
  refused_goals = ticks.refused_goals;
  ticks_run = ticks.ticks_run;
  EXPECT_EQ(loop.end, control::TickLoopEnd::ticks_done);
  EXPECT_EQ(loop.ticks, 10000u);
  const std::uint64_t allocations = linux_support::HeapCounter::end();
  EXPECT_EQ(failed_calls, 0u);
  EXPECT_EQ(refused_goals, 20u);  // the NaN goals
  std::printf("heap allocations over %llu controller ticks: %llu\n", static_cast<unsigned long long>(ticks_run),
              static_cast<unsigned long long>(allocations));
  EXPECT_EQ(ticks_run, 10000u);
  EXPECT_EQ(controller.telemetry().tick, 10000u);
  EXPECT_EQ(controller.telemetry().rejected_goals, 20u);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace walkreach
