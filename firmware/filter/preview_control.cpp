// Kajita preview control: see preview_control.hpp.
#include "firmware/filter/preview_control.hpp"

#include <cmath>

namespace walkreach::filter {
namespace {

using Mat4 = Eigen::Matrix<double, 4, 4>;
using Vec4 = Eigen::Matrix<double, 4, 1>;

bool valid_config(const PreviewConfig& c) {
  const double v[] = {c.dt, c.com_height, c.gravity, c.qe, c.r, c.tolerance};
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return c.dt > 0.0 && c.dt <= 0.1 && c.com_height > 0.1 && c.com_height < 3.0 && c.gravity > 0.0 && c.qe > 0.0 &&
         c.r > 0.0 && c.preview_samples >= 1 && c.preview_samples <= kMaxPreviewSamples && c.max_iterations >= 1 &&
         c.tolerance > 0.0;
}

void cart_table(const PreviewConfig& c, Mat4& At, Vec4& Bt) {
  const double dt = c.dt, hg = c.com_height / c.gravity;
  Eigen::Matrix3d A;
  A << 1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0;
  const Eigen::Vector3d B(dt * dt * dt / 6.0, 0.5 * dt * dt, dt);
  const Eigen::RowVector3d C(1.0, 0.0, -hg);
  At.setZero();
  At(0, 0) = 1.0;
  At.block<1, 3>(0, 1) = C * A;
  At.block<3, 3>(1, 1) = A;
  Bt(0) = C * B;
  Bt.tail<3>() = B;
}

}  // namespace

double preview_zmp(const PreviewGains& g, const PreviewAxis& a) {
  return a.x[0] - g.config.com_height / g.config.gravity * a.x[2];
}

PreviewStatus compute_preview_gains(const PreviewConfig& config, PreviewGains& gains) {
  gains.valid = false;
  if (!valid_config(config)) return PreviewStatus::invalid_config;
  gains.config = config;
  Mat4 At;
  Vec4 Bt;
  cart_table(config, At, Bt);
  Mat4 Q = Mat4::Zero();
  Q(0, 0) = config.qe;
  Mat4 P = Q;
  bool converged = false;
  int it = 0;
  for (; it < config.max_iterations; ++it) {
    const Vec4 PB = P * Bt;
    const double s = config.r + Bt.dot(PB);
    const Eigen::Matrix<double, 1, 4> BtPA = PB.transpose() * At;
    const Mat4 next = At.transpose() * P * At - BtPA.transpose() * BtPA / s + Q;
    const double change = (next - P).lpNorm<Eigen::Infinity>();
    P = 0.5 * (next + next.transpose());
    if (change <= config.tolerance * P.lpNorm<Eigen::Infinity>()) {
      converged = true;
      break;
    }
  }
  gains.iterations = it + 1;
  if (!converged || !P.allFinite()) return PreviewStatus::riccati_not_converged;
  gains.P = P;
  const Vec4 PB = P * Bt;
  const double s = config.r + Bt.dot(PB);
  const Eigen::Matrix<double, 1, 4> K = PB.transpose() * At / s;
  gains.gi = K(0);
  for (int i = 0; i < 3; ++i) gains.gx[i] = K(1 + i);
  const Mat4 Ac = At - Bt * K;
  Vec4 I = Vec4::Zero();
  I(0) = 1.0;
  Vec4 X = -Ac.transpose() * P * I;
  gains.gp[0] = -gains.gi;
  for (int j = 1; j < config.preview_samples; ++j) {
    gains.gp[j] = Bt.dot(X) / s;
    X = Ac.transpose() * X;
  }
  for (int j = config.preview_samples; j < kMaxPreviewSamples; ++j) gains.gp[j] = 0.0;
  gains.valid = true;
  return PreviewStatus::ok;
}

double preview_step(const PreviewGains& g, PreviewAxis& a, double p_ref_now, const double* p_ref_future) {
  const PreviewConfig& c = g.config;
  const double hg = c.com_height / c.gravity;
  const double p = a.x[0] - hg * a.x[2];
  a.error_sum += p - p_ref_now;
  double u = -g.gi * a.error_sum - g.gx[0] * a.x[0] - g.gx[1] * a.x[1] - g.gx[2] * a.x[2];
  for (int j = 0; j < c.preview_samples; ++j) u -= g.gp[j] * p_ref_future[j];
  const double dt = c.dt;
  const double x0 = a.x[0] + dt * a.x[1] + 0.5 * dt * dt * a.x[2] + dt * dt * dt / 6.0 * u;
  const double x1 = a.x[1] + dt * a.x[2] + 0.5 * dt * dt * u;
  const double x2 = a.x[2] + dt * u;
  a.x[0] = x0;
  a.x[1] = x1;
  a.x[2] = x2;
  return u;
}

tables::TableStatus write_preview_table(const PreviewGains& g, std::uint64_t model_hash, std::uint8_t* buffer,
                                        std::size_t capacity, std::size_t& size) {
  if (!g.valid) return tables::TableStatus::value_out_of_range;
  tables::TableWriter w(buffer, capacity);
  const PreviewConfig& c = g.config;
  const double params[8] = {c.dt, c.com_height, c.gravity, c.qe, c.r, static_cast<double>(c.preview_samples),
                            static_cast<double>(g.iterations), 0.0};
  const double state[4] = {g.gi, g.gx[0], g.gx[1], g.gx[2]};
  tables::TableStatus st = w.add_f64(kPreviewSectionParameters, params, 8);
  if (st != tables::TableStatus::ok) return st;
  st = w.add_f64(kPreviewSectionStateGains, state, 4);
  if (st != tables::TableStatus::ok) return st;
  st = w.add_f64(kPreviewSectionPreviewGains, g.gp, static_cast<std::uint32_t>(c.preview_samples));
  if (st != tables::TableStatus::ok) return st;
  return w.finish(tables::TableKind::preview_gains, kPreviewTableVersion, model_hash, "kajita preview gains", size);
}

PreviewStatus load_preview_table(const tables::TableView& view, PreviewGains& g, tables::TableStatus& ts) {
  g.valid = false;
  ts = tables::TableStatus::ok;
  if (!view.valid()) {
    ts = tables::TableStatus::too_small;
    return PreviewStatus::invalid_table;
  }
  if (view.header().kind != tables::TableKind::preview_gains) {
    ts = tables::TableStatus::wrong_kind;
    return PreviewStatus::invalid_table;
  }
  if (view.header().kind_version != kPreviewTableVersion) {
    ts = tables::TableStatus::wrong_kind_version;
    return PreviewStatus::invalid_table;
  }
  tables::TableSection params, state, preview;
  ts = view.find(kPreviewSectionParameters, tables::ElementType::f64, 8, params);
  if (ts != tables::TableStatus::ok) return PreviewStatus::invalid_table;
  ts = view.find(kPreviewSectionStateGains, tables::ElementType::f64, 4, state);
  if (ts != tables::TableStatus::ok) return PreviewStatus::invalid_table;
  PreviewConfig c;
  c.dt = params.f64(0);
  c.com_height = params.f64(1);
  c.gravity = params.f64(2);
  c.qe = params.f64(3);
  c.r = params.f64(4);
  const double n = params.f64(5);
  if (!(n >= 1.0 && n <= kMaxPreviewSamples) || n != std::floor(n)) {
    ts = tables::TableStatus::value_out_of_range;
    return PreviewStatus::invalid_table;
  }
  c.preview_samples = static_cast<int>(n);
  if (!valid_config(c)) {
    ts = tables::TableStatus::value_out_of_range;
    return PreviewStatus::invalid_table;
  }
  ts = view.find(kPreviewSectionPreviewGains, tables::ElementType::f64, static_cast<std::uint32_t>(c.preview_samples),
                 preview);
  if (ts != tables::TableStatus::ok) return PreviewStatus::invalid_table;
  const double iterations = params.f64(6);  // informational; range-checked before the cast
  if (!(iterations >= 0.0 && iterations <= 1e7)) {
    ts = tables::TableStatus::value_out_of_range;
    return PreviewStatus::invalid_table;
  }
  g.config = c;
  g.iterations = static_cast<int>(iterations);
  g.gi = state.f64(0);
  for (int i = 0; i < 3; ++i) g.gx[i] = state.f64(1 + i);
  preview.copy_f64(g.gp, static_cast<std::uint32_t>(c.preview_samples));
  for (int j = c.preview_samples; j < kMaxPreviewSamples; ++j) g.gp[j] = 0.0;
  g.P.setZero();  // not stored: only the gains are needed on the device
  g.valid = true;
  return PreviewStatus::ok;
}

}  // namespace walkreach::filter
