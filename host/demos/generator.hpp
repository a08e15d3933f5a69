// Seeded generator of drawer-task demonstrations (docs/primitives.md; paper Sec. 3.1
// describes the human data it stands in for). Trials are composed from gait-phase-locked
// waveforms with per-trial and per-joint timing variability, minimum-jerk reaches whose
// end postures come from inverse kinematics on the HRP-2 URDF (KDL), trunk and head motion
// and noise. They are deliberately NOT drawn from an anechoic mixture: lags vary per
// trial, phase is warped, amplitudes depend nonlinearly on step length, and reaches blend
// in with envelopes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/demos/demo_format.hpp"

namespace walkreach::demos {

struct GeneratorOptions {
  std::uint64_t seed = 6;
  int trials = 10;
  std::string urdf = "sim/robot/hrp2.urdf";
  double sample_rate_hz = 100.0;
};

struct GeneratorReport {
  double max_left_hand_error_m = 0;   // handle tracking during grasp and pull
  double max_right_hand_error_m = 0;  // object at the end of the reach
  double max_limit_violation_rad = 0; // 0 if every sample is inside the URDF limits
};

struct JointLimit {
  double lower = 0, upper = 0, velocity = 0;  // [rad], [rad], [rad/s]
};
// Limits of the HRP-2 joints (hrp2_joint_names order) from the URDF.
std::vector<JointLimit> load_joint_limits(const std::string& urdf);

std::vector<Trial> generate_demonstrations(const GeneratorOptions& options, GeneratorReport* report = nullptr);

}  // namespace walkreach::demos
