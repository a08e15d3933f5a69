// Walking pattern generator (firmware/wpg/wpg.hpp): walking scenarios checked with
// independent code: the ZMP recomputed from the output CoM positions and velocities of
// consecutive ticks (the cart-table model's constant jerk over a tick eliminated) and
// tested against the support polygon built here from the output foot poses (foot
// rectangle in single support, convex hull of both soles in double support); steady-state
// mean velocity in the trunk frame; landing points inside the reachable region; swing
// feet at rest at lift-off and touch-down; start and stop; and every QP solved on the way
// checked against its KKT conditions (tests/qp/kkt_check.hpp).
#include "firmware/wpg/wpg.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "firmware/wpg/wpg_table.hpp"
#include "tests/qp/kkt_check.hpp"

namespace walkreach::wpg {
namespace {

constexpr double kDt = 0.005;

// ---- independent geometry (test side) --------------------------------------------------
struct P2 {
  double x, y;
};

void sole_corners(const FootPose& f, const WpgConfig& c, std::vector<P2>& out) {
  const double hx = 0.5 * c.foot_length, hy = 0.5 * c.foot_width;
  const double cs = std::cos(f.yaw), sn = std::sin(f.yaw);
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) out.push_back({f.x + cs * sx * hx - sn * sy * hy, f.y + sn * sx * hx + cs * sy * hy});
  }
}

// Signed distance of p inside the convex hull of pts (positive inside): minimum over the
// hull edges (gift wrapping over all point pairs: an edge is a hull edge when every point
// lies on one side).
double hull_margin(const std::vector<P2>& pts, P2 p) {
  double best = std::numeric_limits<double>::infinity();
  bool any = false;
  for (size_t i = 0; i < pts.size(); ++i) {
    for (size_t j = 0; j < pts.size(); ++j) {
      if (i == j) continue;
      const double ex = pts[j].x - pts[i].x, ey = pts[j].y - pts[i].y;
      const double len = std::hypot(ex, ey);
      if (len < 1e-9) continue;
      // left normal side must contain all points for a counter-clockwise hull edge i->j
      bool edge = true;
      for (const P2& q : pts) {
        if ((ex * (q.y - pts[i].y) - ey * (q.x - pts[i].x)) / len < -1e-9) {
          edge = false;
          break;
        }
      }
      if (!edge) continue;
      any = true;
      const double d = (ex * (p.y - pts[i].y) - ey * (p.x - pts[i].x)) / len;
      best = std::min(best, d);
    }
  }
  return any ? best : -1.0;
}

struct Sample {
  WpgOutput out;
  WpgStatus status;
};

struct ScenarioRun {
  std::vector<Sample> samples;
  double min_zmp_margin = 1e9;   // [m] to the true support polygon (no security margin)
  double max_zmp_formula_error = 0.0;
  int failures = 0;
  int landings = 0;
  double worst_reach_violation = 0.0;
  double max_touchdown_speed = 0.0, max_liftoff_speed = 0.0;
  double max_interfoot_yaw = 0.0;
  qp::testing::KktResiduals worst_kkt;
  int kkt_checked = 0;
};

using Reference = WpgInput (*)(double t);

struct Scenario {
  Reference reference;
  double duration;
  double stop_at = -1.0;  // request_stop time
  int stop_steps = 1;
  bool check_kkt = false;
  const FootstepPlan* footsteps = nullptr;  // fixed footsteps (set before the start)
  Foot first_swing = Foot::right;           // with footsteps
};

void add_kkt(ScenarioRun& run, const WpgData& d) {
  static qp::DenseQpProblem<kQpVariables, kQpConstraints> p;
  assemble_qp(d, p);
  qp::testing::PlainQp q;
  q.n = p.n;
  q.m = p.m;
  q.n_eq = p.n_eq;
  q.H.resize(q.n * q.n);
  q.g.resize(q.n);
  q.A.resize(q.m * q.n);
  q.b.resize(q.m);
  for (int i = 0; i < q.n; ++i) {
    q.g[i] = p.g(i);
    for (int j = 0; j < q.n; ++j) q.H[i * q.n + j] = p.H(i, j);
  }
  for (int i = 0; i < q.m; ++i) {
    q.b[i] = p.b(i);
    for (int j = 0; j < q.n; ++j) q.A[i * q.n + j] = p.A(i, j);
  }
  std::vector<double> x(q.n), lambda(q.m);
  for (int i = 0; i < q.n; ++i) x[i] = d.solution(i);
  for (int i = 0; i < q.m; ++i) lambda[i] = d.solver.lambda()(i);
  const auto r = qp::testing::kkt_residuals(q, x, lambda);
  run.worst_kkt.stationarity = std::max(run.worst_kkt.stationarity, r.stationarity);
  run.worst_kkt.primal = std::max(run.worst_kkt.primal, r.primal);
  run.worst_kkt.dual = std::max(run.worst_kkt.dual, r.dual);
  run.worst_kkt.complementarity = std::max(run.worst_kkt.complementarity, r.complementarity);
  ++run.kkt_checked;
}

ScenarioRun simulate(const WpgModel& model, const Scenario& sc) {
  static WpgData data;
  ScenarioRun run;
  EXPECT_EQ(init(model, data), Status::ok);
  if (sc.footsteps != nullptr) {
    EXPECT_EQ(set_footstep_plan(data, *sc.footsteps), Status::ok);
    request_start(data, sc.first_swing);
  } else {
    request_start(data);
  }
  const WpgConfig& c = model.config;
  const double hg = c.com_height / c.gravity;
  WpgOutput prev{};
  prev.left = data.feet[index(Foot::left)];
  prev.right = data.feet[index(Foot::right)];
  SupportPhase prev_phase = SupportPhase::double_support;
  int prev_step = 0;
  const int ticks = static_cast<int>(std::lround(sc.duration / kDt));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kDt;
    if (sc.stop_at >= 0.0 && std::fabs(t - sc.stop_at) < 0.5 * kDt) request_stop(data, sc.stop_steps);
    Sample s;
    s.status = tick(model, data, sc.reference(t), s.out);
    if (s.status != WpgStatus::ok) ++run.failures;
    if (sc.check_kkt && s.out.qp_status == qp::QpStatus::ok) add_kkt(run, data);
    const WpgOutput& o = s.out;
    if (o.phase == SupportPhase::double_support) {
      EXPECT_NEAR(o.left.z, 0.0, 1e-12);
      EXPECT_NEAR(o.right.z, 0.0, 1e-12);
    }
    // Cart-table ZMP of the previous tick, recomputed from the CoM positions and velocities
    // of two consecutive ticks, not from the WPG's com_acc or zmp fields. Over one tick the
    // cart-table model holds the jerk j constant, so with dp = p(k) - p(k-1), dv likewise:
    //   dp = v h + a h^2 / 2 + j h^3 / 6,   dv = a h + j h^2 / 2
    // and eliminating j:  a(k-1) = (6 (dp - v h) - 2 dv h) / h^2  (exact for the model).
    if (k >= 1) {
      const WpgOutput& m = run.samples[k - 1].out;   // the tick whose ZMP is checked
      double zmp_fd[2];
      for (int axis = 0; axis < 2; ++axis) {
        const double dp = o.com_pos[axis] - m.com_pos[axis], dv = o.com_vel[axis] - m.com_vel[axis];
        const double acc = (6.0 * (dp - m.com_vel[axis] * kDt) - 2.0 * dv * kDt) / (kDt * kDt);
        zmp_fd[axis] = m.com_pos[axis] - hg * acc;
      }
      const P2 zmp{zmp_fd[0], zmp_fd[1]};
      run.max_zmp_formula_error =
          std::max(run.max_zmp_formula_error, std::hypot(zmp.x - m.zmp[0], zmp.y - m.zmp[1]));
      std::vector<P2> support;
      if (m.phase == SupportPhase::left_support) sole_corners(m.left, c, support);
      if (m.phase == SupportPhase::right_support) sole_corners(m.right, c, support);
      if (m.phase == SupportPhase::double_support) {
        sole_corners(m.left, c, support);
        sole_corners(m.right, c, support);
      }
      run.min_zmp_margin = std::min(run.min_zmp_margin, hull_margin(support, zmp));
    }
    // Swing feet: speed at lift-off (first single-support tick) and at touch-down.
    const FootPose& sw = o.phase == SupportPhase::left_support ? o.right : o.left;
    const FootPose& sw_prev = o.phase == SupportPhase::left_support ? prev.right : prev.left;
    if (o.phase != SupportPhase::double_support && prev_phase == SupportPhase::double_support) {
      const double v = std::sqrt(std::pow(sw.x - sw_prev.x, 2) + std::pow(sw.y - sw_prev.y, 2) +
                                 std::pow(sw.z - sw_prev.z, 2)) / kDt;
      run.max_liftoff_speed = std::max(run.max_liftoff_speed, v);
    }
    if (o.step_index != prev_step) {
      // Touch-down: the foot that landed moved little during the last tick.
      const bool left_landed = o.phase == SupportPhase::double_support
                                   ? (prev_phase == SupportPhase::right_support)
                                   : (o.phase == SupportPhase::left_support);
      const FootPose& now = left_landed ? o.left : o.right;
      const FootPose& before = left_landed ? prev.left : prev.right;
      const FootPose& support_foot = left_landed ? o.right : o.left;
      const double v = std::sqrt(std::pow(now.x - before.x, 2) + std::pow(now.y - before.y, 2) +
                                 std::pow(now.z - before.z, 2)) / kDt;
      run.max_touchdown_speed = std::max(run.max_touchdown_speed, v);
      // Reachable region in the support foot's frame (y toward the landed foot's side).
      const double cs = std::cos(support_foot.yaw), sn = std::sin(support_foot.yaw);
      const double dx = now.x - support_foot.x, dy = now.y - support_foot.y;
      const double lx = cs * dx + sn * dy, ly = (-sn * dx + cs * dy) * (left_landed ? 1.0 : -1.0);
      const bool closing = o.gait == GaitState::standing;
      double viol = 0.0;
      viol = std::max(viol, c.step_x_min - lx);
      viol = std::max(viol, lx - c.step_x_max);
      viol = std::max(viol, c.step_y_min - ly);
      viol = std::max(viol, ly - c.step_y_max);
      if (!closing) run.worst_reach_violation = std::max(run.worst_reach_violation, viol);
      run.max_interfoot_yaw = std::max(run.max_interfoot_yaw, std::fabs(now.yaw - support_foot.yaw));
      ++run.landings;
    }
    prev = o;
    prev_phase = o.phase;
    prev_step = o.step_index;
    run.samples.push_back(s);
  }
  return run;
}

// Mean CoM velocity in the trunk frame over [t0, t1] (a whole number of gait cycles).
void mean_velocity(const ScenarioRun& run, double t0, double t1, double& vx, double& vy, double& omega) {
  vx = vy = omega = 0.0;
  int n = 0;
  double yaw0 = 0.0, yaw1 = 0.0;
  for (const Sample& s : run.samples) {
    if (s.out.time < t0 - 1e-9 || s.out.time > t1 + 1e-9) continue;
    const double cs = std::cos(s.out.trunk_yaw), sn = std::sin(s.out.trunk_yaw);
    vx += cs * s.out.com_vel[0] + sn * s.out.com_vel[1];
    vy += -sn * s.out.com_vel[0] + cs * s.out.com_vel[1];
    if (n == 0) yaw0 = s.out.trunk_yaw;
    yaw1 = s.out.trunk_yaw;
    ++n;
  }
  vx /= n;
  vy /= n;
  omega = (yaw1 - yaw0) / (t1 - t0);
}

const WpgModel& default_model() {
  static WpgModel model;
  static bool done = false;
  if (!done) {
    EXPECT_EQ(init_model(WpgConfig{}, model), Status::ok);
    done = true;
  }
  return model;
}

void expect_safe(const ScenarioRun& run, const char* what) {
  EXPECT_EQ(run.failures, 0) << what;
  // The recomputed ZMP is exact for the cart-table model up to rounding: positions of
  // about 1 m over h^2 = 2.5e-5 s^2 leave about 1e-10 m.
  EXPECT_GE(run.min_zmp_margin, -1e-9) << what;
  EXPECT_LE(run.max_zmp_formula_error, 1e-9) << what;
  EXPECT_LE(run.worst_reach_violation, 1e-6) << what;
  // Mean speed over the last / first tick of a swing that ends / starts at rest (the
  // swing polynomial's end velocity is zero; peak swing speeds are about 1-2 m/s).
  EXPECT_LE(run.max_touchdown_speed, 0.1) << what;
  EXPECT_LE(run.max_liftoff_speed, 0.02) << what;
  EXPECT_LE(run.max_interfoot_yaw, default_model().config.max_interfoot_yaw + 1e-9) << what;
  std::printf("%-28s landings %3d  min ZMP margin %.2f mm  ZMP vs recomputed %.2g mm  touch-down %.4f m/s  "
              "lift-off %.4f m/s\n", what, run.landings, 1e3 * run.min_zmp_margin, 1e3 * run.max_zmp_formula_error,
              run.max_touchdown_speed, run.max_liftoff_speed);
}

double g_vx = 0.0, g_vy = 0.0, g_omega = 0.0;
WpgInput constant_reference(double) { return {g_vx, g_vy, g_omega}; }

TEST(Wpg, status_names_are_stable) {
  EXPECT_STREQ(name(WpgStatus::ok), "ok");
  EXPECT_STREQ(name(WpgStatus::qp_fallback), "qp_fallback");
  EXPECT_STREQ(name(WpgStatus::fallback_exhausted), "fallback_exhausted");
  EXPECT_STREQ(name(WpgStatus::invalid_input), "invalid_input");
  EXPECT_STREQ(name(SupportPhase::left_support), "left_support");
}

TEST(Wpg, straight_walking_tracks_velocity_within_5_percent_with_zmp_inside_support) {
  for (double v : {0.1, 0.2, 0.3, 0.4, 0.5}) {
    g_vx = v;
    g_vy = 0.0;
    g_omega = 0.0;
    const ScenarioRun run = simulate(default_model(), {constant_reference, 8.0});
    char what[64];
    std::snprintf(what, sizeof what, "straight %.1f m/s", v);
    expect_safe(run, what);
    double vx, vy, w;
    mean_velocity(run, 4.8, 8.0, vx, vy, w);  // two gait cycles in steady state
    std::printf("%-28s mean velocity %.4f m/s (error %.2f %%), lateral %.4f m/s\n", what, vx, 100.0 * (vx - v) / v, vy);
    EXPECT_LE(std::fabs(vx - v), 0.05 * v) << what;
    EXPECT_LE(std::fabs(vy), 0.05 * v) << what;
  }
}

TEST(Wpg, sideways_walking_tracks_lateral_velocity) {
  for (double v : {0.1, -0.1, 0.05}) {
    g_vx = 0.0;
    g_vy = v;
    g_omega = 0.0;
    const ScenarioRun run = simulate(default_model(), {constant_reference, 8.0});
    char what[64];
    std::snprintf(what, sizeof what, "sideways %.2f m/s", v);
    expect_safe(run, what);
    double vx, vy, w;
    mean_velocity(run, 4.8, 8.0, vx, vy, w);
    std::printf("%-28s mean lateral velocity %.4f m/s (error %.2f %%)\n", what, vy, 100.0 * (vy - v) / std::fabs(v));
    EXPECT_LE(std::fabs(vy - v), 0.05 * std::fabs(v)) << what;
    EXPECT_LE(std::fabs(vx), 0.05 * std::fabs(v)) << what;
  }
}

TEST(Wpg, turning_tracks_velocity_and_yaw_rate) {
  const double cases[][3] = {{0.2, 0.0, 0.3}, {0.3, 0.0, -0.4}, {0.0, 0.0, 0.3}};
  for (const auto& cse : cases) {
    g_vx = cse[0];
    g_vy = cse[1];
    g_omega = cse[2];
    const ScenarioRun run = simulate(default_model(), {constant_reference, 8.0});
    char what[64];
    std::snprintf(what, sizeof what, "turning %.1f m/s %.1f rad/s", cse[0], cse[2]);
    expect_safe(run, what);
    double vx, vy, w;
    mean_velocity(run, 4.8, 8.0, vx, vy, w);
    std::printf("%-28s mean velocity %.4f m/s, lateral %.4f m/s, yaw rate %.4f rad/s\n", what, vx, vy, w);
    if (cse[0] > 0.0) EXPECT_LE(std::fabs(vx - cse[0]), 0.05 * cse[0]) << what;
    EXPECT_LE(std::fabs(w - cse[2]), 0.05 * std::fabs(cse[2])) << what;
  }
}

WpgInput abrupt_reference(double t) {
  if (t < 2.0) return {0.1, 0.0, 0.0};
  if (t < 4.0) return {0.5, 0.0, 0.0};
  if (t < 6.0) return {-0.1, 0.0, 0.0};
  if (t < 8.0) return {0.0, 0.1, 0.3};
  return {0.3, -0.05, -0.3};
}

TEST(Wpg, abrupt_velocity_changes_keep_zmp_inside_and_qps_kkt_optimal) {
  const ScenarioRun run = simulate(default_model(), {abrupt_reference, 10.0, -1.0, 1, true});
  expect_safe(run, "abrupt changes");
  EXPECT_GE(run.kkt_checked, 1000);
  std::printf("walking QPs: %d checked, worst KKT: stationarity %.2e primal %.2e dual %.2e complementarity %.2e\n",
              run.kkt_checked, run.worst_kkt.stationarity, run.worst_kkt.primal, run.worst_kkt.dual,
              run.worst_kkt.complementarity);
  EXPECT_LE(run.worst_kkt.worst(), 1e-8);
}

// Random references (forward 0..0.5 m/s, lateral +-0.08 m/s, yaw rate +-0.4 rad/s),
// changed every second, then a stop.
std::mt19937 g_rng(4);
double g_random[3] = {0.2, 0.0, 0.0};
WpgInput random_reference(double t) {
  static double last_change = -1.0;
  if (t < 1e-9) last_change = -1.0;
  if (t - last_change >= 1.0 - 1e-9) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    g_random[0] = 0.25 + 0.25 * u(g_rng);
    g_random[1] = 0.08 * u(g_rng);
    g_random[2] = 0.4 * u(g_rng);
    last_change = t;
  }
  return {g_random[0], g_random[1], g_random[2]};
}

TEST(Wpg, random_reference_changes_keep_every_qp_feasible) {
#ifdef NDEBUG
  const int runs = 4;
  const double duration = 40.0;
#else
  const int runs = 1;  // debug-asan: keep the test short
  const double duration = 15.0;
#endif
  for (int r = 0; r < runs; ++r) {
    const ScenarioRun run = simulate(default_model(), {random_reference, duration, duration - 4.0, 1});
    char what[64];
    std::snprintf(what, sizeof what, "random references, run %d", r);
    expect_safe(run, what);
    EXPECT_EQ(run.samples.back().out.gait, GaitState::standing) << what;
  }
}

WpgInput walk_then_stop(double) { return {0.3, 0.0, 0.1}; }

TEST(Wpg, stop_after_k_steps_ends_with_feet_side_by_side_at_rest) {
  for (int k : {0, 2}) {
    const ScenarioRun run = simulate(default_model(), {walk_then_stop, 9.0, 3.0, k});
    char what[64];
    std::snprintf(what, sizeof what, "stop after %d steps", k);
    expect_safe(run, what);
    const WpgOutput& last = run.samples.back().out;
    EXPECT_EQ(last.gait, GaitState::standing) << what;
    const WpgConfig& c = default_model().config;
    EXPECT_NEAR(last.left.yaw, last.right.yaw, 1e-12) << what;
    const double cs = std::cos(last.right.yaw), sn = std::sin(last.right.yaw);
    const double dx = last.left.x - last.right.x, dy = last.left.y - last.right.y;
    EXPECT_NEAR(cs * dx + sn * dy, 0.0, 1e-9) << what;            // side by side
    EXPECT_NEAR(-sn * dx + cs * dy, c.feet_distance, 1e-9) << what;  // at the rest distance
    EXPECT_LT(std::hypot(last.com_vel[0], last.com_vel[1]), 2e-3) << what;
    EXPECT_LT(std::hypot(last.com_acc[0], last.com_acc[1]), 2e-3) << what;
    // At rest: the CoM stands above a point of the two-feet support polygon.
    std::vector<P2> feet;
    sole_corners(last.left, c, feet);
    sole_corners(last.right, c, feet);
    EXPECT_GT(hull_margin(feet, {last.com_pos[0], last.com_pos[1]}), 0.0) << what;
    // Landings after the request: k normal ones (the current swing first), then the
    // closing one; one more if the current landing point was already frozen.
    int step_at_request = 0;
    for (const Sample& s : run.samples) {
      if (s.out.time <= 3.0) step_at_request = s.out.step_index;
    }
    EXPECT_GE(last.step_index - step_at_request, k + 1) << what;
    EXPECT_LE(last.step_index - step_at_request, k + 2) << what;
    std::printf("%-28s steps after request %d, final CoM speed %.2e m/s\n", what,
                last.step_index - step_at_request, std::hypot(last.com_vel[0], last.com_vel[1]));
  }
}

TEST(Wpg, standing_without_start_request_stays_at_rest) {
  static WpgData data;
  ASSERT_EQ(init(default_model(), data), Status::ok);
  WpgOutput o;
  for (int k = 0; k < 200; ++k) ASSERT_EQ(tick(default_model(), data, {0.3, 0.0, 0.0}, o), WpgStatus::ok);
  EXPECT_EQ(o.gait, GaitState::standing);
  EXPECT_NEAR(o.com_pos[0], 0.0, 1e-9);
  EXPECT_NEAR(o.com_pos[1], 0.0, 1e-9);
  EXPECT_EQ(o.phase, SupportPhase::double_support);
}

TEST(Wpg, swing_foot_rises_to_the_configured_height) {
  g_vx = 0.3;
  g_vy = 0.0;
  g_omega = 0.0;
  const ScenarioRun run = simulate(default_model(), {constant_reference, 4.0});
  double top = 0.0;
  for (const Sample& s : run.samples) top = std::max(top, std::max(s.out.left.z, s.out.right.z));
  EXPECT_NEAR(top, default_model().config.step_height, 1e-3);
}

TEST(Wpg, infeasible_state_falls_back_to_the_last_plan_without_nan) {
  static WpgData data;
  const WpgModel& model = default_model();
  ASSERT_EQ(init(model, data), Status::ok);
  request_start(data);
  WpgOutput o;
  for (int k = 0; k < 300; ++k) ASSERT_EQ(tick(model, data, {0.3, 0.0, 0.0}, o), WpgStatus::ok);
  data.cy(1) += 3.0;  // a 3 m/s lateral push: no footstep can capture it
  const WpgStatus st = tick(model, data, {0.3, 0.0, 0.0}, o);
  EXPECT_EQ(st, WpgStatus::qp_fallback);
  EXPECT_NE(o.qp_status, qp::QpStatus::ok);
  EXPECT_LT(o.velocity_scale, 1.0);
  bool exhausted = false;
  for (int k = 0; k < 400; ++k) {
    const WpgStatus s = tick(model, data, {0.3, 0.0, 0.0}, o);
    exhausted = exhausted || s == WpgStatus::fallback_exhausted;
    for (double v : {o.com_pos[0], o.com_pos[1], o.com_vel[0], o.com_vel[1], o.com_acc[0], o.com_acc[1], o.zmp[0],
                     o.zmp[1], o.left.x, o.left.y, o.right.x, o.right.y}) {
      ASSERT_TRUE(std::isfinite(v));
    }
  }
  EXPECT_TRUE(exhausted);
}

// ---- fixed footsteps (docs/wpg.md "Fixed footsteps") ----------------------------------

// The landing points of a run: the feet after each touch-down, in order.
std::vector<FootPose> landings(const ScenarioRun& run) {
  std::vector<FootPose> out;
  int step = 0;
  for (size_t k = 0; k < run.samples.size(); ++k) {
    const WpgOutput& o = run.samples[k].out;
    if (o.step_index == step) continue;
    step = o.step_index;
    // the foot that landed is the one whose pose changed over the swing: the new support
    // foot at the next single support; at a landing in double support both are on the
    // ground, so take the one that moved since the previous landing
    const FootPose& l = o.left;
    const FootPose& r = o.right;
    const bool left = out.empty() ? (step % 2 == 0) : std::hypot(l.x - out.back().x, l.y - out.back().y) > 1e-9 &&
                                                          std::hypot(r.x - out.back().x, r.y - out.back().y) < 1e-9;
    out.push_back(left ? l : r);
  }
  return out;
}

FootstepPlan irregular_plan() {
  // support of steps 1..8: the right foot first, irregular lengths, a lateral drift; the
  // last one is the closing step, given 3 cm ahead and 2 cm wide of where the closing rule
  // puts it (beside the one before it at feet_distance)
  const double xs[] = {0.20, 0.42, 0.62, 0.85, 1.05, 1.25, 1.40, 1.43};
  const double ys[] = {-0.095, 0.095, -0.090, 0.100, -0.085, 0.105, -0.085, 0.125};
  FootstepPlan p;
  p.count = 8;
  for (int i = 0; i < p.count; ++i) p.steps[i] = {i + 1, i % 2 == 0 ? Foot::right : Foot::left, xs[i], ys[i]};
  p.close_on_last = true;
  return p;
}

WpgInput quarter_metre_per_second(double) { return {0.25, 0.0, 0.0}; }

TEST(WpgFixedFootsteps, the_feet_land_on_the_given_footsteps_and_the_walk_closes_on_the_last) {
  static const FootstepPlan plan = irregular_plan();
  Scenario sc{quarter_metre_per_second, 9.0};
  sc.footsteps = &plan;
  sc.check_kkt = true;
  const ScenarioRun run = simulate(default_model(), sc);
  EXPECT_EQ(run.failures, 0);
  const std::vector<FootPose> land = landings(run);
  ASSERT_EQ(static_cast<int>(land.size()), plan.count);
  for (int i = 0; i + 1 < plan.count; ++i) {
    EXPECT_NEAR(land[i].x, plan.steps[i].x, 1e-9) << "landing " << i;
    EXPECT_NEAR(land[i].y, plan.steps[i].y, 1e-9) << "landing " << i;
  }
  // the closing step: beside the footstep before it, whatever the plan gave (straight feet)
  const int last = plan.count - 1;
  EXPECT_NEAR(land[last].x, plan.steps[last - 1].x, 1e-9);
  EXPECT_NEAR(land[last].y, plan.steps[last - 1].y + default_model().config.feet_distance, 1e-9);
  const WpgOutput& end = run.samples.back().out;
  EXPECT_EQ(end.gait, GaitState::standing);
  EXPECT_EQ(end.step_index, plan.steps[plan.count - 1].step);
  EXPECT_GT(run.min_zmp_margin, 0.0);  // the ZMP inside the true support polygon at every tick
  EXPECT_LT(run.worst_kkt.stationarity, 1e-6);
  EXPECT_LT(run.worst_kkt.primal, 1e-6);
  double clamp = 0.0;
  int fixed_ticks = 0;
  for (const Sample& s : run.samples) {
    clamp = std::max(clamp, s.out.fixed_clamp);
    fixed_ticks += s.out.fixed_footsteps > 0;
  }
  EXPECT_EQ(clamp, 0.0);
  EXPECT_GT(fixed_ticks, 1000);
}

TEST(WpgFixedFootsteps, a_footstep_beyond_the_reachable_region_lands_on_its_boundary) {
  // a narrow reachable region (lateral 0.16-0.22 m) and a third landing (right foot)
  // 0.25 m right of the left foot before it: 0.03 m beyond the region
  WpgConfig c;
  c.step_y_max = 0.22;
  static WpgModel model;
  ASSERT_EQ(init_model(c, model), Status::ok);
  static FootstepPlan plan = irregular_plan();
  plan.steps[2].y = plan.steps[1].y - 0.25;
  Scenario sc{quarter_metre_per_second, 9.0};
  sc.footsteps = &plan;
  const ScenarioRun run = simulate(model, sc);
  const std::vector<FootPose> land = landings(run);
  ASSERT_GE(land.size(), 3u);
  EXPECT_NEAR(land[1].y - land[2].y, c.step_y_max, 1e-9);  // straight feet: the region's lateral bound
  EXPECT_NEAR(land[2].x, plan.steps[2].x, 1e-9);
  double clamp = 0.0;
  for (const Sample& s : run.samples) clamp = std::max(clamp, s.out.fixed_clamp);
  EXPECT_NEAR(clamp, 0.03, 1e-9);
  EXPECT_EQ(run.failures, 0);
  EXPECT_GT(run.min_zmp_margin, 0.0);
}

TEST(WpgFixedFootsteps, clearing_the_plan_withdraws_its_closing_step) {
  static WpgData data;
  const WpgModel& model = default_model();
  ASSERT_EQ(init(model, data), Status::ok);
  const FootstepPlan plan = irregular_plan();
  ASSERT_EQ(set_footstep_plan(data, plan), Status::ok);
  request_start(data, Foot::right);
  WpgOutput o;
  for (int k = 0; k < 300; ++k) ASSERT_EQ(tick(model, data, {0.25, 0.0, 0.0}, o), WpgStatus::ok);
  EXPECT_EQ(data.closing_step, plan.steps[plan.count - 1].step);  // the plan's last footstep closes the walk
  clear_footstep_plan(data);
  EXPECT_EQ(data.closing_step, -1);  // walking on, footsteps placed by the QP again
  for (int k = 0; k < 2000; ++k) ASSERT_EQ(tick(model, data, {0.25, 0.0, 0.0}, o), WpgStatus::ok);
  EXPECT_EQ(o.gait, GaitState::walking);
  EXPECT_GT(o.step_index, plan.steps[plan.count - 1].step);
  EXPECT_EQ(o.fixed_footsteps, 0);
}

TEST(WpgFixedFootsteps, invalid_plans_are_refused_and_the_plan_kept) {
  static WpgData data;
  ASSERT_EQ(init(default_model(), data), Status::ok);
  const FootstepPlan good = irregular_plan();
  ASSERT_EQ(set_footstep_plan(data, good), Status::ok);
  FootstepPlan bad = good;
  bad.steps[3].x = std::nan("");
  EXPECT_EQ(set_footstep_plan(data, bad), Status::invalid_argument);
  bad = good;
  bad.steps[3].foot = bad.steps[2].foot;  // feet must alternate
  EXPECT_EQ(set_footstep_plan(data, bad), Status::invalid_argument);
  bad = good;
  bad.steps[4].step = bad.steps[3].step;  // steps must follow each other
  EXPECT_EQ(set_footstep_plan(data, bad), Status::invalid_argument);
  bad = good;
  bad.count = kMaxFixedFootsteps + 1;
  EXPECT_EQ(set_footstep_plan(data, bad), Status::invalid_argument);
  EXPECT_EQ(data.fixed.count, good.count);
  EXPECT_EQ(data.fixed.steps[3].x, good.steps[3].x);
}

TEST(Wpg, nan_reference_is_rejected_and_treated_as_zero) {
  static WpgData data;
  ASSERT_EQ(init(default_model(), data), Status::ok);
  WpgOutput o;
  EXPECT_EQ(tick(default_model(), data, {std::nan(""), 0.0, 0.0}, o), WpgStatus::invalid_input);
  EXPECT_TRUE(std::isfinite(o.com_pos[0]));
}

TEST(Wpg, invalid_configurations_are_refused) {
  WpgModel model;
  WpgConfig c;
  c.com_height = -1.0;
  EXPECT_EQ(init_model(c, model), Status::invalid_argument);
  c = WpgConfig{};
  c.double_support = 0.3;  // longer than a sample period
  EXPECT_EQ(init_model(c, model), Status::invalid_argument);
  c = WpgConfig{};
  c.step_y_min = 0.3;  // rest stance outside the reachable region
  EXPECT_EQ(init_model(c, model), Status::invalid_argument);
  c = WpgConfig{};
  c.gamma = std::nan("");
  EXPECT_EQ(init_model(c, model), Status::invalid_argument);
  static WpgData data;
  EXPECT_EQ(init(model, data), Status::not_ready);
  WpgOutput o;
  EXPECT_EQ(tick(model, data, {}, o), WpgStatus::not_initialized);
}

TEST(Wpg, com_height_is_configurable) {
  WpgConfig c;
  c.com_height = 0.75;
  static WpgModel model;
  ASSERT_EQ(init_model(c, model), Status::ok);
  g_vx = 0.3;
  g_vy = 0.0;
  g_omega = 0.0;
  static WpgData data;
  ASSERT_EQ(init(model, data), Status::ok);
  request_start(data);
  WpgOutput o;
  const double hg = 0.75 / c.gravity;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(tick(model, data, {0.3, 0.0, 0.0}, o), WpgStatus::ok);
    EXPECT_NEAR(o.zmp[0], o.com_pos[0] - hg * o.com_acc[0], 1e-12);
  }
  EXPECT_DOUBLE_EQ(o.com_pos[2], 0.75);
}

}  // namespace
}  // namespace walkreach::wpg

// ---- table of kind wpg ---------------------------------------------------------------------

namespace walkreach::wpg {
namespace {

TEST(WpgTable, configuration_round_trips_and_bad_values_are_refused) {
  WpgConfig c;
  c.com_height = 0.78;
  c.step_height = 0.07;
  c.qp_max_iterations = 150;
  std::vector<std::uint8_t> buffer(4096);
  std::size_t size = 0;
  ASSERT_EQ(write_wpg_table(c, 0xabc, buffer.data(), buffer.size(), size), tables::TableStatus::ok);
  tables::TableView view;
  ASSERT_EQ(view.parse(buffer.data(), size, {tables::TableKind::wpg, kWpgTableVersion, true, 0xabc}),
            tables::TableStatus::ok);
  WpgConfig loaded;
  ASSERT_EQ(load_wpg_config(view, loaded), tables::TableStatus::ok);
  double a[kWpgParameterCount], b[kWpgParameterCount];
  config_to_parameters(c, a);
  config_to_parameters(loaded, b);
  for (int i = 0; i < kWpgParameterCount; ++i) EXPECT_EQ(a[i], b[i]) << kWpgParameterNames[i];
  // A parameter set that does not make a valid model is refused; the config is unchanged.
  WpgConfig bad;
  bad.com_height = -1.0;
  ASSERT_EQ(write_wpg_table(bad, 0, buffer.data(), buffer.size(), size), tables::TableStatus::ok);
  ASSERT_EQ(view.parse(buffer.data(), size), tables::TableStatus::ok);
  WpgConfig kept;
  kept.com_height = 0.9;
  EXPECT_EQ(load_wpg_config(view, kept), tables::TableStatus::value_out_of_range);
  EXPECT_EQ(kept.com_height, 0.9);
}

}  // namespace
}  // namespace walkreach::wpg
