// Whole-body IK on the HRP-2 model (docs/ik.md "Tests"). Truth: targets made by forward
// kinematics of known configurations, errors recomputed by the model's forward kinematics
// (checked against KDL in tests/model), the URDF's numbers, the joint limits of the
// model, and the first-order optimality of the posture objective by finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "tests/ik/ik_fixture.hpp"

namespace walkreach::ik::test {
namespace {

constexpr double kMet = 1e-6;  // [m], [rad]: the brief's "met"
constexpr double kPi = 3.14159265358979323846;

const Model& hrp2() { return model::test::hrp2_model(); }

// Half-sitting with the base at (x, y), feet on the ground: a seed far from most targets.
ConfigVector seed_at(double x, double y) {
  ConfigVector q = hrp2().half_sitting;
  q[0] = x;
  q[1] = y;
  return q;
}

TEST(IkNames, statuses_have_stable_names) {
  EXPECT_STREQ(name(IkStatus::ok), "ok");
  EXPECT_STREQ(name(IkStatus::leg_out_of_reach), "leg_out_of_reach");
  EXPECT_STREQ(name(IkStatus::joint_limit_clamped), "joint_limit_clamped");
  EXPECT_STREQ(name(IkStatus::velocity_limited), "velocity_limited");
  EXPECT_STREQ(name(IkStatus::hand_not_converged), "hand_not_converged");
  EXPECT_STREQ(name(IkStatus::com_not_converged), "com_not_converged");
  EXPECT_STREQ(name(IkStatus::invalid_input), "invalid_input");
  EXPECT_STREQ(name(IkStatus::invalid_model), "invalid_model");
}

// The URDF: hips at (0, -+0.06, 0) from BODY, knee 0.035 m outward-in along the pitch axis
// and 0.30 m down, shank 0.30 m, sole 0.105 m below the ankle.
TEST(IkInit, resolves_hrp2_joints_by_name_and_reads_the_leg_geometry_of_the_urdf) {
  const IkModel& ik = hrp2_ik();
  const Model& m = hrp2();
  ASSERT_TRUE(ik.valid);
  const char* leg[2] = {"RLEG_JOINT", "LLEG_JOINT"};
  const char* arm[2] = {"RARM_JOINT", "LARM_JOINT"};
  for (int s = 0; s < 2; ++s) {
    for (int k = 0; k < kLegJoints; ++k) {
      char name_k[32];
      std::snprintf(name_k, sizeof name_k, "%s%d", leg[s], k);
      EXPECT_STREQ(m.joint_name[ik.leg[s].joint[k] + 1], name_k);
    }
    for (int k = 0; k < kArmTaskJoints; ++k) {
      char name_k[32];
      std::snprintf(name_k, sizeof name_k, "%s%d", arm[s], k);
      EXPECT_STREQ(m.joint_name[ik.arm[s].joint[k] + 1], name_k);
    }
    char gripper[32];
    std::snprintf(gripper, sizeof gripper, "%s6", arm[s]);
    EXPECT_STREQ(m.joint_name[ik.arm[s].gripper + 1], gripper);
    const double side = s == kRight ? -1.0 : 1.0;
    EXPECT_TRUE(ik.leg[s].hip.isApprox(Eigen::Vector3d(0, side * 0.06, 0)));
    EXPECT_TRUE(ik.leg[s].thigh.isApprox(Eigen::Vector3d(0, side * 0.035, -0.3)));
    EXPECT_TRUE(ik.leg[s].shank.isApprox(Eigen::Vector3d(0, 0, -0.3)));
    EXPECT_TRUE(ik.leg[s].sole_translation.isApprox(Eigen::Vector3d(0, 0, -0.105)));
    EXPECT_NEAR(ik.leg[s].reach_max, std::sqrt(0.6 * 0.6 + 0.035 * 0.035), 1e-12);
  }
  EXPECT_STREQ(m.frame_name[ik.leg[kRight].sole_frame], "RLEG_SOLE");
  EXPECT_STREQ(m.frame_name[ik.arm[kLeft].hand_frame], "LARM_HAND");
  EXPECT_STREQ(m.joint_name[ik.chest[1] + 1], "CHEST_JOINT1");
  EXPECT_STREQ(m.joint_name[ik.head[0] + 1], "HEAD_JOINT0");
}

TEST(IkInit, refuses_models_the_closed_form_does_not_fit_and_bad_configs) {
  IkModel ik;
  auto m = std::make_unique<Model>(hrp2());
  IkConfig bad;
  bad.com_tolerance = -1.0;
  EXPECT_EQ(init_model(*m, bad, ik), IkStatus::invalid_model);
  EXPECT_FALSE(ik.valid);
  // Hip roll not at the hip yaw joint: the hip axes no longer intersect.
  const int roll = model::find_joint(*m, "LLEG_JOINT1");
  m->placement_translation[roll + 1] = Eigen::Vector3d(0.01, 0, 0);
  m->placement_translation_zero[roll + 1] = false;
  EXPECT_EQ(init_model(*m, IkConfig{}, ik), IkStatus::invalid_model);
  // A knee about x.
  *m = hrp2();
  m->elementary_axis[model::find_joint(*m, "RLEG_JOINT3") + 1] = 0;
  EXPECT_EQ(init_model(*m, IkConfig{}, ik), IkStatus::invalid_model);
  // A missing hand frame.
  *m = hrp2();
  std::strcpy(m->frame_name[model::find_frame(*m, "RARM_HAND")], "NOT_A_HAND");
  EXPECT_EQ(init_model(*m, IkConfig{}, ik), IkStatus::invalid_model);
  // solve() on a refused model: q_out = q_prev.
  auto d = std::make_unique<IkData>();
  ConfigVector q = seed_at(0.3, 0.1), out = ConfigVector::Constant(7.0);
  EXPECT_EQ(solve(ik, *d, IkTargets{}, q, 0.0, out), IkStatus::invalid_model);
  EXPECT_EQ(out, q);
}

// Priority 1 from a seed up to 1 m away: feet, CoM, waist height and attitude met; with the
// posture of the generating configuration the solution is that configuration.
TEST(IkSolve, feasible_targets_are_met_by_forward_kinematics_and_recover_the_configuration) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  std::mt19937_64 rng(11);
  double worst = 0.0, worst_q = 0.0;
  int worst_iterations = 0;
  for (int trial = 0; trial < 500; ++trial) {
    fill_targets(m, ik, random_near_half_sitting(m, rng), false, *g);
    ConfigVector q;
    const IkStatus st = solve(ik, *d, g->targets, seed_at(0.0, 0.0), 0.0, q);
    ASSERT_EQ(st, IkStatus::ok) << "trial " << trial << " com " << d->com_error;
    const Errors e = errors_of(m, ik, g->targets, q);
    worst = std::max(worst, e.priority1());
    worst_q = std::max(worst_q, (q.segment(7, m.n_joints) - g->q.segment(7, m.n_joints)).cwiseAbs().maxCoeff());
    worst_q = std::max(worst_q, (q.head<2>() - g->q.head<2>()).cwiseAbs().maxCoeff());
    worst_iterations = std::max(worst_iterations, d->com_iterations);
    EXPECT_LE(e.com, ik.config.com_tolerance * 1.01);
  }
  std::printf("priority 1: largest error %.3g (m, rad); largest joint / waist difference to the generator %.3g; "
              "CoM iterations <= %d\n", worst, worst_q, worst_iterations);
  EXPECT_LE(worst, kMet);
  EXPECT_LE(worst_q, kMet);
}

TEST(IkSolve, feasible_hand_targets_are_met_with_priority_one) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  std::mt19937_64 rng(12);
  double worst1 = 0.0, worst2 = 0.0;
  int worst_iterations = 0;
  for (int trial = 0; trial < 300; ++trial) {
    fill_targets(m, ik, random_near_half_sitting(m, rng), true, *g);
    g->targets.left_hand_active = trial % 3 != 1;
    g->targets.right_hand_active = trial % 3 != 2;
    // Posture: the generator's chest and head (so the hand targets stay reachable), and
    // half-sitting's arms, so the arms must move.
    ConfigVector seed = seed_at(g->q[0] + 0.05, g->q[1] - 0.05);
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < kArmTaskJoints; ++k) g->posture[ik.arm[s].joint[k]] = m.half_sitting[7 + ik.arm[s].joint[k]];
    ConfigVector q;
    const IkStatus st = solve(ik, *d, g->targets, seed, 0.0, q);
    ASSERT_EQ(st, IkStatus::ok) << "trial " << trial << " hands " << d->hand_error[0] << " " << d->hand_error[1]
                                << " gen arms " << g->q.segment(7 + 16, 14).transpose() << "\n out arms "
                                << q.segment(7 + 16, 14).transpose();
    const Errors e = errors_of(m, ik, g->targets, q);
    worst1 = std::max(worst1, e.priority1());
    if (g->targets.right_hand_active) worst2 = std::max(worst2, e.hand[kRight]);
    if (g->targets.left_hand_active) worst2 = std::max(worst2, e.hand[kLeft]);
    worst_iterations = std::max(worst_iterations, d->iterations);
  }
  std::printf("with hands: priority 1 largest error %.3g, hands %.3g m, iterations <= %d\n", worst1, worst2,
              worst_iterations);
  EXPECT_LE(worst1, kMet);
  EXPECT_LE(worst2, kMet);
}

// The pointing task (docs/ik.md Sec. 4 "Pointing"): the hand at its target and its
// wrist-to-hand direction along the axis, both of a generating configuration, recomputed
// by forward kinematics; priority 1 unchanged by it (the same bound as without hands).
// Then an axis no arm configuration meets (pointing up and back through the shoulder):
// priority 1 still exact, and the hand task reports hand_not_converged, never ok.
TEST(IkSolve, feasible_pointing_targets_are_met_and_never_change_priority_one) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  auto fk = std::make_unique<model::Data>();
  std::mt19937_64 rng(21);
  double worst1 = 0.0, worst_hand = 0.0, worst_axis = 0.0, worst_reported = 0.0;
  int solved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    fill_targets(m, ik, random_near_half_sitting(m, rng), true, *g);
    model::forward_kinematics(m, *fk, g->q);
    model::update_frame_placements(m, *fk);
    Eigen::Vector3d axis[2];
    for (int s = 0; s < 2; ++s) {
      const int f = ik.arm[s].hand_frame;
      axis[s] = (fk->opf[f] - fk->op[m.frame_body[f]]).normalized();
    }
    g->targets.right_hand_pointing = trial % 3 != 2;
    g->targets.left_hand_pointing = trial % 3 != 1;
    g->targets.right_hand_axis = axis[kRight];
    g->targets.left_hand_axis = axis[kLeft];
    // Posture: half-sitting's arms (so the arms must move); seeded at half-sitting.
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < kArmTaskJoints; ++k) g->posture[ik.arm[s].joint[k]] = m.half_sitting[7 + ik.arm[s].joint[k]];
    ConfigVector q;
    const IkStatus st = solve(ik, *d, g->targets, seed_at(g->q[0] + 0.05, g->q[1] - 0.05), 0.0, q);
    // The seed is half-sitting's arm, up to 0.25 rad per joint from the generator.
    const Errors e = errors_of(m, ik, g->targets, q);
    worst1 = std::max(worst1, e.priority1());
    EXPECT_EQ(st, IkStatus::ok) << "trial " << trial;
    if (st != IkStatus::ok) continue;
    ++solved;
    model::forward_kinematics(m, *fk, q);
    model::update_frame_placements(m, *fk);
    for (int s = 0; s < 2; ++s) {
      const int f = ik.arm[s].hand_frame;
      worst_hand = std::max(worst_hand, e.hand[s]);
      const bool on = s == kRight ? g->targets.right_hand_pointing : g->targets.left_hand_pointing;
      if (!on) continue;
      const Eigen::Vector3d a = (fk->opf[f] - fk->op[m.frame_body[f]]).normalized();
      const double angle = std::atan2(a.cross(axis[s]).norm(), a.dot(axis[s]));
      worst_axis = std::max(worst_axis, angle);
      worst_reported = std::max(worst_reported, std::fabs(angle - d->hand_axis_error[s]));
    }
  }
  std::printf("pointing: %d of 300 solved ok; hands %.3g m, axes %.3g rad (reported to %.3g), priority 1 %.3g\n",
              solved, worst_hand, worst_axis, worst_reported, worst1);
  EXPECT_EQ(solved, 300);
  EXPECT_LE(worst_hand, kMet);
  EXPECT_LE(worst_axis, kMet / ik.arm[kRight].wrist_to_hand);  // the wrist point within kMet
  EXPECT_LE(worst_reported, 1e-9);
  EXPECT_LE(worst1, 1e-9);

  // An axis no configuration meets: the hand pointing back up through its own shoulder.
  fill_targets(m, ik, m.half_sitting, true, *g);
  g->targets.left_hand_active = false;
  g->targets.right_hand_pointing = true;
  g->targets.right_hand_axis = Eigen::Vector3d(-0.6, 0.0, 0.8);
  ConfigVector q;
  EXPECT_EQ(solve(ik, *d, g->targets, m.half_sitting, 0.0, q), IkStatus::hand_not_converged);
  EXPECT_GT(d->hand_axis_error[kRight], 0.1);
  EXPECT_LE(errors_of(m, ik, g->targets, q).priority1(), 1e-9);
}

// Lower priorities never change a higher priority's error: priority 1 with no hand task,
// with feasible hand tasks, with unreachable hand tasks and with other postures.
TEST(IkSolve, hand_tasks_and_posture_never_change_priority_one) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double spread = 0.0, worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    fill_targets(m, ik, random_near_half_sitting(m, rng), true, *g);
    const ConfigVector seed = seed_at(g->q[0], g->q[1]);
    // Another posture: every joint but the chest (which carries the shoulders: the hand
    // targets stay reachable) anywhere within +-0.6 rad of half-sitting.
    double other_posture[model::kMaxJoints];
    for (int j = 0; j < m.n_joints; ++j)
      other_posture[j] = std::clamp(m.half_sitting[7 + j] + 0.6 * u(rng), m.lower_limit[j], m.upper_limit[j]);
    for (int j : ik.chest) other_posture[j] = g->q[7 + j];
    Errors e[4];
    for (int variant = 0; variant < 4; ++variant) {
      IkTargets t = g->targets;
      if (variant == 0) t.left_hand_active = t.right_hand_active = false;
      if (variant == 2) t.posture = other_posture;
      if (variant == 3) {  // unreachable: 2 m away
        t.left_hand += Eigen::Vector3d(2.0, 0.5, 0.3);
        t.right_hand -= Eigen::Vector3d(0.3, 2.0, 0.2);
        t.posture = nullptr;
      }
      ConfigVector q;
      const IkStatus st = solve(ik, *d, t, seed, 0.0, q);
      ASSERT_EQ(st, variant == 3 ? IkStatus::hand_not_converged : IkStatus::ok) << trial << " " << variant;
      e[variant] = errors_of(m, ik, t, q);
      worst = std::max(worst, e[variant].priority1());
    }
    for (int variant = 1; variant < 4; ++variant) {
      for (int s = 0; s < 2; ++s) {
        spread = std::max(spread, std::fabs(e[variant].foot_p[s] - e[0].foot_p[s]));
        spread = std::max(spread, std::fabs(e[variant].foot_R[s] - e[0].foot_R[s]));
      }
      spread = std::max(spread, std::fabs(e[variant].com - e[0].com));
    }
  }
  std::printf("priority-1 errors: largest %.3g, largest change by a lower priority %.3g\n", worst, spread);
  EXPECT_LE(worst, 1e-9);
  EXPECT_LE(spread, 1e-9);
}

// The posture acts in the null space of the hand tasks: with and without it the hand
// errors are the same (both within hand_tolerance; with a tolerance of 1e-11, equal to
// 1e-9), while the arms differ.
TEST(IkSolve, posture_never_changes_the_hand_errors) {
  const Model& m = hrp2();
  IkConfig tight;
  tight.hand_tolerance = 1e-11;
  const std::unique_ptr<IkModel> models[2] = {make_hrp2_ik(IkConfig{}), make_hrp2_ik(tight)};
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  for (int config = 0; config < 2; ++config) {
    const IkModel& ik = *models[config];
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double spread = 0.0, worst = 0.0, arm_change = 1e9;
    for (int trial = 0; trial < 200; ++trial) {
      fill_targets(m, ik, random_near_half_sitting(m, rng), true, *g);
      const ConfigVector seed = g->q;  // the generator's arms also satisfy the hands
      double posture[model::kMaxJoints];
      for (int j = 0; j < m.n_joints; ++j)
        posture[j] = std::clamp(g->q[7 + j] + 0.4 * u(rng), m.lower_limit[j], m.upper_limit[j]);
      for (int j : ik.chest) posture[j] = g->q[7 + j];  // the shoulders stay: the targets stay reachable
      IkTargets with = g->targets, without = g->targets;
      with.posture = posture;
      without.posture = nullptr;
      ConfigVector q_with, q_without;
      ASSERT_EQ(solve(ik, *d, with, seed, 0.0, q_with), IkStatus::ok) << trial;
      ASSERT_EQ(solve(ik, *d, without, seed, 0.0, q_without), IkStatus::ok) << trial;
      const Errors a = errors_of(m, ik, with, q_with), b = errors_of(m, ik, without, q_without);
      for (int s = 0; s < 2; ++s) {
        spread = std::max(spread, std::fabs(a.hand[s] - b.hand[s]));
        worst = std::max({worst, a.hand[s], b.hand[s]});
      }
      double change = 0.0;
      for (int s = 0; s < 2; ++s)
        for (int k = 0; k < kArmTaskJoints; ++k) {
          const int j = ik.arm[s].joint[k];
          change = std::max(change, std::fabs(q_with[7 + j] - q_without[7 + j]));
        }
      arm_change = std::min(arm_change, change);
    }
    std::printf("hand tolerance %.0e: hand errors largest %.3g, largest change by the posture %.3g; "
                "smallest arm change %.3g rad\n", ik.config.hand_tolerance, worst, spread, arm_change);
    EXPECT_LE(worst, ik.config.hand_tolerance);
    EXPECT_LE(spread, config == 0 ? ik.config.hand_tolerance : 1e-9);
    EXPECT_GT(arm_change, 1e-3);  // the posture did act
  }
}

// Priority 3 is optimal in the null space of priority 2: at the solution, the posture
// error (posture - arms) has no component along the directions that keep the hands fixed.
// Those directions come from the Jacobian of "hand position as a function of the arm
// angles", by central differences of a solve without hand tasks (which sets the arms to
// the posture and re-solves priority 1, the waist moving with the CoM).
TEST(IkSolve, posture_is_first_order_optimal_in_the_null_space_of_the_hand_task) {
  const Model& m = hrp2();
  IkConfig tight;
  tight.hand_tolerance = 1e-10;
  tight.arm_step_tolerance = 1e-12;
  tight.max_iterations = 40;
  tight.com_tolerance = 1e-14;  // the finite differences below divide the CoM residual by h
  const auto ik = make_hrp2_ik(tight);
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    fill_targets(m, *ik, random_near_half_sitting(m, rng, 0.15), true, *g);
    g->targets.left_hand_active = false;  // right hand only: a 3 x 6 task
    double posture[model::kMaxJoints];
    for (int j = 0; j < m.n_joints; ++j) posture[j] = g->q[7 + j];
    for (int k = 0; k < kArmTaskJoints; ++k) posture[ik->arm[kRight].joint[k]] += 0.3 * u(rng);
    IkTargets t = g->targets;
    t.posture = posture;
    // Ticks with the same targets: each solve makes posture_iterations null-space steps,
    // so the posture optimum is reached over ticks (docs/ik.md Sec. 4).
    ConfigVector q = g->q;
    for (int tick = 0; tick < 30; ++tick) ASSERT_EQ(solve(*ik, *d, t, q, 0.0, q), IkStatus::ok);
    // Hand position of the no-hand solve with the right arm at a.
    const auto hand_of = [&](const Eigen::Matrix<double, 6, 1>& a) {
      double p2[model::kMaxJoints];
      for (int j = 0; j < m.n_joints; ++j) p2[j] = q[7 + j];
      for (int k = 0; k < kArmTaskJoints; ++k) p2[ik->arm[kRight].joint[k]] = a[k];
      IkTargets t2 = t;
      t2.right_hand_active = false;
      t2.posture = p2;
      ConfigVector q2;
      auto d2 = std::make_unique<IkData>();
      EXPECT_EQ(solve(*ik, *d2, t2, q, 0.0, q2), IkStatus::ok);
      return frame_pose(m, d2->model_data, q2, ik->arm[kRight].hand_frame).p;
    };
    Eigen::Matrix<double, 6, 1> a, z;
    for (int k = 0; k < kArmTaskJoints; ++k) {
      const int j = ik->arm[kRight].joint[k];
      a[k] = q[7 + j];
      z[k] = posture[j] - q[7 + j];
    }
    Eigen::Matrix<double, 3, 6> J;
    const double h = 1e-5;
    for (int k = 0; k < kArmTaskJoints; ++k) {
      Eigen::Matrix<double, 6, 1> ap = a, am = a;
      ap[k] += h;
      am[k] -= h;
      J.col(k) = (hand_of(ap) - hand_of(am)) / (2 * h);
    }
    // Component of z in the null space of J, relative to |z|.
    const Eigen::Matrix<double, 6, 6> N =
        Eigen::Matrix<double, 6, 6>::Identity() - J.transpose() * (J * J.transpose()).inverse() * J;
    worst = std::max(worst, z.norm() > 1e-6 ? (N * z).norm() / z.norm() : 0.0);
  }
  std::printf("null-space component of the posture error at the solution: largest %.3g (relative)\n", worst);
  EXPECT_LE(worst, 1e-6);
}

// Position limits always hold, whatever the targets.
TEST(IkSolve, position_limits_always_hold_and_output_stays_finite) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int statuses[8] = {};
  for (int trial = 0; trial < 2000; ++trial) {
    IkTargets t;
    const double yaw = 3 * u(rng);
    t.right_sole = {Eigen::Vector3d(0.6 * u(rng), -0.1 + 0.5 * u(rng), 0.4 * u(rng)),
                    rpy(0.8 * u(rng), 0.8 * u(rng), yaw + 0.8 * u(rng))};
    t.left_sole = {Eigen::Vector3d(0.6 * u(rng), 0.1 + 0.5 * u(rng), 0.4 * u(rng)),
                   rpy(0.8 * u(rng), 0.8 * u(rng), yaw + 0.8 * u(rng))};
    t.com_x = 0.5 * u(rng);
    t.com_y = 0.5 * u(rng);
    t.waist_z = 0.65 + 0.2 * u(rng);
    t.waist_R = rpy(0.4 * u(rng), 0.4 * u(rng), yaw);
    t.right_hand_active = u(rng) > 0;
    t.left_hand_active = u(rng) > 0;
    t.right_hand = Eigen::Vector3d(u(rng), u(rng), 0.8 + u(rng));
    t.left_hand = Eigen::Vector3d(u(rng), u(rng), 0.8 + u(rng));
    double posture[model::kMaxJoints];
    for (int j = 0; j < m.n_joints; ++j) posture[j] = 4 * u(rng);  // often beyond the limits
    t.posture = trial % 2 ? posture : nullptr;
    ConfigVector q;
    const IkStatus st = solve(ik, *d, t, seed_at(0.0, 0.0), 0.0, q);
    ASSERT_NE(st, IkStatus::invalid_input);
    ++statuses[static_cast<int>(st)];
    ASSERT_TRUE(q.head(m.nq).allFinite()) << trial;
    for (int j = 0; j < m.n_joints; ++j) {
      ASSERT_GE(q[7 + j], m.lower_limit[j]) << trial << " joint " << j;
      ASSERT_LE(q[7 + j], m.upper_limit[j]) << trial << " joint " << j;
    }
    // Priority 1's waist part is exact whatever happens to the feet.
    EXPECT_EQ(q[2], t.waist_z);
    EXPECT_LE(angle_between(t.waist_R, model::base_rotation(q)), 1e-12);
  }
  for (int s = 0; s < 8; ++s)
    if (statuses[s]) std::printf("%-20s %d\n", name(static_cast<IkStatus>(s)), statuses[s]);
}

// The shoulder rolls' inward limit (IkConfig::shoulder_roll_inward): hand targets across the
// body, which the model's limits meet with the upper arm turned in (a shoulder roll toward
// the body), are met within the tighter range; the other limits stay the model's; a NaN or
// a limit beyond the outer one is refused.
TEST(IkSolve, shoulder_roll_inward_limit_holds_where_the_model_limit_would_turn_the_arm_in) {
  const Model& m = hrp2();
  IkConfig tight;
  tight.shoulder_roll_inward = 0.0;
  auto ik = std::make_unique<IkModel>();
  ASSERT_EQ(init_model(m, tight, *ik), IkStatus::ok);
  const int roll_l = model::find_joint(m, "LARM_JOINT1"), roll_r = model::find_joint(m, "RARM_JOINT1");
  for (int j = 0; j < m.n_joints; ++j) {
    EXPECT_EQ(ik->lower_limit[j], j == roll_l ? 0.0 : m.lower_limit[j]) << j;
    EXPECT_EQ(ik->upper_limit[j], j == roll_r ? 0.0 : m.upper_limit[j]) << j;
  }
  auto d = std::make_unique<IkData>();
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int turned_in_by_the_model_limits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    IkTargets t;
    t.right_sole = {Eigen::Vector3d(0.0, -0.095, 0.0), Eigen::Matrix3d::Identity()};
    t.left_sole = {Eigen::Vector3d(0.0, 0.095, 0.0), Eigen::Matrix3d::Identity()};
    t.waist_z = 0.62;
    // each hand in front of the chest, toward the other side
    t.left_hand_active = t.right_hand_active = true;
    t.left_hand = Eigen::Vector3d(0.30 + 0.1 * u(rng), 0.05 + 0.1 * u(rng), 0.85 + 0.1 * u(rng));
    t.right_hand = Eigen::Vector3d(0.30 + 0.1 * u(rng), -0.05 + 0.1 * u(rng), 0.85 + 0.1 * u(rng));
    ConfigVector q_model, q_tight;
    (void)solve(hrp2_ik(), *d, t, seed_at(0.0, 0.0), 0.0, q_model);
    if (q_model[7 + roll_l] < 0.0 || q_model[7 + roll_r] > 0.0) ++turned_in_by_the_model_limits;
    const IkStatus st = solve(*ik, *d, t, seed_at(0.0, 0.0), 0.0, q_tight);
    ASSERT_NE(st, IkStatus::invalid_input);
    ASSERT_TRUE(q_tight.allFinite());
    EXPECT_GE(q_tight[7 + roll_l], 0.0) << trial;
    EXPECT_LE(q_tight[7 + roll_r], 0.0) << trial;
    for (int j = 0; j < m.n_joints; ++j) {
      ASSERT_GE(q_tight[7 + j], m.lower_limit[j]) << trial << " joint " << j;
      ASSERT_LE(q_tight[7 + j], m.upper_limit[j]) << trial << " joint " << j;
    }
  }
  EXPECT_GT(turned_in_by_the_model_limits, 30) << "the targets must need the inward range for the test to bite";
  IkConfig bad = tight;
  bad.shoulder_roll_inward = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(init_model(m, bad, *ik), IkStatus::invalid_model);
  bad.shoulder_roll_inward = -2.0;  // the left roll's lower limit above its upper one (1.658 rad)
  EXPECT_EQ(init_model(m, bad, *ik), IkStatus::invalid_model);
}

// With dt > 0 every joint moves by at most vmax dt per call; a distant target is then
// reached over several ticks, after which the status is ok and the targets are met.
TEST(IkSolve, velocity_limits_hold_and_a_distant_target_is_reached_over_ticks) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  std::mt19937_64 rng(17);
  const double dt = 0.005;
  int limited = 0;
  for (int trial = 0; trial < 50; ++trial) {
    fill_targets(m, ik, random_near_half_sitting(m, rng, 0.4), trial % 2 == 0, *g);
    ConfigVector q = seed_at(g->q[0] + 0.1, g->q[1]);
    set_base(q, q.head<3>(), g->targets.waist_R);
    IkStatus st = IkStatus::ok;
    int tick = 0;
    for (; tick < 400; ++tick) {
      ConfigVector next;
      st = solve(ik, *d, g->targets, q, dt, next);
      ASSERT_NE(st, IkStatus::invalid_input);
      for (int j = 0; j < m.n_joints; ++j) {
        ASSERT_LE(std::fabs(next[7 + j] - q[7 + j]), m.velocity_limit[j] * dt * (1 + 1e-12) + 1e-15)
            << "trial " << trial << " tick " << tick << " joint " << m.joint_name[j + 1];
        ASSERT_GE(next[7 + j], m.lower_limit[j]);
        ASSERT_LE(next[7 + j], m.upper_limit[j]);
      }
      if (st == IkStatus::velocity_limited) ++limited;
      q = next;
      if (st == IkStatus::ok && tick > 0) break;
    }
    ASSERT_EQ(st, IkStatus::ok) << "trial " << trial << " after " << tick << " ticks";
    const Errors e = errors_of(m, ik, g->targets, q);
    EXPECT_LE(e.priority1(), kMet);
  }
  EXPECT_GT(limited, 0);
}

// A sole target beyond the leg's reach: leg_out_of_reach, finite output in the limits,
// the foot orientation kept and the ankle at the leg's full length toward the target.
TEST(IkSolve, unreachable_sole_gives_leg_out_of_reach_and_the_nearest_pose) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  fill_targets(m, ik, m.half_sitting, false, *g);
  for (int trial = 0; trial < 4; ++trial) {
    IkTargets t = g->targets;
    Pose& sole = trial % 2 ? t.left_sole : t.right_sole;
    sole.p.z() -= 0.10 + 0.2 * trial;  // below the stretched leg
    ConfigVector q;
    const IkStatus st = solve(ik, *d, t, m.half_sitting, 0.0, q);
    EXPECT_EQ(st, IkStatus::leg_out_of_reach);
    EXPECT_TRUE(q.head(m.nq).allFinite());
    EXPECT_FALSE(d->leg_reached[trial % 2 ? kLeft : kRight]);
    EXPECT_TRUE(d->leg_reached[trial % 2 ? kRight : kLeft]);
    const Errors e = errors_of(m, ik, t, q);
    EXPECT_LE(e.foot_R[trial % 2 ? kLeft : kRight], 1e-9);
    EXPECT_LE(e.com, 1e-9);  // the CoM, a priority-1 task too, is still met
    // Nearest: hip-ankle distance = the leg's full reach (knee straight).
    const LegChain& L = ik.leg[trial % 2 ? kLeft : kRight];
    auto md = std::make_unique<model::Data>();
    model::forward_kinematics(m, *md, q);
    const Eigen::Vector3d hip = md->op[L.joint[0] + 1], ankle = md->op[L.joint[5] + 1];
    EXPECT_NEAR((ankle - hip).norm(), L.reach_max, 1e-9);
    EXPECT_NEAR(q[7 + L.joint[3]], 0.0, 1e-9);
  }
}

// d CoM_xy / d waist_xy with the feet held (the CoM loop's Newton matrix) against central
// differences of solves with shifted CoM targets: the waist moves by G dc.
TEST(IkSolve, com_waist_jacobian_matches_finite_differences) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  std::mt19937_64 rng(19);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    fill_targets(m, ik, random_near_half_sitting(m, rng), false, *g);
    ConfigVector q;
    ASSERT_EQ(solve(ik, *d, g->targets, g->q, 0.0, q), IkStatus::ok);
    // The matrix at q: a solve from q with a CoM target 0.1 um away computes it there.
    IkTargets t = g->targets;
    t.com_x += 1e-7;
    ConfigVector tmp;
    ASSERT_EQ(solve(ik, *d, t, q, 0.0, tmp), IkStatus::ok);
    const Eigen::Matrix2d J = d->com_waist_jacobian;
    Eigen::Matrix2d fd;
    const double h = 1e-5;
    for (int k = 0; k < 2; ++k) {
      IkTargets tp = g->targets, tm = g->targets;
      (k == 0 ? tp.com_x : tp.com_y) += h;
      (k == 0 ? tm.com_x : tm.com_y) -= h;
      ConfigVector qp, qm;
      ASSERT_EQ(solve(ik, *d, tp, q, 0.0, qp), IkStatus::ok);
      ASSERT_EQ(solve(ik, *d, tm, q, 0.0, qm), IkStatus::ok);
      fd.col(k) = (qp.head<2>() - qm.head<2>()) / (2 * h);  // d waist / d com = J^-1
    }
    worst = std::max(worst, (fd.inverse() - J).cwiseAbs().maxCoeff());
  }
  std::printf("d CoM / d waist vs finite differences: largest difference %.3g\n", worst);
  EXPECT_LE(worst, 1e-6);
}

TEST(IkSolve, nan_and_malformed_inputs_are_invalid_input_and_return_q_prev) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  fill_targets(m, ik, m.half_sitting, true, *g);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  double bad_posture[model::kMaxJoints];
  std::copy(g->posture, g->posture + m.n_joints, bad_posture);
  bad_posture[20] = nan;
  for (int c = 0; c < 16; ++c) {
    IkTargets t = g->targets;
    ConfigVector q_prev = seed_at(0.2, -0.1);
    double dt = 0.005;
    switch (c) {
      case 0: t.com_x = nan; break;
      case 1: t.com_y = inf; break;
      case 2: t.waist_z = nan; break;
      case 3: t.waist_R(1, 2) = nan; break;
      case 4: t.left_sole.p.x() = nan; break;
      case 5: t.right_sole.R(0, 0) = nan; break;
      case 6: t.left_hand.z() = nan; break;
      case 7: t.right_hand.y() = -inf; break;
      case 8: t.posture = bad_posture; break;
      case 9: t.waist_R *= 1.01; break;                       // not orthonormal
      case 10: t.left_sole.R.col(0) *= -1.0; break;           // a reflection
      case 11: dt = -0.005; break;
      case 12: dt = nan; break;
      case 13: q_prev[20] = nan; break;
      case 14: t.right_hand_pointing = true, t.right_hand_axis.x() = nan; break;
      case 15: t.left_hand_pointing = true, t.left_hand_axis = Eigen::Vector3d(0.0, 0.0, -1.01); break;  // not unit
    }
    ConfigVector q = ConfigVector::Constant(3.0);
    EXPECT_EQ(solve(ik, *d, t, q_prev, dt, q), IkStatus::invalid_input) << "case " << c;
    for (int k = 0; k < m.nq; ++k) {
      if (std::isnan(q_prev[k])) {
        EXPECT_TRUE(std::isnan(q[k]));
      } else {
        EXPECT_EQ(q[k], q_prev[k]) << "case " << c;
      }
    }
    // Aliased q_out / q_prev.
    ConfigVector same = q_prev;
    EXPECT_EQ(solve(ik, *d, t, same, dt, same), IkStatus::invalid_input);
  }
  // An inactive hand's target is not read, nor the pointing axis of an inactive hand.
  IkTargets t = g->targets;
  t.left_hand_active = false;
  t.left_hand.x() = nan;
  t.left_hand_pointing = true;
  t.left_hand_axis.y() = nan;
  ConfigVector q;
  EXPECT_EQ(solve(ik, *d, t, m.half_sitting, 0.0, q), IkStatus::ok);
}

TEST(IkSolve, q_out_may_alias_q_prev) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  std::mt19937_64 rng(18);
  fill_targets(m, ik, random_near_half_sitting(m, rng), true, *g);
  ConfigVector separate, same = seed_at(g->q[0], g->q[1]);
  const IkStatus a = solve(ik, *d, g->targets, same, 0.005, separate);
  const IkStatus b = solve(ik, *d, g->targets, same, 0.005, same);
  EXPECT_EQ(a, b);
  EXPECT_EQ(separate.head(m.nq), same.head(m.nq));
}

}  // namespace
}  // namespace walkreach::ik::test
