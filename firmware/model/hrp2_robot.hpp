// The robot file of HRP-2: its joint names in the model's joint order (docs/model.md
// "1. The URDF") and its named postures [rad].
// The robot file of HRP-2: what the programs need before a model table is loaded (the
// controller app, the HAL backends, the virtual drives, the simulator's initial posture).
// The model table carries the same half-sitting configuration (from the URDF), and
// tests/model/model_table_test.cpp compares the two.
#pragma once

namespace walkreach::model {

inline constexpr int kHrp2JointCount = 30;

// The model table's joint names (model::Model::joint_name of the actuated joints, in order).
inline constexpr const char* kHrp2JointNames[kHrp2JointCount] = {
    "RLEG_JOINT0", "RLEG_JOINT1", "RLEG_JOINT2", "RLEG_JOINT3", "RLEG_JOINT4", "RLEG_JOINT5",
    "LLEG_JOINT0", "LLEG_JOINT1", "LLEG_JOINT2", "LLEG_JOINT3", "LLEG_JOINT4", "LLEG_JOINT5",
    "CHEST_JOINT0", "CHEST_JOINT1", "HEAD_JOINT0", "HEAD_JOINT1",
    "RARM_JOINT0", "RARM_JOINT1", "RARM_JOINT2", "RARM_JOINT3", "RARM_JOINT4", "RARM_JOINT5", "RARM_JOINT6",
    "LARM_JOINT0", "LARM_JOINT1", "LARM_JOINT2", "LARM_JOINT3", "LARM_JOINT4", "LARM_JOINT5", "LARM_JOINT6"};

inline constexpr double kHrp2HalfSitting[kHrp2JointCount] = {
    0.0, 0.0, -0.4538, 0.8727, -0.4189, 0.0,              // right leg
    0.0, 0.0, -0.4538, 0.8727, -0.4189, 0.0,              // left leg
    0.0, 0.0,                                             // chest yaw, pitch
    0.0, 0.0,                                             // head yaw, pitch
    0.2618, -0.1745, 0.0, -0.5236, 0.0, 0.0, 0.1745,      // right arm
    0.2618, 0.1745, 0.0, -0.5236, 0.0, 0.0, 0.1745,       // left arm
};

}  // namespace walkreach::model
