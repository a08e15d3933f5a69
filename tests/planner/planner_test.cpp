// Step planner (docs/planner.md) on the synthetic primitive table, whose planner section
// holds known literals (tests/primitives/synthetic_table.hpp): the regression and ranges
// bound from it, the closed-form steps against a brute-force search of the same end-state
// comfort problem, the plan's geometry and timing, footsteps, re-planning, statuses.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>

#include "firmware/planner/planner.hpp"
#include "firmware/primitives/primitive_model.hpp"
#include "tests/primitives/synthetic_table.hpp"

namespace walkreach::planner {
namespace {

// The synthetic table's planner section and timing (the literals of synthetic_table.hpp).
constexpr double kR0 = 0.48, kRDepth = 0.2, kRStep = -0.1, kPull = 0.2;
constexpr double kL1Nom = 0.53, kL1Min = 0.38, kL1Max = 0.64, kL1Sigma = 0.02;
constexpr double kL2Nom = 0.25, kL2Min = 0.08, kL2Max = 0.45, kL2Sigma = 0.08;
constexpr double kPeriod = 1.6;           // [s]
constexpr std::uint32_t kTicks = 320;     // 1.6 s / 5 ms
constexpr double kHalfWidth = 0.095;      // [m] docs/planner.md "Footsteps"

struct Fixture {
  std::uint8_t image[capacity::kMaxTableBytes];
  tables::TableView view;
  primitives::PrimitiveModel primitives;
  PlannerModel model;
  bool bound = false;
};

Fixture& fx() {
  static Fixture f;
  if (!f.bound) {
    const std::size_t size = primitives::testing::make_synthetic_table(f.image, sizeof f.image);
    f.bound = size > 0 &&
              primitives::load_primitive_table(f.image, size, primitives::testing::kSynthModelHash, f.view,
                                               f.primitives) == primitives::PrimitiveStatus::ok &&
              primitives::load_planner_model(f.primitives, f.model) == PlannerStatus::ok;
  }
  return f;
}

bool same_action(const PlannedAction& a, const PlannedAction& b) {
  if (a.action != b.action || a.step_length != b.step_length || a.start_x != b.start_x ||
      a.start_tick != b.start_tick || a.param_count != b.param_count)
    return false;
  for (int k = 0; k < a.param_count; ++k)
    if (a.params[k] != b.params[k]) return false;
  return true;
}

bool same_plan(const Plan& a, const Plan& b) {
  if (a.count != b.count || a.normal_steps != b.normal_steps || a.reach != b.reach || a.standoff != b.standoff ||
      a.depth != b.depth || a.footstep_count != b.footstep_count || a.total_ticks != b.total_ticks)
    return false;
  for (int c = 0; c < a.count; ++c)
    if (!same_action(a.actions[c], b.actions[c])) return false;
  for (int f = 0; f < a.footstep_count; ++f)
    if (a.footsteps[f].side != b.footsteps[f].side || a.footsteps[f].time != b.footsteps[f].time ||
        a.footsteps[f].x != b.footsteps[f].x || a.footsteps[f].y != b.footsteps[f].y)
      return false;
  return true;
}

double travel(const Plan& p) {
  double x = 0;
  for (int c = 0; c < p.count; ++c) x += p.actions[c].step_length;
  return x;
}

TEST(Planner, binds_the_planner_section_of_the_primitive_table) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  const PlannerModel& m = f.model;
  EXPECT_EQ(m.reach0, kR0);
  EXPECT_EQ(m.reach_depth, kRDepth);
  EXPECT_EQ(m.reach_step, kRStep);
  EXPECT_EQ(m.drawer_pull, kPull);
  EXPECT_EQ(m.l1_nominal, kL1Nom);
  EXPECT_EQ(m.l1_min, kL1Min);
  EXPECT_EQ(m.l1_max, kL1Max);
  EXPECT_EQ(m.l1_sigma, kL1Sigma);
  EXPECT_EQ(m.l2_nominal, kL2Nom);
  EXPECT_EQ(m.l2_min, kL2Min);
  EXPECT_EQ(m.l2_max, kL2Max);
  EXPECT_EQ(m.l2_sigma, kL2Sigma);
  EXPECT_EQ(m.period, kPeriod);
  EXPECT_EQ(m.ticks_per_action, kTicks);
  // an unusable primitive model (a refused table) gives an unusable planner
  static primitives::PrimitiveModel unbound;
  PlannerModel pm;
  EXPECT_EQ(primitives::load_planner_model(unbound, pm), PlannerStatus::not_ready);
  static Plan p;
  EXPECT_EQ(plan_goal(pm, {2.5, 0.2}, p), PlannerStatus::not_ready);
  const double l[1] = {0.5};
  EXPECT_EQ(plan_steps(pm, l, 1, 0.2, 0.2, p), PlannerStatus::not_ready);
}

TEST(Planner, plan_covers_the_distance_and_adds_steps_for_far_goals) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  static Plan p;
  int last = 0;
  for (double D = 1.5; D <= 4.0; D += 0.1) {
    ASSERT_EQ(plan_goal(f.model, {D, 0.2}, p), PlannerStatus::ok) << D;
    EXPECT_NEAR(travel(p) + p.standoff, D, 1e-9);
    EXPECT_GE(p.normal_steps, last);  // monotone in the distance
    last = p.normal_steps;
  }
  EXPECT_GE(last, 5);
  // refused goals leave the last plan as it was
  static Plan kept;
  kept = p;
  EXPECT_EQ(plan_goal(f.model, {std::nan(""), 0.2}, p), PlannerStatus::goal_invalid);
  EXPECT_EQ(plan_goal(f.model, {2.5, INFINITY}, p), PlannerStatus::goal_invalid);
  EXPECT_EQ(plan_goal(f.model, {0.0, 0.2}, p), PlannerStatus::goal_invalid);
  EXPECT_EQ(plan_goal(f.model, {-1.0, 0.2}, p), PlannerStatus::goal_invalid);
  EXPECT_EQ(plan_goal(f.model, {2.5, -0.01}, p), PlannerStatus::goal_invalid);
  EXPECT_EQ(plan_goal(f.model, {40.0, 0.2}, p), PlannerStatus::goal_unreachable);  // beyond 14 normal steps
  EXPECT_EQ(plan_goal(f.model, {0.3, 0.2}, p), PlannerStatus::goal_unreachable);   // closer than one step
  EXPECT_TRUE(same_plan(p, kept));
}

// Brute force of the end-state comfort problem (docs/planner.md): for each number of
// normal steps n, every shortened step l2 on a fine grid, the normal step l1 that closes
// n l1 + (1 + r_s) l2 = W, the feasible ones, the least
// n (l1 - l1_nom)^2 / s1^2 + (l2 - l2_nom)^2 / s2^2.
struct Brute {
  int n = -1;
  double l1 = 0, l2 = 0, cost = 1e300;
};
Brute brute_force(double D, double depth, int min_normal, int max_normal) {
  const double b = 1 + kRStep;
  const double W = D + depth - kPull - kR0 - kRDepth * depth;
  const double s1 = kL1Sigma * kL1Sigma, s2 = kL2Sigma * kL2Sigma;
  Brute best;
  constexpr int kGrid = 20000;
  for (int n = min_normal; n <= max_normal; ++n) {
    if (n == 0) {  // the shortened step alone closes the distance: l2 = W / b
      const double l2 = W / b;
      const double cost = (l2 - kL2Nom) * (l2 - kL2Nom) / s2;
      if (l2 >= kL2Min && l2 <= kL2Max && cost < best.cost) best = {0, 0.0, l2, cost};
      continue;
    }
    for (int g = 0; g <= kGrid; ++g) {
      const double l2 = kL2Min + (kL2Max - kL2Min) * g / kGrid;
      const double l1 = (W - b * l2) / n;
      if (l1 < kL1Min || l1 > kL1Max) continue;
      const double cost = n * (l1 - kL1Nom) * (l1 - kL1Nom) / s1 + (l2 - kL2Nom) * (l2 - kL2Nom) / s2;
      if (cost < best.cost) best = {n, l1, l2, cost};
    }
  }
  return best;
}

TEST(Planner, closed_form_steps_are_the_cheapest_feasible_steps) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  const double s1 = kL1Sigma * kL1Sigma, s2 = kL2Sigma * kL2Sigma;
  int compared = 0;
  for (double depth : {0.1, 0.25})
    for (double D = 1.2; D <= 4.5; D += 0.05) {
      StepSolution s;
      const PlannerStatus st = solve_steps(f.model, D, depth, 1, kMaxActions - 2, s);
      const Brute bf = brute_force(D, depth, 1, kMaxActions - 2);
      if (bf.n < 0) {
        EXPECT_EQ(st, PlannerStatus::goal_unreachable) << D;
        continue;
      }
      ASSERT_EQ(st, PlannerStatus::ok) << D;
      EXPECT_EQ(s.normal, bf.n) << D;
      EXPECT_NEAR(s.l2, bf.l2, 2 * (kL2Max - kL2Min) / 20000) << D;
      EXPECT_NEAR(s.l1, bf.l1, 1e-4) << D;
      const double cost = s.normal * (s.l1 - kL1Nom) * (s.l1 - kL1Nom) / s1 + (s.l2 - kL2Nom) * (s.l2 - kL2Nom) / s2;
      EXPECT_LE(cost, bf.cost + 1e-9) << D;  // never worse than any grid point
      EXPECT_NEAR(s.reach, kR0 + kRDepth * depth + kRStep * s.l2, 1e-12);
      ++compared;
    }
  EXPECT_GT(compared, 80);
  // zero normal steps (a re-plan close to the drawer): the shortened step alone
  StepSolution s;
  const double D = 0.75;
  ASSERT_EQ(solve_steps(f.model, D, 0.2, 0, 3, s), PlannerStatus::ok);
  const Brute bf = brute_force(D, 0.2, 0, 3);
  EXPECT_EQ(s.normal, bf.n);
  EXPECT_NEAR(s.l2, bf.l2, 2 * (kL2Max - kL2Min) / 20000);
}

TEST(Planner, actions_parameters_and_timing_follow_the_regression) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  static Plan p;
  for (double depth : {0.08, 0.2, 0.3}) {
    ASSERT_EQ(plan_goal(f.model, {2.8, depth}, p), PlannerStatus::ok);
    ASSERT_GE(p.count, 3);
    const double l2 = p.actions[p.count - 2].step_length;
    EXPECT_NEAR(p.reach, kR0 + kRDepth * depth + kRStep * l2, 1e-12);
    EXPECT_NEAR(p.standoff, p.reach - depth + kPull, 1e-12);
    EXPECT_EQ(p.depth, depth);
    EXPECT_EQ(p.normal_steps, p.count - 2);
    double x = 0;
    for (int c = 0; c < p.count; ++c) {
      const PlannedAction& a = p.actions[c];
      const Action want =
          c < p.count - 2 ? Action::normal_step : (c == p.count - 2 ? Action::shortened_step : Action::standing_reach);
      EXPECT_EQ(a.action, want) << c;
      EXPECT_EQ(a.start_tick, c * kTicks);
      EXPECT_NEAR(a.start_x, x, 1e-12);
      x += a.step_length;
      if (a.action == Action::standing_reach) {
        EXPECT_EQ(a.step_length, 0.0);
        ASSERT_EQ(a.param_count, 2);
        EXPECT_EQ(a.params[0], p.reach);
        EXPECT_EQ(a.params[1], depth);
      } else {
        ASSERT_EQ(a.param_count, 1);
        EXPECT_EQ(a.params[0], a.step_length);
        EXPECT_GE(a.step_length, a.action == Action::normal_step ? kL1Min : kL2Min);
        EXPECT_LE(a.step_length, a.action == Action::normal_step ? kL1Max : kL2Max);
      }
    }
    EXPECT_EQ(p.total_ticks, static_cast<std::uint32_t>(p.count) * kTicks);
    EXPECT_EQ(action_at(f.model, p, 0), 0);
    EXPECT_EQ(action_at(f.model, p, kTicks - 1), 0);
    EXPECT_EQ(action_at(f.model, p, kTicks), 1);
    EXPECT_EQ(action_at(f.model, p, p.total_ticks), p.count);
  }
}

TEST(Planner, explicit_steps_are_planned_as_given) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  static Plan p;
  const double l[3] = {0.5, 0.55, 0.6};
  ASSERT_EQ(plan_steps(f.model, l, 3, 0.2, 0.15, p), PlannerStatus::ok);
  ASSERT_EQ(p.count, 5);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(p.actions[c].step_length, l[c]);
  EXPECT_EQ(p.actions[3].step_length, 0.2);
  EXPECT_NEAR(p.reach, kR0 + kRDepth * 0.15 + kRStep * 0.2, 1e-12);
  EXPECT_EQ(plan_steps(f.model, l, -1, 0.2, 0.15, p), PlannerStatus::goal_unreachable);
  EXPECT_EQ(plan_steps(f.model, l, kMaxActions - 1, 0.2, 0.15, p), PlannerStatus::goal_unreachable);
  const double bad[1] = {std::nan("")};
  EXPECT_EQ(plan_steps(f.model, bad, 1, 0.2, 0.15, p), PlannerStatus::goal_invalid);
  EXPECT_EQ(plan_steps(f.model, l, 3, -0.2, 0.15, p), PlannerStatus::goal_invalid);
  EXPECT_EQ(plan_steps(f.model, l, 3, 0.2, std::nan(""), p), PlannerStatus::goal_invalid);
  EXPECT_EQ(p.count, 5);  // refused: the plan as it was
}

TEST(Planner, footsteps_alternate_right_then_left_on_their_side_of_the_pelvis) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  static Plan p;
  ASSERT_EQ(plan_goal(f.model, {3.0, 0.2}, p), PlannerStatus::ok);
  const int walking = p.count - 1;  // every action but the standing reach
  ASSERT_EQ(p.footstep_count, 2 * walking);
  double last_x = 0;
  for (int c = 0; c < walking; ++c) {
    const Footstep& r = p.footsteps[2 * c];
    const Footstep& l = p.footsteps[2 * c + 1];
    EXPECT_EQ(r.side, Foot::right);
    EXPECT_EQ(l.side, Foot::left);
    // y is left-positive (docs/planner.md "Frames"): the right sole is on the -y side
    EXPECT_EQ(r.y, -kHalfWidth);
    EXPECT_EQ(l.y, kHalfWidth);
    EXPECT_NEAR(r.time, (c + 0.5) * kPeriod, 1e-12);
    EXPECT_NEAR(l.time, (c + 1.0) * kPeriod, 1e-12);
    EXPECT_GT(r.x, last_x);
    if (c + 1 < walking) EXPECT_GT(l.x, r.x);  // the shortened step ends side by side
    last_x = l.x;
  }
  // the last heel strike (end of the shortened step) is under the final pelvis position
  EXPECT_NEAR(p.footsteps[p.footstep_count - 1].x, travel(p), 1e-12);
  // Foot values index the HAL's per-foot arrays: foot_wrench[0] right, [1] left
  EXPECT_EQ(index(Foot::right), 0);
  EXPECT_EQ(index(Foot::left), 1);
  EXPECT_EQ(other(Foot::right), Foot::left);
}

// The gait the footsteps describe (docs/planner.md "Footsteps"), checked from the plan's
// own step lengths: each foot advances by the pelvis advance of every normal action after
// the first, the first action's two steps from standstill are equal, and the walk ends
// with the feet side by side under the final pelvis position.
TEST(Planner, footsteps_start_with_two_equal_steps_and_end_side_by_side) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  static Plan p;
  ASSERT_EQ(plan_goal(f.model, {3.0, 0.2}, p), PlannerStatus::ok);
  ASSERT_GE(p.normal_steps, 2);
  const Footstep* s = p.footsteps;
  EXPECT_NEAR(s[0].x, s[1].x - s[0].x, 1e-12);  // from standstill: two equal steps
  for (int c = 1; c < p.normal_steps; ++c) {
    const double L = p.actions[c].step_length;
    if (c >= 2) EXPECT_NEAR(s[2 * c].x - s[2 * c - 2].x, L, 1e-12);
    EXPECT_NEAR(s[2 * c + 1].x - s[2 * c - 1].x, L, 1e-12);
  }
  const int last = p.footstep_count - 1;
  EXPECT_EQ(s[last].x, s[last - 1].x);
  EXPECT_NEAR(s[last].x, travel(p), 1e-12);
  EXPECT_NEAR(s[last].y - s[last - 1].y, 2 * kHalfWidth, 1e-12);
}

// docs/planner.md "Longest step": checked from the plan's own footsteps (every step from
// one footstep to the next, from the feet side by side at x = 0) and its pelvis travel.
TEST(Planner, longest_step_shortens_the_first_action) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  const double D = 3.0, depth = 0.2;
  static Plan free_plan, limited;
  ASSERT_EQ(plan_goal(f.model, {D, depth}, free_plan), PlannerStatus::ok);
  double longest_free = 0, last = 0;
  for (int i = 0; i < free_plan.footstep_count; ++i) {
    longest_free = std::max(longest_free, free_plan.footsteps[i].x - last);
    last = free_plan.footsteps[i].x;
  }
  PlannerModel m = f.model;
  m.max_step = longest_free - 0.02;  // the free plan's first steps no longer fit
  ASSERT_EQ(plan_goal(m, {D, depth}, limited), PlannerStatus::ok);
  last = 0;
  for (int i = 0; i < limited.footstep_count; ++i) {
    EXPECT_LE(limited.footsteps[i].x - last, m.max_step + 1e-12) << "footstep " << i;
    last = limited.footsteps[i].x;
  }
  EXPECT_LT(limited.actions[0].step_length, free_plan.actions[0].step_length);
  for (int c = 0; c < limited.count; ++c)
    if (limited.actions[c].action == Action::normal_step) EXPECT_LE(limited.actions[c].step_length, m.l1_max + 1e-12);
  EXPECT_NEAR(travel(limited) + limited.standoff, D, 1e-9);  // the goal is still where the walk ends
  // a re-plan farther away during the first action keeps every step within the limit too
  static Plan moved;
  moved = limited;
  ASSERT_EQ(replan(m, {D + 0.6, depth}, 10, moved), PlannerStatus::ok);
  last = 0;
  for (int i = 0; i < moved.footstep_count; ++i) {
    EXPECT_LE(moved.footsteps[i].x - last, m.max_step + 1e-12) << "re-planned footstep " << i;
    last = moved.footsteps[i].x;
  }
  EXPECT_NEAR(travel(moved) + moved.standoff, D + 0.6, 1e-9);
  // no limit: the plan as before; a limit no gait can meet: refused
  m.max_step = 0;
  static Plan again;
  ASSERT_EQ(plan_goal(m, {D, depth}, again), PlannerStatus::ok);
  EXPECT_TRUE(same_plan(again, free_plan));
  m.max_step = 0.05;
  EXPECT_EQ(plan_goal(m, {D, depth}, again), PlannerStatus::goal_unreachable);
}

TEST(Planner, replan_keeps_started_actions_and_covers_the_new_distance) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  static Plan p, before;
  ASSERT_EQ(plan_goal(f.model, {2.4, 0.2}, p), PlannerStatus::ok);
  before = p;
  const std::uint32_t tick = 200;  // in the first step
  ASSERT_EQ(replan(f.model, {3.2, 0.25}, tick, p), PlannerStatus::ok);
  EXPECT_TRUE(same_action(p.actions[0], before.actions[0]));  // started: kept bit for bit
  EXPECT_NEAR(travel(p) + p.standoff, 3.2, 1e-9);
  EXPECT_GT(p.normal_steps, before.normal_steps);
  EXPECT_EQ(p.depth, 0.25);
  for (int c = 1; c < p.count; ++c) {
    EXPECT_NEAR(p.actions[c].start_x, p.actions[c - 1].start_x + p.actions[c - 1].step_length, 1e-12);
    EXPECT_EQ(p.actions[c].start_tick, p.actions[c - 1].start_tick + kTicks);
  }
  // the re-planned rest is the plan of the remaining distance from the end of the first step
  StepSolution s;
  ASSERT_EQ(solve_steps(f.model, 3.2 - before.actions[0].step_length, 0.25, 0, kMaxActions - 3, s), PlannerStatus::ok);
  EXPECT_EQ(p.normal_steps, 1 + s.normal);
  EXPECT_EQ(p.actions[p.count - 2].step_length, s.l2);
}

TEST(Planner, refused_or_late_replans_keep_the_plan) {
  const Fixture& f = fx();
  ASSERT_TRUE(f.bound);
  static Plan p, kept;
  p = Plan{};
  EXPECT_EQ(replan(f.model, {3.0, 0.2}, 0, p), PlannerStatus::not_ready);  // no plan yet
  ASSERT_EQ(plan_goal(f.model, {2.6, 0.2}, p), PlannerStatus::ok);
  kept = p;
  const std::uint32_t in_first = 100;
  EXPECT_EQ(replan(f.model, {std::nan(""), 0.2}, in_first, p), PlannerStatus::goal_invalid);
  EXPECT_EQ(replan(f.model, {2.6, -1.0}, in_first, p), PlannerStatus::goal_invalid);
  // the goal moved behind the end of the step in progress
  EXPECT_EQ(replan(f.model, {0.8 * p.actions[0].step_length, 0.2}, in_first, p), PlannerStatus::goal_behind);
  EXPECT_EQ(replan(f.model, {60.0, 0.2}, in_first, p), PlannerStatus::goal_unreachable);
  EXPECT_TRUE(same_plan(p, kept));
  // during the shortened step, the reach, and after the end: the plan is kept (ok)
  const std::uint32_t shortened = p.actions[p.count - 2].start_tick + 10;
  EXPECT_EQ(replan(f.model, {3.5, 0.2}, shortened, p), PlannerStatus::ok);
  EXPECT_EQ(replan(f.model, {3.5, 0.2}, p.total_ticks - 1, p), PlannerStatus::ok);
  EXPECT_EQ(replan(f.model, {3.5, 0.2}, p.total_ticks + 500, p), PlannerStatus::ok);
  EXPECT_TRUE(same_plan(p, kept));
}

TEST(Planner, names_are_stable) {
  EXPECT_STREQ(name(PlannerStatus::ok), "ok");
  EXPECT_STREQ(name(PlannerStatus::goal_invalid), "goal_invalid");
  EXPECT_STREQ(name(PlannerStatus::goal_unreachable), "goal_unreachable");
  EXPECT_STREQ(name(PlannerStatus::goal_behind), "goal_behind");
  EXPECT_STREQ(name(PlannerStatus::not_ready), "not_ready");
  EXPECT_STREQ(name(Action::normal_step), "normal_step");
  EXPECT_STREQ(name(Action::shortened_step), "shortened_step");
  EXPECT_STREQ(name(Action::standing_reach), "standing_reach");
  EXPECT_EQ(static_cast<int>(Action::normal_step), 1);  // the demonstrations' action numbers
  EXPECT_EQ(static_cast<int>(Action::standing_reach), 3);
  EXPECT_STREQ(name(Foot::right), "right");
  EXPECT_STREQ(name(Foot::left), "left");
}

}  // namespace
}  // namespace walkreach::planner
