// Step planner of the drawer task (paper Sec. 3.3.2, Fig. 7; docs/planner.md): from the
// goal (drawer distance, object depth) to the number of normal steps, their length, the
// shortened step and the final reach, by end-state comfort: the steps are chosen so that
// the robot ends at the comfortable reach R = r0 + r_d depth + r_s L2 learned from the
// demonstrations. Extra normal steps appear when the goal is beyond reach; a goal that
// moves mid-approach is re-planned from the end of the step in progress.
//
// Model / Data split: PlannerModel is constant, bound from the planner section of a
// primitive table (docs/primitives.md, section 40; primitives::load_planner_model hands it
// over from a bound PrimitiveModel, so the planner never depends on firmware/primitives);
// Plan (firmware/planner/plan.hpp) is the workspace and the result. No heap, pure: time is
// the synthesis tick the caller passes.
#pragma once

#include <cstdint>

#include "firmware/planner/plan.hpp"

namespace walkreach::planner {

enum class [[nodiscard]] PlannerStatus : std::uint8_t {
  ok = 0,
  goal_invalid = 1,      // non-finite distance or depth, distance <= 0 or depth < 0
  goal_unreachable = 2,  // no step sequence within kMaxActions fits the step ranges
  goal_behind = 3,       // re-plan: the goal is not beyond the end of the step in progress
  not_ready = 4,         // no model bound (refused table), or a re-plan before any plan
};
const char* name(PlannerStatus status);

struct PlannerModel {
  // End-state comfort regression: reach R = reach0 + reach_depth d + reach_step L2.
  double reach0 = 0;       // [m]
  double reach_depth = 0;  // [m/m] per metre of object depth d
  double reach_step = 0;   // [m/m] per metre of shortened step L2 (> -0.9)
  double drawer_pull = 0;  // [m] how far the drawer is pulled open
  // Step lengths [m]: nominal, range, spread (cost weight 1 / sigma^2). L1 normal steps,
  // L2 the shortened step.
  double l1_nominal = 0, l1_min = 0, l1_max = 0, l1_sigma = 0;
  double l2_nominal = 0, l2_min = 0, l2_max = 0, l2_sigma = 0;
  double period = 0;                   // [s] duration T of every action
  std::uint32_t ticks_per_action = 0;  // T / 5 ms; 0 while no model is bound
  // [m] the robot's longest step between consecutive footsteps, 0: no limit. Set by the
  // user of the plan (the controller, from its WPG's reachable region), not by the table:
  // plan_goal() then shortens the first action, whose steps from standstill are the
  // longest of the gait (docs/planner.md "Footsteps"), and spreads the difference over the
  // other normal steps (docs/planner.md "Longest step").
  double max_step = 0;
};

// Binds a planner section (PlannerField layout, validated by the table's loader) and the
// duration of every action. not_ready if the period is not positive; the planner model is
// then unusable.
PlannerStatus load_planner_model(const double (&section)[kPlnFieldCount], double action_period_s, PlannerModel& model);

// Closed-form step solution for `distance` metres of remaining approach (drawer front
// from the start of the next action) with min_normal..max_normal normal steps.
struct StepSolution {
  int normal = 0;
  double l1 = 0, l2 = 0;  // [m] normal and shortened step lengths
  double reach = 0;       // [m] final pelvis-to-object distance
};
PlannerStatus solve_steps(const PlannerModel& model, double distance, double depth, int min_normal, int max_normal,
                          StepSolution& out);

// Plan for a fresh start at tick 0: pelvis at x = 0, at the start of a normal step.
PlannerStatus plan_goal(const PlannerModel& model, const PlanGoal& goal, Plan& plan);

// Explicit plan (training examples, tests): `normal` normal steps of the given lengths,
// then the shortened step l2 and the reach for `depth`.
PlannerStatus plan_steps(const PlannerModel& model, const double* normal_lengths, int normal, double l2,
                         double depth, Plan& plan);

// Re-plan for a goal that moved (world frame of the plan origin), at synthesis tick `tick`
// (the next tick to synthesize). Every action started by then is kept; the rest is planned
// again from the end of the action in progress (zero or more normal steps). During the
// shortened step or the reach, and after the end, the plan is kept (ok). A refused goal
// leaves the plan as it was.
PlannerStatus replan(const PlannerModel& model, const PlanGoal& goal, std::uint32_t tick, Plan& plan);

// Index of the action in progress at `tick` (count when the plan is over).
int action_at(const PlannerModel& model, const Plan& plan, std::uint32_t tick);

}  // namespace walkreach::planner
