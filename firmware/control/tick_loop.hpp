// The one control loop of every backend (docs/control.md "Tick loop"): wait for the tick,
// read the HAL, let the caller compute the command, write the HAL. The controller app on
// the mock and CAN backends, the simulation run and the allocation test all run their
// ticks through run_ticks; what differs between them (goals from a queue or a CAN node,
// posture cues, metrics, telemetry) is in the hooks they pass.
//
// Time comes from the HAL only (wait_next_tick): simulation time in lockstep, the
// monotonic clock on the robot. No heap, no exceptions; a template, so the hooks inline.
#pragma once

#include <cstdint>

#include "hal/hal.hpp"

namespace walkreach::control {

// The clock of one tick, as the HAL gave it.
struct TickTime {
  std::uint64_t index = 0;   // 0 for the first tick of run_ticks
  std::uint64_t now_us = 0;  // HAL time of this tick [us]
  std::uint32_t dt_us = 0;   // since the previous tick [us]
};

// Why run_ticks returned, and what the HAL said on the way.
enum class [[nodiscard]] TickLoopEnd : std::uint8_t {
  ticks_done = 0,    // max_ticks ran
  hooks_stopped = 1, // a hook asked to stop (a signal, the run's end condition)
  hal_stopped = 2,   // wait_next_tick answered stopped (the simulation ended)
};
const char* name(TickLoopEnd end);

struct TickLoopResult {
  TickLoopEnd end = TickLoopEnd::ticks_done;
  std::uint64_t ticks = 0;          // ticks that ran the whole sequence
  std::uint32_t late_ticks = 0;     // wait_next_tick: deadline_missed (counted, not fatal)
  std::uint32_t wait_errors = 0;    // wait_next_tick: any other status but ok and stopped
  std::uint32_t read_errors = 0;    // read not ok (handed to the hook, which decides)
  std::uint32_t write_errors = 0;   // write not ok
};

// The hooks of a loop: derive and hide what you need; the defaults do nothing.
struct TickHooks {
  // Before wait_next_tick (e.g. count what the backend's step allocates). false: stop.
  bool before_wait(std::uint64_t /*index*/) { return true; }
  // After the wake-up, before read (timing, time-based cues). false: stop.
  bool on_wake(const TickTime& /*time*/, hal::HalStatus /*wait_status*/) { return true; }
  // After read: goals and the controller's tick, filling `command`. The read status is
  // handed over (a device fault is the hook's to handle). false: stop before the write.
  bool control(const TickTime& time, hal::HalStatus read_status, const hal::SensorFrame& sensors,
               hal::JointCommand& command) = delete;
  // After write (telemetry, metrics). false: stop.
  bool on_written(const TickTime& /*time*/, hal::HalStatus /*write_status*/) { return true; }
};

// Hooks made of callables, for a loop whose state lives in the caller's function (the
// simulation run): before_wait(index), on_wake(time, status), control(time, status,
// sensors, command), on_written(time, status), each returning false to stop.
template <class BeforeWait, class OnWake, class Control, class OnWritten>
struct CallableHooks {
  BeforeWait before_wait_fn;
  OnWake on_wake_fn;
  Control control_fn;
  OnWritten on_written_fn;
  bool before_wait(std::uint64_t index) { return before_wait_fn(index); }
  bool on_wake(const TickTime& time, hal::HalStatus status) { return on_wake_fn(time, status); }
  bool control(const TickTime& time, hal::HalStatus status, const hal::SensorFrame& sensors, hal::JointCommand& command) {
    return control_fn(time, status, sensors, command);
  }
  bool on_written(const TickTime& time, hal::HalStatus status) { return on_written_fn(time, status); }
};
template <class BeforeWait, class OnWake, class Control, class OnWritten>
CallableHooks<BeforeWait, OnWake, Control, OnWritten> callable_hooks(BeforeWait before_wait, OnWake on_wake,
                                                                     Control control, OnWritten on_written) {
  return {before_wait, on_wake, control, on_written};
}

// The first tick, before the loop: waits for it and reads the sensors with the nominal
// period, so the controller can start from the measured posture. Not the HAL's activate:
// the caller activates the backend and starts its controller from `sensors`. A late first
// tick (deadline_missed: the CAN backend's grid starts at configure, which can take longer
// than a period) still reads, as in run_ticks; any other failed wait returns unread.
inline hal::HalStatus first_tick(hal::HardwareInterface& hal, std::uint32_t period_us, std::uint64_t& now_us,
                                 hal::SensorFrame& sensors) {
  const hal::HalStatus waited = hal.wait_next_tick(now_us);
  if (waited != hal::HalStatus::ok && waited != hal::HalStatus::deadline_missed) return waited;
  return hal.read(now_us, period_us, sensors);
}

// Runs at most `max_ticks` ticks from `now_us` (the time of the previous tick, updated).
template <class Hooks>
TickLoopResult run_ticks(hal::HardwareInterface& hal, std::uint64_t max_ticks, std::uint64_t& now_us,
                         hal::SensorFrame& sensors, hal::JointCommand& command, Hooks& hooks) {
  TickLoopResult r;
  const auto ended = [&r](TickLoopEnd end) {
    r.end = end;
    return r;
  };
  for (std::uint64_t k = 0; k < max_ticks; ++k) {
    if (!hooks.before_wait(k)) return ended(TickLoopEnd::hooks_stopped);
    const std::uint64_t previous_us = now_us;
    const hal::HalStatus waited = hal.wait_next_tick(now_us);
    if (waited == hal::HalStatus::stopped) return ended(TickLoopEnd::hal_stopped);
    if (waited == hal::HalStatus::deadline_missed) ++r.late_ticks;
    else if (waited != hal::HalStatus::ok) ++r.wait_errors;
    const TickTime time{k, now_us, static_cast<std::uint32_t>(now_us - previous_us)};
    if (!hooks.on_wake(time, waited)) return ended(TickLoopEnd::hooks_stopped);
    const hal::HalStatus read = hal.read(time.now_us, time.dt_us, sensors);
    if (read != hal::HalStatus::ok) ++r.read_errors;
    if (!hooks.control(time, read, sensors, command)) return ended(TickLoopEnd::hooks_stopped);
    const hal::HalStatus written = hal.write(time.now_us, time.dt_us, command);
    if (written != hal::HalStatus::ok) ++r.write_errors;
    ++r.ticks;
    if (!hooks.on_written(time, written)) return ended(TickLoopEnd::hooks_stopped);
  }
  return ended(TickLoopEnd::ticks_done);
}

inline const char* name(TickLoopEnd end) {
  switch (end) {
    case TickLoopEnd::ticks_done: return "ticks_done";
    case TickLoopEnd::hooks_stopped: return "hooks_stopped";
    case TickLoopEnd::hal_stopped: return "hal_stopped";
  }
  return "unknown";
}

}  // namespace walkreach::control
