// Dynamic filter (firmware/filter/dynamic_filter.hpp). Independent truths:
//   * central differences: the analytic velocity and acceleration of a composed rotation;
//   * the multibody ZMP of a rigid translation of the frozen robot, and of a walking
//     robot whose mass is all in the base: the cart-table ZMP c - (z_c/g) c'' exactly, so
//     the filter must see no error and correct nothing;
//   * the realized walk: the motion a controller commands (IK per tick of the WPG output
//     plus the correction) re-evaluated after the fact by central differences along the
//     ticks and RNEA, never through the filter's window: its multibody ZMP error with the
//     correction against without it.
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
  spec.duration = 3.0;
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

// The filter reduces the error it is meant to reduce: with the correction, the realized
// motion's multibody ZMP is closer to the WPG's reference (a wrong sign would double it).
TEST(DynamicFilter, full_mode_reduces_the_multibody_zmp_error_of_the_realized_walk) {
  const Robot& r = hrp2();
  WalkSpec spec;
  spec.vx = 0.2;
  spec.duration = 4.0;
  const Walk w = run_walk(r, filter_config(r, FilterMode::full), spec);
  for (std::size_t k = 0; k < w.status.size(); ++k) ASSERT_EQ(w.status[k], FilterStatus::ok) << "tick " << k;
  const auto off = realized_zmp_error(r, w, 0.0);
  const auto on = realized_zmp_error(r, w, 1.0);
  const std::size_t end = w.wpg.size() - 1;
  const Eigen::Vector2d off_all = rms(off, 200, end), on_all = rms(on, 200, end);  // from the first swing on
  const Eigen::Vector2d off_steady = rms(off, 400, end), on_steady = rms(on, 400, end);
  double max_correction = 0.0;
  for (const auto& c : w.correction) max_correction = std::max(max_correction, c.norm());
  std::printf("realized multibody ZMP error RMS (x, y), 0.2 m/s: t = 1-4 s uncorrected %.2f %.2f mm, corrected %.2f %.2f mm;"
              " t = 2-4 s %.2f %.2f -> %.2f %.2f mm; max correction %.1f mm\n",
              1e3 * off_all.x(), 1e3 * off_all.y(), 1e3 * on_all.x(), 1e3 * on_all.y(), 1e3 * off_steady.x(),
              1e3 * off_steady.y(), 1e3 * on_steady.x(), 1e3 * on_steady.y(), 1e3 * max_correction);
  EXPECT_LT(on_all.x(), 0.6 * off_all.x());
  EXPECT_LT(on_all.y(), 0.8 * off_all.y());
  EXPECT_LT(on_steady.x(), 0.3 * off_steady.x());
  EXPECT_LT(on_steady.y(), 0.5 * off_steady.y());
}

// With the upper body moving, `legs` (upper body frozen inside the filter) compensates the
// legs only: between no filter and the full-body filter (the paper's Fig. 11 ordering).
// The upper-body motion is chosen so that its inertial effect adds to the legs'; one that
// cancels it can make `legs` worse than no filter (printed, not asserted).
TEST(DynamicFilter, legs_mode_lies_between_off_and_full_when_the_upper_body_moves) {
  const Robot& r = hrp2();
  auto measure = [&](double swing, double chest_phase, FilterMode mode, const Walk** keep) {
    WalkSpec spec;
    spec.vx = 0.2;
    spec.duration = 4.0;
    spec.swing = swing;
    spec.chest_phase = chest_phase;
    static std::unique_ptr<Walk> last;
    last = std::make_unique<Walk>(run_walk(r, filter_config(r, mode), spec));
    if (keep) *keep = last.get();
    return rms(realized_zmp_error(r, *last, 1.0), 400, last->wpg.size() - 1);
  };
  const Walk* legs_walk = nullptr;
  const Eigen::Vector2d off = measure(-0.3, 2.57, FilterMode::off, nullptr);
  const Eigen::Vector2d legs = measure(-0.3, 2.57, FilterMode::legs, &legs_walk);
  int legs_ok = 0;
  for (FilterStatus s : legs_walk->status) legs_ok += s == FilterStatus::ok;
  const Eigen::Vector2d full = measure(-0.3, 2.57, FilterMode::full, nullptr);
  std::printf("upper body moving (shoulders 0.3 rad, chest): realized ZMP error RMS x, t = 2-4 s: off %.1f mm, legs %.1f mm,"
              " full %.1f mm\n",
              1e3 * off.x(), 1e3 * legs.x(), 1e3 * full.x());
  EXPECT_EQ(legs_ok, static_cast<int>(legs_walk->status.size()));
  EXPECT_LT(legs.x(), 0.9 * off.x());
  EXPECT_LT(full.x(), 0.5 * legs.x());
  EXPECT_LT(full.y(), legs.y() + 0.5e-3);
  const Eigen::Vector2d off2 = measure(0.3, 1.0, FilterMode::off, nullptr);
  const Eigen::Vector2d legs2 = measure(0.3, 1.0, FilterMode::legs, nullptr);
  const Eigen::Vector2d full2 = measure(0.3, 1.0, FilterMode::full, nullptr);
  std::printf("upper body cancelling the legs (other phases): off %.1f mm, legs %.1f mm, full %.1f mm\n", 1e3 * off2.x(),
              1e3 * legs2.x(), 1e3 * full2.x());
  EXPECT_LT(full2.x(), 0.5 * off2.x());
}

// The sliding window keeps samples evaluated from earlier WPG solutions; recomputing the
// whole window each tick from the current solution is the reference. The difference is
// measured on the errors the servo sees and on the correction; the bound is loose: the
// correction may differ by a fraction of the ~6 mm it is, and the reused window must still
// do the filter's job on the realized walk.
TEST(DynamicFilter, sliding_window_reuse_against_recomputing_the_window) {
  const Robot& r = hrp2();
  WalkSpec spec;
  spec.vx = 0.2;
  spec.duration = 3.0;
  FilterConfig reuse = filter_config(r, FilterMode::full), recompute = reuse;
  recompute.reuse = false;
  const Walk a = run_walk(r, reuse, spec), b = run_walk(r, recompute, spec);
  int evaluated_a = 0, evaluated_b = 0;
  for (std::size_t k = 0; k < a.out.size(); ++k) {
    evaluated_a += a.out[k].samples_evaluated;
    evaluated_b += b.out[k].samples_evaluated;
  }
  const std::size_t end = a.out.size() - 1;
  for (std::size_t from : {std::size_t{200}, std::size_t{400}}) {
    Eigen::Vector2d de = Eigen::Vector2d::Zero(), dc = Eigen::Vector2d::Zero(), e = Eigen::Vector2d::Zero();
    double max_dc = 0.0;
    for (std::size_t k = from; k < end; ++k) {
      const Eigen::Vector2d ea(a.out[k].zmp_error[0], a.out[k].zmp_error[1]);
      const Eigen::Vector2d eb(b.out[k].zmp_error[0], b.out[k].zmp_error[1]);
      de += (ea - eb).cwiseAbs2();
      e += eb.cwiseAbs2();
      dc += (a.correction[k] - b.correction[k]).cwiseAbs2();
      max_dc = std::max(max_dc, (a.correction[k] - b.correction[k]).norm());
    }
    const double n = static_cast<double>(end - from);
    de = (de / n).cwiseSqrt();
    dc = (dc / n).cwiseSqrt();
    e = (e / n).cwiseSqrt();
    const Eigen::Vector2d ra = rms(realized_zmp_error(r, a, 1.0), from, end);
    const Eigen::Vector2d rb = rms(realized_zmp_error(r, b, 1.0), from, end);
    const Eigen::Vector2d r0 = rms(realized_zmp_error(r, a, 0.0), from, end);
    std::printf("reuse vs recompute, t = %.0f-3 s: ZMP error seen RMS %.2f %.2f mm (of %.2f %.2f mm), correction RMS %.3f %.3f mm"
                " (max %.3f mm); realized error off %.2f %.2f, reuse %.2f %.2f, recompute %.2f %.2f mm\n",
                from * 0.005, 1e3 * de.x(), 1e3 * de.y(), 1e3 * e.x(), 1e3 * e.y(), 1e3 * dc.x(), 1e3 * dc.y(),
                1e3 * max_dc, 1e3 * r0.x(), 1e3 * r0.y(), 1e3 * ra.x(), 1e3 * ra.y(), 1e3 * rb.x(), 1e3 * rb.y());
    EXPECT_LT(dc.norm(), 1e-3);
    EXPECT_LT(max_dc, 2e-3);
    EXPECT_LT(ra.x(), 0.6 * r0.x());
    EXPECT_LT(rb.x(), 0.6 * r0.x());
  }
  std::printf("window samples evaluated per tick: reuse %.2f, recompute %.1f\n", evaluated_a / double(a.out.size()),
              evaluated_b / double(b.out.size()));
  EXPECT_LT(evaluated_a, static_cast<int>(1.1 * a.out.size()) + 200);  // one per tick (+ the first window)
}

// More Newton-like steps re-evaluate the window at the predicted correction (every sample,
// every tick; here on the 35 ms grid of jrl-walkgen to keep the test short). The realized
// error stays reduced; the figures are in docs/filter.md.
TEST(DynamicFilter, iterations_relinearize_the_window_and_still_reduce_the_error) {
  const Robot& r = hrp2();
  WalkSpec spec;
  spec.vx = 0.2;
  spec.duration = 3.0;
  const std::size_t from = 200;
  for (int iterations : {1, 2}) {
    FilterConfig c = filter_config(r, FilterMode::full);
    c.sampling_ticks = 7;
    c.iterations = iterations;
    const Walk w = run_walk(r, c, spec);
    for (std::size_t k = 0; k < w.status.size(); ++k) ASSERT_EQ(w.status[k], FilterStatus::ok) << "tick " << k;
    int evaluated = 0;
    for (const auto& o : w.out) evaluated += o.samples_evaluated;
    const Eigen::Vector2d off = rms(realized_zmp_error(r, w, 0.0), from, w.wpg.size() - 1);
    const Eigen::Vector2d on = rms(realized_zmp_error(r, w, 1.0), from, w.wpg.size() - 1);
    std::printf("35 ms grid, %d iteration(s): realized error t = 1-3 s %.2f %.2f -> %.2f %.2f mm, %.1f samples per tick\n",
                iterations, 1e3 * off.x(), 1e3 * off.y(), 1e3 * on.x(), 1e3 * on.y(),
                evaluated / static_cast<double>(w.out.size()));
    EXPECT_LT(on.x(), 0.7 * off.x());
  }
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
    wpg::tick(*wm, *wd, wpg::WpgInput{0.2, 0.0, 0.0}, wo);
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
  for (int k = 0; k < 600; ++k) {
    const FilterStatus s = rig.step(out);
    ASSERT_TRUE(s == FilterStatus::ok || s == FilterStatus::correction_limited) << name(s);
    limited += s == FilterStatus::correction_limited;
    EXPECT_LE(std::fabs(out.com_correction[0]), 1e-3);
    EXPECT_LE(std::fabs(out.com_correction[1]), 1e-3);
  }
  EXPECT_GT(limited, 0);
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
