// Firmware primitives without the host trainer (also built for aarch64): table binding and
// refusal, oscillator behaviour, baked-source interpolation, blending across a re-plan. The
// planner's own tests are in tests/planner.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/planner/planner.hpp"
#include "firmware/primitives/synthesis.hpp"
#include "tests/primitives/synthetic_table.hpp"

namespace walkreach::primitives {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Fixture {
  std::uint8_t image[capacity::kMaxTableBytes];
  std::size_t size = 0;
  tables::TableView view;
  PrimitiveModel model;
  SynthesisData data;
  planner::PlannerModel planner;
  planner::Plan plan;
};

Fixture& fx() {
  static Fixture f;
  static bool init = [] {
    f.size = testing::make_synthetic_table(f.image, sizeof f.image);
    return true;
  }();
  (void)init;
  return f;
}

TEST(PrimitivesFirmware, synthetic_table_binds) {
  Fixture& f = fx();
  ASSERT_GT(f.size, 0u);
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  EXPECT_EQ(f.model.nj, 18);
  EXPECT_EQ(f.model.sources, 7);
  EXPECT_NEAR(f.model.omega, 2 * kPi / 1.6, 1e-12);
}

TEST(PrimitivesFirmware, wrong_model_hash_kind_or_crc_refused) {
  Fixture& f = fx();
  static PrimitiveModel m;
  tables::TableView v;
  tables::TableStatus ts;
  EXPECT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash + 1, v, m, &ts), PrimitiveStatus::table_invalid);
  EXPECT_EQ(ts, tables::TableStatus::model_hash_mismatch);
  EXPECT_STREQ(name(PrimitiveStatus::table_invalid), "table_invalid");
  static std::uint8_t copy[capacity::kMaxTableBytes];
  for (std::size_t i = 0; i < f.size; ++i) copy[i] = f.image[i];
  copy[f.size / 3] ^= 1;
  EXPECT_EQ(load_primitive_table(copy, f.size, testing::kSynthModelHash, v, m, &ts), PrimitiveStatus::table_invalid);
  EXPECT_EQ(ts, tables::TableStatus::crc_mismatch);
  // a model table is not a primitive table
  static std::uint8_t other[4096];
  tables::TableWriter w(other, sizeof other);
  const double x = 1;
  ASSERT_EQ(w.add_f64(1, &x, 1), tables::TableStatus::ok);
  std::size_t n = 0;
  ASSERT_EQ(w.finish(tables::TableKind::model, 1, 0, "model", n), tables::TableStatus::ok);
  EXPECT_EQ(load_primitive_table(other, n, 0, v, m, &ts), PrimitiveStatus::table_invalid);
}

TEST(PrimitivesFirmware, baked_source_interpolates_the_table_exactly_at_samples) {
  Fixture& f = fx();
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  for (int k = 0; k < f.model.phase_size; k += 17)
    EXPECT_NEAR(source_value(f.model, 2, 2 * kPi * k / f.model.phase_size), f.model.phase_table[2][k + 1], 1e-12);
  // between samples: close to the analytic shape the table was sampled from
  const double th = 1.2345;
  EXPECT_NEAR(source_value(f.model, 0, th), std::sin(th) + 0.2 * std::cos(3 * th), 1e-5);
}

TEST(PrimitivesFirmware, oscillators_stay_on_the_unit_circle_at_the_right_frequency) {
  Fixture& f = fx();
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  ASSERT_EQ(primitives::load_planner_model(f.model, f.planner), planner::PlannerStatus::ok);
  ASSERT_EQ(planner::plan_goal(f.planner, {2.5, 0.2}, f.plan), planner::PlannerStatus::ok);
  ASSERT_EQ(start_plan(f.model, f.plan, f.data), PrimitiveStatus::ok);
  for (int k = 0; k < 640; ++k) ASSERT_EQ(synthesize_tick(f.model, f.data), PrimitiveStatus::ok);
  // analytic solution on the limit cycle: phase = omega t
  EXPECT_NEAR(f.data.leader_phase, f.model.omega * 640 * 0.005, 1e-7);  // RK4 phase drift
  for (int j = 0; j < f.model.sources; ++j)
    EXPECT_NEAR(std::hypot(f.data.osc_x[j], f.data.osc_y[j]), 1.0, 1e-8);  // RK4 at 5 ms
}

TEST(PrimitivesFirmware, replan_keeps_started_actions_and_blends) {
  Fixture& f = fx();
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  ASSERT_EQ(primitives::load_planner_model(f.model, f.planner), planner::PlannerStatus::ok);
  ASSERT_EQ(planner::plan_goal(f.planner, {2.4, 0.2}, f.plan), planner::PlannerStatus::ok);
  ASSERT_EQ(start_plan(f.model, f.plan, f.data), PrimitiveStatus::ok);
  const int before = f.data.plan.normal_steps;
  const double first = f.data.plan.actions[0].step_length;
  double prev[capacity::kMaxJoints];
  for (int k = 0; k < 200; ++k) EXPECT_EQ(synthesize_tick(f.model, f.data), PrimitiveStatus::ok);
  for (int i = 0; i < f.model.nj; ++i) prev[i] = f.data.q[i];
  ASSERT_EQ(planner::replan(f.planner, {3.2, 0.2}, f.data.tick, f.plan), planner::PlannerStatus::ok);
  ASSERT_EQ(update_plan(f.model, f.plan, f.data), PrimitiveStatus::ok);
  EXPECT_EQ(f.data.plan.actions[0].step_length, first);
  EXPECT_GT(f.data.plan.normal_steps, before);
  while (!finished(f.data)) {
    EXPECT_EQ(synthesize_tick(f.model, f.data), PrimitiveStatus::ok);
    for (int i = 0; i < f.model.nj; ++i) {
      ASSERT_LE(std::abs(f.data.q[i] - prev[i]), f.model.vmax[i] * 0.005);
      prev[i] = f.data.q[i];
    }
  }
  EXPECT_EQ(f.data.rate_limited_ticks, 0);
}

// Ticks of the synthesis to the end, every joint of every tick (for exact comparisons).
int run_to_end(const PrimitiveModel& m, SynthesisData& d, double* out, int max_values) {
  int n = 0;
  while (!finished(d)) {
    if (synthesize_tick(m, d) != PrimitiveStatus::ok) return -1;
    for (int i = 0; i < m.nj && n < max_values; ++i) out[n++] = d.q[i];
  }
  return n;
}

TEST(PrimitivesFirmware, refused_or_unchanged_update_leaves_the_synthesis_as_it_was) {
  Fixture& f = fx();
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  ASSERT_EQ(primitives::load_planner_model(f.model, f.planner), planner::PlannerStatus::ok);
  ASSERT_EQ(planner::plan_goal(f.planner, {2.6, 0.2}, f.plan), planner::PlannerStatus::ok);
  // Truth: the same plan synthesized with no update call at all (the synthesis is pure).
  static SynthesisData reference;
  ASSERT_EQ(start_plan(f.model, f.plan, reference), PrimitiveStatus::ok);
  for (int k = 0; k < 400; ++k) ASSERT_EQ(synthesize_tick(f.model, reference), PrimitiveStatus::ok);
  ASSERT_EQ(start_plan(f.model, f.plan, f.data), PrimitiveStatus::ok);
  for (int k = 0; k < 400; ++k) ASSERT_EQ(synthesize_tick(f.model, f.data), PrimitiveStatus::ok);
  // unchanged plan: nothing to do
  ASSERT_EQ(update_plan(f.model, f.plan, f.data), PrimitiveStatus::ok);
  // a plan that changes an action already started (the first step, tick 400 is in action 1)
  static planner::Plan changed;
  changed = f.plan;
  changed.actions[0].step_length += 0.01;
  changed.actions[0].params[0] += 0.01;
  EXPECT_EQ(update_plan(f.model, changed, f.data), PrimitiveStatus::plan_mismatch);
  EXPECT_STREQ(name(PrimitiveStatus::plan_mismatch), "plan_mismatch");
  // a fresh plan for another goal restarts at tick 0: refused mid-walk
  ASSERT_EQ(planner::plan_goal(f.planner, {3.4, 0.2}, changed), planner::PlannerStatus::ok);
  EXPECT_EQ(update_plan(f.model, changed, f.data), PrimitiveStatus::plan_mismatch);
  static double a[80000], b[80000];
  const int na = run_to_end(f.model, f.data, a, 80000), nb = run_to_end(f.model, reference, b, 80000);
  ASSERT_GT(na, 0);
  ASSERT_EQ(na, nb);
  for (int k = 0; k < na; ++k) ASSERT_EQ(a[k], b[k]) << k;
}

TEST(PrimitivesFirmware, update_recomputes_exactly_the_weights_of_the_new_actions) {
  Fixture& f = fx();
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  ASSERT_EQ(primitives::load_planner_model(f.model, f.planner), planner::PlannerStatus::ok);
  ASSERT_EQ(planner::plan_goal(f.planner, {2.4, 0.2}, f.plan), planner::PlannerStatus::ok);
  ASSERT_EQ(start_plan(f.model, f.plan, f.data), PrimitiveStatus::ok);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(synthesize_tick(f.model, f.data), PrimitiveStatus::ok);
  ASSERT_EQ(planner::replan(f.planner, {3.2, 0.2}, f.data.tick, f.plan), planner::PlannerStatus::ok);
  ASSERT_EQ(update_plan(f.model, f.plan, f.data), PrimitiveStatus::ok);
  ASSERT_EQ(f.data.plan.count, f.plan.count);
  // Truth: LWLR evaluated on its own for each action's task parameters.
  static double w[capacity::kMaxJoints][kMaxWeightsPerJoint];
  double kernel[capacity::kMaxTrainingExamples];
  for (int c = 0; c < f.plan.count; ++c) {
    const planner::PlannedAction& act = f.plan.actions[c];
    lwlr_weights(f.model, act.action, act.params, kernel, w);
    const int per_joint = 2 + f.model.sources_action[planner::index(act.action)];
    for (int i = 0; i < f.model.nj; ++i)
      for (int k = 0; k < per_joint; ++k) ASSERT_EQ(f.data.weights[c][i][k], w[i][k]) << c;
  }
}

TEST(PrimitivesFirmware, malformed_plans_are_refused) {
  Fixture& f = fx();
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  ASSERT_EQ(primitives::load_planner_model(f.model, f.planner), planner::PlannerStatus::ok);
  static planner::Plan p;
  p = planner::Plan{};
  EXPECT_EQ(start_plan(f.model, p, f.data), PrimitiveStatus::plan_invalid);  // empty
  ASSERT_EQ(planner::plan_goal(f.planner, {2.5, 0.2}, p), planner::PlannerStatus::ok);
  static planner::Plan bad;
  bad = p;
  bad.actions[1].start_tick += 1;  // not on the action grid of this table's period
  EXPECT_EQ(start_plan(f.model, bad, f.data), PrimitiveStatus::plan_invalid);
  bad = p;
  bad.total_ticks += 320;
  EXPECT_EQ(start_plan(f.model, bad, f.data), PrimitiveStatus::plan_invalid);
  bad = p;
  bad.actions[bad.count - 1].param_count = 1;  // the reach memory takes [reach, depth]
  EXPECT_EQ(start_plan(f.model, bad, f.data), PrimitiveStatus::value_out_of_range);
  EXPECT_STREQ(name(PrimitiveStatus::plan_invalid), "plan_invalid");
  static PrimitiveModel unbound;
  EXPECT_EQ(start_plan(unbound, p, f.data), PrimitiveStatus::not_ready);
}

}  // namespace
}  // namespace walkreach::primitives
