// The walking-and-reaching controller, one call per 5 ms tick (README "Data flow of one
// 5 ms control tick"). Pure library: sensors and time come in, joint targets go out.
//
// Today it holds the posture it starts in, validates goals, and executes posture changes
// (minimum jerk, velocity-limited). The planner, WPG, dynamic filter and IK stages are
// added to tick() as they are built; the interface stays.
#pragma once

#include <cstdint>

#include "firmware/common/capacity.hpp"
#include "firmware/common/status.hpp"
#include "firmware/control/goal_check.hpp"
#include "firmware/control/posture_interpolator.hpp"
#include "hal/types.hpp"

namespace walkreach::control {

enum class ControllerState : std::uint8_t {
  idle = 0,      // not started: no targets produced
  standing = 1,  // holding a posture
  moving = 2,    // posture transition in progress
  stopped = 3,   // controlled stop after a fault: hold, drives disabled
};

constexpr const char* name(ControllerState s) {
  switch (s) {
    case ControllerState::idle: return "idle";
    case ControllerState::standing: return "standing";
    case ControllerState::moving: return "moving";
    case ControllerState::stopped: return "stopped";
  }
  return "unknown";
}

struct ControllerConfig {
  int joint_count = 0;
  double velocity_limit[capacity::kMaxJoints] = {};  // [rad/s]; 0: unlimited
  double position_min[capacity::kMaxJoints] = {};    // [rad]
  double position_max[capacity::kMaxJoints] = {};    // [rad]; min == max: unlimited
};

struct ControllerTelemetry {
  ControllerState state = ControllerState::idle;
  std::uint32_t tick = 0;
  bool has_goal = false;
  hal::Goal goal{};
  GoalVerdict last_verdict = GoalVerdict::accepted;
  hal::Goal last_rejected{};
  std::uint32_t rejected_goals = 0;
  std::uint32_t sensor_faults = 0;  // ticks with non-finite or missing joint readings
};

class Controller {
 public:
  Status configure(const ControllerConfig& config);
  // Starts from the measured posture: the first targets equal the measured positions.
  Status start(const hal::SensorFrame& sensors);
  // One control tick. Always writes a finite command (a held posture when in doubt).
  Status tick(const hal::SensorFrame& sensors, std::uint64_t now_us, std::uint32_t dt_us, hal::JointCommand& out);

  GoalVerdict submit_goal(const hal::Goal& goal);
  Status request_posture(const double* q_target, double duration_s);
  void stop();  // controlled stop: hold the current targets, disable motion

  const ControllerTelemetry& telemetry() const { return telemetry_; }

 private:
  ControllerConfig config_{};
  bool configured_ = false;
  ControllerTelemetry telemetry_{};
  PostureInterpolator posture_{};
  double q_cmd_[capacity::kMaxJoints] = {};
};

}  // namespace walkreach::control
