// The simulation does not depend on which way the robot faces (docs/sim.md "Contact"): a
// world turned about the vertical is the same world. The robot twists its hips fast enough
// for the soles to slip on the ground in yaw (friction at its limit, where the shape of the
// friction pyramid matters); started at different headings, the motion seen from the
// robot's start frame must be the same. Truth: the rotational symmetry of the physics. With
// ODE's default friction directions (world x and y for a level ground) the slip differed
// by heading; the check below fails then.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "firmware/model/hrp2_robot.hpp"
#include "sim/hrp2.hpp"
#include "sim/simulation.hpp"

namespace walkreach::sim {
namespace {

struct TwistResult {
  Eigen::Isometry3d root;      // final pose, in the start frame (the start heading taken out)
  Eigen::Isometry3d sole[2];   // final sole poses, the same frame
  double sole_yaw_slip[2] = {};  // [rad] each sole's yaw change over the run
};

double yaw_of(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

// Both hip yaws in phase, 0.25 rad at 2.5 Hz for 2 s: the pelvis swings about the
// vertical over the feet, whose reaction torque exceeds what the soles' friction holds.
TwistResult twist_at_heading(double heading) {
  SimConfig config = hrp2_config();
  config.initial_yaw = heading;
  Simulation sim(config);
  const Eigen::Isometry3d start = Eigen::Isometry3d(Eigen::AngleAxisd(-heading, Eigen::Vector3d::UnitZ()));
  double sole_yaw0[2];
  for (int s = 0; s < 2; ++s) sole_yaw0[s] = yaw_of(sim.frame_pose(config.sole_frames[static_cast<std::size_t>(s)]).linear());
  std::vector<double> q(model::kHrp2HalfSitting, model::kHrp2HalfSitting + model::kHrp2JointCount);
  const int steps_per_period = 5;
  const double period = steps_per_period * config.physics_dt;
  sim.set_enabled(true);
  for (int k = 0; k < 400; ++k) {  // 400 periods of 5 ms
    const double t = (k + 1) * period;
    const double ramp = std::fmin(1.0, t / 0.4);
    const double yaw = ramp * 0.25 * std::sin(2.0 * M_PI * 2.5 * t);
    q[0] = model::kHrp2HalfSitting[0] + yaw;  // RLEG_JOINT0, hip yaw
    q[6] = model::kHrp2HalfSitting[6] + yaw;  // LLEG_JOINT0
    sim.set_targets(q.data(), period);
    for (int i = 0; i < steps_per_period; ++i) EXPECT_TRUE(sim.step());
  }
  TwistResult r;
  r.root = start * sim.sensors().root_pose;
  for (int s = 0; s < 2; ++s) {
    const Eigen::Isometry3d sole = sim.frame_pose(config.sole_frames[static_cast<std::size_t>(s)]);
    r.sole[s] = start * sole;
    r.sole_yaw_slip[s] = yaw_of(sole.linear()) - sole_yaw0[s];
  }
  EXPECT_FALSE(sim.sensors().fell) << "heading " << heading;
  return r;
}

TEST(SimHeading, a_slipping_twist_is_the_same_at_every_heading) {
  const TwistResult ref = twist_at_heading(0.0);
  std::printf("heading 0: sole yaw slip right %.2f mrad, left %.2f mrad; root (%.5f, %.5f) yaw %.5f\n",
              1e3 * ref.sole_yaw_slip[0], 1e3 * ref.sole_yaw_slip[1], ref.root.translation().x(), ref.root.translation().y(),
              yaw_of(ref.root.linear()));
  // the friction was at its limit: the soles turned on the ground
  EXPECT_GT(std::fabs(ref.sole_yaw_slip[0]), 2e-3);
  EXPECT_GT(std::fabs(ref.sole_yaw_slip[1]), 2e-3);
  for (double heading : {0.7, -2.0}) {
    const TwistResult r = twist_at_heading(heading);
    double position = (r.root.translation() - ref.root.translation()).norm();
    double angle = Eigen::AngleAxisd(r.root.linear() * ref.root.linear().transpose()).angle();
    for (int s = 0; s < 2; ++s) {
      position = std::fmax(position, (r.sole[s].translation() - ref.sole[s].translation()).norm());
      angle = std::fmax(angle, Eigen::AngleAxisd(r.sole[s].linear() * ref.sole[s].linear().transpose()).angle());
    }
    std::printf("heading %.1f: sole yaw slip right %.2f mrad, left %.2f mrad; root and soles differ from heading 0 "
                "by %.3g m, %.3g rad\n",
                heading, 1e3 * r.sole_yaw_slip[0], 1e3 * r.sole_yaw_slip[1], position, angle);
    EXPECT_LT(position, 1e-6) << "heading " << heading;
    EXPECT_LT(angle, 1e-6) << "heading " << heading;
  }
}

}  // namespace
}  // namespace walkreach::sim
