// The naive baseline's player (firmware/control/naive_player.hpp, docs/eval.md "The naive
// baseline"): on the HRP-2 model and a freshly trained full-body table, against the
// synthesis run on its own (the same plan, ticked beside it): what reaches the servos is
// the synthesis, legs included, after a fade from the measured posture; goals are checked.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "firmware/control/naive_player.hpp"
#include "host/demos/generator.hpp"
#include "host/model/urdf_model.hpp"
#include "host/primitives/model_check.hpp"
#include "host/primitives/training.hpp"
#include "tests/primitives/synthetic_table.hpp"

namespace walkreach::control {
namespace {

constexpr double kDt = capacity::kControlPeriodUs * 1e-6;

struct Tables {
  std::unique_ptr<model::Model> robot;
  std::vector<std::uint8_t> model_image, full_body;
  std::uint64_t hash = 0;
  tables::TableView view;
  primitives::PrimitiveModel primitives;
};

Tables& tables() {
  static std::unique_ptr<Tables> t = [] {
    auto p = std::make_unique<Tables>();
    demos::GeneratorOptions g;
    g.urdf = WALKREACH_SOURCE_DIR "/sim/robot/hrp2.urdf";
    const auto trials = demos::generate_demonstrations(g);
    p->model_image = host::build_model_table(host::parse_urdf_file(g.urdf));
    p->robot = host::load_model_image(p->model_image, "hrp2");
    const primitives::ModelInfo info = primitives::read_model_table(p->model_image, "hrp2");
    p->hash = info.hash;
    primitives::TrainOptions o;
    o.full_body = true;
    p->full_body = primitives::train(trials, info.limits, info.hash, o).table;
    if (primitives::load_primitive_table(p->full_body.data(), p->full_body.size(), info.hash, p->view, p->primitives) !=
        primitives::PrimitiveStatus::ok)
      std::abort();
    return p;
  }();
  return *t;
}

hal::SensorFrame half_sitting(const model::Model& robot) {
  hal::SensorFrame s;
  s.joint_count = robot.n_joints;
  for (int j = 0; j < robot.n_joints; ++j) s.q[j] = robot.half_sitting[7 + j];
  return s;
}

hal::Goal goal(double distance, double depth, std::uint16_t sequence = 1) {
  hal::Goal g;
  g.drawer_distance_m = distance, g.object_depth_m = depth, g.sequence = sequence;
  return g;
}

TEST(NaivePlayer, refuses_an_upper_body_table) {
  Tables& t = tables();
  static std::uint8_t buffer[256 * 1024];
  const std::size_t n = primitives::testing::make_synthetic_table(buffer, sizeof buffer);
  ASSERT_GT(n, 0u);
  tables::TableView view;
  static primitives::PrimitiveModel upper;
  ASSERT_EQ(primitives::load_primitive_table(buffer, n, primitives::testing::kSynthModelHash, view, upper),
            primitives::PrimitiveStatus::ok);
  ASSERT_FALSE(upper.full_body);
  static NaiveModel m;
  EXPECT_EQ(init_naive(*t.robot, upper, m), Status::invalid_argument);
  EXPECT_FALSE(m.valid);
  static NaiveData d;
  EXPECT_EQ(start_naive(m, d, half_sitting(*t.robot)), Status::not_ready);
  hal::JointCommand out;
  EXPECT_EQ(tick_naive(m, d, half_sitting(*t.robot), out), Status::not_ready);
  EXPECT_FALSE(out.enable);
}

TEST(NaivePlayer, refuses_bad_goals_and_keeps_standing) {
  Tables& t = tables();
  static NaiveModel m;
  m.blend_s = 0.0;  // the fade would divide by zero
  EXPECT_EQ(init_naive(*t.robot, t.primitives, m), Status::invalid_argument);
  m.blend_s = 0.4;
  EXPECT_EQ(init_naive(*t.robot, t.primitives, m, -0.1), Status::invalid_argument);
  ASSERT_EQ(init_naive(*t.robot, t.primitives, m), Status::ok);
  static NaiveData d;
  EXPECT_EQ(submit_naive_goal(m, d, goal(2.5, 0.2)), GoalRefusal::not_ready);  // before start
  hal::SensorFrame s = half_sitting(*t.robot);
  s.q[3] = std::nan("");
  EXPECT_EQ(start_naive(m, d, s), Status::invalid_argument);
  s = half_sitting(*t.robot);
  ASSERT_EQ(start_naive(m, d, s), Status::ok);
  EXPECT_EQ(submit_naive_goal(m, d, goal(std::nan(""), 0.2)), GoalRefusal::invalid);
  EXPECT_EQ(d.last_verdict, GoalVerdict::non_finite);
  EXPECT_EQ(submit_naive_goal(m, d, goal(0.1, 0.2)), GoalRefusal::behind);
  EXPECT_EQ(submit_naive_goal(m, d, goal(2.5, 0.9)), GoalRefusal::invalid);
  EXPECT_EQ(d.last_verdict, GoalVerdict::depth_out_of_range);
  EXPECT_EQ(d.state, WalkState::standing);
  hal::JointCommand out;
  for (int k = 0; k < 10; ++k) ASSERT_EQ(tick_naive(m, d, s, out), Status::ok);
  for (int j = 0; j < t.robot->n_joints; ++j) EXPECT_EQ(out.q_ref[j], s.q[j]) << j;  // the posture held
  ASSERT_EQ(submit_naive_goal(m, d, goal(2.5, 0.2)), GoalRefusal::none);
  EXPECT_EQ(d.state, WalkState::walking);
  EXPECT_EQ(submit_naive_goal(m, d, goal(2.7, 0.2, 2)), GoalRefusal::busy);  // no re-planning
}

TEST(NaivePlayer, plays_the_synthesis_legs_included_after_a_fade_from_the_measured_posture) {
  Tables& t = tables();
  static NaiveModel m;
  ASSERT_EQ(init_naive(*t.robot, t.primitives, m), Status::ok);
  static NaiveData d;
  const hal::SensorFrame s = half_sitting(*t.robot);
  ASSERT_EQ(start_naive(m, d, s), Status::ok);
  ASSERT_EQ(submit_naive_goal(m, d, goal(2.6, 0.2)), GoalRefusal::none);
  // the reference: the planner and the synthesis run on their own on the same goal, with
  // the closed loop's longest step
  planner::PlannerModel pm;
  ASSERT_EQ(primitives::load_planner_model(t.primitives, pm), planner::PlannerStatus::ok);
  pm.max_step = WalkingConfig{}.wpg.step_x_max;
  static planner::Plan plan;
  planner::PlanGoal pg;
  pg.distance = 2.6, pg.depth = 0.2;
  ASSERT_EQ(planner::plan_goal(pm, pg, plan), planner::PlannerStatus::ok);
  static primitives::SynthesisData ref;
  ASSERT_EQ(primitives::start_plan(t.primitives, plan, ref), primitives::PrimitiveStatus::ok);
  const primitives::PrimitiveModel& p = t.primitives;
  ASSERT_TRUE(p.full_body);
  int legs = 0;
  for (int i = 0; i < p.nj; ++i) legs += p.joint_index[i] < 12 ? 1 : 0;
  EXPECT_EQ(legs, 12);  // the legs come from the table
  const int blend_ticks = static_cast<int>(std::ceil(m.blend_s / kDt));
  hal::JointCommand out;
  double first_offset[capacity::kMaxJoints] = {};
  double worst_step = 0.0, prev[capacity::kMaxJoints];
  int ticks = 0;
  bool after_blend_exact = true;
  while (d.state == WalkState::walking && ticks < 20000) {
    ASSERT_EQ(tick_naive(m, d, s, out), Status::ok);
    ASSERT_EQ(primitives::synthesize_tick(p, ref), primitives::PrimitiveStatus::ok);
    for (int i = 0; i < p.nj; ++i) {
      const int j = static_cast<int>(p.joint_index[i]);
      ASSERT_TRUE(std::isfinite(out.q_ref[j]));
      const double off = out.q_ref[j] - ref.q[i];
      if (ticks == 0) {
        EXPECT_NEAR(out.q_ref[j], s.q[j], 1e-12) << j;  // starts where the robot is
        first_offset[i] = off;
      } else if (ticks < blend_ticks) {
        EXPECT_LE(std::fabs(off), std::fabs(first_offset[i]) + 1e-12) << j;  // the fade only shrinks
      } else {
        after_blend_exact = after_blend_exact && out.q_ref[j] == ref.q[i];
      }
      if (ticks > 0) worst_step = std::fmax(worst_step, std::fabs(out.q_ref[j] - prev[j]));
    }
    for (int j = 0; j < t.robot->n_joints; ++j) prev[j] = out.q_ref[j];
    ++ticks;
  }
  EXPECT_TRUE(after_blend_exact);  // then exactly the synthesis
  EXPECT_EQ(static_cast<std::uint32_t>(ticks), plan.total_ticks);
  EXPECT_EQ(d.state, WalkState::standing);
  EXPECT_LT(worst_step, 0.05);  // no jump between ticks (joint velocity limits x 5 ms are 0.02-0.04 rad)
  // standing after the plan: the last posture held
  double last[capacity::kMaxJoints];
  for (int j = 0; j < t.robot->n_joints; ++j) last[j] = out.q_ref[j];
  for (int k = 0; k < 50; ++k) ASSERT_EQ(tick_naive(m, d, s, out), Status::ok);
  for (int j = 0; j < t.robot->n_joints; ++j) EXPECT_EQ(out.q_ref[j], last[j]) << j;
}

}  // namespace
}  // namespace walkreach::control
