// The one control loop (firmware/control/tick_loop.hpp) against a scripted HAL: the order
// of the calls and hooks, the clock handed to the hooks, the counts of each HAL status, and
// each way the loop ends.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware/control/tick_loop.hpp"

namespace {

using namespace walkreach;
using hal::HalStatus;

// A HAL whose clock advances by `period_us` per tick and whose answers are scripted per
// tick; it logs every call.
class ScriptedHal final : public hal::HardwareInterface {
 public:
  std::vector<std::string> log;
  std::uint32_t period_us = 5000;
  std::vector<HalStatus> wait_status, read_status, write_status;  // per tick, default ok
  std::uint64_t clock_us = 0;
  int waits = 0, reads = 0, writes = 0;

  HalStatus configure() override { return HalStatus::ok; }
  HalStatus activate() override { return HalStatus::ok; }
  HalStatus deactivate() override { return HalStatus::ok; }
  hal::Lifecycle lifecycle() const override { return hal::Lifecycle::active; }
  HalStatus wait_next_tick(std::uint64_t& now_us) override {
    clock_us += period_us;
    now_us = clock_us;
    log.push_back("wait");
    return at(wait_status, waits++);
  }
  HalStatus read(std::uint64_t now_us, std::uint32_t dt_us, hal::SensorFrame& out) override {
    log.push_back("read " + std::to_string(now_us) + " " + std::to_string(dt_us));
    out.q[0] = static_cast<double>(now_us);
    return at(read_status, reads++);
  }
  HalStatus write(std::uint64_t now_us, std::uint32_t dt_us, const hal::JointCommand& command) override {
    log.push_back("write " + std::to_string(now_us) + " " + std::to_string(dt_us) + " q " +
                  std::to_string(static_cast<long long>(command.q_ref[0])));
    return at(write_status, writes++);
  }
  bool poll_goal(hal::Goal&) override { return false; }
  int joint_count() const override { return 1; }
  const char* backend_name() const override { return "scripted"; }

 private:
  static HalStatus at(const std::vector<HalStatus>& v, int i) {
    return i < static_cast<int>(v.size()) ? v[static_cast<std::size_t>(i)] : HalStatus::ok;
  }
};

struct LoggingHooks : control::TickHooks {
  ScriptedHal* hal = nullptr;
  std::vector<HalStatus> read_seen;
  long stop_in_wake_at = -1, stop_in_control_at = -1;
  bool on_wake(const control::TickTime& t, HalStatus) {
    hal->log.push_back("wake " + std::to_string(t.index) + " " + std::to_string(t.now_us) + " " +
                       std::to_string(t.dt_us));
    return static_cast<long>(t.index) != stop_in_wake_at;
  }
  bool control(const control::TickTime& t, HalStatus read, const hal::SensorFrame& s, hal::JointCommand& c) {
    read_seen.push_back(read);
    c.q_ref[0] = s.q[0] + 1.0;  // the command depends on this tick's sensors
    hal->log.push_back("control " + std::to_string(t.index));
    return static_cast<long>(t.index) != stop_in_control_at;
  }
  bool on_written(const control::TickTime& t, HalStatus) {
    hal->log.push_back("written " + std::to_string(t.index));
    return true;
  }
};

TEST(TickLoop, calls_wait_read_control_write_in_order_with_the_hal_clock) {
  ScriptedHal hal;
  LoggingHooks hooks;
  hooks.hal = &hal;
  hal::SensorFrame sensors;
  hal::JointCommand command;
  std::uint64_t now = 0;
  ASSERT_EQ(control::first_tick(hal, 5000, now, sensors), HalStatus::ok);
  EXPECT_EQ(now, 5000u);
  const control::TickLoopResult r = control::run_ticks(hal, 2, now, sensors, command, hooks);
  EXPECT_EQ(r.end, control::TickLoopEnd::ticks_done);
  EXPECT_EQ(r.ticks, 2u);
  EXPECT_EQ(now, 15000u);
  const std::vector<std::string> expected = {
      "wait", "read 5000 5000",  // first_tick
      "wait", "wake 0 10000 5000", "read 10000 5000", "control 0", "write 10000 5000 q 10001", "written 0",
      "wait", "wake 1 15000 5000", "read 15000 5000", "control 1", "write 15000 5000 q 15001", "written 1"};
  EXPECT_EQ(hal.log, expected);
}

TEST(TickLoop, counts_each_hal_status_and_hands_the_read_status_to_the_hook) {
  ScriptedHal hal;
  hal.wait_status = {HalStatus::ok, HalStatus::deadline_missed, HalStatus::timeout};
  hal.read_status = {HalStatus::device_fault, HalStatus::ok, HalStatus::io_error};
  hal.write_status = {HalStatus::ok, HalStatus::invalid_command};
  LoggingHooks hooks;
  hooks.hal = &hal;
  hal::SensorFrame sensors;
  hal::JointCommand command;
  std::uint64_t now = 0;
  const control::TickLoopResult r = control::run_ticks(hal, 4, now, sensors, command, hooks);
  EXPECT_EQ(r.ticks, 4u);
  EXPECT_EQ(r.late_ticks, 1u);
  EXPECT_EQ(r.wait_errors, 1u);
  EXPECT_EQ(r.read_errors, 2u);
  EXPECT_EQ(r.write_errors, 1u);
  const std::vector<HalStatus> seen = {HalStatus::device_fault, HalStatus::ok, HalStatus::io_error, HalStatus::ok};
  EXPECT_EQ(hooks.read_seen, seen);
}

// Runs the scripted HAL with logging hooks until the loop ends (at most 100 ticks).
control::TickLoopResult run_until_end(ScriptedHal& hal, LoggingHooks& hooks) {
  hooks.hal = &hal;
  hal::SensorFrame s;
  hal::JointCommand c;
  std::uint64_t now = 0;
  return control::run_ticks(hal, 100, now, s, c, hooks);
}

TEST(TickLoop, ends_when_a_hook_or_the_hal_says_so) {
  {  // a hook stops at the wake-up of tick 3: three whole ticks ran, no read for the fourth
    ScriptedHal hal;
    LoggingHooks hooks;
    hooks.stop_in_wake_at = 3;
    const control::TickLoopResult r = run_until_end(hal, hooks);
    EXPECT_EQ(r.end, control::TickLoopEnd::hooks_stopped);
    EXPECT_EQ(r.ticks, 3u);
    EXPECT_EQ(hal.reads, 3);
  }
  {  // the control hook stops: no write for that tick
    ScriptedHal hal;
    LoggingHooks hooks;
    hooks.stop_in_control_at = 1;
    const control::TickLoopResult r = run_until_end(hal, hooks);
    EXPECT_EQ(r.end, control::TickLoopEnd::hooks_stopped);
    EXPECT_EQ(r.ticks, 1u);
    EXPECT_EQ(hal.writes, 1);
  }
  {  // the simulation ended: wait_next_tick answers stopped
    ScriptedHal hal;
    hal.wait_status = {HalStatus::ok, HalStatus::ok, HalStatus::stopped};
    LoggingHooks hooks;
    const control::TickLoopResult r = run_until_end(hal, hooks);
    EXPECT_EQ(r.end, control::TickLoopEnd::hal_stopped);
    EXPECT_EQ(r.ticks, 2u);
    EXPECT_STREQ(control::name(r.end), "hal_stopped");
  }
}

}  // namespace
