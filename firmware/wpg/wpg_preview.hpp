// The WPG's predicted trajectory at a future time: what the dynamic filter needs over its
// preview window (docs/filter.md "Window"; paper Sec. 3.4). Pure functions of the constant
// model and of the WPG state after a tick (firmware/wpg/wpg.hpp); nothing is modified.
//
//   * CoM: the jerks of the last feasible plan (WpgData::plan, the QP solution of docs/wpg.md
//     "Decision variables": intervals [0, dt), [dt, T), [T, 2T), ..., [(N-1)T, NT) from the
//     time the plan was computed) integrated exactly (firmware/wpg/lipm.hpp) from the
//     current CoM state, which lies on that plan. Beyond the plan's end, the WPG's own
//     fallback is continued: the acceleration brought to zero over one sample period T,
//     then constant velocity (WpgSample::beyond_plan is set).
//   * Reference ZMP: cart-table ZMP of the predicted CoM, z = p - (h/g) a.
//   * Feet: the gait schedule continued from the current step with the planned landing
//     points (WpgData::target_*): the current swing follows its quintic to the landing
//     target at rest (the same polynomial SwingAxis::advance() re-plans every tick, so the
//     prediction is exact while the target stays), the next swing starts at rest from the
//     lift-off pose toward the second landing point; a closing step ends in standing.
//     Beyond the second previewed landing the feet are held (beyond_footsteps is set).
//   * Trunk yaw: integrated yaw-rate reference, clamped to the hip-yaw range of the feet
//     as in tick().
// Frames and units as in wpg.hpp: world, x forward, y left, z up; [m], [s], [rad].
#pragma once

#include "firmware/common/status.hpp"
#include "firmware/wpg/wpg.hpp"

namespace walkreach::wpg {

// The WPG's prediction at time data.time + t_ahead.
struct WpgSample {
  double t_ahead = 0.0;                                      // [s] after data.time
  double com_pos[3] = {}, com_vel[3] = {}, com_acc[3] = {};  // world [m, m/s, m/s^2]; z constant
  double zmp[2] = {};                                        // [m] reference ZMP (cart-table)
  FootPose left, right;                                      // [m, rad] sole centres
  SupportPhase phase = SupportPhase::double_support;
  GaitState gait = GaitState::standing;
  double trunk_yaw = 0.0;                                    // [rad]
  bool beyond_plan = false;       // the CoM left the plan's horizon (extrapolated)
  bool beyond_footsteps = false;  // the feet passed the previewed landings (held)
};

// Prediction at `t_ahead` >= 0 seconds after data.time (t_ahead = 0 reproduces the output
// of the last tick). Status::not_ready before init, Status::invalid_argument for a
// negative or non-finite t_ahead (the sample is then left untouched).
Status predict(const WpgModel& model, const WpgData& data, double t_ahead, WpgSample& out);

}  // namespace walkreach::wpg
