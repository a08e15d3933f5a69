// The walking controller on the HRP-2 model and a freshly trained primitive table, with a
// kinematic robot: the measured joints are the last targets and the feet loaded as the
// WPG's support phase says, so that what the controller does is its own (no physics).
// Shared by the controller's tests and its benchmark.
#pragma once

#include <cstdlib>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "firmware/control/walking.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/model.hpp"
#include "host/demos/generator.hpp"
#include "host/model/urdf_model.hpp"
#include "host/primitives/model_check.hpp"
#include "host/primitives/training.hpp"

namespace walkreach::control::test {

struct Fixture {
  std::unique_ptr<model::Model> robot;
  std::vector<std::uint8_t> model_image, primitive_image;
  tables::TableView view;
  primitives::PrimitiveModel primitives;
  control::WalkingModel walking;
  control::WalkingData data;
  hal::SensorFrame sensors;
  hal::JointCommand command;
  model::Data kinematics;  // forward kinematics of the commanded configuration (the IMU)
};

inline Fixture& fixture() {
  static std::unique_ptr<Fixture> f = [] {
    auto p = std::make_unique<Fixture>();
    demos::GeneratorOptions g;
    g.urdf = WALKREACH_SOURCE_DIR "/sim/robot/hrp2.urdf";  // ctest runs it from its build folder
    const auto trials = demos::generate_demonstrations(g);
    p->model_image = host::build_model_table(host::parse_urdf_file(g.urdf));
    p->robot = host::load_model_image(p->model_image, "hrp2");
    const primitives::ModelInfo info = primitives::read_model_table(p->model_image, "hrp2");
    const primitives::TrainResult r = primitives::train(trials, info.limits, info.hash, primitives::TrainOptions{});
    p->primitive_image = r.table;
    if (primitives::load_primitive_table(p->primitive_image.data(), p->primitive_image.size(), info.hash, p->view,
                                         p->primitives) != primitives::PrimitiveStatus::ok)
      std::abort();
    if (control::init_model(control::WalkingConfig{}, *p->robot, p->primitives, p->walking) != Status::ok) std::abort();
    return p;
  }();
  return *f;
}

// The controller started, standing in half-sitting on both feet, no goal yet.
inline void start_standing(Fixture& f) {
  f.sensors = hal::SensorFrame{};
  f.sensors.joint_count = f.robot->n_joints;
  for (int j = 0; j < f.robot->n_joints; ++j) f.sensors.q[j] = f.walking.half_sitting[7 + j];
  f.sensors.imu.orientation_wxyz[0] = 1.0;
  f.sensors.foot_wrench[0].force[2] = f.sensors.foot_wrench[1].force[2] = 280.0;
  f.data = control::WalkingData{};
  if (control::start(f.walking, f.data, f.sensors) != Status::ok) std::abort();
}

// Standing in half-sitting, then the goal (drawer distance, object depth, lateral offset).
inline void start(Fixture& f, double distance = 2.6, double depth = 0.2, double lateral = 0.0) {
  start_standing(f);
  hal::Goal goal;
  goal.drawer_distance_m = distance, goal.object_depth_m = depth, goal.lateral_offset_m = lateral, goal.sequence = 1;
  if (control::submit_goal(f.walking, f.data, goal) != control::GoalRefusal::none) std::abort();
}

// One controller tick, then the kinematic robot: measured = commanded. Returns the tick's status.
inline Status step(Fixture& f) {
  const Status s = control::tick(f.walking, f.data, f.sensors, f.command);
  for (int j = 0; j < f.robot->n_joints; ++j) f.sensors.q[j] = f.command.q_ref[j];
  // the trunk IMU: the orientation of its frame on the commanded configuration (the chest
  // joints between the base and the IMU included, as on the robot)
  if (f.walking.imu_frame >= 0) {
    model::forward_kinematics(*f.robot, f.kinematics, f.data.q);
    model::update_frame_placements(*f.robot, f.kinematics);
    const Eigen::Quaterniond q(f.kinematics.oRf[f.walking.imu_frame]);
    f.sensors.imu.orientation_wxyz[0] = q.w(), f.sensors.imu.orientation_wxyz[1] = q.x();
    f.sensors.imu.orientation_wxyz[2] = q.y(), f.sensors.imu.orientation_wxyz[3] = q.z();
  }
  const bool left = f.data.wpg_out.phase != wpg::SupportPhase::right_support;
  const bool right = f.data.wpg_out.phase != wpg::SupportPhase::left_support;
  f.sensors.foot_wrench[0].force[2] = right ? (left ? 280.0 : 560.0) : 0.0;
  f.sensors.foot_wrench[1].force[2] = left ? (right ? 280.0 : 560.0) : 0.0;
  return s;
}

}  // namespace walkreach::control::test
