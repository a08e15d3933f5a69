// Scripted servo motions shared by the simulator tests and bench_sim.
#pragma once

#include <cmath>
#include <vector>

#include "firmware/model/hrp2_robot.hpp"

namespace walkreach::sim::testing {

// Lateral weight shift (sway): hip roll and ankle roll of both legs in parallel, so the
// pelvis slides sideways over flat feet; amplitude [rad], frequency [Hz], ramped in over
// the first period. Optional squat (knee depth [rad], hip and ankle pitch share it).
inline void sway_posture(double t, double amplitude, double frequency, double squat, std::vector<double>& q) {
  q.assign(model::kHrp2HalfSitting, model::kHrp2HalfSitting + model::kHrp2JointCount);
  const double ramp = std::fmin(1.0, t * frequency);
  const double roll = ramp * amplitude * std::sin(2.0 * M_PI * frequency * t);
  const double bend = squat * 0.5 * (1.0 - std::cos(2.0 * M_PI * 0.5 * frequency * t));
  for (int leg = 0; leg < 2; ++leg) {
    const int o = 6 * leg;
    q[o + 1] += roll;   // hip roll
    q[o + 5] -= roll;   // ankle roll: the sole stays flat
    q[o + 2] -= 0.5 * bend;  // hip pitch
    q[o + 3] += bend;        // knee
    q[o + 4] -= 0.5 * bend;  // ankle pitch
  }
}

}  // namespace walkreach::sim::testing
