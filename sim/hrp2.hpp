// HRP-2 defaults for the simulator: joint order and names (firmware/model/hrp2_robot.hpp
// order), frames of sim/robot/hrp2.urdf, servo gains, self-collision groups.
#pragma once

#include <string>

#include "sim/simulation.hpp"

namespace walkreach::sim {

// The HRP-2 URDF of the source tree (sim/robot/hrp2.urdf).
std::string default_hrp2_urdf();

// Joint names in the model's joint order (docs/model.md "1. The URDF"): RLEG_JOINT0-5,
// LLEG_JOINT0-5, CHEST_JOINT0-1, HEAD_JOINT0-1, RARM_JOINT0-6, LARM_JOINT0-6.
const std::vector<std::string>& hrp2_joint_names();

// Servo parameters per joint (docs/sim.md "Servo model"; the values are this project's
// choice for an approximate model, not HRP-2's drive settings, which are not public).
ServoParams hrp2_servo(const std::string& joint_name);

// A complete configuration standing in half-sitting on flat ground, 1 kHz, dWorldStep.
SimConfig hrp2_config(const std::string& urdf_path = default_hrp2_urdf());

}  // namespace walkreach::sim
