// The drawer scene and the grasp model: the cabinet and drawer stand where the scene
// config puts them, the object rests inside at the configured depth; closing the left
// gripper at the handle attaches the hand (a fixed joint); pulling the arm back opens the
// drawer along its slide, and the object rides along; opening the gripper lets go.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "firmware/model/hrp2_robot.hpp"
#include "sim/hrp2.hpp"

namespace walkreach::sim {
namespace {

constexpr int kLeftGripper = 29;   // LARM_JOINT6
constexpr int kLeftShoulder = 23;  // LARM_JOINT0 (pitch: + swings the arm backwards)

TEST(SimScene, object_rests_in_the_drawer_at_the_configured_place) {
  SimConfig c = hrp2_config();
  c.scene.enabled = true;
  c.scene.drawer_distance = 1.5;
  c.scene.lateral_offset = 0.2;
  c.scene.object_depth = 0.25;
  Simulation sim(c);
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(sim.step());
  const Scene& scene = sim.scene();
  EXPECT_NEAR(scene.object_position.x(), 1.5 + 0.25, 1e-3);
  EXPECT_NEAR(scene.object_position.y(), 0.2 + c.scene.object_lateral, 1e-3);
  // the object rests on the drawer bottom at the task's height (firmware/common/drawer_task.hpp)
  EXPECT_NEAR(scene.object_position.z(), task::kObjectHeight, 1e-3);
  EXPECT_NEAR(scene.drawer_opening, 0.0, 1e-6);  // closed, held by the slide friction
  EXPECT_NEAR(scene.handle_position.x(), 1.5 - c.scene.handle_protrusion, 1e-6);
  EXPECT_NEAR(scene.handle_position.y(), 0.2 + c.scene.handle_lateral, 1e-6);
  EXPECT_NEAR(scene.handle_position.z(), task::kHandleHeight, 1e-6);
  EXPECT_FALSE(sim.sensors().fell);
  EXPECT_FALSE(sim.sensors().grasping[1]);
}

// move_scene turns the whole cabinet: after settling, the object rests in the drawer and
// the handle sits where the task geometry (firmware/common/drawer_task.hpp), rotated by the
// yaw about the front's middle, puts them; the drawer stays closed (the slide turned with
// it: a slide left along x would let the turned drawer fall out or jam). Moved back to yaw
// 0 at the first place, everything is where the unturned scene had it.
TEST(SimScene, a_turned_scene_rests_with_the_task_geometry_rotated) {
  SimConfig c = hrp2_config();
  c.scene.enabled = true;
  c.scene.drawer_distance = 6.0;
  c.scene.object_depth = 0.25;
  Simulation sim(c);
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(sim.step());
  const Eigen::Vector3d handle0 = sim.scene().handle_position, object0 = sim.scene().object_position;
  const double yaw = 0.6, x = 3.0, y = -1.0, depth = 0.2;
  ASSERT_TRUE(sim.move_scene(x, y, depth, yaw));
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(sim.step());
  const Scene& scene = sim.scene();
  const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw)), left(-std::sin(yaw), std::cos(yaw));
  const Eigen::Vector2d front(x, y);
  const Eigen::Vector2d handle = front - c.scene.handle_protrusion * along + c.scene.handle_lateral * left;
  const Eigen::Vector2d object = front + depth * along + c.scene.object_lateral * left;
  EXPECT_NEAR(scene.handle_position.x(), handle.x(), 1e-3);
  EXPECT_NEAR(scene.handle_position.y(), handle.y(), 1e-3);
  EXPECT_NEAR(scene.handle_position.z(), task::kHandleHeight, 1e-3);
  EXPECT_NEAR(scene.object_position.x(), object.x(), 2e-3);
  EXPECT_NEAR(scene.object_position.y(), object.y(), 2e-3);
  EXPECT_NEAR(scene.object_position.z(), task::kObjectHeight, 1e-3);
  EXPECT_NEAR(scene.drawer_opening, 0.0, 1e-4);
  ASSERT_TRUE(sim.move_scene(6.0, 0.0, 0.25, 0.0));
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(sim.step());
  EXPECT_LT((sim.scene().handle_position - handle0).norm(), 1e-3);
  EXPECT_LT((sim.scene().object_position - object0).norm(), 2e-3);
  EXPECT_FALSE(sim.sensors().fell);
}

TEST(SimScene, closed_left_hand_at_the_handle_grasps_and_pulls_the_drawer_open) {
  // find where the left hand is in half-sitting, and put the handle there
  Eigen::Vector3d hand;
  {
    Simulation probe(hrp2_config());
    hand = probe.frame_pose("LARM_HAND").translation();
  }
  SimConfig c = hrp2_config();
  c.scene.enabled = true;
  // This test's own drawer, placed at the hand: narrow, with the handle in its middle
  // (the task's wide drawer would stand where the robot's legs are) and the bar 6 cm in
  // front, 7 cm below the top. (With the task's handle, 5 cm in front and 7.5 cm below,
  // the same arm swing pulls 91 mm and its abrupt end at the ramp's end lets the object
  // slide 17 mm on the drawer bottom: physical, but not what this checks.)
  c.scene.drawer_width = 0.44;
  c.scene.handle_lateral = 0.0;
  c.scene.object_lateral = 0.0;
  c.scene.handle_protrusion = 0.06;
  c.scene.handle_height_below_top = 0.07;
  c.scene.drawer_distance = hand.x() + c.scene.handle_protrusion;  // the handle bar in front of the drawer
  c.scene.lateral_offset = hand.y() - c.scene.handle_lateral;
  c.scene.drawer_top_height = hand.z() + c.scene.handle_height_below_top;
  c.scene.object_depth = 0.2;
  Simulation sim(c);
  ASSERT_LT((sim.scene().handle_position - hand).norm(), 1e-9);

  double q[model::kHrp2JointCount];
  for (int i = 0; i < model::kHrp2JointCount; ++i) q[i] = model::kHrp2HalfSitting[i];
  q[kLeftGripper] = -0.1;  // close
  sim.set_targets(q, 0.005);
  ASSERT_TRUE(sim.step());
  EXPECT_TRUE(sim.sensors().grasping[1]);
  EXPECT_FALSE(sim.sensors().grasping[0]);
  const double object_x0 = sim.scene().object_position.x();

  q[kLeftShoulder] += 0.35;  // swing the arm back
  sim.set_targets(q, 1.5);
  while (sim.time() < 2.5) ASSERT_TRUE(sim.step());
  const double opening = sim.scene().drawer_opening;
  std::printf("drawer opened by %.1f mm, object moved %.1f mm\n", 1e3 * opening,
              1e3 * (object_x0 - sim.scene().object_position.x()));
  EXPECT_GT(opening, 0.03);
  EXPECT_NEAR(object_x0 - sim.scene().object_position.x(), opening, 0.01);
  EXPECT_FALSE(sim.sensors().fell);

  q[kLeftGripper] = 0.3;  // open: let go
  sim.set_targets(q, 0.1);
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(sim.step());
  EXPECT_FALSE(sim.sensors().grasping[1]);
}

TEST(SimScene, a_hand_far_from_any_grasp_point_does_not_grasp) {
  SimConfig c = hrp2_config();
  c.scene.enabled = true;
  c.scene.drawer_distance = 1.0;
  Simulation sim(c);
  double q[model::kHrp2JointCount];
  for (int i = 0; i < model::kHrp2JointCount; ++i) q[i] = model::kHrp2HalfSitting[i];
  q[kLeftGripper] = -0.1;
  q[kLeftGripper - 7] = -0.1;
  sim.set_targets(q, 0.005);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(sim.step());
  EXPECT_FALSE(sim.sensors().grasping[0]);
  EXPECT_FALSE(sim.sensors().grasping[1]);
}

}  // namespace
}  // namespace walkreach::sim
