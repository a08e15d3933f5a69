#include "host/demos/generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <array>
#include <memory>
#include <random>
#include <sstream>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>

#include "firmware/common/drawer_task.hpp"

namespace walkreach::demos {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Scene constants (world frame, x toward the drawer; heights relative to the waist, which
// stays near the half-sitting 0.6487 m while standing).
// The task geometry is the one the simulator's scene and the controller use
// (firmware/common/drawer_task.hpp); the subject's pelvis is on the drawer's centre line.
constexpr double kWaist = 0.6487;          // [m] BODY origin above the ground, half-sitting
constexpr double kDrawerPull = task::kDrawerPull;              // [m] how far the left hand pulls the drawer out
constexpr double kHandleProtrusion = task::kHandleProtrusion;  // [m] handle in front of the drawer front
constexpr double kHandleY = task::kHandleLateral, kHandleZ = task::kHandleHeight - kWaist;  // [m] BODY frame
constexpr double kObjectY = task::kObjectLateral, kObjectZ = task::kObjectHeight - kWaist;  // [m]
constexpr double kComfortReach = 0.48;     // [m] preferred pelvis-to-object distance at d = 0.195 m
constexpr double kComfortDepthGain = 0.25; // reach grows with object depth (Sec. 3.3.2)

double minjerk(double u) {
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

// Upper-body arm chain BODY -> hand with joint limits, position IK by damped least squares
// with a posture prior (keeps the solution human-like and inside the limits).
struct ArmChain {
  KDL::Chain chain;
  std::vector<int> model_index;  // index in hrp2_joint_names of each chain joint
  std::vector<double> lower, upper;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;

  Eigen::Vector3d position(const std::vector<double>& q) const {
    KDL::JntArray a(chain.getNrOfJoints());
    for (unsigned i = 0; i < a.rows(); ++i) a(i) = q[model_index[i]];
    KDL::Frame f;
    fk->JntToCart(a, f);
    return {f.p.x(), f.p.y(), f.p.z()};
  }
  // Solves for the arm joints (chain joints not named CHEST_*), leaving the chest as given.
  double solve(std::vector<double>& q, const Eigen::Vector3d& target, const std::vector<double>& prior) const {
    const unsigned n = chain.getNrOfJoints();
    double err = 0;
    for (int it = 0; it < 400; ++it) {
      const Eigen::Vector3d e = target - position(q);
      err = e.norm();
      if (err < 1e-5) break;
      KDL::JntArray a(n);
      for (unsigned i = 0; i < n; ++i) a(i) = q[model_index[i]];
      KDL::Jacobian J(n);
      jac->JntToJac(a, J);
      Eigen::MatrixXd Jp(3, n);
      for (unsigned i = 0; i < n; ++i) {
        const bool chest = model_index[i] == 12 || model_index[i] == 13;
        for (int r = 0; r < 3; ++r) Jp(r, i) = chest ? 0.0 : J(r, i);
      }
      // Damped pseudo-inverse for the hand position, posture prior in the null space.
      Eigen::VectorXd pr(n);
      for (unsigned i = 0; i < n; ++i) pr(i) = prior[model_index[i]] - q[model_index[i]];
      const Eigen::Matrix3d JJt = Jp * Jp.transpose() + 1e-4 * Eigen::Matrix3d::Identity();
      const Eigen::MatrixXd Jpinv = Jp.transpose() * JJt.inverse();
      const Eigen::MatrixXd Nproj = Eigen::MatrixXd::Identity(n, n) - Jpinv * Jp;
      const Eigen::VectorXd dq = Jpinv * e + Nproj * (0.1 * pr);
      for (unsigned i = 0; i < n; ++i) {
        const int m = model_index[i];
        if (m == 12 || m == 13) continue;
        const double step = std::clamp(dq(i), -0.2, 0.2);
        q[m] = std::clamp(q[m] + step, lower[i] + 1e-3, upper[i] - 1e-3);
      }
    }
    return err;
  }
};

struct Robot {
  ArmChain left, right;
  std::vector<double> lower, upper;  // per hrp2 joint
};

void make_chain(const KDL::Tree& tree, const urdf::ModelInterfaceSharedPtr& model, const std::string& tip,
                ArmChain& arm) {
  if (!tree.getChain("BODY", tip, arm.chain)) throw DemoError("URDF: no chain BODY -> " + tip);
  const auto& names = hrp2_joint_names();
  for (unsigned s = 0; s < arm.chain.getNrOfSegments(); ++s) {
    const KDL::Joint& j = arm.chain.getSegment(s).getJoint();
    if (j.getType() == KDL::Joint::None) continue;
    auto it = std::find(names.begin(), names.end(), j.getName());
    if (it == names.end()) throw DemoError("URDF joint " + j.getName() + " is not an HRP-2 joint name");
    arm.model_index.push_back(static_cast<int>(it - names.begin()));
    auto uj = model->getJoint(j.getName());
    arm.lower.push_back(uj && uj->limits ? uj->limits->lower : -kPi);
    arm.upper.push_back(uj && uj->limits ? uj->limits->upper : kPi);
  }
  arm.fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(arm.chain);
  arm.jac = std::make_unique<KDL::ChainJntToJacSolver>(arm.chain);
}

Robot load_robot(const std::string& path) {
  std::string file = path;
  if (!file.empty() && file[0] != '/') {
    FILE* f = std::fopen(file.c_str(), "r");
    if (!f) file = std::string(WALKREACH_SOURCE_DIR) + "/" + path;
    else std::fclose(f);
  }
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(file);
  if (!model) throw DemoError(file + ": cannot parse URDF");
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(file, tree)) throw DemoError(file + ": kdl_parser failed");
  Robot r;
  make_chain(tree, model, "LARM_HAND", r.left);
  make_chain(tree, model, "RARM_HAND", r.right);
  for (const auto& n : hrp2_joint_names()) {
    auto j = model->getJoint(n);
    if (!j || !j->limits) throw DemoError(file + ": joint " + n + " missing or without limits");
    r.lower.push_back(j->limits->lower);
    r.upper.push_back(j->limits->upper);
  }
  return r;
}

// Smooth noise: a few random sinusoids per joint (0.3-2 Hz), plus white noise.
struct Noise {
  std::vector<std::array<double, 9>> p;  // amp, freq, phase x3
  double white = 0;
  void init(std::mt19937_64& rng, int joints, double amp, double white_amp) {
    std::uniform_real_distribution<double> U(0, 1);
    p.resize(joints);
    for (auto& a : p)
      for (int k = 0; k < 3; ++k) {
        a[3 * k] = amp * (0.5 + U(rng)) / 1.7;
        a[3 * k + 1] = 0.3 + 1.7 * U(rng);
        a[3 * k + 2] = 2 * kPi * U(rng);
      }
    white = white_amp;
  }
  double at(int j, double t) const {
    double v = 0;
    for (int k = 0; k < 3; ++k) v += p[j][3 * k] * std::sin(2 * kPi * p[j][3 * k + 1] * t + p[j][3 * k + 2]);
    return v;
  }
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", v);
  return b;
}

}  // namespace

std::vector<JointLimit> load_joint_limits(const std::string& path) {
  std::string file = path;
  if (!file.empty() && file[0] != '/') {
    FILE* f = std::fopen(file.c_str(), "r");
    if (!f) file = std::string(WALKREACH_SOURCE_DIR) + "/" + path;
    else std::fclose(f);
  }
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(file);
  if (!model) throw DemoError(file + ": cannot parse URDF");
  std::vector<JointLimit> out;
  for (const auto& n : hrp2_joint_names()) {
    auto j = model->getJoint(n);
    if (!j || !j->limits) throw DemoError(file + ": joint " + n + " missing or without limits");
    out.push_back({j->limits->lower, j->limits->upper, j->limits->velocity});
  }
  return out;
}

std::vector<Trial> generate_demonstrations(const GeneratorOptions& opt, GeneratorReport* report) {
  const Robot robot = load_robot(opt.urdf);
  const auto& names = hrp2_joint_names();
  const int NJ = static_cast<int>(names.size());
  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> N01(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  GeneratorReport rep;

  // Goals: start distances spread over 2.3-2.9 m, object depths over 12-27 cm, shuffled.
  std::vector<double> distances, depths;
  for (int i = 0; i < opt.trials; ++i) {
    const double f = opt.trials > 1 ? double(i) / (opt.trials - 1) : 0.5;
    distances.push_back(2.3 + 0.6 * f + 0.02 * (U(rng) - 0.5));
    depths.push_back(0.12 + 0.15 * f);
  }
  std::shuffle(depths.begin(), depths.end(), rng);

  std::vector<Trial> trials;
  for (int trial = 0; trial < opt.trials; ++trial) {
    const double D = distances[trial], d = depths[trial];
    // ---- step plan of the "subject" (predictive: the shortened step absorbs the change) --
    const double reach_pref = kComfortReach + kComfortDepthGain * (d - 0.195) + 0.008 * N01(rng);
    const double walk_total = D + d - kDrawerPull - reach_pref;  // pelvis travel [m]
    const double L1_nominal = 0.54;
    int n = 1;
    double best = 1e9;
    for (int k = 1; k <= 6; ++k) {
      const double L2 = walk_total - k * L1_nominal;
      if (std::abs(L2 - 0.27) < best) best = std::abs(L2 - 0.27), n = k;
    }
    // The normal steps take a small share of the mismatch; the shortened step the rest.
    const double L2_raw = walk_total - n * L1_nominal;
    const double L1 = std::clamp(L1_nominal + 0.50 * (L2_raw - 0.27) / n + 0.006 * N01(rng), 0.48, 0.60);
    std::vector<double> L(n, L1);
    for (auto& l : L) l = std::clamp(l + 0.008 * N01(rng), 0.47, 0.61);
    double Lsum = 0;
    for (double l : L) Lsum += l;
    // The subject does not fully compensate: a longer shortened step leaves a shorter
    // reach (the negative correlation of Sec. 3.3.2).
    const double L2_first = walk_total - Lsum;
    const double reach_actual = reach_pref - 0.15 * (L2_first - 0.27);
    const double L2 = D + d - kDrawerPull - reach_actual - Lsum;
    const double x_final = Lsum + L2;
    const double standoff = D - x_final;                 // pelvis to drawer front [m]
    const double reach = standoff + d - kDrawerPull;     // pelvis to object, forward [m]

    // ---- human timing: per-cycle durations, phase warp, per-joint lags ------------------
    std::vector<double> seg_T(n + 2), seg_t0(n + 3, 0.0);
    const double cadence = 1.12 * (1 + 0.03 * N01(rng));
    for (int k = 0; k < n; ++k) seg_T[k] = cadence * (1 + 0.025 * N01(rng)) * (0.8 + 0.37 * L[k] / 0.54);
    seg_T[n] = 1.15 * (1 + 0.04 * N01(rng));
    seg_T[n + 1] = 1.85 * (1 + 0.05 * N01(rng));
    for (int k = 0; k < n + 2; ++k) seg_t0[k + 1] = seg_t0[k] + seg_T[k];
    const double warp = 0.05 + 0.08 * U(rng);
    const double lagR = 0.15 * N01(rng), lagL = 0.15 * N01(rng), lag_elbow = 0.35 + 0.2 * N01(rng);
    const double lag_chest = 0.2 * N01(rng), lag_yaw = 0.2 * N01(rng);
    std::vector<double> joint_lag(NJ);
    for (auto& l : joint_lag) l = 0.12 * U(rng);  // [s] reach onset lag per joint
    const double left_onset_u = 0.30 + 0.1 * U(rng);
    const double right_onset_u = 0.18 + 0.12 * U(rng);
    const double swing_gain = 0.30 + 0.06 * U(rng);  // arm swing [rad per m of step]
    Noise noise;
    noise.init(rng, NJ, 0.006, 0.0015);
    std::vector<double> white(NJ);

    // Key times [s].
    const double t2 = seg_t0[n], t3 = seg_t0[n + 1], t_end = seg_t0[n + 2];
    const double t_grasp = t3 + 0.12 * seg_T[n + 1];
    const double t_pull0 = t3 + 0.20 * seg_T[n + 1], t_pull1 = t3 + 0.75 * seg_T[n + 1];
    const double t_reach0 = t3 + right_onset_u * seg_T[n + 1], t_reach1 = t3 + 0.93 * seg_T[n + 1];
    const double lean_final = std::clamp(0.22 + 1.2 * (reach - 0.40), 0.1, 0.7);
    const double lean_grasp = std::clamp(0.12 + 1.0 * (standoff - kHandleProtrusion - 0.40), 0.05, 0.5);

    // ---- chest and head, then arms (walking waveform), then reaches by IK ---------------
    auto walk_phase = [&](double t, int& seg, double& u) {
      seg = 0;
      while (seg < n + 1 && t >= seg_t0[seg + 1]) ++seg;
      u = std::clamp((t - seg_t0[seg]) / seg_T[seg], 0.0, 1.0);
      const double w = u + warp * std::sin(2 * kPi * u) / (2 * kPi);
      return 2 * kPi * (std::min(seg, n) + w);
    };
    // Walking posture (nonlinear in phase and step length) for one instant.
    auto walking = [&](double psi, double Lk, double swing_env, std::vector<double>& q) {
      const double A = swing_gain * Lk * swing_env;
      const double sL = Lk / 0.54;
      q[12] = -0.05 * sL * swing_env * std::sin(psi + lag_yaw);                 // chest yaw, counter-rotation
      q[13] = 0.05 + 0.015 * std::sin(2 * psi + lag_chest);                       // chest pitch
      q[14] = 0.6 * 0.05 * sL * swing_env * std::sin(psi + lag_yaw + 0.2);       // head yaw, stabilizing
      q[15] = 0.10 + 0.012 * std::sin(2 * psi + 0.4 + lag_chest);                // head pitch
      auto arm = [&](int base, double side, double lag) {
        const double ph = psi + lag + (side > 0 ? kPi : 0.0);
        const double sw = -std::cos(ph) - 0.15 * std::sin(2 * ph + 0.6);        // skewed swing
        q[base + 0] = 0.2618 + A * sw;                                            // shoulder pitch
        q[base + 1] = side * (0.1745 + 0.025 * (1 - std::cos(2 * ph)));          // shoulder roll
        q[base + 2] = 0.04 * std::sin(ph + 1.0) * swing_env;                      // shoulder yaw
        const double flex = 0.5 * (1 + std::cos(ph + lag_elbow));
        q[base + 3] = -0.5236 - 1.3 * A * std::pow(flex, 1.6);                    // elbow
        q[base + 4] = 0.03 * std::sin(ph);                                        // wrist yaw
        q[base + 5] = -0.05 - 0.04 * std::sin(ph + 0.5);                          // wrist pitch
        q[base + 6] = 0.1745;                                                     // gripper
      };
      arm(16, -1.0, lagR);
      arm(23, +1.0, lagL);
      // Legs (for the full-body baseline only): a plain gait waveform around half-sitting.
      auto leg = [&](int base, double ph) {
        const double stride = 0.6 * sL * swing_env;
        q[base + 0] = 0.0;
        q[base + 1] = 0.02 * std::sin(ph);
        q[base + 2] = -0.4538 - 0.35 * stride * std::cos(ph);
        q[base + 3] = 0.8727 + 0.5 * stride * std::pow(std::max(0.0, std::sin(ph - 0.3)), 2);
        q[base + 4] = -0.4189 + 0.2 * stride * std::cos(ph + 0.4);
        q[base + 5] = -0.02 * std::sin(ph);
      };
      leg(0, psi + kPi);  // right leg half a cycle from the left
      leg(6, psi);
    };

    // Key postures by IK (hands exactly at handle and object).
    std::vector<double> q_stand(NJ);
    walking(2 * kPi * (n + 1), L2, 0.0, q_stand);
    auto chest_at = [&](double t, std::vector<double>& q) {
      // chest pitch: lean for the handle, then further for the object; yaw toward the object
      const double lean = q[13] + (lean_grasp - q[13]) * minjerk((t - (t2 + 0.4 * seg_T[n])) / (t_grasp - t2 - 0.4 * seg_T[n])) +
                          (lean_final - lean_grasp) * minjerk((t - t_reach0 + 0.1) / (t_reach1 - t_reach0));
      q[13] = lean;
      q[12] = q[12] + (-0.10 - q[12]) * minjerk((t - t_reach0) / (t_reach1 - t_reach0));
      q[15] = q[15] + (0.45 - q[15]) * minjerk((t - t2) / (t_grasp - t2));      // look at the drawer
      q[14] = q[14] + (-0.18 - q[14]) * minjerk((t - t_reach0 + 0.2) / (t_reach1 - t_reach0));
    };
    auto body_target = [&](double t, double x_pelvis, bool left) {
      if (left) {
        const double pulled = kDrawerPull * minjerk((t - t_pull0) / (t_pull1 - t_pull0));
        return Eigen::Vector3d(D - kHandleProtrusion - pulled - x_pelvis, kHandleY, kHandleZ);
      }
      return Eigen::Vector3d(D + d - kDrawerPull - x_pelvis, kObjectY, kObjectZ);
    };
    // Pelvis forward velocity profile [m/s]: two double-support dips per cycle while
    // walking, a power-law deceleration over the shortened step, standing afterwards.
    const double ripple_phase = 0.3 * N01(rng);
    auto pelvis_v = [&](double t) {
      int seg;
      double u;
      walk_phase(t, seg, u);
      if (seg < n) return L[seg] / seg_T[seg] * (1 + 0.16 * std::cos(4 * kPi * u + ripple_phase));
      if (seg == n) {
        const double v0 = L[n - 1] / seg_T[n - 1] * (1 + 0.16 * std::cos(ripple_phase));
        const double m = std::max(0.2, v0 * seg_T[n] / L2 - 1);
        const double base = v0 * std::pow(1 - u, m);
        return base * (1 + 0.10 * std::sin(2 * kPi * u) * (1 - u));
      }
      return 0.0;
    };
    // Integrate pelvis x on a fine grid, then rescale each segment to its exact length.
    const double dt = 1.0 / opt.sample_rate_hz;
    const int samples = static_cast<int>(std::floor(t_end / dt)) + 1;
    std::vector<double> px(samples), tt(samples);
    {
      double x = 0;
      for (int s = 0; s < samples; ++s) {
        tt[s] = s * dt;
        if (s) x += 0.5 * dt * (pelvis_v(tt[s - 1]) + pelvis_v(tt[s]));
        px[s] = x;
      }
      // exact segment lengths: piecewise affine correction of x
      std::vector<double> xs(n + 3, 0.0);
      for (int k = 0; k < n; ++k) xs[k + 1] = xs[k] + L[k];
      xs[n + 1] = xs[n] + L2;
      xs[n + 2] = xs[n + 1];
      auto raw_at = [&](double t) {
        const double fi = std::clamp(t / dt, 0.0, double(samples - 1));
        const int i = std::min(static_cast<int>(fi), samples - 2);
        return px[i] + (fi - i) * (px[i + 1] - px[i]);
      };
      std::vector<double> rs(n + 3);
      for (int k = 0; k < n + 3; ++k) rs[k] = raw_at(seg_t0[k]);
      for (int s = 0; s < samples; ++s) {
        int seg;
        double u;
        walk_phase(tt[s], seg, u);
        const double span = rs[seg + 1] - rs[seg];
        px[s] = seg <= n && span > 1e-9 ? xs[seg] + (px[s] - rs[seg]) / span * (xs[seg + 1] - xs[seg]) : xs[n + 1];
      }
    }

    Trial T;
    T.joint_names = names;
    std::vector<double> q(NJ), q_prev_left(NJ), q_prev_right(NJ);
    std::vector<double> q_handle, q_object;
    // IK at the grasp instant (left) and at the end of the reach (right), with the chest
    // posture of that instant; during the pull the left arm follows the handle by IK.
    auto posture_at = [&](double t, std::vector<double>& out) {
      int seg;
      double u;
      const double psi = walk_phase(t, seg, u);
      const double Lk = seg < n ? L[seg] : L2;
      const double env = seg < n ? 1.0 : (seg == n ? 1.0 - 0.6 * minjerk(u) : 0.4 * (1 - minjerk(u * 3)));
      walking(seg <= n ? psi : 2 * kPi * (n + 1) + 0.0 * u, Lk, env, out);
      chest_at(t, out);
    };
    std::vector<double> prior_reach(NJ);
    {
      std::vector<double> qk(NJ);
      posture_at(t_grasp, qk);
      for (int j = 0; j < NJ; ++j) prior_reach[j] = qk[j];
      // natural reaching prior: arm forward, elbow bent
      for (int base : {16, 23}) {
        prior_reach[base + 0] = -0.9;
        prior_reach[base + 2] = 0.0;
        prior_reach[base + 3] = -0.9;
        prior_reach[base + 4] = 0.0;
        prior_reach[base + 5] = -0.2;
      }
      prior_reach[17] = -0.15;
      prior_reach[24] = 0.15;
      q_handle = prior_reach;
      for (int j = 12; j < 16; ++j) q_handle[j] = qk[j];
      const double e = robot.left.solve(q_handle, body_target(t_grasp, px[std::min(samples - 1, int(t_grasp / dt))], true), prior_reach);
      if (std::getenv("WALKREACH_DEMO_DEBUG")) std::fprintf(stderr, "trial %d grasp err %.4f lean %.3f\n", trial, e, q_handle[13]);
      rep.max_left_hand_error_m = std::max(rep.max_left_hand_error_m, e);
      posture_at(t_end, qk);
      q_object = prior_reach;
      for (int j = 12; j < 16; ++j) q_object[j] = qk[j];
      const double e2 = robot.right.solve(q_object, body_target(t_end, px[samples - 1], false), prior_reach);
      rep.max_right_hand_error_m = std::max(rep.max_right_hand_error_m, e2);
    }
    std::vector<double> q_left_ik = q_handle;
    for (int s = 0; s < samples; ++s) {
      const double t = tt[s];
      posture_at(t, q);
      // Left arm: minimum-jerk blend toward the grasp posture, per-joint onset lags.
      const double tl0 = t2 + left_onset_u * seg_T[n];
      for (int j = 23; j < 29; ++j) {
        const double b = minjerk((t - tl0 - joint_lag[j]) / (t_grasp - tl0 - joint_lag[j]));
        q[j] = (1 - b) * q[j] + b * q_handle[j];
      }
      if (t >= t_grasp) {  // holding the handle: IK tracks it (chest moves, drawer slides)
        for (int j = 12; j < 16; ++j) q_left_ik[j] = q[j];
        const double e = robot.left.solve(q_left_ik, body_target(t, px[s], true), q_handle);
        rep.max_left_hand_error_m = std::max(rep.max_left_hand_error_m, e);
        if (std::getenv("WALKREACH_DEMO_DEBUG") && e > 0.005) std::fprintf(stderr, "trial %d t %.2f pull err %.4f\n", trial, t - t3, e);
        for (int j = 23; j < 29; ++j) q[j] = q_left_ik[j];
      }
      q[29] = 0.1745 + (0.7 - 0.1745) * minjerk((t - tl0) / (t_grasp - tl0 - 0.1)) -
              0.55 * minjerk((t - t_grasp) / 0.5);  // open, then close on the handle
      // Right arm: from the (decaying) swing toward the object posture; the posture that
      // reaches the object is re-solved at the end with the final chest.
      for (int j = 16; j < 22; ++j) {
        const double b = minjerk((t - t_reach0 - joint_lag[j]) / (t_reach1 - t_reach0 - joint_lag[j]));
        q[j] = (1 - b) * q[j] + b * q_object[j];
      }
      q[22] = 0.1745 + (0.8 - 0.1745) * minjerk((t - t_reach0) / (t_reach1 - t_reach0));  // opens to grasp
      // Noise: smooth + white; none on an arm while its hand is at the handle / object.
      const double contact_left = minjerk((t - t_grasp + 0.3) / 0.3);
      const double contact_right = minjerk((t - t_reach1 + 0.4) / 0.4);
      for (int j = 0; j < NJ; ++j) {
        double m = 1.0;
        if (j >= 23) m = 1 - contact_left;
        if (j >= 16 && j < 23) m = 1 - contact_right;
        if (j == 12 || j == 13) m = 1 - std::max(contact_left, contact_right);
        q[j] += m * (noise.at(j, t) + noise.white * N01(rng));
        const double over = std::max(q[j] - robot.upper[j], robot.lower[j] - q[j]);
        if (over > 0) q[j] = std::clamp(q[j], robot.lower[j], robot.upper[j]);
      }
      int seg;
      double u;
      const double psi = walk_phase(t, seg, u);
      const double env = seg < n ? 1.0 : (seg == n ? 1 - minjerk(u) : 0.0);
      T.time.push_back(t);
      T.segment.push_back(seg);
      T.action.push_back(seg < n ? 1 : (seg == n ? 2 : 3));
      T.event.push_back("");
      T.pelvis_x.push_back(px[s] + 0.002 * N01(rng) * 0.2);
      T.pelvis_y.push_back(0.035 * env * std::sin(psi + 0.3));
      T.pelvis_yaw.push_back(0.07 * env * std::sin(psi + lag_yaw + 0.5));
      T.joints.push_back(q);
    }
    // Final right-hand error with the actual last posture.
    rep.max_right_hand_error_m = std::max(rep.max_right_hand_error_m,
                                          (robot.right.position(T.joints.back()) - body_target(t_end, px.back(), false)).norm());
    // Foot events (left heel strike opens every walking cycle and closes the approach).
    auto mark = [&](double t, const char* ev) {
      const int s = std::clamp(static_cast<int>(std::lround(t / dt)), 0, samples - 1);
      if (T.event[s].empty()) T.event[s] = ev;
    };
    for (int k = 0; k <= n; ++k) {
      mark(seg_t0[k], "LHS");
      mark(seg_t0[k] + 0.1 * seg_T[k], "RTO");
      mark(seg_t0[k] + 0.5 * seg_T[k], "RHS");
      mark(seg_t0[k] + 0.6 * seg_T[k], "LTO");
    }
    mark(t3, "LHS");
    for (const auto& row : T.joints)
      for (int j = 0; j < NJ; ++j)
        rep.max_limit_violation_rad =
            std::max(rep.max_limit_violation_rad, std::max(row[j] - robot.upper[j], robot.lower[j] - row[j]));

    std::ostringstream steps;
    for (int k = 0; k < n; ++k) steps << (k ? ";" : "") << fmt(L[k]);
    steps << ";" << fmt(L2);
    T.meta["source"] = "synthetic (walkreach demos generate), retargeted to the HRP-2 URDF; not motion capture";
    T.meta["trial"] = std::to_string(trial);
    T.meta["seed"] = std::to_string(opt.seed);
    T.meta["start_distance_m"] = fmt(D);
    T.meta["object_depth_m"] = fmt(d);
    T.meta["drawer_pull_m"] = fmt(kDrawerPull);
    T.meta["step_lengths_m"] = steps.str();
    T.meta["standoff_m"] = fmt(standoff);
    T.meta["reach_distance_m"] = fmt(reach);
    trials.push_back(std::move(T));
  }
  if (report) *report = rep;
  return trials;
}

}  // namespace walkreach::demos
