// The hardware abstraction the firmware runs against (README "Architecture"): one HAL, a
// lifecycle, typed returns. Backends: mock (hal/mock), the in-process ODE simulator
// (hal/sim) and SocketCAN CiA 402 drives (hal/socketcan).
//
// Real-time loop, per tick:  wait_next_tick(now) -> read(now, dt) -> controller -> write(now, dt)
// Time is the backend's: simulation time in lockstep, CLOCK_MONOTONIC on hardware. The
// firmware libraries never read a clock; they get `now_us` and `dt_us` from here.
#pragma once

#include <cstdint>

#include "hal/types.hpp"

namespace walkreach::hal {

class HardwareInterface {
 public:
  virtual ~HardwareInterface() = default;

  // unconfigured -> inactive. Opens devices, resolves joint names to indices, reads states.
  virtual HalStatus configure() = 0;
  // inactive -> active. Seeds targets from the measured positions, enables the drives.
  virtual HalStatus activate() = 0;
  // active -> inactive. Controlled stop: hold position, disable motion.
  virtual HalStatus deactivate() = 0;
  virtual Lifecycle lifecycle() const = 0;

  // Blocks until the next tick is due (real time) or advances the simulation to it
  // (lockstep). Returns the tick time; deadline_missed when the tick came late.
  virtual HalStatus wait_next_tick(std::uint64_t& now_us) = 0;
  // Sensors at `now_us`; `dt_us` is the period since the previous tick. inactive or active.
  virtual HalStatus read(std::uint64_t now_us, std::uint32_t dt_us, SensorFrame& out) = 0;
  // Joint targets, applied from this tick on. Only while active.
  virtual HalStatus write(std::uint64_t now_us, std::uint32_t dt_us, const JointCommand& command) = 0;
  // A goal received since the last call, if any (goal frame on CAN, scripted in simulation).
  [[nodiscard]] virtual bool poll_goal(Goal& out) = 0;

  virtual int joint_count() const = 0;
  virtual const char* backend_name() const = 0;
};

}  // namespace walkreach::hal
