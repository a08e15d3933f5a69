// Kajita preview control (firmware/filter/preview_control.hpp): the gains satisfy the
// discrete Riccati equation (residual evaluated here), and the servo tracks a ZMP step
// like the analytic cart-table solution: for a ZMP step of height D at t0 with perfect
// tracking, the bounded solution of x'' = w^2 (x - p), w = sqrt(g / z_c), is
//   x(t) = D/2 e^{w (t - t0)}  (t < t0),   x(t) = D (1 - 1/2 e^{-w (t - t0)})  (t >= t0).
#include "firmware/filter/preview_control.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace walkreach::filter {
namespace {

const PreviewGains& default_gains() {
  static PreviewGains g;
  static bool done = false;
  if (!done) {
    EXPECT_EQ(compute_preview_gains(PreviewConfig{}, g), PreviewStatus::ok);
    done = true;
  }
  return g;
}

TEST(PreviewControl, status_names_are_stable) {
  EXPECT_STREQ(name(PreviewStatus::ok), "ok");
  EXPECT_STREQ(name(PreviewStatus::riccati_not_converged), "riccati_not_converged");
  EXPECT_STREQ(name(PreviewStatus::invalid_table), "invalid_table");
}

TEST(PreviewControl, gains_solve_the_discrete_riccati_equation) {
  const PreviewGains& g = default_gains();
  const PreviewConfig& c = g.config;
  // Augmented cart-table system built here, independently of the implementation.
  const double dt = c.dt, hg = c.com_height / c.gravity;
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A(0, 0) = 1.0;
  A(0, 1) = 1.0;
  A(0, 2) = dt;
  A(0, 3) = dt * dt / 2.0 - hg;
  A(1, 1) = 1.0;
  A(1, 2) = dt;
  A(1, 3) = dt * dt / 2.0;
  A(2, 2) = 1.0;
  A(2, 3) = dt;
  A(3, 3) = 1.0;
  Eigen::Vector4d B(dt * dt * dt / 6.0 - hg * dt, dt * dt * dt / 6.0, dt * dt / 2.0, dt);
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = c.qe;
  const Eigen::Matrix4d& P = g.P;
  const double s = c.r + B.dot(P * B);
  const Eigen::Matrix4d residual = A.transpose() * P * A - (A.transpose() * P * B) * (B.transpose() * P * A) / s + Q - P;
  std::printf("Riccati: %d iterations, relative residual %.2e, G_i %.3f, G_x %.3f %.3f %.3f\n", g.iterations,
              residual.lpNorm<Eigen::Infinity>() / P.lpNorm<Eigen::Infinity>(), g.gi, g.gx[0], g.gx[1], g.gx[2]);
  EXPECT_LE(residual.lpNorm<Eigen::Infinity>(), 1e-9 * P.lpNorm<Eigen::Infinity>());
  // The gains are those of the Riccati solution.
  const Eigen::RowVector4d K = (B.transpose() * P * A) / s;
  EXPECT_NEAR(g.gi, K(0), 1e-9 * std::fabs(K(0)));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(g.gx[i], K(1 + i), 1e-9 * std::fabs(K(1 + i)));
  // Closed loop stable.
  const Eigen::Matrix4d Ac = A - B * K;
  Eigen::Vector4d v = Eigen::Vector4d::Ones();
  for (int i = 0; i < 5000; ++i) v = Ac * v;
  EXPECT_LT(v.norm(), 1e-6);
  // Preview gains decay over the 1.6 s window.
  EXPECT_LT(std::fabs(g.gp[c.preview_samples - 1]), 0.02 * std::fabs(g.gp[0]));
}

TEST(PreviewControl, zmp_step_is_tracked_like_the_analytic_cart_table_solution) {
  const PreviewGains& g = default_gains();
  const PreviewConfig& c = g.config;
  const double D = 0.1, t0 = 2.0, w = std::sqrt(c.gravity / c.com_height), hg = c.com_height / c.gravity;
  PreviewAxis axis;
  std::vector<double> future(c.preview_samples);
  std::vector<double> x;
  x.push_back(0.0);
  double max_com_error = 0.0, max_zmp_error_away = 0.0, max_fd_error = 0.0, final_error = 0.0;
  const int ticks = static_cast<int>(7.0 / c.dt);
  std::vector<double> zmp(ticks);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * c.dt;
    for (int j = 0; j < c.preview_samples; ++j) future[j] = t + (j + 1) * c.dt >= t0 - 1e-12 ? D : 0.0;
    preview_step(g, axis, t >= t0 - 1e-12 ? D : 0.0, future.data());
    const double tn = t + c.dt;
    const double analytic = tn < t0 ? 0.5 * D * std::exp(w * (tn - t0)) : D * (1.0 - 0.5 * std::exp(-w * (tn - t0)));
    max_com_error = std::max(max_com_error, std::fabs(axis.x[0] - analytic));
    zmp[k] = preview_zmp(g, axis);
    const double ref = tn >= t0 - 1e-12 ? D : 0.0;
    if (std::fabs(tn - t0) > 0.2) max_zmp_error_away = std::max(max_zmp_error_away, std::fabs(zmp[k] - ref));
    if (tn > 6.0) final_error = std::max(final_error, std::fabs(zmp[k] - ref) + std::fabs(axis.x[0] - D));
    x.push_back(axis.x[0]);
  }
  // ZMP from the CoM positions alone (central second difference, exact up to jerk
  // changes, hence away from the step): cart-table consistency.
  for (int k = 1; k + 1 < ticks; ++k) {
    if (std::fabs(k * c.dt - t0) < 0.2) continue;
    const double acc = (x[k + 1] - 2.0 * x[k] + x[k - 1]) / (c.dt * c.dt);
    max_fd_error = std::max(max_fd_error, std::fabs(x[k] - hg * acc - zmp[k - 1]));
  }
  std::printf("ZMP step %.2f m: max |CoM - analytic| %.3f mm, max ZMP error beyond +-0.2 s %.3f mm, "
              "final error %.2e m, cart-table consistency %.2e m\n",
              D, 1e3 * max_com_error, 1e3 * max_zmp_error_away, final_error, max_fd_error);
  EXPECT_LT(max_com_error, 1e-3);           // 1 % of the step
  EXPECT_LT(max_zmp_error_away, 1e-3);
  EXPECT_LT(final_error, 1e-6);              // integral action: no steady-state error
  EXPECT_LT(max_fd_error, 1e-4);
}

TEST(PreviewControl, gains_round_trip_through_a_preview_gains_table) {
  const PreviewGains& g = default_gains();
  std::vector<std::uint8_t> buffer(16 * 1024);
  std::size_t size = 0;
  ASSERT_EQ(write_preview_table(g, 0x1234, buffer.data(), buffer.size(), size), tables::TableStatus::ok);
  tables::TableView view;
  ASSERT_EQ(view.parse(buffer.data(), size, {tables::TableKind::preview_gains, kPreviewTableVersion, true, 0x1234}),
            tables::TableStatus::ok);
  auto loaded = std::make_unique<PreviewGains>();
  tables::TableStatus ts;
  ASSERT_EQ(load_preview_table(view, *loaded, ts), PreviewStatus::ok);
  EXPECT_EQ(loaded->config.preview_samples, g.config.preview_samples);
  EXPECT_EQ(loaded->gi, g.gi);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(loaded->gx[i], g.gx[i]);
  for (int j = 0; j < g.config.preview_samples; ++j) ASSERT_EQ(loaded->gp[j], g.gp[j]);
  // A table of another kind is refused with a named reason.
  std::size_t other = 0;
  tables::TableWriter w(buffer.data(), buffer.size());
  const double one = 1.0;
  ASSERT_EQ(w.add_f64(1, &one, 1), tables::TableStatus::ok);
  ASSERT_EQ(w.finish(tables::TableKind::wpg, 1, 0, "x", other), tables::TableStatus::ok);
  ASSERT_EQ(view.parse(buffer.data(), other), tables::TableStatus::ok);
  EXPECT_EQ(load_preview_table(view, *loaded, ts), PreviewStatus::invalid_table);
  EXPECT_EQ(ts, tables::TableStatus::wrong_kind);
  EXPECT_FALSE(loaded->valid);
}

TEST(PreviewControl, invalid_configurations_are_refused) {
  auto g = std::make_unique<PreviewGains>();
  PreviewConfig c;
  c.preview_samples = kMaxPreviewSamples + 1;
  EXPECT_EQ(compute_preview_gains(c, *g), PreviewStatus::invalid_config);
  c = PreviewConfig{};
  c.r = std::nan("");
  EXPECT_EQ(compute_preview_gains(c, *g), PreviewStatus::invalid_config);
  c = PreviewConfig{};
  c.max_iterations = 3;
  EXPECT_EQ(compute_preview_gains(c, *g), PreviewStatus::riccati_not_converged);
  EXPECT_FALSE(g->valid);
}

}  // namespace
}  // namespace walkreach::filter
