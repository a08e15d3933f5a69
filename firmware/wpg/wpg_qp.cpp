// The condensed QP of a walking-pattern-generator tick (docs/wpg.md "1. Formulation",
// "1.1 Incremental build"). Equation numbers refer to Herdt et al. 2010 (Advanced Robotics 24).
#include <cmath>
#include <cstring>

#include "firmware/wpg/wpg_internal.hpp"

// Matrix-matrix products use lazyProduct (coefficient-based): Eigen's blocked GEMM kernel
// keeps a heap fallback for its workspace, a link error on the heap-less bare-metal target.
namespace walkreach::wpg::internal {
namespace {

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
  const FootPose& sp = d.feet[index(d.support)];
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

// Support, known ZMP centre and footstep weights (WpgData::zcentre, zweight) of the
// samples T..NT.
void sample_supports(const WpgModel& m, WpgData& d, Support* sup) {
  const WpgConfig& c = m.config;
  d.zweight.setZero();
  for (int k = 0; k < kHorizon; ++k) {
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
}

// Standing samples (after the closing step, or not walking): the windowed velocity leaves
// an oscillation of the window's period free, so the instantaneous velocity is driven to
// zero there as well (Herdt eq. 11 with V_ref = 0). Bit k of the result: sample k + 1.
static_assert(kHorizon <= 32, "the standing samples are a 32-bit mask");
std::uint32_t standing_samples(const Support* sup) {
  std::uint32_t mask = 0;
  for (int k = 0; k < kHorizon; ++k) {
    if (!sup[k].moving) mask |= 1u << k;
  }
  return mask;
}
bool standing(std::uint32_t mask, int k) { return (mask >> k) & 1u; }

// Per-axis Hessian (identical for x and y) from the footstep weights of the samples and
// the standing samples; everything else in it is the model's.
void build_hessian(const WpgModel& m, WpgData& d, std::uint32_t still) {
  const WpgConfig& c = m.config;
  const auto& P = m.lipm;
  const double beta = c.beta, eps = c.footstep_regularization;
  constexpr int J = kJerks;
  d.H.setZero();
  d.H.topLeftCorner<J, J>() = m.Qjj;
  const Eigen::Matrix<double, J, kPreviewSteps> cross = -m.bPzuT.lazyProduct(d.zweight);
  d.H.block<J, kPreviewSteps>(0, J) = cross;
  d.H.block<kPreviewSteps, J>(J, 0) = cross.transpose();
  d.H.block<kPreviewSteps, kPreviewSteps>(J, J) =
      beta * d.zweight.transpose().lazyProduct(d.zweight) + eps * Eigen::Matrix<double, kPreviewSteps, kPreviewSteps>::Identity();
  for (int k = 0; k < kHorizon; ++k) {
    if (standing(still, k)) {
      // Replace the windowed term of this sample by the instantaneous one.
      const double aw2 = c.alpha / (m.window * m.window);
      d.H.topLeftCorner<J, J>().noalias() += c.alpha * P.Pvu.row(k + 1).transpose() * P.Pvu.row(k + 1);
      d.H.topLeftCorner<J, J>().noalias() -= aw2 * m.Av.row(k).transpose() * m.Av.row(k);
    }
  }
}

// ---- Hessian cache (WpgData::hessian_cache) ----------------------------------------------

// Slot of this tick's schedule phase: the tick of the step cycle; standing has the last one.
int phase_slot(const WpgModel& m, const WpgData& d) {
  if (d.gait != GaitState::walking) return HessianCache::kPhases - 1;
  return static_cast<int>(std::lround(d.tau / m.config.control_period)) % HessianCache::kPhases;
}

const HessianJerkBlock* find_jerk_block(const HessianCache& cache, std::uint32_t still) {
  for (const HessianJerkBlock& b : cache.jerk_blocks) {
    if (b.used && b.still == still) return &b;
  }
  return nullptr;
}

// The cached Hessian and factor of this phase into d.H, d.L; false if not cached.
bool restore_hessian(const HessianPhase& p, const HessianJerkBlock* block, WpgData& d, std::uint32_t still) {
  if (!p.used || p.still != still || block == nullptr ||
      std::memcmp(p.zweight.data(), d.zweight.data(), sizeof(p.zweight)) != 0) {
    return false;
  }
  constexpr int J = kJerks, F = kPreviewSteps;
  d.H.topLeftCorner<J, J>() = block->h;
  d.H.rightCols<F>() = p.h_footsteps;
  d.H.block<F, J>(J, 0) = p.h_footsteps.topRows<J>().transpose();  // as build_hessian()
  d.L.topLeftCorner<J, J>() = block->l;
  d.L.topRightCorner<J, F>().setZero();  // qp::cholesky() zeroes the strict upper triangle
  d.L.bottomRows<F>() = p.l_footsteps;
  return true;
}

void store_hessian(HessianCache& cache, int slot, const WpgData& d, std::uint32_t still) {
  constexpr int J = kJerks, F = kPreviewSteps;
  HessianPhase& p = cache.phases[slot];
  p.used = true;
  p.still = still;
  p.zweight = d.zweight;
  p.h_footsteps = d.H.rightCols<F>();
  p.l_footsteps = d.L.bottomRows<F>();
  if (find_jerk_block(cache, still) != nullptr) return;
  HessianJerkBlock& b = cache.jerk_blocks[cache.next_jerk_block];
  cache.next_jerk_block = (cache.next_jerk_block + 1) % HessianCache::kJerkBlocks;
  b.used = true;
  b.still = still;
  b.h = d.H.topLeftCorner<J, J>();
  b.l = d.L.topLeftCorner<J, J>();
}

// Hessian and its Cholesky factor into d.H, d.L: from the cache when this schedule phase
// was seen before (bit-identical: the key is every input of build_hessian() but the
// model, compared bit for bit), else built and factored as without the cache, and cached
// if the factorization succeeded.
qp::QpStatus hessian_and_factor(const WpgModel& m, WpgData& d, std::uint32_t still) {
  HessianCache& cache = d.hessian_cache;
  const int slot = phase_slot(m, d);
  if (cache.enabled) {
    if (restore_hessian(cache.phases[slot], find_jerk_block(cache, still), d, still)) {
      ++cache.hits;
      return qp::QpStatus::ok;
    }
    ++cache.misses;
  }
  build_hessian(m, d, still);
  const qp::QpStatus factor = qp::cholesky(d.H, kAxisVariables, d.L, 1e16);
  if (cache.enabled && factor == qp::QpStatus::ok) store_hessian(cache, slot, d, still);
  return factor;
}

// Nominal footsteps (regularization target): previous foot + nominal step.
void nominal_footsteps(const WpgModel& m, const WpgData& d, double vx, double vy, double* nom_x, double* nom_y) {
  double px = d.feet[index(d.support)].x, py = d.feet[index(d.support)].y;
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
void build_gradients(const WpgModel& m, WpgData& d, std::uint32_t still, const double* nom_x, const double* nom_y) {
  const WpgConfig& c = m.config;
  const auto& P = m.lipm;
  constexpr int N = kHorizon;
  constexpr int J = kJerks;
  const double beta = c.beta, eps = c.footstep_regularization;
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
    if (still != 0) {
      const double aw2 = c.alpha / (m.window * m.window);
      for (int k = 0; k < N; ++k) {
        if (!standing(still, k)) continue;
        g.head<J>() += c.alpha * P.Pvs.row(k + 1).dot(cs) * P.Pvu.row(k + 1).transpose();
        g.head<J>() -= (aw2 * m.Avs.row(k).dot(cs) - c.alpha / m.window * target(k)) * m.Av.row(k).transpose();
      }
    }
    g.tail<kPreviewSteps>() = -beta * d.zweight.transpose() * zs_minus_centre;
    for (int j = 0; j < kPreviewSteps; ++j) g(J + j) -= eps * (axis == 0 ? nom_x[j] : nom_y[j]);
  }
}

// Row templates: ZMP at sample k (template k; 0 is the next tick), footstep i relative to
// footstep i-1. The support-switch and terminal templates are set with their rows.
void sample_templates(const WpgModel& m, WpgData& d, const Support* sup) {
  const auto& P = m.lipm;
  constexpr int J = kJerks;
  d.templates.setZero();
  d.templates.row(kTemplateNextTick).head<J>() = P.Pzu.row(0);
  for (int k = 0; k < kHorizon; ++k) {
    d.templates.row(k + 1).head<J>() = P.Pzu.row(k + 1);
    if (!sup[k].known) {
      for (int j = 0; j < kPreviewSteps; ++j) d.templates(k + 1, J + j) = -sup[k].wf[j];
    }
  }
  d.templates(kTemplateFootstep, J) = 1.0;
  d.templates(kTemplateFootstep + 1, J + 1) = 1.0;
  d.templates(kTemplateFootstep + 1, J) = -1.0;
}

// Equalities: closing footstep (side by side with the previous one), frozen landing, fixed
// footsteps of the FootstepPlan (docs/wpg.md "Fixed footsteps"; a fixed footstep needs the
// one before it known, so that its reachable region is known too).
void add_footstep_equalities(const WpgModel& m, WpgData& d, int ic) {
  d.fixed_mask = 0;
  d.fixed_clamp = 0.0;
  if (d.gait != GaitState::walking) return;
  const WpgConfig& c = m.config;
  const FootPose& sp = d.feet[index(d.support)];
  double known_x = sp.x, known_y = sp.y;  // the footstep before F_i, if known
  bool known = true;
  for (int i = 1; i <= kPreviewSteps; ++i) {
    double fx = 0.0, fy = 0.0;
    if (i == ic) {
      const double yaw = d.foot_yaw[i - 1];
      const double w = side_of(d.foot_of[i]) * c.feet_distance;
      const double ox = -std::sin(yaw) * w + (i == 1 ? sp.x : 0.0);
      const double oy = std::cos(yaw) * w + (i == 1 ? sp.y : 0.0);
      add_row(d, kTemplateFootstep + i - 1, 1.0, 0.0, ox, make_tag(4, d.step + i, 0, 0));
      add_row(d, kTemplateFootstep + i - 1, 0.0, 1.0, oy, make_tag(4, d.step + i, 0, 1));
      known = false;
    } else if (i == 1 && d.target_frozen) {
      add_row(d, kTemplateFootstep, 1.0, 0.0, d.target_x[0], make_tag(5, d.step + 1, 0, 0));
      add_row(d, kTemplateFootstep, 0.0, 1.0, d.target_y[0], make_tag(5, d.step + 1, 0, 1));
      known_x = d.target_x[0], known_y = d.target_y[0];
    } else if (known && fixed_footstep(d, d.step + i, d.foot_of[i], fx, fy)) {
      const double moved = clamp_to_reachable(m, known_x, known_y, d.foot_yaw[i - 1], d.foot_of[i], fx, fy);
      if (moved > d.fixed_clamp) d.fixed_clamp = moved;
      // template F_i - F_{i-1} for i = 2: the known F_1 moves to the right-hand side
      const double bx = i == 1 ? fx : fx - known_x, by = i == 1 ? fy : fy - known_y;
      add_row(d, kTemplateFootstep + i - 1, 1.0, 0.0, bx, make_tag(6, d.step + i, 0, 0));
      add_row(d, kTemplateFootstep + i - 1, 0.0, 1.0, by, make_tag(6, d.step + i, 0, 1));
      d.fixed_mask |= static_cast<std::uint8_t>(1u << (i - 1));
      known_x = fx, known_y = fy;
    } else {
      known = false;
    }
  }
}

// ZMP at the next tick inside the true support polygon.
void add_next_tick_rows(const WpgModel& m, WpgData& d) {
  const auto& P = m.lipm;
  Support s1;
  support_at(m, d, m.config.control_period, true, s1);
  const double zsx = P.Pzs.row(0).dot(d.cx), zsy = P.Pzs.row(0).dot(d.cy);
  add_zmp_rows(m, d, s1, kTemplateNextTick, zsx, zsy, 2, 0);
}

// ZMP at the end of each double support in the horizon, where the support polygon shrinks
// from the two-feet hull to the new support foot. Between samples: the samples alone
// would let the ZMP leave the foot there, and the next-tick rows could then become
// infeasible when that instant comes close.
void add_support_switch_rows(const WpgModel& m, WpgData& d, int ic) {
  if (d.gait != GaitState::walking) return;
  const WpgConfig& c = m.config;
  const auto& P = m.lipm;
  constexpr int N = kHorizon;
  constexpr int J = kJerks;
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
      const FootPose& f = d.feet[index(d.support)];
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
void add_sample_rows(const WpgModel& m, WpgData& d, const Support* sup) {
  const auto& P = m.lipm;
  for (int k = 0; k < kHorizon; ++k) {
    add_zmp_rows(m, d, sup[k], k + 1, P.Pzs.row(k + 1).dot(d.cx), P.Pzs.row(k + 1).dot(d.cy), 1, k + 1);
  }
}

// Reachable region of each previewed footstep in the frame of the previous one (Herdt
// eq. 14), for footsteps that are free variables.
void add_reachable_rows(const WpgModel& m, WpgData& d, int ic) {
  if (d.gait != GaitState::walking) return;
  const WpgConfig& c = m.config;
  const FootPose& sp = d.feet[index(d.support)];
  for (int i = 1; i <= kPreviewSteps; ++i) {
    if (i >= ic || (i == 1 && d.target_frozen) || (d.fixed_mask & (1u << (i - 1)))) continue;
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

}  // namespace

qp::QpStatus build_qp(const WpgModel& m, WpgData& d, double vx, double vy, double omega) {
  preview_feet(m, d, omega);
  const int ic = d.gait == GaitState::walking ? closing_offset(d) : 1000;
  Support sup[kHorizon];
  sample_supports(m, d, sup);
  windowed_reference(m, d, vx, vy, omega);
  const std::uint32_t still = standing_samples(sup);
  const qp::QpStatus factor = hessian_and_factor(m, d, still);
  double nom_x[kPreviewSteps], nom_y[kPreviewSteps];
  nominal_footsteps(m, d, vx, vy, nom_x, nom_y);
  build_gradients(m, d, still, nom_x, nom_y);
  sample_templates(m, d, sup);
  d.row_count = 0;
  add_footstep_equalities(m, d, ic);
  d.eq_count = d.row_count;
  add_next_tick_rows(m, d);
  add_support_switch_rows(m, d, ic);
  add_sample_rows(m, d, sup);
  add_terminal_rows(m, d, vx, vy, ic);  // terminal capture point (Scianca et al. 2020)
  add_reachable_rows(m, d, ic);
  return factor;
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

}  // namespace walkreach::wpg::internal

namespace walkreach::wpg {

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

}  // namespace walkreach::wpg
