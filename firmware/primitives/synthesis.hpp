// Online synthesis of the drawer task from learned primitives (Sec. 3.3.2, Fig. 6):
//   step planner (end-state comfort)  ->  LWLR (task parameters -> mixing weights, only
//   when the plan changes)  ->  coupled Andronov-Hopf oscillators (5 ms, RK4; a delay is a
//   phase rotation)  ->  baked source tables  ->  anechoic mixing (Sec. 3.3.1)
//       q_i(t) = m_i + w_i0 s_0(t) + sum_j w_ij s_j(t - tau_ij),   s_0 = cos(phi_lead / 2)
//   => q(t) [rad], v_ref(t) [m/s], omega_ref(t) [rad/s], planned footsteps.
// No heap; all buffers in SynthesisData. Pure: time is the tick count.
#pragma once

#include <cstdint>

#include "firmware/primitives/primitive_model.hpp"

namespace walkreach::primitives {

inline constexpr int kMaxFootsteps = 2 * capacity::kMaxPlannedSteps;

struct Goal {
  double distance = 0;  // [m] drawer front, world x, measured from the pelvis at the plan origin
  double depth = 0;     // [m] object behind the drawer front
};

struct PlannedAction {
  int action = 1;            // 1 normal step, 2 shortened step, 3 standing reach
  double step_length = 0;    // [m] pelvis advance over the action (0 for action 3)
  double start_x = 0;        // [m] pelvis x at the action start, world frame
  std::uint32_t start_tick = 0;
  double params[capacity::kMaxTaskParameters] = {};  // LWLR task parameters (docs/primitives.md)
  int param_count = 0;
};

struct Footstep {
  int side = 0;       // 0 right, 1 left
  double time = 0;    // [s] heel strike
  double x = 0, y = 0;  // [m] world frame
};

struct Plan {
  int count = 0;
  PlannedAction actions[capacity::kMaxPlannedSteps];
  int normal_steps = 0;
  double reach = 0;      // [m] pelvis-to-object distance at the end (end-state comfort)
  double standoff = 0;   // [m] pelvis-to-drawer-front distance at the end
  double depth = 0;      // [m]
  int footstep_count = 0;
  Footstep footsteps[kMaxFootsteps];
  std::uint32_t total_ticks = 0;
};

struct SynthesisData {
  Plan plan;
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

// Step planner + LWLR for a fresh start at tick 0 (pelvis at x = 0, start of a normal step).
PrimitiveStatus plan_goal(const PrimitiveModel& model, const Goal& goal, SynthesisData& data);
// Explicit plan (training examples, tests): `normal` normal-step lengths, then L2, depth.
PrimitiveStatus plan_steps(const PrimitiveModel& model, const double* normal_lengths, int normal, double l2,
                           double depth, SynthesisData& data);
// Re-plan mid-walk for a goal that moved (world frame). Actions already started are kept;
// the rest is planned again. The mixing weights change only for actions not yet started,
// and transitions are blended, so no joint jumps.
PrimitiveStatus replan_goal(const PrimitiveModel& model, const Goal& goal, SynthesisData& data);
// One 5 ms tick: outputs at t = tick * dt, then advances the oscillators.
PrimitiveStatus synthesize_tick(const PrimitiveModel& model, SynthesisData& data);
inline bool finished(const SynthesisData& data) { return data.tick >= data.plan.total_ticks; }

// Pure step planner (Sec. 3.3.2): how many normal steps, their length and the shortened
// step for `distance` metres of remaining approach (drawer front from the current start).
struct StepSolution {
  int normal = 0;
  double l1 = 0, l2 = 0, reach = 0;
};
PrimitiveStatus solve_steps(const PrimitiveModel& model, double distance, double depth, int min_normal,
                            int max_normal, StepSolution& out);

// Mixing weights by LWLR for `action` (1..3) at task parameters x; out[i][0..1+J_a].
void lwlr_weights(const PrimitiveModel& model, int action, const double* x, double* kernel_scratch,
                  double (*out)[kMaxWeightsPerJoint]);

// Baked source j at phase theta [rad] (periodic cubic interpolation of the phase table).
double source_value(const PrimitiveModel& model, int j, double theta);

}  // namespace walkreach::primitives
