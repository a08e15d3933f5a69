// URDF -> ODE builder and servo model on a physical pendulum (tests/sim/pendulum.urdf),
// against closed-form mechanics:
//  - fixed joints are lumped: mass, CoM and inertia by the parallel-axis theorem;
//  - a passive pendulum swings with the small-amplitude period 2 pi sqrt(I_O / (m g d));
//  - a servo holding the arm at an angle applies the gravity torque m g d sin(q);
//  - a servo whose torque limit is below that torque saturates at the limit and lets go.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulation.hpp"

namespace walkreach::sim {
namespace {

const std::string kPendulum = WALKREACH_TEST_DIR "/pendulum.urdf";
constexpr double kMass = 1.5;            // arm 1.0 + tip 0.5 [kg]
constexpr double kCom = (1.0 * 0.25 + 0.5 * 0.5) / 1.5;  // [m] below the pivot
// inertia about the pivot (y): arm I_c + m d^2, tip I_c + m d^2
constexpr double kInertiaPivot = 0.0052 + 1.0 * 0.25 * 0.25 + 0.0001 + 0.5 * 0.5 * 0.5;

SimConfig pendulum_config() {
  SimConfig c;
  c.urdf_path = kPendulum;
  c.fixed_root = true;
  c.initial_height = 1.0;
  c.joint_names = {"hinge"};
  return c;
}

TEST(SimBuilder, fixed_joints_are_lumped_with_parallel_axis) {
  const RobotDescription robot = load_urdf_file(kPendulum);
  ASSERT_EQ(robot.bodies.size(), 2u);
  ASSERT_EQ(robot.joints.size(), 1u);
  const Body& arm = robot.bodies[1];
  EXPECT_NEAR(arm.mass, kMass, 1e-12);
  EXPECT_NEAR(arm.com.z(), -kCom, 1e-12);
  const double iyy_about_com = kInertiaPivot - kMass * kCom * kCom;
  EXPECT_NEAR(arm.inertia(1, 1), iyy_about_com, 1e-12);
  const Frame* marker = robot.find_frame("marker");
  ASSERT_NE(marker, nullptr);
  EXPECT_EQ(marker->body, 1);
  EXPECT_NEAR(marker->pose.translation().z(), -0.55, 1e-12);
}

TEST(SimBuilder, missing_urdf_is_a_clear_error) {
  SimConfig c = pendulum_config();
  c.urdf_path = "/nonexistent/robot.urdf";
  try {
    Simulation sim(c);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read URDF"), std::string::npos) << e.what();
  }
}

TEST(SimBuilder, passive_pendulum_period_matches_closed_form) {
  SimConfig c = pendulum_config();
  ServoParams passive;
  passive.kp = passive.kd = 0.0;
  c.servos = {passive};
  const double q0 = 0.05;  // [rad] small amplitude
  c.initial_q = {q0};
  c.physics_dt = 0.0005;
  Simulation sim(c);
  // zero crossings of q, downward and upward: half periods
  double last_q = sim.sensors().q[0], first = -1.0, last = -1.0;
  int crossings = 0;
  while (sim.time() < 6.0) {
    sim.step();
    const double q = sim.sensors().q[0];
    if ((last_q > 0.0) != (q > 0.0)) {
      const double t = sim.time() - c.physics_dt * q / (q - last_q);  // linear interpolation
      if (first < 0) first = t;
      last = t;
      ++crossings;
    }
    last_q = q;
  }
  ASSERT_GE(crossings, 4);
  const double measured = 2.0 * (last - first) / (crossings - 1);
  const double expected = 2.0 * M_PI * std::sqrt(kInertiaPivot / (kMass * c.gravity * kCom));
  EXPECT_NEAR(measured, expected, 2e-3 * expected) << "measured " << measured << " s, expected " << expected << " s";
}

TEST(SimBuilder, servo_torque_balances_gravity_at_rest) {
  SimConfig c = pendulum_config();
  ServoParams servo;
  servo.kp = 400.0, servo.kd = 20.0, servo.rotor_inertia = 0.01;
  c.servos = {servo};
  Simulation sim(c);
  const double target = 1.0;  // [rad]
  sim.set_targets(&target, 1.0);
  while (sim.time() < 5.0) sim.step();
  const SimSensors& s = sim.sensors();
  const double gravity_torque = kMass * c.gravity * kCom * std::sin(s.q[0]);
  EXPECT_NEAR(s.dq[0], 0.0, 1e-6);
  EXPECT_NEAR(s.tau[0], gravity_torque, 1e-3 * gravity_torque);
  // the PD law: steady error = torque / kp
  EXPECT_NEAR(target - s.q[0], gravity_torque / servo.kp, 1e-4);
}

TEST(SimBuilder, servo_saturates_at_its_torque_limit) {
  SimConfig c = pendulum_config();
  ServoParams servo;
  servo.kp = 400.0, servo.kd = 20.0, servo.torque_limit = 2.0;  // [N m] < m g d = 4.9 N m
  c.servos = {servo};
  Simulation sim(c);
  const double target = M_PI / 2;
  sim.set_targets(&target, 0.5);
  double peak = 0.0, q_max = 0.0;
  while (sim.time() < 3.0) {
    sim.step();
    peak = std::max(peak, std::fabs(sim.sensors().tau[0]));
    q_max = std::max(q_max, sim.sensors().q[0]);
  }
  EXPECT_LE(peak, servo.torque_limit * (1.0 + 1e-9));
  EXPECT_GT(peak, servo.torque_limit * 0.999);  // it did saturate
  // Energy bound: a torque of at most tau_max lifts the arm from rest at q = 0 at most to
  // the q where tau_max q = m g d (1 - cos q) (work = potential energy; damping only lowers it).
  const double mgd = kMass * c.gravity * kCom;
  double lo = 0.1, hi = 3.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (servo.torque_limit * mid > mgd * (1.0 - std::cos(mid)) ? lo : hi) = mid;
  }
  EXPECT_LT(q_max, lo + 1e-3);
  EXPECT_LT(q_max, target - 0.5);
}

}  // namespace
}  // namespace walkreach::sim
