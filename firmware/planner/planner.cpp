#include "firmware/planner/planner.hpp"

#include <cmath>


namespace walkreach::planner {

const char* name(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::ok: return "ok";
    case PlannerStatus::goal_invalid: return "goal_invalid";
    case PlannerStatus::goal_unreachable: return "goal_unreachable";
    case PlannerStatus::goal_behind: return "goal_behind";
    case PlannerStatus::not_ready: return "not_ready";
  }
  return "unknown";
}

namespace {

constexpr double kDt = capacity::kControlPeriodUs * 1e-6;  // [s] 5 ms
// [m] lateral sole-centre offset from the pelvis line of the planned footsteps
// (docs/planner.md "Footsteps").
constexpr double kFootHalfWidth = 0.095;
// The first action's steps from standstill: the right foot at kFirstRightStep L, the left
// at 1.25 L (compute_footsteps), two equal steps of kFirstRightStep L.
constexpr double kFirstRightStep = 0.625;

bool ready(const PlannerModel& m) { return m.ticks_per_action > 0; }

bool valid_goal(const PlanGoal& g) {
  return std::isfinite(g.distance) && std::isfinite(g.depth) && g.distance > 0 && g.depth >= 0;
}

// Heel strikes of every walking action (docs/planner.md "Footsteps"): the right foot at
// mid-action, the left one at its end; none during the standing reach. In steady walking
// each foot lands a quarter of the action's pelvis advance ahead of the pelvis; from
// standstill the two steps of the first action are equal; the shortened step ends with
// both feet side by side under the final pelvis position (the stance of the reach).
void compute_footsteps(const PlannerModel& m, Plan& p) {
  p.footstep_count = 0;
  const std::uint32_t tpa = m.ticks_per_action;
  for (int c = 0; c < p.count && p.footstep_count + 2 <= kMaxFootsteps; ++c) {
    const PlannedAction& a = p.actions[c];
    if (a.action == Action::standing_reach) break;
    const bool normal = a.action == Action::normal_step;
    const double t0 = a.start_tick * kDt, L = a.step_length;
    const double right_x = !normal ? L : (c == 0 ? kFirstRightStep * L : 0.75 * L);
    const double left_x = normal ? 1.25 * L : L;
    const Footstep r{Foot::right, t0 + 0.5 * tpa * kDt, a.start_x + right_x, -kFootHalfWidth};
    const Footstep l{Foot::left, t0 + tpa * kDt, a.start_x + left_x, kFootHalfWidth};
    p.footsteps[p.footstep_count++] = r;
    p.footsteps[p.footstep_count++] = l;
  }
}

// Fills the plan from action index `first` on: `normal` normal steps, the shortened step,
// the standing reach. Actions before `first` are kept.
PlannerStatus build(const PlannerModel& m, Plan& p, int first, const double* normal_lengths, int normal, double l2,
                    double depth) {
  if (first + normal + 2 > kMaxActions) return PlannerStatus::goal_unreachable;
  const std::uint32_t tpa = m.ticks_per_action;
  double x = 0;
  std::uint32_t tick = 0;
  if (first > 0) {
    const PlannedAction& prev = p.actions[first - 1];
    x = prev.start_x + prev.step_length;
    tick = prev.start_tick + tpa;
  }
  const double reach = m.reach0 + m.reach_depth * depth + m.reach_step * l2;
  int c = first;
  for (int k = 0; k < normal + 2; ++k, ++c) {
    PlannedAction& a = p.actions[c];
    a = PlannedAction{};
    a.action = k < normal ? Action::normal_step : (k == normal ? Action::shortened_step : Action::standing_reach);
    a.step_length = k < normal ? normal_lengths[k] : (k == normal ? l2 : 0.0);
    a.start_x = x;
    a.start_tick = tick;
    if (a.action == Action::standing_reach) {
      a.params[0] = reach;
      a.params[1] = depth;
      a.param_count = 2;
    } else {
      a.params[0] = a.step_length;
      a.param_count = 1;
    }
    x += a.step_length;
    tick += tpa;
  }
  p.count = c;
  p.normal_steps = 0;
  for (int k = 0; k < p.count; ++k) p.normal_steps += p.actions[k].action == Action::normal_step;
  p.reach = reach;
  p.depth = depth;
  p.standoff = reach - depth + m.drawer_pull;
  p.total_ticks = tick;
  compute_footsteps(m, p);
  return PlannerStatus::ok;
}

// Whether the footsteps of `n` normal actions of `lengths` and the shortened step `l2`
// keep every step within the longest step (docs/planner.md "Longest step"); `prev` is the
// pelvis advance of the action before them, or negative from standstill. The steps are those
// of compute_footsteps: from standstill two of 0.625 L; the right foot into a normal action
// 0.75 L_k - 0.25 L_(k-1), the left 0.5 L_k; into the shortened step L2 - 0.25 L_last.
bool steps_fit(const PlannerModel& m, double prev, const double* lengths, int n, double l2) {
  if (!(m.max_step > 0)) return true;
  const double tol = 1e-12;
  for (int k = 0; k < n; ++k) {
    const double L = lengths[k], before = k > 0 ? lengths[k - 1] : prev;
    const double right = before < 0 ? kFirstRightStep * L : 0.75 * L - 0.25 * before;
    const double left = before < 0 ? (1.25 - kFirstRightStep) * L : 0.5 * L;
    if (right > m.max_step + tol || left > m.max_step + tol) return false;
  }
  const double last = n > 0 ? lengths[n - 1] : prev;
  return (last < 0 ? l2 : l2 - 0.25 * last) <= m.max_step + tol;
}

// The closed-form steps (solve_steps) fitted to the longest step: from standstill (prev < 0)
// the first action no longer than its two equal steps allow, the difference spread over the
// other normal actions, each kept within [l1_min, l1_max]; if the steps still do not fit,
// one more normal action, up to max_normal.
PlannerStatus fitted_steps(const PlannerModel& m, double distance, double depth, double prev, int max_normal,
                           double (&lengths)[kMaxActions], StepSolution& s) {
  const double first_cap = m.max_step > 0 && prev < 0 ? m.max_step / kFirstRightStep : 1e300;
  for (int min_normal = prev < 0 ? 1 : 0; min_normal <= max_normal; ++min_normal) {
    const PlannerStatus st = solve_steps(m, distance, depth, min_normal, max_normal, s);
    if (st != PlannerStatus::ok) return st;
    for (int k = 0; k < s.normal; ++k) lengths[k] = s.l1;
    bool fits = true;
    if (s.normal > 0 && lengths[0] > first_cap) {
      fits = s.normal >= 2 && first_cap >= m.l1_min - 1e-12;
      const double excess = lengths[0] - first_cap;
      lengths[0] = first_cap;
      for (int k = 1; fits && k < s.normal; ++k) {
        lengths[k] += excess / (s.normal - 1);
        fits = lengths[k] <= m.l1_max + 1e-12;
      }
    }
    if (fits && steps_fit(m, prev, lengths, s.normal, s.l2)) return PlannerStatus::ok;
    min_normal = s.normal;  // next: at least one more normal action
  }
  return PlannerStatus::goal_unreachable;
}

}  // namespace

PlannerStatus load_planner_model(const double (&pl)[kPlnFieldCount], double action_period_s, PlannerModel& m) {
  m = PlannerModel{};
  if (!(action_period_s > 0)) return PlannerStatus::not_ready;
  m.reach0 = pl[kPlnReach0];
  m.reach_depth = pl[kPlnReachDepth];
  m.reach_step = pl[kPlnReachStep];
  m.drawer_pull = pl[kPlnDrawerPull];
  m.l1_nominal = pl[kPlnL1Nominal];
  m.l1_min = pl[kPlnL1Min];
  m.l1_max = pl[kPlnL1Max];
  m.l1_sigma = pl[kPlnL1Sigma];
  m.l2_nominal = pl[kPlnL2Nominal];
  m.l2_min = pl[kPlnL2Min];
  m.l2_max = pl[kPlnL2Max];
  m.l2_sigma = pl[kPlnL2Sigma];
  m.period = action_period_s;
  m.ticks_per_action = static_cast<std::uint32_t>(std::lround(action_period_s / kDt));
  return PlannerStatus::ok;
}

PlannerStatus solve_steps(const PlannerModel& m, double distance, double depth, int min_normal, int max_normal,
                          StepSolution& out) {
  if (!std::isfinite(distance) || !std::isfinite(depth) || distance <= 0 || depth < 0)
    return PlannerStatus::goal_invalid;
  const double b = 1.0 + m.reach_step;
  // Pelvis travel W = n L1 + b L2 leaves the comfortable reach R = r0 + r_d d + r_s L2.
  const double W = distance + depth - m.drawer_pull - m.reach0 - m.reach_depth * depth;
  const double s1 = m.l1_sigma * m.l1_sigma, s2 = m.l2_sigma * m.l2_sigma;
  double best = 1e300;
  bool found = false;
  for (int n = min_normal; n <= max_normal; ++n) {
    double l1 = m.l1_nominal, l2;
    if (n == 0) {
      l2 = W / b;
    } else {
      // Least change from the nominal steps; the shortened step absorbs most (s2 >> s1).
      const double mu = (W - n * m.l1_nominal - b * m.l2_nominal) / (n * s1 + b * b * s2);
      l1 = m.l1_nominal + mu * s1;
      l2 = m.l2_nominal + mu * b * s2;
      if (l2 < m.l2_min || l2 > m.l2_max) {
        l2 = l2 < m.l2_min ? m.l2_min : m.l2_max;
        l1 = (W - b * l2) / n;
      }
    }
    if (l2 < m.l2_min - 1e-12 || l2 > m.l2_max + 1e-12) continue;
    if (n > 0 && (l1 < m.l1_min || l1 > m.l1_max)) continue;
    const double cost =
        n * (l1 - m.l1_nominal) * (l1 - m.l1_nominal) / s1 + (l2 - m.l2_nominal) * (l2 - m.l2_nominal) / s2;
    if (cost < best) {
      best = cost;
      found = true;
      out.normal = n;
      out.l1 = l1;
      out.l2 = l2;
    }
  }
  if (!found) return PlannerStatus::goal_unreachable;
  out.reach = m.reach0 + m.reach_depth * depth + m.reach_step * out.l2;
  return PlannerStatus::ok;
}

PlannerStatus plan_goal(const PlannerModel& m, const PlanGoal& goal, Plan& p) {
  if (!ready(m)) return PlannerStatus::not_ready;
  double lengths[kMaxActions];
  StepSolution s;
  const PlannerStatus st = fitted_steps(m, goal.distance, goal.depth, -1.0, kMaxActions - 2, lengths, s);
  if (st != PlannerStatus::ok) return st;
  return build(m, p, 0, lengths, s.normal, s.l2, goal.depth);
}

PlannerStatus plan_steps(const PlannerModel& m, const double* normal_lengths, int normal, double l2, double depth,
                         Plan& p) {
  if (!ready(m)) return PlannerStatus::not_ready;
  if (normal < 0 || normal + 2 > kMaxActions) return PlannerStatus::goal_unreachable;
  if (!std::isfinite(l2) || l2 < 0 || !std::isfinite(depth) || depth < 0) return PlannerStatus::goal_invalid;
  for (int k = 0; k < normal; ++k)
    if (!std::isfinite(normal_lengths[k]) || normal_lengths[k] < 0) return PlannerStatus::goal_invalid;
  return build(m, p, 0, normal_lengths, normal, l2, depth);
}

PlannerStatus replan(const PlannerModel& m, const PlanGoal& goal, std::uint32_t tick, Plan& p) {
  if (!ready(m) || p.count == 0) return PlannerStatus::not_ready;
  if (!valid_goal(goal)) return PlannerStatus::goal_invalid;
  const int c = action_at(m, p, tick);
  if (c >= p.count) return PlannerStatus::ok;                          // finished
  if (p.actions[c].action != Action::normal_step) return PlannerStatus::ok;  // approach already ending: keep it
  const PlannedAction& cur = p.actions[c];
  const double remaining = goal.distance - (cur.start_x + cur.step_length);
  if (!(remaining > 0)) return PlannerStatus::goal_behind;
  StepSolution s;
  double lengths[kMaxActions];
  const PlannerStatus st = fitted_steps(m, remaining, goal.depth, cur.step_length, kMaxActions - 2 - (c + 1), lengths, s);
  if (st != PlannerStatus::ok) return st;  // the old plan stays active
  return build(m, p, c + 1, lengths, s.normal, s.l2, goal.depth);
}

int action_at(const PlannerModel& m, const Plan& p, std::uint32_t tick) {
  if (!ready(m)) return p.count;
  const auto c = tick / m.ticks_per_action;
  return c >= static_cast<std::uint32_t>(p.count) ? p.count : static_cast<int>(c);
}

}  // namespace walkreach::planner
