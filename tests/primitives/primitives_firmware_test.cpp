// Firmware primitives without the host trainer (also built for aarch64): table binding and
// refusal, planner geometry and re-planning, oscillator behaviour, baked-source interpolation.
#include <gtest/gtest.h>

#include <cmath>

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
  w.add_f64(1, &x, 1);
  std::size_t n = 0;
  w.finish(tables::TableKind::model, 1, 0, "model", n);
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

TEST(PrimitivesFirmware, planner_covers_distance_and_adds_steps_for_far_goals) {
  Fixture& f = fx();
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  int last = 0;
  for (double D = 1.5; D <= 4.0; D += 0.1) {
    ASSERT_EQ(plan_goal(f.model, {D, 0.2}, f.data), PrimitiveStatus::ok) << D;
    double x = 0;
    for (int c = 0; c < f.data.plan.count; ++c) x += f.data.plan.actions[c].step_length;
    EXPECT_NEAR(x + f.data.plan.standoff, D, 1e-9);
    EXPECT_GE(f.data.plan.normal_steps, last);  // monotone in the distance
    last = f.data.plan.normal_steps;
  }
  EXPECT_GE(last, 5);
  EXPECT_EQ(plan_goal(f.model, {std::nan(""), 0.2}, f.data), PrimitiveStatus::goal_invalid);
  EXPECT_EQ(plan_goal(f.model, {40.0, 0.2}, f.data), PrimitiveStatus::goal_unreachable);
}

TEST(PrimitivesFirmware, oscillators_stay_on_the_unit_circle_at_the_right_frequency) {
  Fixture& f = fx();
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  ASSERT_EQ(plan_goal(f.model, {2.5, 0.2}, f.data), PrimitiveStatus::ok);
  for (int k = 0; k < 640; ++k) ASSERT_EQ(synthesize_tick(f.model, f.data), PrimitiveStatus::ok);
  // analytic solution on the limit cycle: phase = omega t
  EXPECT_NEAR(f.data.leader_phase, f.model.omega * 640 * 0.005, 1e-7);  // RK4 phase drift
  for (int j = 0; j < f.model.sources; ++j)
    EXPECT_NEAR(std::hypot(f.data.osc_x[j], f.data.osc_y[j]), 1.0, 1e-8);  // RK4 at 5 ms
}

TEST(PrimitivesFirmware, replan_keeps_started_actions_and_blends) {
  Fixture& f = fx();
  ASSERT_EQ(load_primitive_table(f.image, f.size, testing::kSynthModelHash, f.view, f.model), PrimitiveStatus::ok);
  ASSERT_EQ(plan_goal(f.model, {2.4, 0.2}, f.data), PrimitiveStatus::ok);
  const int before = f.data.plan.normal_steps;
  const double first = f.data.plan.actions[0].step_length;
  double prev[capacity::kMaxJoints];
  for (int k = 0; k < 200; ++k) synthesize_tick(f.model, f.data);
  for (int i = 0; i < f.model.nj; ++i) prev[i] = f.data.q[i];
  ASSERT_EQ(replan_goal(f.model, {3.2, 0.2}, f.data), PrimitiveStatus::ok);
  EXPECT_EQ(f.data.plan.actions[0].step_length, first);
  EXPECT_GT(f.data.plan.normal_steps, before);
  while (!finished(f.data)) {
    synthesize_tick(f.model, f.data);
    for (int i = 0; i < f.model.nj; ++i) {
      ASSERT_LE(std::abs(f.data.q[i] - prev[i]), f.model.vmax[i] * 0.005);
      prev[i] = f.data.q[i];
    }
  }
  EXPECT_EQ(f.data.rate_limited_ticks, 0);
}

}  // namespace
}  // namespace walkreach::primitives
