// With flat feet, the ZMP measured in the simulation (ankle F/T, and the contact centre of
// pressure) matches the multibody ZMP of the simulated motion computed by the firmware
// model (firmware/model: floating-base RNEA from the URDF's model table, docs/model.md) —
// an independent implementation of the dynamics in generalized coordinates
// (tests/sim/model_zmp.hpp). Motion: a lateral sway with a squat
// (tests/sim/sim_scenarios.hpp), 1 kHz, the default stepper.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/hrp2.hpp"
#include "tests/sim/model_zmp.hpp"
#include "tests/sim/sim_scenarios.hpp"

namespace walkreach::sim {
namespace {

TEST(SimZmpModel, measured_zmp_matches_firmware_multibody_zmp_while_swaying) {
  SimConfig config = hrp2_config();
  Simulation sim(config);
  testing::ModelZmp reference(config.urdf_path, sim);
  EXPECT_NEAR(reference.model().total_mass, sim.robot_mass(), 1e-9);

  const double h = config.physics_dt;
  std::vector<double> q_ref;
  double sq_ft = 0.0, sq_cop = 0.0, worst = 0.0, sq_lateral = 0.0;
  int n = 0;
  const int steps = static_cast<int>(6.0 / h);
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    if (k % 5 == 0) {
      testing::sway_posture(std::fmax(0.0, t - 1.0), t > 1.0 ? 0.06 : 0.0, 0.5, t > 1.0 ? 0.3 : 0.0, q_ref);
      sim.set_targets(q_ref.data(), 5 * h);
    }
    ASSERT_TRUE(sim.step());
    const SimSensors& s = sim.sensors();
    ASSERT_FALSE(s.fell);
    Eigen::Vector3d zmp;
    ASSERT_TRUE(reference.after_step(s, h, zmp));
    if (t < 0.5) continue;  // first contact settling
    const double e_ft = (s.zmp_measured - zmp.head<2>()).norm();
    sq_ft += e_ft * e_ft;
    sq_cop += (s.cop_contact - zmp.head<2>()).squaredNorm();
    sq_lateral += (s.zmp_measured.y() - s.com.y()) * (s.zmp_measured.y() - s.com.y());
    worst = std::max(worst, e_ft);
    ++n;
  }
  const double rms_ft = std::sqrt(sq_ft / n), rms_cop = std::sqrt(sq_cop / n);
  std::printf("measured (F/T) vs firmware multibody ZMP: rms %.4f mm, max %.4f mm; contact CoP vs multibody rms %.4f mm; "
              "dynamic part |ZMP - CoM|_y rms %.2f mm\n",
              1e3 * rms_ft, 1e3 * worst, 1e3 * rms_cop, 1e3 * std::sqrt(sq_lateral / n));
  EXPECT_LT(rms_ft, 0.005);   // docs/sim.md: "within a few mm"; budget 5 mm RMS
  EXPECT_LT(rms_cop, 0.005);
  EXPECT_GT(std::sqrt(sq_lateral / n), 0.001);  // the motion is dynamic: ZMP != CoM projection
}

}  // namespace
}  // namespace walkreach::sim

namespace walkreach::sim {
namespace {

// Compound joints (two co-located hinges as one universal joint, the symmetric middle link
// lumped) change the constraint rows, not the mechanics: the same sway gives the same
// joint trajectories and contact forces as 30 separate hinges.
TEST(SimZmpModel, compound_joints_give_the_same_motion_as_separate_hinges) {
  std::vector<double> q_ref;
  std::vector<std::vector<double>> q[2];
  std::vector<double> fz[2];
  for (int variant = 0; variant < 2; ++variant) {
    SimConfig config = hrp2_config();
    config.compound_joints = variant == 1;
    config.ball_joints = false;  // universal pairs only, which are exact (ball compounds: below)
    Simulation sim(config);
    if (variant == 1) {
      EXPECT_EQ(sim.compound_pairs().size(), 8u);
    }
    for (int k = 0; k < 2000; ++k) {
      const double t = k * config.physics_dt;
      if (k % 5 == 0) {
        testing::sway_posture(t, 0.06, 1.0, 0.3, q_ref);
        sim.set_targets(q_ref.data(), 5 * config.physics_dt);
      }
      ASSERT_TRUE(sim.step());
      q[variant].push_back(sim.sensors().q);
      fz[variant].push_back(sim.sensors().contact[0].force.z());
    }
  }
  double dq_max = 0.0, dfz_max = 0.0;
  for (std::size_t k = 0; k < q[0].size(); ++k) {
    for (std::size_t i = 0; i < q[0][k].size(); ++i) dq_max = std::max(dq_max, std::fabs(q[0][k][i] - q[1][k][i]));
    dfz_max = std::max(dfz_max, std::fabs(fz[0][k] - fz[1][k]));
  }
  std::printf("compound vs hinges over 2 s of sway: max |dq| %.2e rad, max |dFz right| %.3f N\n", dq_max, dfz_max);
  EXPECT_LT(dq_max, 1e-4);
  EXPECT_LT(dfz_max, 2.0);
}

// Sway with a squat and the pelvis turning on the hips (hip yaw of both legs, +-0.15 rad at
// 0.5 Hz): the motion that exercises the approximation of the ball compounds (the hip yaw
// link lumped into the waist at its creation orientation).
void sway_and_turn(double t, std::vector<double>& q) {
  testing::sway_posture(t, 0.05, 0.5, 0.3, q);
  const double yaw = 0.15 * std::fmin(1.0, 0.5 * t) * std::sin(2.0 * M_PI * 0.5 * t);
  q[0] += yaw;  // RLEG_JOINT0
  q[6] += yaw;  // LLEG_JOINT0
}

// The default model (ball hips, universal pairs elsewhere) against 30 separate hinges and
// against the firmware's multibody ZMP, on a motion with hip yaw.
TEST(SimZmpModel, ball_hips_follow_separate_hinges_and_the_multibody_zmp_while_turning) {
  std::vector<double> q_ref;
  std::vector<std::vector<double>> q[2];
  std::vector<double> fz[2];
  std::vector<Eigen::Vector2d> zmp[2];
  double zmp_model_sq[2] = {0.0, 0.0};
  int zmp_model_n[2] = {0, 0};
  for (int variant = 0; variant < 2; ++variant) {
    SimConfig config = hrp2_config();
    config.compound_joints = variant == 1;
    Simulation sim(config);
    testing::ModelZmp reference(config.urdf_path, sim);
    if (variant == 1) {
      ASSERT_EQ(sim.compound_balls().size(), 2u);  // the hips; the shoulders' roll range reaches gimbal lock
      for (const Simulation::BallTriple& b : sim.compound_balls())
        EXPECT_TRUE(b.joints[0] == "RLEG_JOINT0" || b.joints[0] == "LLEG_JOINT0") << b.joints[0];
      EXPECT_EQ(sim.compound_pairs().size(), 6u);
      for (const Simulation::BallTriple& b : sim.compound_balls())
        std::printf("ball compound %s %s %s: lumping error %.2e kg m^2\n", b.joints[0].c_str(), b.joints[1].c_str(),
                    b.joints[2].c_str(), b.lumping_error);
    }
    const double h = config.physics_dt;
    for (int k = 0; k < 4000; ++k) {
      const double t = k * h;
      if (k % 5 == 0) {
        sway_and_turn(t, q_ref);
        sim.set_targets(q_ref.data(), 5 * h);
      }
      ASSERT_TRUE(sim.step());
      const SimSensors& s = sim.sensors();
      ASSERT_FALSE(s.fell);
      q[variant].push_back(s.q);
      fz[variant].push_back(s.contact[0].force.z());
      zmp[variant].push_back(s.zmp_measured);
      Eigen::Vector3d model;
      ASSERT_TRUE(reference.after_step(s, h, model));
      if (t > 0.5) {
        zmp_model_sq[variant] += (s.zmp_measured - model.head<2>()).squaredNorm();
        ++zmp_model_n[variant];
      }
    }
  }
  double dq_max = 0.0, dfz_sq = 0.0, dzmp_sq = 0.0;
  for (std::size_t k = 0; k < q[0].size(); ++k) {
    for (std::size_t i = 0; i < q[0][k].size(); ++i) dq_max = std::max(dq_max, std::fabs(q[0][k][i] - q[1][k][i]));
    dfz_sq += (fz[0][k] - fz[1][k]) * (fz[0][k] - fz[1][k]);
    dzmp_sq += (zmp[0][k] - zmp[1][k]).squaredNorm();
  }
  const double n = static_cast<double>(q[0].size());
  const double rms_hinges = std::sqrt(zmp_model_sq[0] / zmp_model_n[0]);
  const double rms_ball = std::sqrt(zmp_model_sq[1] / zmp_model_n[1]);
  std::printf("ball hips vs 30 hinges over 4 s of sway and turn: max |dq| %.2e rad, rms dFz right %.3f N, "
              "rms dZMP %.4f mm; measured vs multibody ZMP rms: hinges %.4f mm, default %.4f mm\n",
              dq_max, std::sqrt(dfz_sq / n), 1e3 * std::sqrt(dzmp_sq / n), 1e3 * rms_hinges, 1e3 * rms_ball);
  EXPECT_LT(dq_max, 1e-3);
  EXPECT_LT(std::sqrt(dfz_sq / n), 1.0);      // [N], of ~290 N per foot
  EXPECT_LT(std::sqrt(dzmp_sq / n), 0.5e-3);  // [m]
  EXPECT_LT(rms_ball, 0.005);                 // docs/sim.md's budget, 5 mm RMS
}

// The ball compounds' joint angles are an exact inverse of the URDF chain: from the waist
// pose and the three hip angles, forward kinematics reproduces the thigh that ODE
// integrated. Their rates agree with the central difference of the angles as well as the
// rates of 30 separate hinges do (the difference is the discretization: the targets ramp
// piecewise linearly over each 5 ms tick).
struct HipChainCheck {
  double rot_err = 0.0, pos_err = 0.0, rate_err = 0.0, rate_max = 0.0;
};

HipChainCheck check_hip_chain(bool compound) {
  SimConfig config = hrp2_config();
  config.compound_joints = compound;
  Simulation sim(config);
  const RobotDescription& robot = sim.robot();
  const double h = config.physics_dt;
  std::vector<double> q_ref, q_all;
  std::vector<std::vector<double>> q, dq;
  HipChainCheck r;
  for (int k = 0; k < 2000; ++k) {
    if (k % 5 == 0) {
      sway_and_turn(k * h, q_ref);
      sim.set_targets(q_ref.data(), 5 * h);
    }
    if (!sim.step()) break;
    sim.robot_joint_positions(q_all);
    for (const Simulation::BallTriple& b : sim.compound_balls()) {
      const Joint* j[3];
      int index[3];
      for (int i = 0; i < 3; ++i) {
        index[i] = robot.find_joint(b.joints[i]);
        j[i] = &robot.joints[static_cast<std::size_t>(index[i])];
      }
      Eigen::Isometry3d pose = sim.body_poses()[static_cast<std::size_t>(j[0]->parent_body)];
      for (int i = 0; i < 3; ++i) pose = pose * j[i]->origin * joint_motion(*j[i], q_all[static_cast<std::size_t>(index[i])]);
      const Eigen::Isometry3d& child = sim.body_poses()[static_cast<std::size_t>(j[2]->child_body)];
      r.rot_err = std::max(r.rot_err, Eigen::AngleAxisd(pose.linear().transpose() * child.linear()).angle());
      r.pos_err = std::max(r.pos_err, (pose.translation() - child.translation()).norm());
    }
    q.push_back(sim.sensors().q);
    dq.push_back(sim.sensors().dq);
  }
  for (std::size_t k = 1; k + 1 < q.size(); ++k)
    for (std::size_t i : {0u, 1u, 2u, 6u, 7u, 8u}) {  // the hip joints, HAL order
      const double fd = (q[k + 1][i] - q[k - 1][i]) / (2 * h);
      r.rate_err = std::max(r.rate_err, std::fabs(fd - dq[k][i]));
      r.rate_max = std::max(r.rate_max, std::fabs(dq[k][i]));
    }
  return r;
}

TEST(SimZmpModel, ball_compound_angles_and_rates_invert_the_hip_chain) {
  {
    SimConfig config = hrp2_config();
    Simulation sim(config);
    ASSERT_EQ(sim.compound_balls().size(), 2u);
  }
  const HipChainCheck ball = check_hip_chain(true), hinges = check_hip_chain(false);
  std::printf("ball hips: FK of the extracted angles vs the ODE thigh %.2e rad, %.2e m; rates vs central "
              "difference %.2e rad/s (30 hinges: %.2e rad/s; peak rate %.3f rad/s)\n",
              ball.rot_err, ball.pos_err, ball.rate_err, hinges.rate_err, ball.rate_max);
  EXPECT_LT(ball.rot_err, 1e-9);
  EXPECT_LT(ball.pos_err, 1e-5);  // the ball joint's constraint drift
  EXPECT_GT(ball.rate_max, 0.1);  // the hips do move
  EXPECT_LT(ball.rate_err, 1.1 * hinges.rate_err + 1e-4);
}

// The URDF position limits hold on the ball-compound hips as they do on hinges: the robot
// hanging 0.3 m above the ground (fixed root: a sole touching the ground would block the
// hip roll with stiff leg servos), one right-hip axis at a time commanded 0.3 rad past its lower limit
// (yaw and roll outwards, pitch forwards: away from the other leg). The drive clamps the
// target to the range (software position limits) and the joint stop holds the overshoot.
TEST(SimZmpModel, ball_compound_hips_stop_at_the_urdf_limits) {
  for (std::size_t axis = 0; axis < 3; ++axis) {  // RLEG_JOINT0..2, HAL order
    double final_q[2] = {0.0, 0.0}, limit = 0.0;
    for (int variant = 0; variant < 2; ++variant) {
      SimConfig config = hrp2_config();
      config.fixed_root = true;
      config.initial_lift = 0.3;
      config.compound_joints = variant == 1;
      Simulation sim(config);
      const RobotDescription& robot = sim.robot();
      limit = robot.joints[static_cast<std::size_t>(robot.find_joint(config.joint_names[axis]))].lower;
      std::vector<double> q_ref(model::kHrp2HalfSitting, model::kHrp2HalfSitting + model::kHrp2JointCount);
      q_ref[axis] = limit - 0.3;
      sim.set_targets(q_ref.data(), 0.5);
      double overshoot = 0.0;
      for (int k = 0; k < 1500; ++k) {
        ASSERT_TRUE(sim.step());
        ASSERT_TRUE(std::isfinite(sim.sensors().q[axis]));
        overshoot = std::max(overshoot, limit - sim.sensors().q[axis]);
      }
      final_q[variant] = sim.sensors().q[axis];
      std::printf("%s, %s commanded 0.3 rad past its limit %.4f: overshoot %.4f rad, final %.4f rad\n",
                  variant ? "ball hips" : "30 hinges", config.joint_names[axis].c_str(), limit, overshoot,
                  final_q[variant]);
      EXPECT_LT(overshoot, 0.02);                  // ODE's soft stop
      EXPECT_NEAR(final_q[variant], limit, 0.03);  // at the limit, less the servo's sag under gravity
    }
    EXPECT_NEAR(final_q[1], final_q[0], 2e-3);
  }
}

}  // namespace
}  // namespace walkreach::sim
