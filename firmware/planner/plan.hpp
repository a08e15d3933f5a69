// The step planner's output (paper Sec. 3.3.2, docs/planner.md): the sequence of actions
// the synthesis runs, their task parameters, the final reach and the planned footsteps.
// Plain fixed-size types, no functions: firmware/planner fills a Plan
// (firmware/planner/planner.hpp), firmware/primitives consumes it
// (firmware/primitives/synthesis.hpp), so both include this header alone.
//
// Frames and units: world frame of the plan origin (the pelvis at the start of the first
// action), x toward the drawer, y left, z up; [m], [s]; ticks of 5 ms from the plan start.
#pragma once

#include <cstdint>

#include "firmware/common/capacity.hpp"
#include "firmware/common/foot.hpp"

namespace walkreach::planner {

// The planner section of a primitive table (docs/primitives.md, section 40): the step
// planner's regression and ranges (Sec. 3.3.2), reach R = r0 + r_depth d + r_step L2. The
// trainer writes it (host/primitives), load_primitive_model validates it, and
// load_planner_model binds it.
enum PlannerField : int {
  kPlnReach0 = 0, kPlnReachDepth = 1, kPlnReachStep = 2, kPlnDrawerPull = 3, kPlnL1Nominal = 4, kPlnL1Min = 5,
  kPlnL1Max = 6, kPlnL2Nominal = 7, kPlnL2Min = 8, kPlnL2Max = 9, kPlnL1Sigma = 10, kPlnL2Sigma = 11,
  kPlnFieldCount = 16
};

// The three actions of the drawer task (Sec. 3.1). The values are the action numbers of
// the demonstrations (docs/primitives.md "Demonstration CSV format") and of plan.json.
enum class Action : std::uint8_t { normal_step = 1, shortened_step = 2, standing_reach = 3 };

// 0-based index of per-action arrays (PrimitiveModel's LWLR memories, delays, profiles),
// and the action at such an index (0, 1, 2).
constexpr int index(Action a) { return static_cast<int>(a) - 1; }
constexpr Action action_at(int index) { return static_cast<Action>(index + 1); }

constexpr const char* name(Action a) {
  switch (a) {
    case Action::normal_step: return "normal_step";
    case Action::shortened_step: return "shortened_step";
    case Action::standing_reach: return "standing_reach";
  }
  return "unknown";
}

inline constexpr int kMaxActions = capacity::kMaxPlannedSteps;
inline constexpr int kMaxFootsteps = 2 * kMaxActions;  // two heel strikes per walking action

// The goal as the planner sees it: along the plan's x axis, from the pelvis at the plan
// origin. Not hal::Goal, the user's goal as it arrives (pelvis frame at arrival, with a
// lateral offset and a sequence number); the controller converts one into the other
// (docs/control.md "Goal").
struct PlanGoal {
  double distance = 0;  // [m] drawer front, plan x, measured from the pelvis at the plan origin
  double depth = 0;     // [m] object behind the drawer front
};

struct PlannedAction {
  Action action = Action::normal_step;
  double step_length = 0;  // [m] pelvis advance over the action (0 for the standing reach)
  double start_x = 0;      // [m] pelvis x at the action start, world frame
  std::uint32_t start_tick = 0;
  // LWLR task parameters (docs/primitives.md "LWLR memories"): normal and shortened step
  // [step length]; standing reach [reach, depth].
  double params[capacity::kMaxTaskParameters] = {};
  int param_count = 0;
};

struct Footstep {
  Foot side = Foot::right;
  double time = 0;      // [s] heel strike, from the plan start
  double x = 0, y = 0;  // [m] sole centre, world frame
};

// The planner's workspace and result (its Data): written only by plan_goal, plan_steps and
// replan; a refused request leaves it as it was.
struct Plan {
  int count = 0;  // planned actions: normal steps, one shortened step, the standing reach
  PlannedAction actions[kMaxActions];
  int normal_steps = 0;
  double reach = 0;     // [m] pelvis-to-object distance at the end (end-state comfort)
  double standoff = 0;  // [m] pelvis-to-drawer-front distance at the end
  double depth = 0;     // [m] object behind the drawer front
  int footstep_count = 0;
  Footstep footsteps[kMaxFootsteps];
  std::uint32_t total_ticks = 0;  // ticks of the whole plan: count x ticks per action
};

}  // namespace walkreach::planner
