// Postures the controller app executes on the COMMAND frame (docs/can.md), in the model's
// joint order (firmware/model/hrp2_robot.hpp). [rad]
#pragma once

#include "firmware/canopen/node_frames.hpp"
#include "firmware/model/hrp2_robot.hpp"

namespace walkreach::app {

// reach_ready: right arm forward and bent (shoulder pitch -0.7, elbow -1.2), head pitched
// down to look at the drawer; arms_down: both arms hanging straight.
inline void posture_targets(canopen::PostureId id, double* q) {
  for (int i = 0; i < model::kHrp2JointCount; ++i) q[i] = model::kHrp2HalfSitting[i];
  switch (id) {
    case canopen::PostureId::half_sitting: break;
    case canopen::PostureId::reach_ready:
      q[15] = 0.3;   // HEAD_JOINT1 pitch
      q[16] = -0.7;  // RARM_JOINT0 shoulder pitch
      q[19] = -1.2;  // RARM_JOINT3 elbow
      break;
    case canopen::PostureId::arms_down:
      q[16] = 0.0; q[17] = -0.1; q[19] = 0.0;  // right arm
      q[23] = 0.0; q[24] = 0.1; q[26] = 0.0;   // left arm
      break;
  }
}

}  // namespace walkreach::app
