// The WPG's predicted trajectory (firmware/wpg/wpg_preview.hpp), checked against
// independent truths: the tick's own output (t_ahead = 0), the condensed LIPM predictions
// Pps c + Ppu J of the QP the tick solved (lipm.hpp, matrices built by exact propagation),
// the WPG itself run forward while its landing target is frozen (the swing polynomial is
// then fixed), and, loosely, the WPG run forward over the filter's 0.7 s window while it
// keeps re-planning.
#include "firmware/wpg/wpg_preview.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace walkreach::wpg {
namespace {

struct Wpg {
  std::unique_ptr<WpgModel> model = std::make_unique<WpgModel>();
  std::unique_ptr<WpgData> data = std::make_unique<WpgData>();
  WpgOutput out;
  Wpg() {
    EXPECT_EQ(init_model(WpgConfig{}, *model), Status::ok);
    EXPECT_EQ(init(*model, *data), Status::ok);
  }
  WpgStatus step(const WpgInput& in) { return tick(*model, *data, in, out); }
};

double foot_distance(const FootPose& a, const FootPose& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

TEST(WpgPreview, zero_ahead_reproduces_the_output_of_the_tick) {
  Wpg w;
  request_start(*w.data);
  double worst = 0.0;
  int phase_mismatch = 0;
  for (int k = 0; k < 1200; ++k) {
    const WpgInput in{k < 600 ? 0.3 : 0.1, k > 700 ? 0.05 : 0.0, k > 400 ? 0.2 : 0.0};
    if (k == 900) request_stop(*w.data, 1);
    ASSERT_EQ(w.step(in), WpgStatus::ok);
    WpgSample s;
    ASSERT_EQ(predict(*w.model, *w.data, 0.0, s), Status::ok);
    for (int i = 0; i < 2; ++i) {
      worst = std::max({worst, std::fabs(s.com_pos[i] - w.out.com_pos[i]), std::fabs(s.com_vel[i] - w.out.com_vel[i]),
                        std::fabs(s.com_acc[i] - w.out.com_acc[i]), std::fabs(s.zmp[i] - w.out.zmp[i])});
    }
    worst = std::max({worst, foot_distance(s.left, w.out.left), foot_distance(s.right, w.out.right),
                      std::fabs(s.left.yaw - w.out.left.yaw), std::fabs(s.right.yaw - w.out.right.yaw),
                      std::fabs(s.trunk_yaw - w.out.trunk_yaw)});
    if (s.phase != w.out.phase || s.gait != w.out.gait) ++phase_mismatch;
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(phase_mismatch, 0);
}

TEST(WpgPreview, com_at_the_samples_is_the_condensed_prediction_of_the_qp) {
  Wpg w;
  request_start(*w.data);
  const auto& P = w.model->lipm;
  const double dt = w.model->config.control_period, T = w.model->config.sample_period;
  double worst = 0.0;
  for (int k = 0; k < 600; ++k) {
    const Vec3 cx0 = w.data->cx, cy0 = w.data->cy;  // state the QP of this tick starts from
    ASSERT_EQ(w.step(WpgInput{0.25, 0.0, 0.1}), WpgStatus::ok);
    constexpr int n = kAxisVariables;
    const Eigen::Matrix<double, kJerks, 1> jx = w.data->solution.head<kJerks>();
    const Eigen::Matrix<double, kJerks, 1> jy = w.data->solution.segment<kJerks>(n);
    for (int r = 1; r < kJerks; ++r) {  // row r: time r T after the QP's start, i.e. r T - dt from now
      WpgSample s;
      ASSERT_EQ(predict(*w.model, *w.data, r * T - dt, s), Status::ok);
      const double px = P.Pps.row(r).dot(cx0) + P.Ppu.row(r).dot(jx);
      const double py = P.Pps.row(r).dot(cy0) + P.Ppu.row(r).dot(jy);
      const double zx = P.Pzs.row(r).dot(cx0) + P.Pzu.row(r).dot(jx);
      const double vy = P.Pvs.row(r).dot(cy0) + P.Pvu.row(r).dot(jy);
      worst = std::max({worst, std::fabs(s.com_pos[0] - px), std::fabs(s.com_pos[1] - py), std::fabs(s.zmp[0] - zx),
                        std::fabs(s.com_vel[1] - vy)});
      EXPECT_FALSE(s.beyond_plan);
    }
  }
  std::printf("CoM / ZMP prediction against Pps c + Ppu J: max deviation %.2e m\n", worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(WpgPreview, swing_foot_with_a_frozen_target_is_predicted_exactly) {
  Wpg w;
  request_start(*w.data);
  int checked = 0;
  double worst = 0.0;
  for (int k = 0; k < 800; ++k) {
    ASSERT_EQ(w.step(WpgInput{0.3, 0.0, 0.0}), WpgStatus::ok);
    if (!w.data->target_frozen || w.out.phase == SupportPhase::double_support) continue;
    // The landing point is fixed: run a copy of the WPG to touch-down and compare.
    auto copy = std::make_unique<WpgData>(*w.data);
    const double remaining = w.data->ds_current + w.model->config.single_support - w.data->tau;
    const int ticks = static_cast<int>(std::floor(remaining / w.model->config.control_period + 1e-9));
    WpgOutput o;
    for (int j = 1; j <= ticks; ++j) {
      ASSERT_EQ(tick(*w.model, *copy, WpgInput{0.3, 0.0, 0.0}, o), WpgStatus::ok);
      WpgSample s;
      ASSERT_EQ(predict(*w.model, *w.data, j * w.model->config.control_period, s), Status::ok);
      worst = std::max({worst, foot_distance(s.left, o.left), foot_distance(s.right, o.right),
                        std::fabs(s.left.yaw - o.left.yaw), std::fabs(s.right.yaw - o.right.yaw)});
      ++checked;
    }
  }
  std::printf("frozen-target swing: %d predictions, max deviation %.2e m\n", checked, worst);
  EXPECT_GT(checked, 50);
  EXPECT_LT(worst, 1e-10);
}

TEST(WpgPreview, window_prediction_follows_the_replanning_wpg_loosely) {
  // The WPG re-plans every tick (the landing points move while a step progresses), so its
  // later outputs differ from an earlier prediction; in steady walking at a constant
  // reference the differences over the filter's 0.7 s window stay a fraction of what a
  // wrong schedule would give (a step, 0.24 m; a swing height, 0.05 m at the wrong time).
  // docs/filter.md "Reuse" has what this costs the sliding window.
  Wpg w;
  request_start(*w.data);
  for (int k = 0; k < 600; ++k) ASSERT_EQ(w.step(WpgInput{0.3, 0.0, 0.0}), WpgStatus::ok);
  double com = 0.0, zmp = 0.0, feet = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    for (int k = 0; k < 20; ++k) ASSERT_EQ(w.step(WpgInput{0.3, 0.0, 0.0}), WpgStatus::ok);
    auto copy = std::make_unique<WpgData>(*w.data);
    WpgOutput o;
    for (int j = 1; j <= 140; ++j) {
      ASSERT_EQ(tick(*w.model, *copy, WpgInput{0.3, 0.0, 0.0}, o), WpgStatus::ok);
      WpgSample s;
      ASSERT_EQ(predict(*w.model, *w.data, j * w.model->config.control_period, s), Status::ok);
      com = std::max(com, std::hypot(s.com_pos[0] - o.com_pos[0], s.com_pos[1] - o.com_pos[1]));
      zmp = std::max(zmp, std::hypot(s.zmp[0] - o.zmp[0], s.zmp[1] - o.zmp[1]));
      feet = std::max({feet, foot_distance(s.left, o.left), foot_distance(s.right, o.right)});
    }
  }
  std::printf("0.7 s ahead, steady walking 0.3 m/s: max |CoM| %.2f mm, |ZMP| %.2f mm, |feet| %.2f mm\n", 1e3 * com,
              1e3 * zmp, 1e3 * feet);
  EXPECT_LT(com, 0.01);
  EXPECT_LT(zmp, 0.05);
  EXPECT_LT(feet, 0.05);
}

TEST(WpgPreview, standing_feet_stay_and_a_closing_step_ends_in_standing) {
  Wpg w;
  ASSERT_EQ(w.step(WpgInput{}), WpgStatus::ok);
  WpgSample s;
  ASSERT_EQ(predict(*w.model, *w.data, 0.5, s), Status::ok);
  EXPECT_EQ(s.gait, GaitState::standing);
  EXPECT_EQ(s.left.x, w.out.left.x);
  EXPECT_EQ(s.right.y, w.out.right.y);
  request_start(*w.data);
  for (int k = 0; k < 400; ++k) ASSERT_EQ(w.step(WpgInput{0.2, 0.0, 0.0}), WpgStatus::ok);
  request_stop(*w.data, 0);
  ASSERT_EQ(w.step(WpgInput{0.2, 0.0, 0.0}), WpgStatus::ok);
  // The closing step lands within two steps: the prediction far enough ahead is standing,
  // feet side by side at the rest distance.
  ASSERT_EQ(predict(*w.model, *w.data, 2.0, s), Status::ok);
  EXPECT_EQ(s.gait, GaitState::standing);
  EXPECT_EQ(s.phase, SupportPhase::double_support);
  EXPECT_NEAR(std::hypot(s.left.x - s.right.x, s.left.y - s.right.y), w.model->config.feet_distance, 1e-9);
  EXPECT_EQ(s.left.z, 0.0);
  EXPECT_EQ(s.right.z, 0.0);
}

TEST(WpgPreview, bad_arguments_are_refused) {
  Wpg w;
  WpgSample s;
  s.com_pos[0] = 42.0;
  EXPECT_EQ(predict(*w.model, *w.data, -0.01, s), Status::invalid_argument);
  EXPECT_EQ(predict(*w.model, *w.data, std::nan(""), s), Status::invalid_argument);
  EXPECT_EQ(s.com_pos[0], 42.0);  // untouched
  auto fresh = std::make_unique<WpgData>();
  EXPECT_EQ(predict(*w.model, *fresh, 0.1, s), Status::not_ready);
  // Beyond the plan's horizon the CoM is extrapolated and flagged.
  ASSERT_EQ(w.step(WpgInput{}), WpgStatus::ok);
  ASSERT_EQ(predict(*w.model, *w.data, 3.0, s), Status::ok);
  EXPECT_TRUE(s.beyond_plan);
  EXPECT_TRUE(std::isfinite(s.com_pos[0]) && std::isfinite(s.zmp[1]));
}

}  // namespace
}  // namespace walkreach::wpg
