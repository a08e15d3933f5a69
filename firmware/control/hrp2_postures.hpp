// Named HRP-2 postures in the model's joint order (docs/model.md "1. The URDF"):
// RLEG_JOINT0-5, LLEG_JOINT0-5, CHEST_JOINT0-1, HEAD_JOINT0-1, RARM_JOINT0-6,
// LARM_JOINT0-6. [rad]
// The model table carries the same half-sitting configuration (from the URDF); this copy
// serves the app before a model table is loaded, and tests compare the two.
#pragma once

namespace walkreach::control {

inline constexpr int kHrp2JointCount = 30;

inline constexpr double kHrp2HalfSitting[kHrp2JointCount] = {
    0.0, 0.0, -0.4538, 0.8727, -0.4189, 0.0,              // right leg
    0.0, 0.0, -0.4538, 0.8727, -0.4189, 0.0,              // left leg
    0.0, 0.0,                                             // chest yaw, pitch
    0.0, 0.0,                                             // head yaw, pitch
    0.2618, -0.1745, 0.0, -0.5236, 0.0, 0.0, 0.1745,      // right arm
    0.2618, 0.1745, 0.0, -0.5236, 0.0, 0.0, 0.1745,       // left arm
};

}  // namespace walkreach::control
