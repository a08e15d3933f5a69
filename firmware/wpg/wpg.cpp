// Walking pattern generator: see wpg.hpp and docs/wpg.md. Equation numbers refer to
// Herdt et al. 2010 (Advanced Robotics 24).
#include "firmware/wpg/wpg.hpp"

#include <cmath>

// Matrix-matrix products use lazyProduct (coefficient-based): Eigen's blocked GEMM kernel
// keeps a heap fallback for its workspace, a link error on the heap-less bare-metal target.
namespace walkreach::wpg {
namespace {

constexpr double kTimeEps = 1e-9;  // [s] boundary tolerance of the schedule

double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }
Foot other(Foot f) { return f == Foot::left ? Foot::right : Foot::left; }
double side_of(Foot f) { return f == Foot::left ? 1.0 : -1.0; }  // +y for the left foot
bool finite(double v) { return std::isfinite(v); }

// What supports the ZMP at a time of the horizon.
struct Support {
  bool known = true;              // known polygon (edges in `polygon`), else a rectangle
  ConvexPolygon polygon;          // known: true polygon without margin
  double wf[kPreviewSteps] = {};  // rectangle centre = (ox, oy) + sum_j wf[j] F_j
  double ox = 0.0, oy = 0.0;      // known part of the rectangle centre [m]
  double yaw = 0.0, hx = 0.0, hy = 0.0;
  int step = 0;                   // absolute step (tags)
  bool moving = true;             // velocity reference applies
};

double half_length(const WpgModel& m) { return 0.5 * m.config.foot_length; }
double half_width(const WpgModel& m) { return 0.5 * m.config.foot_width; }

// Start time of step (current + 1) relative to now [s].
double next_step_start(const WpgModel& m, const WpgData& d) {
  return d.ds_current + m.config.single_support - d.tau;
}

// Support at time t from now (t > 0). `first_tick`: the true polygon is wanted at a
// landing instant (the frozen landing point is then known).
void support_at(const WpgModel& m, const WpgData& d, double t, bool first_tick, Support& s) {
  const WpgConfig& c = m.config;
  s = Support{};
  s.hx = half_length(m);
  s.hy = half_width(m);
  if (d.gait == GaitState::standing) {
    s.known = true;
    s.polygon = d.double_support_hull;
    s.step = d.step;
    s.moving = false;
    return;
  }
  const double st1 = next_step_start(m, d);
  int i = 0;
  if (t >= st1 - kTimeEps) i = 1 + static_cast<int>(std::floor((t - st1 + kTimeEps) / m.step_period));
  if (i > kPreviewSteps) i = kPreviewSteps;
  s.step = d.step + i;
  const int ic = d.closing_step >= 0 ? d.closing_step - d.step : 1000;
  if (i >= ic) {
    // Standing after the closing step: hull of the two aligned feet, a rectangle attached
    // to the foot before the closing one.
    const int base = ic - 1;
    const double yaw = d.foot_yaw[base];
    const double half = 0.5 * c.feet_distance * side_of(d.foot_of[ic]);
    s.known = false;
    if (base >= 1) s.wf[base - 1] = 1.0;
    const double bx = base >= 1 ? 0.0 : d.feet[static_cast<int>(d.support)].x;
    const double by = base >= 1 ? 0.0 : d.feet[static_cast<int>(d.support)].y;
    s.ox = bx - std::sin(yaw) * half;
    s.oy = by + std::cos(yaw) * half;
    s.yaw = yaw;
    s.hy = half_width(m) + 0.5 * c.feet_distance;
    s.moving = false;
    if (base < 1) {
      s.known = true;
      s.polygon = rectangle_polygon(s.ox, s.oy, yaw, s.hx, s.hy);
    }
    return;
  }
  if (i == 0) {
    const FootPose& sp = d.feet[static_cast<int>(d.support)];
    if (t + d.tau < d.ds_current - kTimeEps) {
      s.known = true;
      s.polygon = d.double_support_hull;
    } else {
      s.known = true;
      s.polygon = rectangle_polygon(sp.x, sp.y, sp.yaw, s.hx, s.hy);
    }
    return;
  }
  if (first_tick && i == 1 && d.target_frozen && t - st1 < c.double_support) {
    const FootPose& sp = d.feet[static_cast<int>(d.support)];
    s.known = true;
    s.polygon = two_feet_hull(sp.x, sp.y, sp.yaw, d.target_x[0], d.target_y[0], d.target_yaw[0], s.hx, s.hy);
    return;
  }
  // Single support on previewed footstep i: its rectangle. Double support at the start of
  // step i (fraction sigma in [0, 1]): the foot rectangle sliding from the previous
  // support foot to footstep i, centre (1 - sigma) F_{i-1} + sigma F_i, linear in the
  // footsteps and inside the two-feet hull (a Minkowski combination of the two soles).
  const double since = t - (st1 + (i - 1) * m.step_period);
  const double sigma = since < c.double_support ? clampd(since / c.double_support, 0.0, 1.0) : 1.0;
  s.known = false;
  s.wf[i - 1] = sigma;
  if (i == 1) {
    const FootPose& sp = d.feet[static_cast<int>(d.support)];
    s.ox = (1.0 - sigma) * sp.x;
    s.oy = (1.0 - sigma) * sp.y;
  } else {
    s.wf[i - 2] = 1.0 - sigma;
  }
  s.yaw = (1.0 - sigma) * d.foot_yaw[i - 1] + sigma * d.foot_yaw[i];
}

// Nominal step of foot `f` relative to the previous support foot, in that foot's frame,
// for a trunk-frame velocity (vx, vy): the mean displacement per step is v P, and the
// lateral distances alternate around a width that keeps both inside the reachable region.
void nominal_step(const WpgModel& m, Foot f, double vx, double vy, double& lx, double& ly) {
  const WpgConfig& c = m.config;
  const double P = m.step_period;
  lx = clampd(vx * P, c.step_x_min, c.step_x_max);
  const double lateral = std::fabs(vy) * P;
  double base = c.feet_distance;
  if (base < c.step_y_min + lateral) base = c.step_y_min + lateral;
  const double side = side_of(f);
  const double toward = side * vy >= 0.0 ? 1.0 : -1.0;  // stepping toward the motion
  ly = side * clampd(base + toward * lateral, c.step_y_min, c.step_y_max);
}

// Trunk-frame velocity reference rotated to the world by the previewed trunk yaw.
void world_velocity(double yaw, double vx, double vy, double& wx, double& wy) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  wx = c * vx - s * vy;
  wy = s * vx + c * vy;
}

std::uint32_t make_tag(std::uint32_t kind, int step, int sample, int edge) {
  return (kind << 28) | ((static_cast<std::uint32_t>(step) & 0xFFFFu) << 12) |
         ((static_cast<std::uint32_t>(sample) & 0xFFu) << 4) | (static_cast<std::uint32_t>(edge) & 0xFu);
}

void add_row(WpgData& d, int templ, double nx, double ny, double b, std::uint32_t tag) {
  if (d.row_count >= kQpConstraints) return;  // capacity is sized for the worst case
  WpgRow& r = d.rows[d.row_count++];
  r.templ = templ;
  r.nx = nx;
  r.ny = ny;
  r.b = b;
  r.tag = tag;
}

// ZMP rows  n'(z - centre) <= h - margin  for one support; z = zs + r'X per axis where
// zs = Pzs_k c (or the next-tick state part).
void add_zmp_rows(const WpgModel& m, WpgData& d, const Support& s, int templ, double zsx, double zsy,
                  std::uint32_t kind, int sample) {
  const double margin = m.config.zmp_margin;
  if (s.known) {
    for (int e = 0; e < s.polygon.count; ++e) {
      const double nx = s.polygon.nx[e], ny = s.polygon.ny[e];
      add_row(d, templ, nx, ny, s.polygon.offset[e] - margin - nx * zsx - ny * zsy, make_tag(kind, s.step, sample, e));
    }
    return;
  }
  const ConvexPolygon rect = rectangle_polygon(s.ox, s.oy, s.yaw, s.hx, s.hy);
  for (int e = 0; e < 4; ++e) {
    const double nx = rect.nx[e], ny = rect.ny[e];
    add_row(d, templ, nx, ny, rect.offset[e] - margin - nx * zsx - ny * zsy, make_tag(kind, s.step, sample, e));
  }
}

void update_hull(const WpgModel& m, WpgData& d) {
  const FootPose& l = d.feet[0];
  const FootPose& r = d.feet[1];
  d.double_support_hull = two_feet_hull(l.x, l.y, l.yaw, r.x, r.y, r.yaw, half_length(m), half_width(m));
}

// Previews which foot lands where (yaw) for S, F1, F2 (Herdt Sec. IV: orientation from the
// yaw-rate reference, outside the QP), with the inter-foot yaw limit.
void preview_feet(const WpgModel& m, WpgData& d, double omega) {
  const WpgConfig& c = m.config;
  d.foot_of[0] = d.support;
  d.foot_of[1] = other(d.support);
  d.foot_of[2] = d.support;
  d.foot_yaw[0] = d.feet[static_cast<int>(d.support)].yaw;
  const double st1 = next_step_start(m, d);
  for (int i = 1; i <= kPreviewSteps; ++i) {
    const double t_mid = st1 + (i - 1) * m.step_period + c.double_support + 0.5 * c.single_support;
    const double wanted = d.trunk_yaw + omega * t_mid;
    d.foot_yaw[i] = clampd(wanted, d.foot_yaw[i - 1] - c.max_interfoot_yaw, d.foot_yaw[i - 1] + c.max_interfoot_yaw);
  }
  if (d.target_frozen) d.foot_yaw[1] = d.target_yaw[0];
  const int ic = d.closing_step >= 0 ? d.closing_step - d.step : 1000;
  for (int i = 1; i <= kPreviewSteps; ++i) {
    if (i >= ic) d.foot_yaw[i] = d.foot_yaw[ic - 1];
  }
}

// Capture point at the end of the horizon, xi_N = p_N + v_N / w (w = sqrt(g/h)), inside a
// box around the capture point of the tail: beyond the horizon the ZMP is assumed to stay
// at the support foot of each step (switching in the middle of the double support) and
// the feet to continue with nominal steps; then xi(t_N) = w int_{t_N}^inf e^{-w(t - t_N)}
// z(t) dt = sum_m (e^{-w(a_m - t_N)} - e^{-w(b_m - t_N)}) Z_m, linear in F1, F2.
void add_terminal_rows(const WpgModel& m, WpgData& d, double vx, double vy, int ic) {
  const WpgConfig& c = m.config;
  const auto& P = m.lipm;
  constexpr int N = kHorizon;
  const double w = std::sqrt(c.gravity / c.com_height);
  const double tN = N * c.sample_period;
  // Foot positions as known part + weights of (F1, F2).
  struct FootExpr {
    double kx, ky, w1, w2;
  };
  constexpr int kTailFeet = 8;
  FootExpr foot[kTailFeet];
  double seg_start[kTailFeet], seg_end[kTailFeet];
  const bool walking = d.gait == GaitState::walking;
  const FootPose& sp = d.feet[static_cast<int>(d.support)];
  if (!walking) {
    foot[0] = {d.double_support_hull.cx, d.double_support_hull.cy, 0.0, 0.0};
    seg_start[0] = tN;
    seg_end[0] = 1e9;
  } else {
    const double st1 = next_step_start(m, d);
    for (int i = 0; i < kTailFeet; ++i) {
      // ZMP on foot i over [start of step i + ds_i / 2, start of step i+1 + ds / 2).
      const double st_i = i == 0 ? -d.tau : st1 + (i - 1) * m.step_period;
      const double ds_i = i == 0 ? d.ds_current : c.double_support;
      const double st_next = st1 + i * m.step_period;
      seg_start[i] = st_i + 0.5 * ds_i;
      seg_end[i] = st_next + 0.5 * c.double_support;
      if (i >= ic) {
        // Standing after the closing step: midpoint of the two feet, forever.
        const FootExpr& base = foot[ic - 1];
        const double yaw = d.foot_yaw[ic - 1 < kPreviewSteps ? ic - 1 : kPreviewSteps];
        const Foot closing_foot = (ic % 2 == 0) ? d.support : other(d.support);  // feet alternate
        const double half = 0.5 * c.feet_distance * side_of(closing_foot);
        foot[i] = {base.kx - std::sin(yaw) * half, base.ky + std::cos(yaw) * half, base.w1, base.w2};
        if (i == ic) seg_start[i] = st_i + 0.5 * ds_i;
        seg_end[i] = 1e9;
        for (int k = i + 1; k < kTailFeet; ++k) {
          foot[k] = foot[i];
          seg_start[k] = seg_end[k] = 1e9;
        }
        break;
      }
      if (i == 0) {
        foot[i] = {sp.x, sp.y, 0.0, 0.0};
      } else if (i == 1) {
        foot[i] = {0.0, 0.0, 1.0, 0.0};
      } else if (i == 2) {
        foot[i] = {0.0, 0.0, 0.0, 1.0};
      } else {
        const double yaw = d.foot_yaw[kPreviewSteps];
        const bool same_as_support = (i % 2) == 0;
        const Foot f = same_as_support ? d.support : other(d.support);
        double lx, ly, ox, oy;
        nominal_step(m, f, vx, vy, lx, ly);
        world_velocity(yaw, lx, ly, ox, oy);
        foot[i] = {foot[i - 1].kx + ox, foot[i - 1].ky + oy, foot[i - 1].w1, foot[i - 1].w2};
      }
    }
    seg_end[kTailFeet - 1] = 1e9;
  }
  double kx = 0.0, ky = 0.0, w1 = 0.0, w2 = 0.0;
  for (int i = 0; i < kTailFeet; ++i) {
    const double a = seg_start[i] > tN ? seg_start[i] : tN;
    const double b = seg_end[i];
    if (b <= a) continue;
    const double weight = std::exp(-w * (a - tN)) - (b >= 1e8 ? 0.0 : std::exp(-w * (b - tN)));
    kx += weight * foot[i].kx;
    ky += weight * foot[i].ky;
    w1 += weight * foot[i].w1;
    w2 += weight * foot[i].w2;
    if (b >= 1e8) break;
  }
  const int templ = kTemplateTerminal;
  constexpr int J = kJerks;
  d.templates.row(templ).head<J>() = P.Ppu.row(N) + P.Pvu.row(N) / w;
  d.templates(templ, J) = -w1;
  d.templates(templ, J + 1) = -w2;
  const Vec3 state_row = P.Pps.row(N).transpose() + P.Pvs.row(N).transpose() / w;
  const double sx = state_row.dot(d.cx), sy = state_row.dot(d.cy);
  const double box = c.terminal_box;
  add_row(d, templ, 1.0, 0.0, box + kx - sx, make_tag(7, d.step, 0, 0));
  add_row(d, templ, -1.0, 0.0, box - kx + sx, make_tag(7, d.step, 0, 1));
  add_row(d, templ, 0.0, 1.0, box + ky - sy, make_tag(7, d.step, 0, 2));
  add_row(d, templ, 0.0, -1.0, box - ky + sy, make_tag(7, d.step, 0, 3));
}

// Whether the velocity reference applies at time t from now (walking, before the
// closing step).
bool moving_at(const WpgModel& m, const WpgData& d, double t) {
  if (d.gait != GaitState::walking) return false;
  if (d.closing_step < 0) return true;
  const int ic = d.closing_step - d.step;
  const double start = next_step_start(m, d) + (ic - 1) * m.step_period;
  return t < start;
}

// Reference of the windowed velocity term at each sample: the world-frame reference
// averaged over (t_k - W, t_k], midpoint rule on the T grid; recorded references for the
// past, the previewed ones (trunk yaw psi + omega t) for the future.
void windowed_reference(const WpgModel& m, WpgData& d, double vx, double vy, double omega) {
  const WpgConfig& c = m.config;
  constexpr int N = kHorizon;
  const int Wk = m.window_samples;
  const double T = c.sample_period;
  double rx[2 * N + 1], ry[2 * N + 1];  // index j + Wk - 1, j = -Wk + 1 .. N: interval ((j-1)T, jT]
  const int ticks_per_sample = static_cast<int>(std::lround(T / c.control_period));
  for (int j = -Wk + 1; j <= 0; ++j) {
    const int ticks = -j * ticks_per_sample + ticks_per_sample / 2;  // midpoint, in the past
    int idx = d.history_head - ticks;
    while (idx < 0) idx += WpgData::kHistory;
    rx[j + Wk - 1] = d.ref_history_x[idx];
    ry[j + Wk - 1] = d.ref_history_y[idx];
  }
  // Future midpoints (j - 1/2) T, rotated by the previewed yaw (rotation recurrence).
  const double ct = std::cos(omega * T), st = std::sin(omega * T);
  double cy = std::cos(d.trunk_yaw + 0.5 * omega * T), sy = std::sin(d.trunk_yaw + 0.5 * omega * T);
  for (int j = 1; j <= N; ++j) {
    const double t = (j - 0.5) * T;
    if (moving_at(m, d, t)) {
      rx[j + Wk - 1] = cy * vx - sy * vy;
      ry[j + Wk - 1] = sy * vx + cy * vy;
    } else {
      rx[j + Wk - 1] = ry[j + Wk - 1] = 0.0;
    }
    const double ncy = cy * ct - sy * st;
    sy = sy * ct + cy * st;
    cy = ncy;
  }
  for (int k = 1; k <= N; ++k) {
    double sx = 0.0, syy = 0.0;
    for (int j = k - Wk + 1; j <= k; ++j) {
      sx += rx[j + Wk - 1];
      syy += ry[j + Wk - 1];
    }
    d.vref(k - 1, 0) = sx / Wk;
    d.vref(k - 1, 1) = syy / Wk;
  }
  // The reference applied now, recorded for the windows of the next ticks.
  if (moving_at(m, d, 0.0)) {
    d.ref_history_x[d.history_head] = std::cos(d.trunk_yaw) * vx - std::sin(d.trunk_yaw) * vy;
    d.ref_history_y[d.history_head] = std::sin(d.trunk_yaw) * vx + std::cos(d.trunk_yaw) * vy;
  } else {
    d.ref_history_x[d.history_head] = d.ref_history_y[d.history_head] = 0.0;
  }
}

// Builds the condensed QP of this tick (Herdt eqs. 9-13).
void build_qp(const WpgModel& m, WpgData& d, double vx, double vy, double omega) {
  const WpgConfig& c = m.config;
  const auto& P = m.lipm;
  constexpr int N = kHorizon;
  const bool walking = d.gait == GaitState::walking;
  preview_feet(m, d, omega);
  const int ic = (walking && d.closing_step >= 0) ? d.closing_step - d.step : 1000;

  // Per-sample support, centre, velocity reference.
  d.zweight.setZero();
  Support sup[N];
  for (int k = 0; k < N; ++k) {
    const double t = (k + 1) * c.sample_period;
    support_at(m, d, t, false, sup[k]);
    if (sup[k].known) {
      d.zcentre(k, 0) = sup[k].polygon.cx;
      d.zcentre(k, 1) = sup[k].polygon.cy;
    } else {
      d.zcentre(k, 0) = sup[k].ox;
      d.zcentre(k, 1) = sup[k].oy;
      for (int j = 0; j < kPreviewSteps; ++j) d.zweight(k, j) = sup[k].wf[j];
    }
  }
  windowed_reference(m, d, vx, vy, omega);

  // Per-axis Hessian (identical for x and y) and its Cholesky factor.
  const double beta = c.beta, eps = c.footstep_regularization;
  constexpr int J = kJerks;
  d.H.setZero();
  d.H.topLeftCorner<J, J>() = m.Qjj;
  const Eigen::Matrix<double, J, kPreviewSteps> cross = -m.bPzuT.lazyProduct(d.zweight);
  d.H.block<J, kPreviewSteps>(0, J) = cross;
  d.H.block<kPreviewSteps, J>(J, 0) = cross.transpose();
  d.H.block<kPreviewSteps, kPreviewSteps>(J, J) =
      beta * d.zweight.transpose().lazyProduct(d.zweight) + eps * Eigen::Matrix<double, kPreviewSteps, kPreviewSteps>::Identity();
  // Standing samples (after the closing step, or not walking): the windowed velocity
  // leaves an oscillation of the window's period free, so the instantaneous velocity is
  // driven to zero there as well (Herdt eq. 11 with V_ref = 0).
  int still_count = 0;
  bool still[N];
  for (int k = 0; k < N; ++k) {
    still[k] = !sup[k].moving;
    if (still[k]) {
      // Replace the windowed term of this sample by the instantaneous one.
      const double aw2 = c.alpha / (m.window * m.window);
      d.H.topLeftCorner<J, J>().noalias() += c.alpha * P.Pvu.row(k + 1).transpose() * P.Pvu.row(k + 1);
      d.H.topLeftCorner<J, J>().noalias() -= aw2 * m.Av.row(k).transpose() * m.Av.row(k);
      ++still_count;
    }
  }
  qp::cholesky(d.H, kAxisVariables, d.L, 1e16);

  // Nominal footsteps (regularization target): previous foot + nominal step.
  double nom_x[kPreviewSteps], nom_y[kPreviewSteps];
  {
    double px = d.feet[static_cast<int>(d.support)].x, py = d.feet[static_cast<int>(d.support)].y;
    for (int i = 1; i <= kPreviewSteps; ++i) {
      const double yaw = d.foot_yaw[i - 1];
      double lx, ly, wx, wy;
      nominal_step(m, d.foot_of[i], vx, vy, lx, ly);
      world_velocity(yaw, lx, ly, wx, wy);
      px += wx;
      py += wy;
      nom_x[i - 1] = px;
      nom_y[i - 1] = py;
    }
  }

  // Gradients (Herdt eq. 11 expanded).
  for (int axis = 0; axis < 2; ++axis) {
    const Vec3& cs = axis == 0 ? d.cx : d.cy;
    auto& g = axis == 0 ? d.gx : d.gy;
    const Eigen::Matrix<double, N, 1> zs_minus_centre = P.Pzs.bottomRows<N>() * cs - d.zcentre.col(axis);
    // Windowed velocity target: vref_k + past_k / W (past_k: position at kT - W when that is
    // before now).
    Eigen::Matrix<double, N, 1> target = d.vref.col(axis);
    for (int k = 1; k <= N; ++k) {
      const int back = k - m.window_samples;
      if (back < 0) {
        const int ticks = static_cast<int>(std::lround(-back * c.sample_period / c.control_period));
        int idx = d.history_head - ticks;
        while (idx < 0) idx += WpgData::kHistory;
        target(k - 1) += (axis == 0 ? d.history_x[idx] : d.history_y[idx]) / m.window;
      }
    }
    g.head<J>() = m.Gs * cs - m.aAvT * target - m.bPzuT * d.zcentre.col(axis);
    if (still_count > 0) {
      const double aw2 = c.alpha / (m.window * m.window);
      for (int k = 0; k < N; ++k) {
        if (!still[k]) continue;
        g.head<J>() += c.alpha * P.Pvs.row(k + 1).dot(cs) * P.Pvu.row(k + 1).transpose();
        g.head<J>() -= (aw2 * m.Avs.row(k).dot(cs) - c.alpha / m.window * target(k)) * m.Av.row(k).transpose();
      }
    }
    g.tail<kPreviewSteps>() = -beta * d.zweight.transpose() * zs_minus_centre;
    for (int j = 0; j < kPreviewSteps; ++j) g(J + j) -= eps * (axis == 0 ? nom_x[j] : nom_y[j]);
  }

  // Row templates: ZMP at sample k (template k; 0 is the next tick), at the end of each
  // double support, footstep i relative to footstep i-1, terminal capture point.
  d.templates.setZero();
  d.templates.row(kTemplateNextTick).head<J>() = P.Pzu.row(0);
  for (int k = 0; k < N; ++k) {
    d.templates.row(k + 1).head<J>() = P.Pzu.row(k + 1);
    if (!sup[k].known) {
      for (int j = 0; j < kPreviewSteps; ++j) d.templates(k + 1, J + j) = -sup[k].wf[j];
    }
  }
  d.templates(kTemplateFootstep, J) = 1.0;
  d.templates(kTemplateFootstep + 1, J + 1) = 1.0;
  d.templates(kTemplateFootstep + 1, J) = -1.0;

  d.row_count = 0;
  const FootPose& sp = d.feet[static_cast<int>(d.support)];
  // Equalities first: closing footstep (side by side with the previous one), frozen landing.
  if (walking) {
    for (int i = 1; i <= kPreviewSteps; ++i) {
      if (i == ic) {
        const double yaw = d.foot_yaw[i - 1];
        const double w = side_of(d.foot_of[i]) * c.feet_distance;
        const double ox = -std::sin(yaw) * w + (i == 1 ? sp.x : 0.0);
        const double oy = std::cos(yaw) * w + (i == 1 ? sp.y : 0.0);
        add_row(d, kTemplateFootstep + i - 1, 1.0, 0.0, ox, make_tag(4, d.step + i, 0, 0));
        add_row(d, kTemplateFootstep + i - 1, 0.0, 1.0, oy, make_tag(4, d.step + i, 0, 1));
      } else if (i == 1 && d.target_frozen) {
        add_row(d, kTemplateFootstep, 1.0, 0.0, d.target_x[0], make_tag(5, d.step + 1, 0, 0));
        add_row(d, kTemplateFootstep, 0.0, 1.0, d.target_y[0], make_tag(5, d.step + 1, 0, 1));
      }
    }
  }
  d.eq_count = d.row_count;

  // ZMP at the next tick inside the true support polygon.
  {
    Support s1;
    support_at(m, d, c.control_period, true, s1);
    const double zsx = P.Pzs.row(0).dot(d.cx), zsy = P.Pzs.row(0).dot(d.cy);
    add_zmp_rows(m, d, s1, kTemplateNextTick, zsx, zsy, 2, 0);
  }
  // ZMP at the end of each double support in the horizon, where the support polygon
  // shrinks from the two-feet hull to the new support foot. Between samples: the samples
  // alone would let the ZMP leave the foot there, and the next-tick rows could then become
  // infeasible when that instant comes close.
  if (walking) {
    const double st1 = next_step_start(m, d);
    const double hg = c.com_height / c.gravity;
    for (int i = 0; i <= kPreviewSteps; ++i) {
      if (i >= ic) break;
      const double t_switch = i == 0 ? d.ds_current - d.tau : st1 + (i - 1) * m.step_period + c.double_support;
      if (!(t_switch > c.control_period + kTimeEps && t_switch < N * c.sample_period)) continue;
      // Interval containing t_switch: it starts at sample r (time dt for r = 0, r T else)
      // and has jerk r + 1.
      const int r = t_switch < c.sample_period ? 0 : static_cast<int>(std::floor(t_switch / c.sample_period));
      const double delta = t_switch - (r == 0 ? c.control_period : r * c.sample_period);
      const Vec3 z_of_state(1.0, delta, 0.5 * delta * delta - hg);
      const double z_of_jerk = delta * delta * delta / 6.0 - hg * delta;
      const int templ = kTemplateSupportSwitch + i;
      d.templates.row(templ).head<J>() =
          z_of_state(0) * P.Ppu.row(r) + z_of_state(1) * P.Pvu.row(r) + z_of_state(2) * P.Pau.row(r);
      const Vec3 sx(P.Pps.row(r).dot(d.cx), P.Pvs.row(r).dot(d.cx), P.Pas.row(r).dot(d.cx));
      const Vec3 sy(P.Pps.row(r).dot(d.cy), P.Pvs.row(r).dot(d.cy), P.Pas.row(r).dot(d.cy));
      const double zsx = z_of_state.dot(sx), zsy = z_of_state.dot(sy);
      d.templates(templ, r + 1) += z_of_jerk;
      Support s;
      s.step = d.step + i;
      s.hx = half_length(m);
      s.hy = half_width(m);
      if (i == 0) {
        const FootPose& f = d.feet[static_cast<int>(d.support)];
        s.known = true;
        s.polygon = rectangle_polygon(f.x, f.y, f.yaw, s.hx, s.hy);
      } else {
        s.known = false;
        s.wf[i - 1] = 1.0;
        s.yaw = d.foot_yaw[i];
        d.templates(templ, J + i - 1) = -1.0;
      }
      add_zmp_rows(m, d, s, templ, zsx, zsy, 6, 0);
    }
  }
  // ZMP at every sample (Herdt eq. 13).
  for (int k = 0; k < N; ++k) {
    add_zmp_rows(m, d, sup[k], k + 1, P.Pzs.row(k + 1).dot(d.cx), P.Pzs.row(k + 1).dot(d.cy), 1, k + 1);
  }
  // Terminal capture point (Scianca et al. 2020, stability constraint with a tail).
  add_terminal_rows(m, d, vx, vy, ic);
  // Reachable region of each previewed footstep in the frame of the previous one (Herdt
  // eq. 14), for footsteps that are free variables.
  if (walking) {
    for (int i = 1; i <= kPreviewSteps; ++i) {
      if (i >= ic || (i == 1 && d.target_frozen)) continue;
      const double yaw = d.foot_yaw[i - 1];
      const double ca = std::cos(yaw), sa = std::sin(yaw), side = side_of(d.foot_of[i]);
      const double n[4][2] = {{ca, sa}, {-ca, -sa}, {-sa * side, ca * side}, {sa * side, -ca * side}};
      const double lim[4] = {c.step_x_max, -c.step_x_min, c.step_y_max, -c.step_y_min};
      for (int e = 0; e < 4; ++e) {
        const double known = i == 1 ? n[e][0] * sp.x + n[e][1] * sp.y : 0.0;
        add_row(d, kTemplateFootstep + i - 1, n[e][0], n[e][1], lim[e] + known, make_tag(3, d.step + i, 0, e));
      }
    }
  }
}

// Condensed least-distance form for the solver: D = A L^-T row by row from the per-axis
// templates (L block-diagonal with two equal blocks), u0 = -L^-1 g.
void fill_least_distance(WpgData& d) {
  constexpr int n = kAxisVariables;
  for (int t = 0; t < kRowTemplates; ++t) {
    Eigen::Matrix<double, n, 1> v = d.templates.row(t).transpose();
    qp::forward_substitute(d.L, n, v);
    d.templates_l.row(t) = v.transpose();
  }
  auto& ld = d.solver.least_distance();
  ld.n = kQpVariables;
  ld.m = d.row_count;
  ld.n_eq = d.eq_count;
  for (int r = 0; r < d.row_count; ++r) {
    const WpgRow& row = d.rows[r];
    ld.D.row(r).head<n>() = row.nx * d.templates_l.row(row.templ);
    ld.D.row(r).segment<n>(n) = row.ny * d.templates_l.row(row.templ);
    ld.b(r) = row.b;
  }
  Eigen::Matrix<double, n, 1> ux = -d.gx, uy = -d.gy;
  qp::forward_substitute(d.L, n, ux);
  qp::forward_substitute(d.L, n, uy);
  ld.u0.head<n>() = ux;
  ld.u0.segment<n>(n) = uy;
}

// Maps the previous active set (by tag) onto this tick's rows.
void warm_start(WpgData& d) {
  int count = 0;
  for (int a = 0; a < d.active_tag_count; ++a) {
    for (int r = d.eq_count; r < d.row_count; ++r) {
      if (d.rows[r].tag == d.active_tags[a]) {
        d.warm_rows[count++] = r;
        break;
      }
    }
  }
  d.warm_count = count;
  d.solver.set_active_set(d.warm_rows, count);
}

void remember_active_set(WpgData& d) {
  d.active_tag_count = 0;
  const int* set = d.solver.active_set();
  for (int k = 0; k < d.solver.active_count() && d.active_tag_count < kQpVariables; ++k) {
    d.active_tags[d.active_tag_count++] = d.rows[set[k]].tag;
  }
}

void begin_step(const WpgModel& m, WpgData& d) {
  const Foot swing = other(d.support);
  const FootPose& f = d.feet[static_cast<int>(swing)];
  d.swing_x = SwingAxis{f.x, 0.0, 0.0};
  d.swing_y = SwingAxis{f.y, 0.0, 0.0};
  d.swing_yaw = SwingAxis{f.yaw, 0.0, 0.0};
  d.swing_z = 0.0;
  d.target_frozen = false;
  update_hull(m, d);
}

bool validate(const WpgConfig& c) {
  const double values[] = {c.sample_period, c.control_period, c.single_support, c.double_support,
                           c.start_double_support, c.com_height, c.gravity, c.alpha, c.beta, c.gamma,
                           c.footstep_regularization, c.foot_length, c.foot_width, c.zmp_margin, c.feet_distance,
                           c.step_x_min, c.step_x_max, c.step_y_min, c.step_y_max, c.max_interfoot_yaw,
                           c.hip_yaw_limit, c.step_height, c.footstep_freeze_time, c.terminal_box, c.velocity_window, c.max_velocity, c.max_yaw_rate, c.max_reference_acceleration, c.max_yaw_acceleration,
                           c.fallback_velocity_scale, c.velocity_scale_recovery};
  for (double v : values) {
    if (!finite(v)) return false;
  }
  if (c.sample_period <= 0.0 || c.control_period <= 0.0 || c.control_period > c.sample_period) return false;
  if (c.single_support < c.sample_period || c.double_support <= 0.0 || c.double_support > c.sample_period) return false;
  if (c.start_double_support < c.double_support) return false;
  // The two-feet hull rows are sized for a start double support of at most N T / 2.
  if (c.start_double_support > 0.5 * kHorizon * c.sample_period + kTimeEps) return false;
  if (!(c.terminal_box > 0.0)) return false;
  if (c.velocity_window < 0.0 || c.velocity_window > kHorizon * c.sample_period + kTimeEps) return false;
  if (c.velocity_window == 0.0 && 2.0 * (c.single_support + c.double_support) > kHorizon * c.sample_period + kTimeEps) {
    return false;
  }
  if (c.control_period * (WpgData::kHistory - 1) < kHorizon * c.sample_period) return false;
  if (c.com_height <= 0.1 || c.com_height > 3.0 || c.gravity <= 0.0) return false;
  if (c.alpha < 0.0 || c.beta < 0.0 || c.gamma <= 0.0 || c.footstep_regularization <= 0.0) return false;
  if (c.foot_length <= 2.0 * c.zmp_margin || c.foot_width <= 2.0 * c.zmp_margin || c.zmp_margin < 0.0) return false;
  if (c.step_x_min >= c.step_x_max || c.step_y_min >= c.step_y_max || c.step_y_min < 0.0) return false;
  if (c.feet_distance < c.step_y_min || c.feet_distance > c.step_y_max) return false;
  if (c.max_interfoot_yaw <= 0.0 || c.hip_yaw_limit <= 0.0 || c.step_height < 0.0) return false;
  if (c.footstep_freeze_time < 0.0 || c.footstep_freeze_time >= c.single_support) return false;
  if (c.max_velocity < 0.0 || c.max_yaw_rate < 0.0) return false;
  if (!(c.max_reference_acceleration > 0.0) || !(c.max_yaw_acceleration > 0.0)) return false;
  if (c.fallback_velocity_scale < 0.0 || c.fallback_velocity_scale > 1.0 || c.velocity_scale_recovery < 0.0) return false;
  if (c.qp_max_iterations < 1 || c.qp_max_iterations > 10000) return false;
  return true;
}

}  // namespace

Status check_config(const WpgConfig& config) { return validate(config) ? Status::ok : Status::invalid_argument; }

Status init_model(const WpgConfig& config, WpgModel& model) {
  model.valid = false;
  if (!validate(config)) return Status::invalid_argument;
  model.config = config;
  const WpgConfig& c = config;
  const double dt = c.control_period;
  double durations[kJerks];
  durations[0] = dt;
  durations[1] = c.sample_period - dt;
  for (int k = 2; k < kJerks; ++k) durations[k] = c.sample_period;
  model.lipm.build(durations, c.com_height, c.gravity);
  const auto& P = model.lipm;
  // Windowed velocity: sample k (time kT) minus the position at kT - W; rows of the samples
  // (index k in the lipm matrices), 0 = now (state only), negative = past (history).
  const double window = c.velocity_window > 0.0 ? c.velocity_window : 2.0 * (c.single_support + c.double_support);
  model.window_samples = static_cast<int>(std::lround(window / c.sample_period));
  model.window = model.window_samples * c.sample_period;
  const int Wk = model.window_samples;
  model.Av.setZero();
  model.Avs.setZero();
  for (int k = 1; k <= kHorizon; ++k) {
    model.Av.row(k - 1) = P.Ppu.row(k);
    model.Avs.row(k - 1) = P.Pps.row(k);
    const int back = k - Wk;
    if (back >= 1) {
      model.Av.row(k - 1) -= P.Ppu.row(back);
      model.Avs.row(k - 1) -= P.Pps.row(back);
    } else if (back == 0) {
      model.Avs(k - 1, 0) -= 1.0;
    }
  }
  const auto Sz = P.Pzu.bottomRows<kHorizon>();
  Eigen::Matrix<double, kJerks, kJerks> jerk_weight = Eigen::Matrix<double, kJerks, kJerks>::Zero();
  for (int k = 0; k < kJerks; ++k) jerk_weight(k, k) = durations[k] / c.sample_period;  // int jerk^2 dt / T
  const double W = model.window;
  model.Qjj = c.alpha / (W * W) * model.Av.transpose().lazyProduct(model.Av) + c.beta * Sz.transpose().lazyProduct(Sz) +
              c.gamma * jerk_weight;
  model.aAvT = c.alpha / W * model.Av.transpose();
  model.bPzuT = c.beta * Sz.transpose();
  model.Gs = c.alpha / (W * W) * model.Av.transpose().lazyProduct(model.Avs) +
             c.beta * Sz.transpose().lazyProduct(P.Pzs.bottomRows<kHorizon>());
  model.A_tick = lipm_a(dt);
  model.B_tick = lipm_b(dt);
  model.step_period = c.single_support + c.double_support;
  model.valid = true;
  return Status::ok;
}

Status init(const WpgModel& model, WpgData& data, const FootPose& left, const FootPose& right) {
  data.initialized = false;
  if (!model.valid) return Status::not_ready;
  if (!finite(left.x) || !finite(left.y) || !finite(left.yaw) || !finite(right.x) || !finite(right.y) ||
      !finite(right.yaw)) {
    return Status::invalid_argument;
  }
  data.feet[0] = left;
  data.feet[1] = right;
  data.feet[0].z = data.feet[1].z = 0.0;
  data.cx = Vec3(0.5 * (left.x + right.x), 0.0, 0.0);
  data.cy = Vec3(0.5 * (left.y + right.y), 0.0, 0.0);
  data.time = 0.0;
  data.gait = GaitState::standing;
  data.step = 0;
  data.tau = 0.0;
  data.ds_current = model.config.double_support;
  data.support = Foot::left;
  data.closing_step = -1;
  data.stop_request = -1;
  data.start_request = false;
  data.trunk_yaw = 0.5 * (left.yaw + right.yaw);
  data.velocity_scale = 1.0;
  data.ref_vx = data.ref_vy = data.ref_omega = 0.0;
  for (int i = 0; i < kPreviewSteps; ++i) {
    data.target_x[i] = data.cx(0);
    data.target_y[i] = data.cy(0);
    data.target_yaw[i] = data.trunk_yaw;
  }
  data.target_frozen = false;
  update_hull(model, data);
  for (int i = 0; i < WpgData::kHistory; ++i) {
    data.history_x[i] = data.cx(0);
    data.history_y[i] = data.cy(0);
    data.ref_history_x[i] = data.ref_history_y[i] = 0.0;
  }
  data.history_head = 0;
  data.solver.settings().max_iterations = model.config.qp_max_iterations;
  data.solver.clear_active_set();
  data.active_tag_count = 0;
  data.solution.setZero();
  data.plan.setZero();
  data.plan_valid = false;
  data.plan_age = 1e9;
  data.last_qp_status = qp::QpStatus::not_solved;
  data.initialized = true;
  return Status::ok;
}

Status init(const WpgModel& model, WpgData& data) {
  FootPose l, r;
  l.y = 0.5 * model.config.feet_distance;
  r.y = -0.5 * model.config.feet_distance;
  return init(model, data, l, r);
}

void request_start(WpgData& data) { data.start_request = true; }

void request_stop(WpgData& data, int more_steps) { data.stop_request = more_steps < 0 ? 0 : more_steps; }

WpgStatus tick(const WpgModel& m, WpgData& d, const WpgInput& input, WpgOutput& out) {
  if (!m.valid || !d.initialized) return WpgStatus::not_initialized;
  const WpgConfig& c = m.config;
  const double dt = c.control_period;
  WpgStatus status = WpgStatus::ok;

  // References: finite, clamped, scaled by the fallback factor.
  double vx = input.vx, vy = input.vy, omega = input.omega;
  if (!finite(vx) || !finite(vy) || !finite(omega)) {
    vx = vy = omega = 0.0;
    status = WpgStatus::invalid_input;
  }
  const double speed = std::sqrt(vx * vx + vy * vy);
  if (speed > c.max_velocity) {
    vx *= c.max_velocity / speed;
    vy *= c.max_velocity / speed;
  }
  omega = clampd(omega, -c.max_yaw_rate, c.max_yaw_rate);
  {
    const double dv = c.max_reference_acceleration * dt, dw = c.max_yaw_acceleration * dt;
    d.ref_vx += clampd(vx - d.ref_vx, -dv, dv);
    d.ref_vy += clampd(vy - d.ref_vy, -dv, dv);
    d.ref_omega += clampd(omega - d.ref_omega, -dw, dw);
    vx = d.ref_vx;
    vy = d.ref_vy;
    omega = d.ref_omega;
  }
  vx *= d.velocity_scale;
  vy *= d.velocity_scale;
  omega *= d.velocity_scale;

  // Gait requests.
  if (d.gait == GaitState::standing && d.start_request) {
    d.gait = GaitState::walking;
    // The first swing foot is the one on the side of the lateral / turning motion.
    const bool left_first = vy > 0.0 || (vy == 0.0 && omega > 0.0);
    d.support = left_first ? Foot::right : Foot::left;
    d.tau = 0.0;
    d.ds_current = c.start_double_support;  // start in double support (issue pitfall)
    d.closing_step = -1;
    begin_step(m, d);
  }
  d.start_request = false;
  if (d.stop_request >= 0) {
    // A landing point already frozen stays: the closing step is then the one after.
    if (d.gait == GaitState::walking) d.closing_step = d.step + 1 + d.stop_request + (d.target_frozen ? 1 : 0);
    d.stop_request = -1;
  }

  // QP.
  build_qp(m, d, vx, vy, omega);
  fill_least_distance(d);
  warm_start(d);
  // Warm start from the previous active set; in the rare case it cycles (degenerate,
  // ill-conditioned rows: 1 tick in 240,000 of random walking), the same QP is solved
  // again from an empty active set. Both attempts are bounded.
  d.solver.settings().max_iterations = c.qp_max_iterations / 2 > 0 ? c.qp_max_iterations / 2 : 1;
  qp::QpStatus qs = d.solver.solve_least_distance(true);
  int qp_iterations = d.solver.iterations();
  if (qs == qp::QpStatus::iteration_limit || qs == qp::QpStatus::ill_conditioned) {
    d.solver.settings().max_iterations = c.qp_max_iterations;
    qs = d.solver.solve_least_distance(false);
    qp_iterations += d.solver.iterations();
  }
  d.last_qp_status = qs;
  double jx = 0.0, jy = 0.0;
  constexpr int n = kAxisVariables;
  if (qs == qp::QpStatus::ok) {
    Eigen::Matrix<double, n, 1> x = d.solver.u().head<n>(), y = d.solver.u().segment<n>(n);
    qp::back_substitute_transposed(d.L, n, x);
    qp::back_substitute_transposed(d.L, n, y);
    d.solution.head<n>() = x;
    d.solution.segment<n>(n) = y;
  }
  if (qs == qp::QpStatus::ok && d.solution.allFinite()) {
    remember_active_set(d);
    d.plan = d.solution;
    d.plan_age = 0.0;
    d.plan_valid = true;
    jx = d.solution(0);
    jy = d.solution(n);
    d.velocity_scale = clampd(d.velocity_scale + c.velocity_scale_recovery, 0.0, 1.0);
    if (d.gait == GaitState::walking) {
      for (int i = 0; i < kPreviewSteps; ++i) {
        if (i == 0 && d.target_frozen) continue;
        d.target_x[i] = d.solution(kJerks + i);
        d.target_y[i] = d.solution(n + kJerks + i);
        d.target_yaw[i] = d.foot_yaw[i + 1];
      }
    }
  } else {
    // Safe fallback: keep the last feasible plan (its jerk at the plan's age), reduce the
    // velocity reference; never NaN.
    d.active_tag_count = 0;
    d.velocity_scale *= c.fallback_velocity_scale;
    // Jerk interval of the plan at its age: [0, dt) -> 0, [dt, T) -> 1, [kT, (k+1)T) -> k + 1.
    const int k = d.plan_age < c.control_period - kTimeEps
                      ? 0
                      : (d.plan_age < c.sample_period - kTimeEps
                             ? 1
                             : 1 + static_cast<int>(std::floor(d.plan_age / c.sample_period + 1e-9)));
    if (d.plan_valid && k < kJerks) {
      jx = d.plan(k);
      jy = d.plan(n + k);
      status = WpgStatus::qp_fallback;
    } else {
      // Plan exhausted: bring the CoM acceleration to zero over one sample period.
      jx = -d.cx(2) / c.sample_period;
      jy = -d.cy(2) / c.sample_period;
      status = WpgStatus::fallback_exhausted;
    }
  }
  d.plan_age += dt;

  // CoM: exact integration over one tick.
  d.cx = m.A_tick * d.cx + m.B_tick * jx;
  d.cy = m.A_tick * d.cy + m.B_tick * jy;
  d.time += dt;
  d.history_head = (d.history_head + 1) % WpgData::kHistory;
  d.history_x[d.history_head] = d.cx(0);
  d.history_y[d.history_head] = d.cy(0);

  // Trunk yaw: integrated yaw rate, within the hip-yaw range of both feet.
  if (d.gait == GaitState::walking) d.trunk_yaw += omega * dt;

  // Swing foot and schedule.
  if (d.gait == GaitState::walking) {
    const double tau0 = d.tau, tau1 = d.tau + dt;
    const double lift = d.ds_current, land = d.ds_current + c.single_support;
    const Foot swing = other(d.support);
    if (tau1 > lift + kTimeEps) {
      const double from = tau0 > lift ? tau0 : lift;
      const double remaining = land - from;
      const double step_dt = (tau1 < land ? tau1 : land) - from;
      d.swing_x.advance(d.target_x[0], remaining, step_dt);
      d.swing_y.advance(d.target_y[0], remaining, step_dt);
      d.swing_yaw.advance(d.target_yaw[0], remaining, step_dt);
      d.swing_z = swing_height((tau1 - lift) / c.single_support, c.step_height);
      if (land - tau1 <= c.footstep_freeze_time + kTimeEps) d.target_frozen = true;
    }
    d.tau = tau1;
    if (tau1 >= land - kTimeEps) {
      // Touch-down: the swing foot is at its landing point, at rest.
      FootPose& f = d.feet[static_cast<int>(swing)];
      f.x = d.target_x[0];
      f.y = d.target_y[0];
      f.z = 0.0;
      f.yaw = d.target_yaw[0];
      ++d.step;
      d.support = swing;
      d.tau = tau1 - land;
      if (d.tau < 0.0) d.tau = 0.0;
      d.ds_current = c.double_support;
      for (int i = 0; i + 1 < kPreviewSteps; ++i) {
        d.target_x[i] = d.target_x[i + 1];
        d.target_y[i] = d.target_y[i + 1];
        d.target_yaw[i] = d.target_yaw[i + 1];
      }
      begin_step(m, d);
      if (d.closing_step >= 0 && d.step >= d.closing_step) {
        d.gait = GaitState::standing;
        d.closing_step = -1;
        d.plan_valid = false;  // the plan's footsteps refer to the walking schedule
      }
    }
  }
  {
    const double lo = (d.feet[0].yaw > d.feet[1].yaw ? d.feet[0].yaw : d.feet[1].yaw) - c.hip_yaw_limit;
    const double hi = (d.feet[0].yaw < d.feet[1].yaw ? d.feet[0].yaw : d.feet[1].yaw) + c.hip_yaw_limit;
    if (lo <= hi) d.trunk_yaw = clampd(d.trunk_yaw, lo, hi);
  }

  // Output.
  out.time = d.time;
  out.com_pos[0] = d.cx(0);
  out.com_pos[1] = d.cy(0);
  out.com_pos[2] = c.com_height;
  out.com_vel[0] = d.cx(1);
  out.com_vel[1] = d.cy(1);
  out.com_vel[2] = 0.0;
  out.com_acc[0] = d.cx(2);
  out.com_acc[1] = d.cy(2);
  out.com_acc[2] = 0.0;
  out.zmp[0] = lipm_zmp(d.cx, c.com_height, c.gravity);
  out.zmp[1] = lipm_zmp(d.cy, c.com_height, c.gravity);
  const bool single = d.gait == GaitState::walking && d.tau >= d.ds_current - kTimeEps;
  const Foot swing = other(d.support);
  FootPose feet[2] = {d.feet[0], d.feet[1]};
  if (single) {
    FootPose& f = feet[static_cast<int>(swing)];
    f.x = d.swing_x.p;
    f.y = d.swing_y.p;
    f.z = d.swing_z;
    f.yaw = d.swing_yaw.p;
  }
  out.left = feet[0];
  out.right = feet[1];
  out.phase = !single ? SupportPhase::double_support
                      : (d.support == Foot::left ? SupportPhase::left_support : SupportPhase::right_support);
  out.gait = d.gait;
  out.step_index = d.step;
  out.trunk_yaw = d.trunk_yaw;
  for (int i = 0; i < kPreviewSteps; ++i) {
    out.planned[i].x = d.target_x[i];
    out.planned[i].y = d.target_y[i];
    out.planned[i].z = 0.0;
    out.planned[i].yaw = d.target_yaw[i];
  }
  out.qp_status = qs;
  out.qp_iterations = qp_iterations;
  out.velocity_scale = d.velocity_scale;
  return status;
}

void assemble_qp(const WpgData& d, qp::DenseQpProblem<kQpVariables, kQpConstraints>& out) {
  constexpr int n = kAxisVariables;
  out.n = kQpVariables;
  out.m = d.row_count;
  out.n_eq = d.eq_count;
  out.H.setZero();
  out.H.topLeftCorner<n, n>() = d.H;
  out.H.block<n, n>(n, n) = d.H;
  out.g.head<n>() = d.gx;
  out.g.segment<n>(n) = d.gy;
  for (int r = 0; r < d.row_count; ++r) {
    const WpgRow& row = d.rows[r];
    out.A.row(r).head<n>() = row.nx * d.templates.row(row.templ);
    out.A.row(r).segment<n>(n) = row.ny * d.templates.row(row.templ);
    out.b(r) = row.b;
  }
}

ConvexPolygon current_support_polygon(const WpgModel& m, const WpgData& d) {
  const bool single = d.gait == GaitState::walking && d.tau >= d.ds_current - kTimeEps;
  if (!single) return d.double_support_hull;
  const FootPose& s = d.feet[static_cast<int>(d.support)];
  return rectangle_polygon(s.x, s.y, s.yaw, half_length(m), half_width(m));
}

}  // namespace walkreach::wpg
