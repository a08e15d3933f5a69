// Online synthesis of the drawer task from learned primitives (Sec. 3.3.2, Fig. 6):
//   a step plan (firmware/planner: end-state comfort)  ->  LWLR (task parameters -> mixing
//   weights, only when the plan changes)  ->  coupled Andronov-Hopf oscillators (5 ms,
//   RK4; a delay is a phase rotation)  ->  baked source tables  ->  anechoic mixing
//   (Sec. 3.3.1)
//       q_i(t) = m_i + w_i0 s_0(t) + sum_j w_ij s_j(t - tau_ij),   s_0 = cos(phi_lead / 2)
//   => q(t) [rad], v_ref(t) [m/s], omega_ref(t) [rad/s].
// No heap; all buffers in SynthesisData. Pure: time is the tick count.
#pragma once

#include <cstdint>

#include "firmware/planner/plan.hpp"
#include "firmware/primitives/primitive_model.hpp"

namespace walkreach::primitives {

struct SynthesisData {
  planner::Plan plan;  // the plan being synthesized: a copy taken by start_plan / update_plan
  // Mixing weights of every planned action, from LWLR: [m_i, w_i0, w_i1..w_iJa].
  double weights[capacity::kMaxPlannedSteps][capacity::kMaxJoints][kMaxWeightsPerJoint] = {};
  // Oscillators (Andronov-Hopf), one per periodic source; 0 is the leader.
  double osc_x[capacity::kMaxSources] = {}, osc_y[capacity::kMaxSources] = {};
  double leader_phase = 0;  // [rad] unwrapped
  std::uint32_t tick = 0;   // next tick to synthesize
  // Transition blending: an offset that decays to zero over blend_time (C1 at both ends).
  double offset[capacity::kMaxJoints] = {};
  double offset_v = 0;  // [m/s] the same for v_ref
  std::uint32_t offset_tick = 0;
  bool offset_active = false;
  bool has_output = false;
  int rate_limited_ticks = 0;  // safety net counters (expected 0)
  int position_limited_ticks = 0;
  // Outputs of the last tick.
  double q[capacity::kMaxJoints] = {};  // [rad] in model joint order of PrimitiveModel::joint_index
  double v_ref = 0;                     // [m/s] forward pelvis velocity
  double omega_ref = 0;                 // [rad/s] pelvis yaw rate
  double pelvis_x = 0;                  // [m] integral of v_ref
  int action_index = 0;                 // planned action of the last tick
  // LWLR scratch
  double lwlr_kernel[capacity::kMaxTrainingExamples] = {};
};

// Starts synthesizing `plan` (planner::plan_goal / plan_steps) at its tick 0: resets the
// oscillators and the blending, computes the LWLR weights of every action.
PrimitiveStatus start_plan(const PrimitiveModel& model, const planner::Plan& plan, SynthesisData& data);
// Takes a re-plan mid-walk (planner::replan at data.tick). Every action started by then
// must be unchanged (plan_mismatch otherwise, the old plan stays); the mixing weights are
// recomputed only for the actions that changed, none of them started, and transitions are
// blended, so no joint jumps. An unchanged plan is a no-op.
PrimitiveStatus update_plan(const PrimitiveModel& model, const planner::Plan& plan, SynthesisData& data);
// One 5 ms tick: outputs at t = tick * dt, then advances the oscillators.
PrimitiveStatus synthesize_tick(const PrimitiveModel& model, SynthesisData& data);
inline bool finished(const SynthesisData& data) { return data.tick >= data.plan.total_ticks; }

// Mixing weights by LWLR for `action` at task parameters x; out[i][0..1+J_a].
void lwlr_weights(const PrimitiveModel& model, planner::Action action, const double* x, double* kernel_scratch,
                  double (*out)[kMaxWeightsPerJoint]);

// Baked source j at phase theta [rad] (periodic cubic interpolation of the phase table).
double source_value(const PrimitiveModel& model, int j, double theta);

}  // namespace walkreach::primitives
