// Test set-up of the dynamic filter: the HRP-2 model (sim/robot/hrp2.urdf through the host
// model builder, as in tests/model), optionally turned into a point mass (every body but
// BODY nearly massless: the cart-table model is then exact), its IK, a WPG whose CoM height
// is the model's, an upper-body motion source, and the realized motion of a walk
// re-evaluated after the fact (IK per tick, central differences along the ticks, RNEA):
// the independent measure of the multibody ZMP error the filter is meant to reduce.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/filter/dynamic_filter.hpp"
#include "firmware/ik/ik.hpp"
#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/zmp.hpp"
#include "firmware/wpg/wpg.hpp"
#include "firmware/wpg/wpg_preview.hpp"
#include "host/model/urdf_model.hpp"

namespace walkreach::filter::test {

inline constexpr double kPi = 3.14159265358979323846;

struct Robot {
  std::unique_ptr<model::Model> model;
  std::unique_ptr<ik::IkModel> ik;
  double waist_z = 0.0;      // [m] half-sitting base height
  double com_height = 0.0;   // [m] whole-body CoM height in half-sitting
  wpg::FootPose left, right; // half-sitting soles (x relative to the CoM)
  int arm_pitch[2] = {-1, -1};  // RARM_JOINT0, LARM_JOINT0
  int chest_pitch = -1;         // CHEST_JOINT1
};

inline Robot make_robot(bool point_mass) {
  Robot r;
  host::RobotDescription robot = host::parse_urdf_file(WALKREACH_HRP2_URDF);
  if (point_mass) {
    // All the mass in BODY: legs and upper body of 1e-9 kg (the table requires m > 0).
    for (std::size_t i = 1; i < robot.bodies.size(); ++i) {
      robot.bodies[i].mass = 1e-9;
      robot.bodies[i].inertia = 1e-15 * Eigen::Matrix3d::Identity();
    }
  }
  r.model = host::load_model_image(host::build_model_table(robot), WALKREACH_HRP2_URDF);
  r.ik = std::make_unique<ik::IkModel>();
  if (ik::init_model(*r.model, ik::IkConfig{}, *r.ik) != ik::IkStatus::ok) throw std::runtime_error("ik init_model");
  const model::Model& m = *r.model;
  auto data = std::make_unique<model::Data>();
  const model::ConfigVector& q = m.half_sitting;
  const model::Vector3 com = model::center_of_mass(m, *data, q);
  model::update_frame_placements(m, *data);
  r.waist_z = q[2];
  r.com_height = com.z();
  const int lf = model::find_frame(m, "LLEG_SOLE"), rf = model::find_frame(m, "RLEG_SOLE");
  if (lf < 0 || rf < 0) throw std::runtime_error("sole frames");
  r.left.x = data->opf[lf].x() - com.x();
  r.left.y = data->opf[lf].y() - com.y();
  r.right.x = data->opf[rf].x() - com.x();
  r.right.y = data->opf[rf].y() - com.y();
  r.arm_pitch[0] = model::find_joint(m, "RARM_JOINT0");
  r.arm_pitch[1] = model::find_joint(m, "LARM_JOINT0");
  r.chest_pitch = model::find_joint(m, "CHEST_JOINT1");
  return r;
}

inline const Robot& hrp2() {
  static const Robot r = make_robot(false);
  return r;
}
inline const Robot& point_mass_hrp2() {
  static const Robot r = make_robot(true);
  return r;
}

// Upper body: half-sitting, plus (amplitude `swing` [rad]) both shoulders pitching in phase
// at the step frequency and the chest pitching forward by up to |swing| (inside its
// -5..60 deg range) with a phase lead; waist at the half-sitting height.
struct UpperMotion {
  const Robot* robot = nullptr;
  double now = 0.0;     // [s] time of the current tick
  double swing = 0.0;   // [rad]
  bool poison = false;  // NaN posture (invalid input tests)
  double chest_phase = 1.0;  // [rad]
};

inline void upper_at(const UpperMotion& u, double t, UpperBodyTargets& out) {
  const model::Model& m = *u.robot->model;
  for (int j = 0; j < m.n_joints; ++j) out.posture[j] = m.half_sitting[7 + j];
  const double w = 2.0 * kPi / 0.8;  // one step period
  const double s = u.swing * std::sin(w * t);
  for (int side = 0; side < 2; ++side) out.posture[u.robot->arm_pitch[side]] += s;
  out.posture[u.robot->chest_pitch] += 0.5 * std::fabs(u.swing) * (1.0 + std::sin(w * t + u.chest_phase));
  out.waist_z = u.robot->waist_z;
  out.waist_tilt.setIdentity();
  out.left_hand_active = out.right_hand_active = false;
  if (u.poison) out.posture[0] = std::nan("");
}

inline bool upper_sample(const void* context, double t_ahead, UpperBodyTargets& out) {
  const UpperMotion& u = *static_cast<const UpperMotion*>(context);
  upper_at(u, u.now + t_ahead, out);
  return true;
}

inline wpg::WpgConfig wpg_config(const Robot& r) {
  wpg::WpgConfig c;
  c.com_height = r.com_height;
  c.feet_distance = r.left.y - r.right.y;
  return c;
}

inline FilterConfig filter_config(const Robot& r, FilterMode mode) {
  FilterConfig c;
  c.mode = mode;
  c.com_height = r.com_height;
  return c;
}

// WPG + filter over a walk; per tick the WPG's output (as a t_ahead = 0 sample), the upper
// body, the filter's correction and outputs.
struct Walk {
  std::vector<wpg::WpgSample> wpg;
  std::vector<UpperBodyTargets> upper;
  std::vector<Eigen::Vector2d> correction;
  std::vector<FilterOutput> out;
  std::vector<FilterStatus> status;
  double dt = 0.005;
};

struct WalkSpec {
  double vx = 0.3, vy = 0.0, omega = 0.0;  // [m/s, rad/s]
  double duration = 4.0;                   // [s] walking
  double swing = 0.0;                      // upper-body amplitude [rad]
  double chest_phase = 1.0;                // [rad]
};

// Runs the WPG for spec.duration seconds (started at 0.05 s) with the filter in `fc`.
inline Walk run_walk(const Robot& r, const FilterConfig& fc, const WalkSpec& spec) {
  auto wm = std::make_unique<wpg::WpgModel>();
  auto wd = std::make_unique<wpg::WpgData>();
  if (wpg::init_model(wpg_config(r), *wm) != Status::ok) throw std::runtime_error("wpg init_model");
  if (wpg::init(*wm, *wd, r.left, r.right) != Status::ok) throw std::runtime_error("wpg init");
  auto fm = std::make_unique<FilterModel>();
  auto fd = std::make_unique<FilterData>();
  if (init_model(fc, *r.model, *r.ik, *fm) != FilterStatus::ok) throw std::runtime_error("filter init_model");
  if (init(*fm, *fd) != FilterStatus::ok) throw std::runtime_error("filter init");
  UpperMotion um{&r, 0.0, spec.swing, false, spec.chest_phase};
  FilterInput in;
  in.wpg_model = wm.get();
  in.wpg_data = wd.get();
  in.upper = UpperBodySource{upper_sample, &um};
  Walk w;
  w.dt = fc.control_period;
  const int ticks = static_cast<int>(std::lround(spec.duration / fc.control_period));
  wpg::WpgOutput wo;
  for (int k = 0; k < ticks; ++k) {
    if (k == 10) wpg::request_start(*wd);
    // A QP fallback is the WPG's own recovery (kept in the walk); a refused input is a bug.
    const wpg::WpgStatus ws = wpg::tick(*wm, *wd, wpg::WpgInput{spec.vx, spec.vy, spec.omega}, wo);
    if (ws == wpg::WpgStatus::invalid_input || ws == wpg::WpgStatus::not_initialized) throw std::runtime_error("wpg tick");
    um.now = wd->time;
    wpg::WpgSample s;
    if (wpg::predict(*wm, *wd, 0.0, s) != Status::ok) throw std::runtime_error("wpg predict");
    UpperBodyTargets u;
    upper_at(um, um.now, u);
    FilterOutput fo;
    const FilterStatus st = tick(*fm, *fd, in, fo);
    w.wpg.push_back(s);
    w.upper.push_back(u);
    w.correction.emplace_back(fo.com_correction[0], fo.com_correction[1]);
    w.out.push_back(fo);
    w.status.push_back(st);
  }
  return w;
}

// The motion a controller would command: per tick the IK of the WPG output plus the
// filter's correction times `correction_scale` (0: the uncorrected motion) with the
// commanded upper body (whatever the filter's mode assumed inside). Returns its multibody
// ZMP error z_ref - z_mb per tick (central differences along the ticks, h = dt; the first
// and last tick get none).
inline std::vector<Eigen::Vector2d> realized_zmp_error(const Robot& r, const Walk& w, double correction_scale) {
  const model::Model& m = *r.model;
  auto ikd = std::make_unique<ik::IkData>();
  auto md = std::make_unique<model::Data>();
  const std::size_t n = w.wpg.size();
  std::vector<model::ConfigVector> q(n);
  model::ConfigVector seed = m.half_sitting;
  ik::IkTargets t;
  for (std::size_t k = 0; k < n; ++k) {
    make_targets(w.wpg[k], w.upper[k], correction_scale * w.correction[k].x(), correction_scale * w.correction[k].y(),
                 t);
    const ik::IkStatus st = ik::solve(*r.ik, *ikd, t, seed, 0.0, q[k]);
    if (st == ik::IkStatus::invalid_input || st == ik::IkStatus::invalid_model) throw std::runtime_error("ik");
    seed = q[k];
  }
  std::vector<Eigen::Vector2d> err(n, Eigen::Vector2d::Zero());
  model::TangentVector v, a;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    central_differences(m, q[k - 1], q[k], q[k + 1], w.dt, v, a);
    model::Vector3 zmp;
    { const model::ModelStatus zs = model::multibody_zmp(m, *md, q[k], v, a, 0.0, zmp); if (zs != model::ModelStatus::ok) throw std::runtime_error(std::string("zmp ") + model::name(zs) + " at tick " + std::to_string(k)); }
    err[k] = Eigen::Vector2d(w.wpg[k].zmp[0] - zmp.x(), w.wpg[k].zmp[1] - zmp.y());
  }
  return err;
}

// RMS per axis of e over ticks [from, to).
inline Eigen::Vector2d rms(const std::vector<Eigen::Vector2d>& e, std::size_t from, std::size_t to) {
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  for (std::size_t k = from; k < to; ++k) s += e[k].cwiseProduct(e[k]);
  return (s / static_cast<double>(to - from)).cwiseSqrt();
}

}  // namespace walkreach::filter::test
