#include "firmware/control/naive_player.hpp"

#include <cmath>

namespace walkreach::control {

namespace {

constexpr double kDt = capacity::kControlPeriodUs * 1e-6;  // [s]

// 1 at u = 0, 0 at u >= 1; zero first and second derivatives at both ends.
double quintic_fade(double u) {
  if (u >= 1.0) return 0.0;
  if (u <= 0.0) return 1.0;
  return 1.0 - u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

}  // namespace

Status init_naive(const model::Model& robot, const primitives::PrimitiveModel& primitives, NaiveModel& out,
                  double max_step) {
  out.valid = false;
  out.robot = &robot;
  out.primitives = &primitives;
  if (primitives.nj <= 0) return Status::not_ready;
  if (!primitives.full_body) return Status::invalid_argument;  // legs must come from the table
  for (int i = 0; i < primitives.nj; ++i)
    if (primitives.joint_index[i] >= static_cast<std::uint32_t>(robot.n_joints)) return Status::invalid_argument;
  if (primitives::load_planner_model(primitives, out.planner) != planner::PlannerStatus::ok) return Status::not_ready;
  if (!(max_step >= 0.0) || !(out.blend_s > 0.0) || !std::isfinite(out.blend_s)) return Status::invalid_argument;
  out.planner.max_step = max_step;
  out.valid = true;
  return Status::ok;
}

Status start_naive(const NaiveModel& m, NaiveData& d, const hal::SensorFrame& sensors) {
  if (!m.valid) return Status::not_ready;
  if (sensors.joint_count != m.robot->n_joints) return Status::invalid_argument;
  for (int j = 0; j < m.robot->n_joints; ++j) {
    if (!std::isfinite(sensors.q[j])) return Status::invalid_argument;
    d.hold[j] = sensors.q[j];
  }
  d.state = WalkState::standing;
  d.has_goal = false;
  d.initialized = true;
  return Status::ok;
}

GoalRefusal submit_naive_goal(const NaiveModel& m, NaiveData& d, const hal::Goal& goal) {
  GoalRefusal refusal = screen_goal(goal, m.valid && d.initialized, d.state == WalkState::standing, d.has_goal,
                                    d.goal.sequence, d.last_verdict);
  if (refusal == GoalRefusal::none) {
    planner::PlanGoal pg;
    pg.distance = goal.drawer_distance_m;
    pg.depth = goal.object_depth_m;
    const planner::PlannerStatus ps = planner::plan_goal(m.planner, pg, d.plan);
    if (ps == planner::PlannerStatus::goal_behind) refusal = GoalRefusal::behind;
    else if (ps != planner::PlannerStatus::ok ||
             primitives::start_plan(*m.primitives, d.plan, d.synthesis) != primitives::PrimitiveStatus::ok)
      refusal = GoalRefusal::unreachable;
  }
  if (refusal == GoalRefusal::none) {
    d.goal = goal;
    d.has_goal = true;
    d.play_tick = 0;
    d.state = WalkState::walking;
  }
  d.last_refusal = refusal;
  return refusal;
}

Status tick_naive(const NaiveModel& m, NaiveData& d, const hal::SensorFrame& sensors, hal::JointCommand& out) {
  const int nj = m.robot != nullptr ? m.robot->n_joints : 0;
  out.joint_count = nj;
  out.enable = m.valid && d.initialized;
  if (!out.enable) {
    for (int j = 0; j < nj; ++j)
      out.q_ref[j] = j < sensors.joint_count && std::isfinite(sensors.q[j]) ? sensors.q[j] : 0.0;
    return Status::not_ready;
  }
  if (d.state == WalkState::walking) {
    const primitives::PrimitiveModel& p = *m.primitives;
    bool finite = primitives::synthesize_tick(p, d.synthesis) == primitives::PrimitiveStatus::ok;
    for (int i = 0; finite && i < p.nj; ++i) finite = std::isfinite(d.synthesis.q[i]);
    if (!finite) {
      d.state = WalkState::stopped;  // the last targets held (numerical_failure below)
    } else {
      const double fade = quintic_fade(d.play_tick * kDt / m.blend_s);
      for (int i = 0; i < p.nj; ++i) {
        const int j = static_cast<int>(p.joint_index[i]);
        if (d.play_tick == 0) d.offset[j] = d.hold[j] - d.synthesis.q[i];
        d.hold[j] = fade > 0.0 ? d.synthesis.q[i] + fade * d.offset[j] : d.synthesis.q[i];
      }
      ++d.play_tick;
      if (primitives::finished(d.synthesis)) d.state = WalkState::standing;  // the last posture held
    }
  }
  for (int j = 0; j < nj; ++j) out.q_ref[j] = d.hold[j];
  return d.state == WalkState::stopped ? Status::numerical_failure : Status::ok;
}

}  // namespace walkreach::control
