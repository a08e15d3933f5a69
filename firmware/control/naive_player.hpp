// The naive baseline of the paper's Sec. 4.5: full-body joint angles, legs included, learned
// from the training trajectories and interpolated for a new goal by the same LWLR, then
// played to the position servos as they come, without the walking pattern generator and
// without the dynamic filter (no CoM, no ZMP, no IK). The paper shows that this falls on
// some novel goals (Table 1); walkreach's evaluation measures it (docs/eval.md).
//
// The same firmware stages as the walk where they apply: the step planner (end-state
// comfort) and the synthesis (firmware/primitives) on a full-body primitive table
// (PrimitiveModel::full_body). The synthesized joints go to the servos; a joint the table
// does not mix (the grippers) holds its posture at start.
//
// Sequence: standing -1-> walking (the synthesis plays) -2-> standing (the last synthesized
// posture held). The first synthesized sample starts from the measured posture: the
// difference fades out over `blend_s` with a quintic (continuous position, velocity and
// acceleration), as the synthesis blends its own transitions (docs/primitives.md "Tick").
//
// Model / Data split as walking.hpp; no heap, every loop bounded.
#pragma once

#include <cstdint>

#include "firmware/common/capacity.hpp"
#include "firmware/common/status.hpp"
#include "firmware/control/goal_check.hpp"
#include "firmware/control/walking.hpp"
#include "firmware/model/model.hpp"
#include "firmware/planner/planner.hpp"
#include "firmware/primitives/primitive_model.hpp"
#include "firmware/primitives/synthesis.hpp"
#include "hal/types.hpp"

namespace walkreach::control {

struct NaiveModel {
  const model::Model* robot = nullptr;
  const primitives::PrimitiveModel* primitives = nullptr;
  planner::PlannerModel planner;
  double blend_s = 0.4;  // [s] fade of the start offset
  bool valid = false;
};

// invalid_argument: the table is not a full-body table, or mixes a joint the robot lacks.
// `max_step` [m]: the planner's longest step between footsteps (planner::PlannerModel),
// the closed loop's by default, so that a goal gets the plan the training runs had.
Status init_naive(const model::Model& robot, const primitives::PrimitiveModel& primitives, NaiveModel& out,
                  double max_step = WalkingConfig{}.wpg.step_x_max);

struct NaiveData {
  WalkState state = WalkState::standing;  // standing or walking (the synthesis plays)
  planner::Plan plan;
  primitives::SynthesisData synthesis;
  double hold[capacity::kMaxJoints] = {};    // [rad] model order: the posture held while standing
  double offset[capacity::kMaxJoints] = {};  // [rad] measured - first synthesized, faded out
  std::uint32_t play_tick = 0;               // ticks since the synthesis started
  hal::Goal goal{};
  bool has_goal = false;
  GoalRefusal last_refusal = GoalRefusal::none;
  GoalVerdict last_verdict = GoalVerdict::accepted;
  bool initialized = false;
};

// Holds the measured posture.
Status start_naive(const NaiveModel& m, NaiveData& d, const hal::SensorFrame& sensors);
// A goal (pelvis frame at arrival; the naive baseline has no odometry, so the drawer is
// where the goal says from where the robot stands): planned and played while standing;
// busy while playing (the baseline does not re-plan).
GoalRefusal submit_naive_goal(const NaiveModel& m, NaiveData& d, const hal::Goal& goal);
// One 5 ms tick: joint targets into `out` (always finite).
Status tick_naive(const NaiveModel& m, NaiveData& d, const hal::SensorFrame& sensors, hal::JointCommand& out);

}  // namespace walkreach::control
