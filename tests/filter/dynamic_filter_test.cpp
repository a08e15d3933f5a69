// Dynamic filter (firmware/filter/dynamic_filter.hpp). Independent truths:
//   * central differences: the analytic velocity and acceleration of a composed rotation;
//   * the multibody ZMP of a rigid translation of the frozen robot, and of a walking
//     robot whose mass is all in the base: the cart-table ZMP c - (z_c/g) c'' exactly, so
//     the filter must see no error and correct nothing;
//   * statuses and outputs on bad inputs, configurations, clamping, and every mode and
//     window option on short walks (the code paths, under the sanitizers too).
// The walks that measure the error reduction are in dynamic_filter_walk_test.cpp.
// Figures printed here are in docs/filter.md.
#include "firmware/filter/dynamic_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "tests/filter/filter_fixture.hpp"

namespace walkreach::filter::test {
namespace {

using model::ConfigVector;
using model::TangentVector;

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

void set_base(ConfigVector& q, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond quat(R);
  q.head<3>() = p;
  q[3] = quat.x();
  q[4] = quat.y();
  q[5] = quat.z();
  q[6] = quat.w();
}

TEST(FilterNames, statuses_and_modes_have_stable_names) {
  EXPECT_STREQ(name(FilterStatus::ok), "ok");
  EXPECT_STREQ(name(FilterStatus::invalid_input), "invalid_input");
  EXPECT_STREQ(name(FilterStatus::no_support), "no_support");
  EXPECT_STREQ(name(FilterStatus::ik_inexact), "ik_inexact");
  EXPECT_STREQ(name(FilterStatus::correction_limited), "correction_limited");
  EXPECT_STREQ(name(FilterStatus::not_initialized), "not_initialized");
  EXPECT_STREQ(name(FilterStatus::invalid_config), "invalid_config");
  EXPECT_EQ(static_cast<int>(FilterStatus::invalid_config), 6);
  EXPECT_STREQ(name(FilterMode::off), "off");
  EXPECT_STREQ(name(FilterMode::legs), "legs");
  EXPECT_STREQ(name(FilterMode::full), "full");
}

// R(t) = exp([a t]) exp([b t]) (body axes a, b): body angular velocity
// omega = R_b(t)' a + b and its derivative (R_b' a) x b; p(t) and the joints polynomial.
TEST(CentralDifferences, match_the_analytic_rates_of_a_composed_rotation_on_so3) {
  const model::Model& m = *hrp2().model;
  const Eigen::Vector3d A(0.7, -0.4, 1.1), B(-0.3, 0.9, 0.5);
  const double t0 = 0.37, h = 1e-3;
  auto config = [&](double t) {
    ConfigVector q = m.half_sitting;
    const Eigen::Vector3d p(0.2 + 0.3 * t + 0.5 * t * t, -0.1 * t * t * t, 0.65 + 0.02 * std::sin(3.0 * t));
    set_base(q, p, exp_so3(A * t) * exp_so3(B * t));
    for (int j = 0; j < m.n_joints; ++j) q[7 + j] = m.half_sitting[7 + j] + 0.1 * std::sin((1.0 + 0.1 * j) * t);
    return q;
  };
  TangentVector v, a;
  central_differences(m, config(t0 - h), config(t0), config(t0 + h), h, v, a);
  const Eigen::Matrix3d R = exp_so3(A * t0) * exp_so3(B * t0);
  const Eigen::Matrix3d Rb = exp_so3(B * t0);
  const Eigen::Vector3d omega = Rb.transpose() * A + B;
  const Eigen::Vector3d omega_dot = (Rb.transpose() * A).cross(B);
  const Eigen::Vector3d pd(0.3 + t0, -0.3 * t0 * t0, 0.06 * std::cos(3.0 * t0));
  const Eigen::Vector3d pdd(1.0, -0.6 * t0, -0.18 * std::sin(3.0 * t0));
  const Eigen::Vector3d v_lin = R.transpose() * pd;
  const Eigen::Vector3d a_lin = R.transpose() * pdd - omega.cross(v_lin);  // d/dt (R' p')
  // Second-order differences: errors O(h^2) times third / fourth derivatives of order 1-10.
  EXPECT_LT((v.segment<3>(0) - v_lin).norm(), 1e-5);
  EXPECT_LT((v.segment<3>(3) - omega).norm(), 1e-5);
  EXPECT_LT((a.segment<3>(0) - a_lin).norm(), 1e-4);
  EXPECT_LT((a.segment<3>(3) - omega_dot).norm(), 1e-4);
  for (int j = 0; j < m.n_joints; ++j) {
    const double w = 1.0 + 0.1 * j;
    EXPECT_NEAR(v[6 + j], 0.1 * w * std::cos(w * t0), 1e-6);
    EXPECT_NEAR(a[6 + j], -0.1 * w * w * std::sin(w * t0), 1e-5);
  }
  std::printf("central differences, h = 1 ms: |omega err| %.1e rad/s, |omega_dot err| %.1e rad/s^2, |a_lin err| %.1e\n",
              (v.segment<3>(3) - omega).norm(), (a.segment<3>(3) - omega_dot).norm(),
              (a.segment<3>(0) - a_lin).norm());
}

// A rigid translation of the whole robot (joints frozen): no angular momentum about the
// CoM, so the multibody ZMP is the cart-table one with the true CoM height.
TEST(MultibodyZmp, of_a_rigid_translation_is_the_cart_table_zmp) {
  const model::Model& m = *hrp2().model;
  auto data = std::make_unique<model::Data>();
  const double w = 2.0 * kPi / 0.8, h = 1e-3;
  auto base = [&](double t) { return Eigen::Vector3d(0.05 * std::sin(w * t) + 0.1 * t, 0.08 * std::cos(0.5 * w * t), 0.0); };
  auto base_acc = [&](double t) {
    return Eigen::Vector3d(-0.05 * w * w * std::sin(w * t), -0.08 * 0.25 * w * w * std::cos(0.5 * w * t), 0.0);
  };
  double worst = 0.0;
  for (double t = 0.0; t < 1.6; t += 0.05) {
    ConfigVector q[3];
    for (int s = 0; s < 3; ++s) {
      q[s] = m.half_sitting;
      q[s].head<3>() += base(t + (s - 1) * h);
    }
    TangentVector v, a;
    central_differences(m, q[0], q[1], q[2], h, v, a);
    model::Vector3 zmp;
    ASSERT_EQ(model::multibody_zmp(m, *data, q[1], v, a, 0.0, zmp), model::ModelStatus::ok);
    const model::Vector3 com = model::center_of_mass(m, *data, q[1]);
    const Eigen::Vector3d acc = base_acc(t);
    const double g = m.gravity.norm();
    worst = std::max({worst, std::fabs(zmp.x() - (com.x() - com.z() / g * acc.x())),
                      std::fabs(zmp.y() - (com.y() - com.z() / g * acc.y()))});
  }
  std::printf("rigid translation: multibody ZMP - cart-table ZMP, max %.2e m\n", worst);
  EXPECT_LT(worst, 1e-5);  // central differences at 1 ms of a motion with |p''''| < 200 m/s^4
}

// All the mass in BODY (legs and upper body massless) and the WPG's CoM height equal to
// BODY's CoM height: the cart-table model is the robot. The window's errors are then only
// the central differences' truncation where the plan's piecewise-constant jerk jumps,
// at most h |jump| / 6 times z_c/g (0.2 mm for a 3 m/s^3 jump; here 0.24 mm once, at the
// start of the walk, and below 0.1 mm elsewhere), and the correction stays far below the
// millimetres of the real robot.
TEST(DynamicFilter, point_mass_robot_walking_gets_no_correction) {
  const Robot& r = point_mass_hrp2();
  WalkSpec spec;
  spec.vx = 0.2;
  spec.duration = 2.0;  // the first step (lift-off 0.45 s, touch-down 1.15 s) and the second
  const Walk w = run_walk(r, filter_config(r, FilterMode::full), spec);
  double max_error = 0.0, max_correction = 0.0, max_swing = 0.0;
  for (std::size_t k = 0; k < w.out.size(); ++k) {
    EXPECT_EQ(w.status[k], FilterStatus::ok) << "tick " << k;
    max_error = std::max({max_error, std::fabs(w.out[k].zmp_error[0]), std::fabs(w.out[k].zmp_error[1])});
    max_correction = std::max(max_correction, w.correction[k].norm());
    max_swing = std::max({max_swing, w.wpg[k].left.z, w.wpg[k].right.z});
  }
  std::printf("point-mass HRP-2 walking 0.2 m/s, legs swinging %.0f mm: max |ZMP error| %.2e m, max |correction| %.2e m\n",
              1e3 * max_swing, max_error, max_correction);
  EXPECT_GT(max_swing, 0.04);
  EXPECT_LT(max_error, 5e-4);
  EXPECT_LT(max_correction, 1e-5);
}

struct FilterRig {
  std::unique_ptr<wpg::WpgModel> wm = std::make_unique<wpg::WpgModel>();
  std::unique_ptr<wpg::WpgData> wd = std::make_unique<wpg::WpgData>();
  std::unique_ptr<FilterModel> fm = std::make_unique<FilterModel>();
  std::unique_ptr<FilterData> fd = std::make_unique<FilterData>();
  UpperMotion um;
  FilterInput in;
  wpg::WpgOutput wo;
  explicit FilterRig(const Robot& r, FilterMode mode = FilterMode::full) {
    EXPECT_EQ(wpg::init_model(wpg_config(r), *wm), Status::ok);
    EXPECT_EQ(wpg::init(*wm, *wd, r.left, r.right), Status::ok);
    EXPECT_EQ(init_model(filter_config(r, mode), *r.model, *r.ik, *fm), FilterStatus::ok);
    EXPECT_EQ(init(*fm, *fd), FilterStatus::ok);
    um.robot = &r;
    in.wpg_model = wm.get();
    in.wpg_data = wd.get();
    in.upper = UpperBodySource{upper_sample, &um};
    wpg::request_start(*wd);
  }
  FilterStatus step(FilterOutput& out) {
    EXPECT_EQ(wpg::tick(*wm, *wd, wpg::WpgInput{0.2, 0.0, 0.0}, wo), wpg::WpgStatus::ok);
    um.now = wd->time;
    return tick(*fm, *fd, in, out);
  }
};

TEST(DynamicFilter, nan_inputs_give_a_status_and_zero_correction_then_recover) {
  const Robot& r = hrp2();
  FilterRig rig(r);
  FilterOutput out;
  for (int k = 0; k < 300; ++k) ASSERT_EQ(rig.step(out), FilterStatus::ok);
  ASSERT_GT(std::hypot(out.com_correction[0], out.com_correction[1]), 1e-4);  // walking: a correction
  // NaN posture from the primitives.
  rig.um.poison = true;
  EXPECT_EQ(rig.step(out), FilterStatus::invalid_input);
  EXPECT_EQ(out.com_correction[0], 0.0);
  EXPECT_EQ(out.com_correction[1], 0.0);
  EXPECT_FALSE(out.zmp_valid);
  rig.um.poison = false;
  // Recovers: the window refills from the present outward (1 + fill_per_tick samples a
  // tick), the correction restarts from zero (the servo state was reset).
  ASSERT_EQ(rig.step(out), FilterStatus::ok);
  EXPECT_EQ(out.samples_evaluated, 1 + rig.fm->config.fill_per_tick);
  EXPECT_FALSE(out.zmp_valid);  // the present cannot be differenced from this solution
  EXPECT_EQ(out.com_correction[0], 0.0);
  EXPECT_EQ(out.com_correction[1], 0.0);
  for (int k = 0; k < 50; ++k) ASSERT_EQ(rig.step(out), FilterStatus::ok);
  EXPECT_TRUE(out.zmp_valid);
  EXPECT_EQ(out.samples_evaluated, 1);  // window full again: one new sample per tick
  // A NaN in the WPG state (its prediction turns NaN).
  auto bad = std::make_unique<wpg::WpgData>(*rig.wd);
  bad->cx(2) = std::nan("");
  FilterInput in = rig.in;
  in.wpg_data = bad.get();
  EXPECT_EQ(tick(*rig.fm, *rig.fd, in, out), FilterStatus::invalid_input);
  EXPECT_EQ(out.com_correction[0], 0.0);
  // Missing inputs.
  in = rig.in;
  in.upper.sample = nullptr;
  EXPECT_EQ(tick(*rig.fm, *rig.fd, in, out), FilterStatus::invalid_input);
  in = rig.in;
  in.wpg_model = nullptr;
  EXPECT_EQ(tick(*rig.fm, *rig.fd, in, out), FilterStatus::invalid_input);
  // An upper-body source that cannot deliver.
  in = rig.in;
  in.upper.sample = [](const void*, double, UpperBodyTargets&) { return false; };
  EXPECT_EQ(tick(*rig.fm, *rig.fd, in, out), FilterStatus::invalid_input);
  // Uninitialized data.
  auto fresh = std::make_unique<FilterData>();
  EXPECT_EQ(tick(*rig.fm, *fresh, rig.in, out), FilterStatus::not_initialized);
}

TEST(DynamicFilter, mode_off_corrects_nothing_and_evaluates_nothing) {
  FilterRig rig(hrp2(), FilterMode::off);
  FilterOutput out;
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(rig.step(out), FilterStatus::ok);
    EXPECT_EQ(out.com_correction[0], 0.0);
    EXPECT_EQ(out.com_correction[1], 0.0);
    EXPECT_EQ(out.samples_evaluated, 0);
    EXPECT_FALSE(out.zmp_valid);
  }
}

TEST(DynamicFilter, the_correction_is_clamped_to_max_correction) {
  const Robot& r = hrp2();
  FilterRig rig(r);
  FilterConfig c = filter_config(r, FilterMode::full);
  c.max_correction = 1e-3;
  ASSERT_EQ(init_model(c, *r.model, *r.ik, *rig.fm), FilterStatus::ok);
  ASSERT_EQ(init(*rig.fm, *rig.fd), FilterStatus::ok);
  FilterOutput out;
  int limited = 0;
  for (int k = 0; k < 300; ++k) {
    const FilterStatus s = rig.step(out);
    ASSERT_TRUE(s == FilterStatus::ok || s == FilterStatus::correction_limited) << name(s);
    limited += s == FilterStatus::correction_limited;
    EXPECT_LE(std::fabs(out.com_correction[0]), 1e-3);
    EXPECT_LE(std::fabs(out.com_correction[1]), 1e-3);
  }
  EXPECT_GT(limited, 0);
}

// Every mode and window option on a short walk: statuses ok, outputs finite, the work per
// tick as documented. Cheap enough for the sanitizer builds.
TEST(DynamicFilter, every_mode_and_window_option_runs_clean_on_a_short_walk) {
  const Robot& r = hrp2();
  struct Case {
    const char* what;
    FilterMode mode;
    int sampling_ticks, iterations;
    bool reuse;
    int ticks, samples_last_tick;
  };
  const Case cases[] = {{"legs", FilterMode::legs, 1, 1, true, 60, 1},
                        {"35 ms grid", FilterMode::full, 7, 1, true, 60, 0},
                        {"recompute 35 ms", FilterMode::full, 7, 1, false, 20, 20},
                        {"2 iterations 35 ms", FilterMode::full, 7, 2, true, 20, 20}};
  for (const Case& k : cases) {
    FilterRig rig(r);
    FilterConfig c = filter_config(r, k.mode);
    c.sampling_ticks = k.sampling_ticks;
    c.iterations = k.iterations;
    c.reuse = k.reuse;
    rig.um.swing = 0.3;
    ASSERT_EQ(init_model(c, *r.model, *r.ik, *rig.fm), FilterStatus::ok) << k.what;
    ASSERT_EQ(init(*rig.fm, *rig.fd), FilterStatus::ok);
    FilterOutput out;
    for (int t = 0; t < k.ticks; ++t) {
      ASSERT_EQ(rig.step(out), FilterStatus::ok) << k.what << " tick " << t;
      ASSERT_TRUE(std::isfinite(out.com_correction[0]) && std::isfinite(out.com_correction[1]));
      ASSERT_TRUE(std::isfinite(out.zmp_error[0]) && std::isfinite(out.zmp_error[1]));
    }
    EXPECT_LE(out.samples_evaluated, k.samples_last_tick + 2) << k.what;
    EXPECT_GE(out.samples_evaluated, k.samples_last_tick) << k.what;
    EXPECT_EQ(out.ik_status, ik::IkStatus::ok) << k.what;
  }
}

TEST(DynamicFilter, configurations_and_gains_are_validated) {
  const Robot& r = hrp2();
  auto fm = std::make_unique<FilterModel>();
  const FilterConfig good = filter_config(r, FilterMode::full);
  ASSERT_EQ(init_model(good, *r.model, *r.ik, *fm), FilterStatus::ok);
  EXPECT_EQ(fm->window_ticks, 140);
  EXPECT_EQ(fm->gains.config.preview_samples, 140);
  auto bad = [&](auto edit) {
    FilterConfig c = good;
    edit(c);
    return init_model(c, *r.model, *r.ik, *fm);
  };
  EXPECT_EQ(bad([](FilterConfig& c) { c.window = 2.0; }), FilterStatus::invalid_config);       // beyond capacity
  EXPECT_EQ(bad([](FilterConfig& c) { c.window = 0.7012; }), FilterStatus::invalid_config);    // not whole ticks
  EXPECT_EQ(bad([](FilterConfig& c) { c.sampling_ticks = 0; }), FilterStatus::invalid_config);
  EXPECT_EQ(bad([](FilterConfig& c) { c.sampling_ticks = kMaxSamplingTicks + 1; }), FilterStatus::invalid_config);
  EXPECT_EQ(bad([](FilterConfig& c) { c.fd_ticks = 0; }), FilterStatus::invalid_config);
  EXPECT_EQ(bad([](FilterConfig& c) { c.iterations = kMaxIterations + 1; }), FilterStatus::invalid_config);
  EXPECT_EQ(bad([](FilterConfig& c) { c.r = std::nan(""); }), FilterStatus::invalid_config);
  EXPECT_EQ(bad([](FilterConfig& c) { c.com_height = -1.0; }), FilterStatus::invalid_config);
  EXPECT_EQ(bad([](FilterConfig& c) { c.mode = static_cast<FilterMode>(7); }), FilterStatus::invalid_config);
  EXPECT_FALSE(fm->valid);
  // An IK built on another model is refused.
  EXPECT_EQ(init_model(good, *point_mass_hrp2().model, *r.ik, *fm), FilterStatus::invalid_config);
  // Gains given (e.g. from a preview_gains table): they must match the sampling and z_c
  // and cover the window; a longer preview is truncated to the window.
  auto gains = std::make_unique<PreviewGains>();
  PreviewConfig pc;
  pc.dt = good.control_period;
  pc.com_height = good.com_height;
  pc.r = good.r;
  pc.preview_samples = 320;
  ASSERT_EQ(compute_preview_gains(pc, *gains), PreviewStatus::ok);
  ASSERT_EQ(init_model(good, *r.model, *r.ik, *fm, gains.get()), FilterStatus::ok);
  EXPECT_EQ(fm->gains.config.preview_samples, 140);
  EXPECT_EQ(fm->gains.gp[139], gains->gp[139]);
  EXPECT_EQ(fm->gains.gp[140], 0.0);
  pc.com_height = good.com_height + 0.05;
  ASSERT_EQ(compute_preview_gains(pc, *gains), PreviewStatus::ok);
  EXPECT_EQ(init_model(good, *r.model, *r.ik, *fm, gains.get()), FilterStatus::invalid_config);
  // An uninitialized model: init and tick refuse.
  auto none = std::make_unique<FilterModel>();
  auto fd = std::make_unique<FilterData>();
  EXPECT_EQ(init(*none, *fd), FilterStatus::not_initialized);
}

}  // namespace
}  // namespace walkreach::filter::test
