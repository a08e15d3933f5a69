// The walking controller's planned footsteps (docs/control.md "Footsteps", "Lateral"), on
// a kinematic robot (tests/control/walking_fixture.hpp), so that every landing is the
// WPG's own: truth is the step planner's plan (its footsteps, in the plan frame from the
// pelvis at the start) and the goal's lateral offset, which the feet must end beside.
// Every footstep but the closing one lands exactly where it was fixed; the closing step
// and the plan-to-WPG mapping after a re-plan are held to the 10 mm between
// executed and planned steps (paper Fig. 9), because the WPG yaws the feet by the
// synthesis' yaw rate against the footsteps' straight line (docs/control.md "Footsteps":
// 0.016 rad at the end of the 2.6 m walk, the closing step, placed beside the one before
// it across the yawed foot, 0.7-3 mm off; measured here).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/control/walking_fixture.hpp"

namespace walkreach::control::test {
namespace {

const wpg::FootPose& foot_pose(const WalkingData& d, Foot foot) {
  return foot == Foot::left ? d.wpg_out.left : d.wpg_out.right;
}

// The walk until the reach begins: for every step number, the closest the WPG's foot of
// that step (in the footstep plan in force) came to its fixed footstep while on the ground
// (z = 0: a swinging foot reaches its landing point only when it lands). Optionally a
// second goal at `jump_tick`, relative to the pelvis then (the odometry's, exact here).
struct Walk {
  double closest[256];     // [m] by WPG step number; 1e9: never on the ground near it
  int jump_step = -1;      // the WPG's step counter at the jump
  double end_x[2] = {};    // [m] feet x at the reach's start, kRight / kLeft order of Foot
};

Walk walk_to_reach(Fixture& f, int jump_tick = -1, double jump_to = 0.0) {
  Walk w;
  for (double& c : w.closest) c = 1e9;
  for (int k = 0; k < 6000 && f.data.state != WalkState::reaching; ++k) {
    if (k == jump_tick) {
      // in the pelvis frame (x along its heading), as the goal frame is
      hal::Goal g = f.data.goal;
      const double c = std::cos(f.data.odometry.base_yaw), s = std::sin(f.data.odometry.base_yaw);
      const double dx = jump_to - f.data.odometry.base_position[0], dy = -f.data.odometry.base_position[1];
      g.drawer_distance_m = c * dx + s * dy;
      g.lateral_offset_m = -s * dx + c * dy;
      g.sequence = static_cast<std::uint16_t>(g.sequence + 1);
      EXPECT_EQ(submit_goal(f.walking, f.data, g), GoalRefusal::none);
      w.jump_step = f.data.wpg_out.step_index;
    }
    EXPECT_EQ(step(f), Status::ok) << "tick " << k;
    const wpg::FootstepPlan& fp = f.data.footstep_plan;
    for (int i = 0; i < fp.count; ++i) {
      const wpg::FootPose& p = foot_pose(f.data, fp.steps[i].foot);
      if (p.z > 1e-9 || fp.steps[i].step < 0 || fp.steps[i].step >= 256) continue;
      double& c = w.closest[fp.steps[i].step];
      c = std::fmin(c, std::hypot(p.x - fp.steps[i].x, p.y - fp.steps[i].y));
    }
  }
  w.end_x[index(Foot::right)] = f.data.wpg_out.right.x;
  w.end_x[index(Foot::left)] = f.data.wpg_out.left.x;
  return w;
}

// Every footstep of the plan is where the WPG lands that foot (to 1e-6 m: the kinematic
// robot follows exactly, and no footstep needed the WPG's reachable-region clamp), the
// footsteps are the plan's along its axis, and the walk ends with both feet side by side
// beside the goal's lateral offset.
TEST(WalkingController, feet_land_on_the_planned_footsteps_and_end_beside_the_lateral_offset) {
  Fixture& f = fixture();
  for (const double lateral : {0.0, -0.1, 0.1}) {
    start(f, 2.6, 0.2, lateral);
    const planner::Plan plan = f.data.plan;  // the plan as accepted
    const wpg::FootstepPlan fp = f.data.footstep_plan;
    ASSERT_GT(plan.footstep_count, 4);
    ASSERT_EQ(fp.count, plan.footstep_count);
    double worst_plan = 0.0;
    for (int i = 0; i < fp.count; ++i) {
      EXPECT_EQ(fp.steps[i].step, f.data.walk_start_step + 1 + i);
      EXPECT_EQ(fp.steps[i].foot, plan.footsteps[i].side);
      // x along the plan's axis (yaw 0 here) from the pelvis at the plan's start; the
      // lateral offset spread over the walk: each footstep at most |lateral| off its
      // planned y, on the offset's side
      worst_plan = std::fmax(worst_plan, std::fabs(fp.steps[i].x - (f.data.plan_origin_x + plan.footsteps[i].x)));
      const double dy = fp.steps[i].y - (f.data.plan_origin_y + plan.footsteps[i].y);
      EXPECT_LE(std::fabs(dy), std::fabs(lateral) + 1e-9) << "footstep " << i;
      EXPECT_GE(dy * lateral, -1e-12) << "footstep " << i;
    }
    EXPECT_LE(worst_plan, 1e-9) << "lateral " << lateral;
    const Walk w = walk_to_reach(f);
    ASSERT_EQ(f.data.state, WalkState::reaching) << "lateral " << lateral;
    double worst_landing = 0.0;
    for (int i = 0; i + 1 < fp.count; ++i) worst_landing = std::fmax(worst_landing, w.closest[fp.steps[i].step]);
    const double closing = w.closest[fp.steps[fp.count - 1].step];
    EXPECT_LE(worst_landing, 1e-6) << "lateral " << lateral;
    EXPECT_LE(closing, 0.010) << "lateral " << lateral;
    // the last two footsteps side by side, centred on the lateral offset
    const wpg::FootPose& l = f.data.wpg_out.left;
    const wpg::FootPose& r = f.data.wpg_out.right;
    EXPECT_NEAR(0.5 * (l.y + r.y), f.data.plan_origin_y + lateral, 0.010) << "lateral " << lateral;
    EXPECT_NEAR(l.x, r.x, 0.010);
    std::printf("lateral %+.2f: %d footsteps, landed within %.2g m of them, the closing step %.2g m; feet centred at"
                " y %+.4f, %.4f m apart in x; foot yaw %.4f rad\n", lateral, fp.count, worst_landing, closing,
                0.5 * (l.y + r.y), l.x - r.x, l.yaw);
  }
}

// A goal that moves away mid-walk: one re-plan, more footsteps, and the steps after the
// re-plan land on the new plan's footsteps, the walk ending 0.5 m further.
TEST(WalkingController, a_replan_lands_on_the_new_footsteps) {
  Fixture& f = fixture();
  start(f, 2.6, 0.2, 0.0);
  const int before_count = f.data.footstep_plan.count;
  const Walk before = walk_to_reach(f);
  start(f, 2.6, 0.2, 0.0);
  const Walk after = walk_to_reach(f, 400, 3.1);  // 2 s, mid-walk
  ASSERT_EQ(f.data.state, WalkState::reaching);
  EXPECT_EQ(f.data.replans, 1);
  const wpg::FootstepPlan& fp = f.data.footstep_plan;
  EXPECT_GT(fp.count, before_count);
  double worst = 0.0;
  int checked = 0;
  for (int i = 0; i < fp.count; ++i) {
    if (fp.steps[i].step <= after.jump_step + 1) continue;  // landed, or frozen, before the re-plan
    EXPECT_NEAR(fp.steps[i].x, f.data.plan_origin_x + f.data.plan.footsteps[i].x, 0.010);
    if (i + 1 < fp.count) worst = std::fmax(worst, after.closest[fp.steps[i].step]);
    ++checked;
  }
  EXPECT_GE(checked, fp.count - 4);
  EXPECT_LE(worst, 1e-6);
  const double further = after.end_x[0] - before.end_x[0];
  EXPECT_NEAR(further, 0.5, 0.05);  // the planner's stance may differ by its step rounding
  std::printf("re-plan: %d footsteps (was %d), %d after it landed within %.2g m, the walk ends %.3f m further\n",
              fp.count, before_count, checked, worst, further);
}

// Falls (docs/control.md "Falls"): the kinematic walk never reaches fall_tilt, and its
// largest measured tilt stays far below it; a trunk IMU tilted past it mid-walk stops the
// walk (stopped, fell) and the commands hold the last targets from then on; a tilt just
// below it does not. The truth is the IMU orientation the test sets, rotated about a
// horizontal axis by a known angle.
// The reach's schedule on the kinematic robot: ticks until the reach's state clock passes `t`.
void reach_until(Fixture& f, double t) {
  for (int k = 0; k < 4000 && f.data.state == WalkState::reaching && f.data.state_tick * 0.005 < t; ++k)
    ASSERT_EQ(step(f), Status::ok);
}

// Held by the handle, the left arm keeps the configuration it grasped in (docs/control.md
// "Reach", item 4): its posture target (priority 3, the null space of its position task)
// is, from the grasp through the pull and the hold, the commanded arm at the grasp, not the
// walk's posture. (The arm's joints themselves move: the chest turns under the anchored
// hand. The physical consequence, both feet loaded through the reach, is walk_goals_test's.)
TEST(WalkingController, the_left_arm_holds_its_grasp_configuration) {
  Fixture& f = fixture();
  start(f);
  walk_to_reach(f);
  ASSERT_EQ(f.data.state, WalkState::reaching);
  const WalkingConfig& c = f.walking.config;
  ASSERT_EQ(c.hands, HandMode::ik);
  const ik::ArmChain& arm = f.walking.ik.arm[ik::kLeft];
  reach_until(f, c.approach_time - 0.01);
  ASSERT_FALSE(f.data.grasp_anchored);
  double walk_posture_distance = 0.0;  // the walk's posture target against the arm: what it was pulled to
  for (int k = 0; k < ik::kArmTaskJoints; ++k)
    walk_posture_distance = std::fmax(walk_posture_distance,
                                      std::fabs(f.data.upper_now.posture[arm.joint[k]] - f.command.q_ref[arm.joint[k]]));
  double before[ik::kArmTaskJoints];
  for (int k = 0; k < ik::kArmTaskJoints; ++k) before[k] = f.command.q_ref[arm.joint[k]];
  ASSERT_EQ(step(f), Status::ok);
  reach_until(f, c.approach_time + 0.006);
  ASSERT_TRUE(f.data.grasp_anchored);
  for (int k = 0; k < ik::kArmTaskJoints; ++k)
    EXPECT_NEAR(f.data.grasp_arm[k], before[k], 0.02) << "the grasp configuration is the arm's at the grasp, joint " << k;
  int ticks = 0;
  while (f.data.state == WalkState::reaching || f.data.state == WalkState::holding) {
    ASSERT_EQ(step(f), Status::ok);
    if (f.data.state != WalkState::reaching && f.data.state != WalkState::holding) break;
    for (int k = 0; k < ik::kArmTaskJoints; ++k)
      ASSERT_EQ(f.data.upper_now.posture[arm.joint[k]], f.data.grasp_arm[k]) << "posture target, joint " << k << ", tick " << ticks;
    ++ticks;
  }
  EXPECT_GT(ticks, 400);  // grasp, pull, reach and hold: 4.0 s of 5 ms ticks
  EXPECT_GT(walk_posture_distance, 0.05) << "the walk's posture is not the grasp's: the check could not tell them apart";
}

// The drawer's axis in the plan frame (docs/control.md "Reach", item 8). The robot's heading
// slips on the ground (here: the trunk IMU turned by alpha about the vertical from the walk's
// start on; the WPG's plan does not turn): the odometry maps the goal's points into the plan
// frame turned by -alpha, and the drawer's axis must turn with them. The left hand's pull
// (its target's displacement over the pull) and the right hand's way (via point to reach
// end, seen from above) then run along the drawer axis at pi - alpha in the plan frame;
// along the goal's odometry-frame direction (pi) they ran askew of the drawer's slide by
// alpha. Truth: the rotation the odometry applies, alpha, set by the test.
TEST(WalkingController, the_pull_and_the_reach_run_along_the_drawer_when_the_heading_slipped) {
  Fixture& f = fixture();
  const WalkingConfig& c = f.walking.config;
  const double t2 = c.approach_time + c.grasp_time, t3 = t2 + c.pull_time;
  for (const double alpha : {0.0, 0.1, -0.08}) {
    start(f);
    const Eigen::Quaterniond slip(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitZ()));
    const auto slipped_step = [&]() {
      const Status st = step(f);
      const Eigen::Quaterniond q = slip * Eigen::Quaterniond(f.sensors.imu.orientation_wxyz[0], f.sensors.imu.orientation_wxyz[1],
                                                             f.sensors.imu.orientation_wxyz[2], f.sensors.imu.orientation_wxyz[3]);
      f.sensors.imu.orientation_wxyz[0] = q.w(), f.sensors.imu.orientation_wxyz[1] = q.x();
      f.sensors.imu.orientation_wxyz[2] = q.y(), f.sensors.imu.orientation_wxyz[3] = q.z();
      return st;
    };
    for (int k = 0; k < 6000 && f.data.state != WalkState::reaching; ++k) ASSERT_EQ(slipped_step(), Status::ok);
    ASSERT_EQ(f.data.state, WalkState::reaching) << alpha;
    EXPECT_NEAR(f.data.odometry.base_yaw - f.data.wpg_out.trunk_yaw, alpha, 2e-3) << "the odometry sees the slip";
    // the right hand's way in, from above
    const double way = std::atan2(f.data.via[1] - f.data.reach_end[1], f.data.via[0] - f.data.reach_end[0]);
    EXPECT_NEAR(std::remainder(way - (M_PI - alpha), 2 * M_PI), 0.0, 2e-3) << "via point from the reach end, alpha " << alpha;
    // the left hand's pull
    for (int k = 0; k < 4000 && f.data.state_tick * 0.005 < t2 + 0.05; ++k) ASSERT_EQ(slipped_step(), Status::ok);
    const double x0 = f.data.hand_target[ik::kLeft][0], y0 = f.data.hand_target[ik::kLeft][1];
    for (int k = 0; k < 4000 && f.data.state_tick * 0.005 < t3 - 0.05; ++k) ASSERT_EQ(slipped_step(), Status::ok);
    const double dx = f.data.hand_target[ik::kLeft][0] - x0, dy = f.data.hand_target[ik::kLeft][1] - y0;
    ASSERT_GT(std::hypot(dx, dy), 0.1) << "the pull moved the hand";
    EXPECT_NEAR(std::remainder(std::atan2(dy, dx) - (M_PI - alpha), 2 * M_PI), 0.0, 2e-3) << "pull direction, alpha " << alpha;
  }
}

// A goal's walk does not depend on the heading the odometry has when it arrives (the
// heading the robot turned, or slipped, since the controller started; in a soak it grows
// goal after goal). The same goal, relative to the pelvis, arriving at odometry headings 0,
// 0.2 and -0.3 rad: the same plan, the same lateral reference for the WPG, and the planned
// footsteps the same relative to the pelvis. Truth: the rotational symmetry of the task,
// the heading set by the test. Until 2026-12-25 the lateral reference was the drawer's
// odometry-frame y, D sin(heading) at a heading: for a drawer 2.6 m straight ahead at 0.2 rad
// the WPG was asked to side-step 0.52 m while the footsteps went straight.
TEST(WalkingController, a_goal_walks_the_same_at_every_odometry_heading) {
  Fixture& f = fixture();
  struct Seen {
    double lateral_velocity = 0.0;
    int footsteps = 0;
    double step_x[planner::kMaxFootsteps] = {}, step_y[planner::kMaxFootsteps] = {};
  };
  const auto goal_at_heading = [&](double heading, double lateral) {
    start_standing(f);
    // standing, the IMU now reads the robot turned by `heading` since the start
    const Eigen::Quaterniond turned(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()));
    f.sensors.imu.orientation_wxyz[0] = turned.w(), f.sensors.imu.orientation_wxyz[3] = turned.z();
    hal::JointCommand command;
    EXPECT_EQ(control::tick(f.walking, f.data, f.sensors, command), Status::ok);
    EXPECT_NEAR(f.data.odometry.base_yaw, heading, 1e-9);
    hal::Goal goal;
    goal.drawer_distance_m = 2.6, goal.object_depth_m = 0.2, goal.lateral_offset_m = lateral, goal.sequence = 1;
    EXPECT_EQ(control::submit_goal(f.walking, f.data, goal), control::GoalRefusal::none);
    Seen seen;
    seen.lateral_velocity = f.data.lateral_velocity;
    seen.footsteps = f.data.plan.footstep_count;
    for (int i = 0; i < seen.footsteps; ++i) seen.step_x[i] = f.data.plan.footsteps[i].x, seen.step_y[i] = f.data.plan.footsteps[i].y;
    return seen;
  };
  for (const double lateral : {0.0, 0.1}) {
    const Seen ref = goal_at_heading(0.0, lateral);
    ASSERT_GT(ref.footsteps, 4);
    if (lateral == 0.0) EXPECT_EQ(ref.lateral_velocity, 0.0);
    else EXPECT_GT(ref.lateral_velocity, 0.0) << "a drawer to the left: a lateral reference to the left";
    for (const double heading : {0.2, -0.3}) {
      const Seen s = goal_at_heading(heading, lateral);
      EXPECT_NEAR(s.lateral_velocity, ref.lateral_velocity, 1e-9) << "heading " << heading << ", lateral " << lateral;
      ASSERT_EQ(s.footsteps, ref.footsteps);
      for (int i = 0; i < s.footsteps; ++i) {
        EXPECT_NEAR(s.step_x[i], ref.step_x[i], 1e-9) << "footstep " << i;
        EXPECT_NEAR(s.step_y[i], ref.step_y[i], 1e-9) << "footstep " << i;
      }
      std::printf("lateral %+.1f m, heading %+.1f rad: lateral reference %.4f m/s (at heading 0: %.4f)\n", lateral, heading,
                  s.lateral_velocity, ref.lateral_velocity);
    }
  }
}

// The guarded reach (docs/control.md "Reach", item 5): in the second half of the way down,
// the right hand measured more than reach_contact_distance from its commanded place (here:
// the measured shoulder joint held back, as by a contact) ends the reach where it is
// measured; the same deviation before the guard is armed, or none, does not. Truth: the
// forward kinematics of the measured joints, computed here with the model.
TEST(WalkingController, the_guarded_reach_stops_where_the_hand_meets_something) {
  Fixture& f = fixture();
  const WalkingConfig& c = f.walking.config;
  const double t3 = c.approach_time + c.grasp_time + c.pull_time;
  const int shoulder = f.walking.ik.arm[ik::kRight].joint[0];
  // no contact: the whole reach, the kinematic arm follows exactly
  start(f);
  walk_to_reach(f);
  ASSERT_EQ(f.data.state, WalkState::reaching);
  reach_until(f, t3 + c.reach_time + 1.0);
  EXPECT_FALSE(f.data.reach_contact);
  EXPECT_LT(f.data.reach_contact_deviation, 1e-6);
  // a deviation before the guard is armed (the way down's first tenth) is no contact
  start(f);
  walk_to_reach(f);
  reach_until(f, t3 + 0.1 * c.reach_time);
  f.sensors.q[shoulder] -= 0.05;
  ASSERT_EQ(step(f), Status::ok);
  EXPECT_FALSE(f.data.reach_contact);
  // the same in the second half: the reach ends where the hand is measured
  start(f);
  walk_to_reach(f);
  reach_until(f, t3 + 0.6 * c.reach_time);
  ASSERT_EQ(f.data.state, WalkState::reaching);
  ASSERT_FALSE(f.data.reach_contact);
  f.sensors.q[shoulder] -= 0.05;
  // the measured hand: FK of the measured joints on the commanded base
  model::ConfigVector q = f.data.q;
  for (int j = 0; j < f.robot->n_joints; ++j) q[7 + j] = f.sensors.q[j];
  model::Data measured;
  model::forward_kinematics(*f.robot, measured, q);
  model::update_frame_placements(*f.robot, measured);
  const Eigen::Vector3d hand = measured.opf[f.walking.hand_frame[ik::kRight]];
  ASSERT_EQ(step(f), Status::ok);
  ASSERT_TRUE(f.data.reach_contact);
  EXPECT_GT(f.data.reach_contact_deviation, c.reach_contact_distance);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f.data.reach_end[i], hand[i], 1e-6) << i;
  // from then on the hand's target stays there, through the rest of the reach and the hold
  for (int k = 0; k < 300 && f.data.state != WalkState::returning; ++k) {
    ASSERT_EQ(step(f), Status::ok);
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(f.data.hand_target[ik::kRight][i], hand[i], 1e-6) << "tick " << k;
  }
}

TEST(WalkingController, a_measured_fall_stops_the_walk_and_a_lean_does_not) {
  Fixture& f = fixture();
  const double limit = f.walking.config.fall_tilt;
  auto tilted_step = [&f](double angle) {  // one tick with the IMU turned about world (1, 1, 0)
    const Eigen::Quaterniond lean(Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 1, 0).normalized()));
    const Eigen::Quaterniond q = lean * Eigen::Quaterniond(f.sensors.imu.orientation_wxyz[0], f.sensors.imu.orientation_wxyz[1],
                                                           f.sensors.imu.orientation_wxyz[2], f.sensors.imu.orientation_wxyz[3]);
    f.sensors.imu.orientation_wxyz[0] = q.w(), f.sensors.imu.orientation_wxyz[1] = q.x();
    f.sensors.imu.orientation_wxyz[2] = q.y(), f.sensors.imu.orientation_wxyz[3] = q.z();
    return control::tick(f.walking, f.data, f.sensors, f.command);
  };
  for (const double angle : {0.9 * limit, 1.1 * limit}) {
    start(f);
    double largest = 0.0;
    for (int k = 0; k < 400; ++k) {  // 2 s into the walk
      ASSERT_EQ(step(f), Status::ok);
      largest = std::fmax(largest, std::hypot(f.data.odometry.base_tilt[0], f.data.odometry.base_tilt[1]));
    }
    ASSERT_EQ(f.data.state, WalkState::walking);
    EXPECT_LT(largest, 0.2 * limit) << "the kinematic walk's own tilt";
    EXPECT_FALSE(f.data.fell);
    ASSERT_EQ(tilted_step(angle), Status::ok);
    if (angle < limit) {
      EXPECT_EQ(f.data.state, WalkState::walking) << angle;
      EXPECT_FALSE(f.data.fell);
      continue;
    }
    EXPECT_EQ(f.data.state, WalkState::stopped);
    EXPECT_TRUE(f.data.fell);
    EXPECT_NEAR(std::hypot(f.data.odometry.base_tilt[0], f.data.odometry.base_tilt[1]), angle, 0.05);
    hal::JointCommand held = f.command;
    for (int k = 0; k < 20; ++k) {
      ASSERT_EQ(control::tick(f.walking, f.data, f.sensors, f.command), Status::ok);
      for (int j = 0; j < f.robot->n_joints; ++j) ASSERT_EQ(f.command.q_ref[j], held.q_ref[j]) << j;
    }
    hal::Goal goal;
    goal.drawer_distance_m = 2.5, goal.object_depth_m = 0.2, goal.sequence = 2;
    EXPECT_NE(control::submit_goal(f.walking, f.data, goal), control::GoalRefusal::none) << "a goal after the fall";
  }
}

}  // namespace
}  // namespace walkreach::control::test
