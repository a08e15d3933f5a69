#include "firmware/ik/ik.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"

namespace walkreach::ik {

const char* name(IkStatus status) {
  switch (status) {
    case IkStatus::ok: return "ok";
    case IkStatus::leg_out_of_reach: return "leg_out_of_reach";
    case IkStatus::joint_limit_clamped: return "joint_limit_clamped";
    case IkStatus::velocity_limited: return "velocity_limited";
    case IkStatus::hand_not_converged: return "hand_not_converged";
    case IkStatus::com_not_converged: return "com_not_converged";
    case IkStatus::invalid_input: return "invalid_input";
    case IkStatus::invalid_model: return "invalid_model";
  }
  return "unknown";
}

namespace {

using model::Matrix3;
using model::Vector3;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
// Rows of the hand tasks, per arm: the hand point (3), then the wrist point (3, only with
// a pointing task: docs/ik.md Sec. 4 "Pointing").
constexpr int kArmRows = 6;
constexpr int kHandRows = 2 * kArmRows;            // both arms
constexpr int kArmColumns = 2 * kArmTaskJoints;    // 6 per arm, both arms
using HandJacobian = Eigen::Matrix<double, kHandRows, kArmColumns>;
using HandMatrix = Eigen::Matrix<double, kHandRows, kHandRows>;
using HandResidual = Eigen::Matrix<double, kHandRows, 1>;
using ArmVector = Eigen::Matrix<double, kArmColumns, 1>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRotationTolerance = 1e-6;  // |R^T R - I| of a target rotation
// Regularization of the null-space projector of the hand tasks, relative to the mean
// eigenvalue of J J^T: keeps J N z = mu (JJ^T + mu)^-1 J z below 1e-12 |J z| away from
// singularities (docs/ik.md Sec. 4).
constexpr double kProjectorRegularization = 1e-12;
constexpr int kClampPasses = 4;         // re-solves of the clamping loop per hand step
constexpr int kCouplingSweeps = 4;      // Jacobi sweeps between the two arms per step (docs/ik.md Sec. 4)
constexpr double kRejectRatio = 1.01;   // LM: a hand error squared growing by more is a failed step
constexpr double kProgressRatio = 0.8;  // a step that leaves more of the squared error made no progress
constexpr int kStallSteps = 3;          // steps without progress after which a hand task has stalled
constexpr double kIntersectTolerance = 1e-12;  // [m] offset below which two joint axes intersect
constexpr double kMinWristToHand = 0.01;       // [m] shortest lever of a pointing task (init_model)

constexpr const char* kLegJointNames[2][kLegJoints] = {
    {"RLEG_JOINT0", "RLEG_JOINT1", "RLEG_JOINT2", "RLEG_JOINT3", "RLEG_JOINT4", "RLEG_JOINT5"},
    {"LLEG_JOINT0", "LLEG_JOINT1", "LLEG_JOINT2", "LLEG_JOINT3", "LLEG_JOINT4", "LLEG_JOINT5"}};
constexpr const char* kArmJointNames[2][kArmJoints] = {
    {"RARM_JOINT0", "RARM_JOINT1", "RARM_JOINT2", "RARM_JOINT3", "RARM_JOINT4", "RARM_JOINT5", "RARM_JOINT6"},
    {"LARM_JOINT0", "LARM_JOINT1", "LARM_JOINT2", "LARM_JOINT3", "LARM_JOINT4", "LARM_JOINT5", "LARM_JOINT6"}};
constexpr const char* kSoleFrames[2] = {"RLEG_SOLE", "LLEG_SOLE"};
constexpr const char* kHandFrames[2] = {"RARM_HAND", "LARM_HAND"};
// Leg axes of the closed form: hip yaw z, hip roll x, hip pitch y, knee y, ankle pitch y,
// ankle roll x (model::Model::elementary_axis: 0 x, 1 y, 2 z).
constexpr int kLegAxes[kLegJoints] = {2, 0, 1, 1, 1, 0};

double wrap(double a) {  // to (-pi, pi]; a is a difference of two atan2 values, |a| < 2 pi
  if (a > kPi) return a - 2.0 * kPi;
  if (a <= -kPi) return a + 2.0 * kPi;
  return a;
}

Matrix3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3 R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Matrix3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3 R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

// Hip-to-ankle vector in the hip-pitch body frame: v(q_knee) = t + Ry(q_knee) s.
Vector3 hip_to_ankle(const LegChain& L, double q_knee) {
  return L.thigh + rot_y(q_knee) * L.shank;
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

bool is_rotation(const Eigen::Matrix3d& R) {
  if (!R.allFinite()) return false;
  const double off = (R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff();
  return off <= kRotationTolerance && R.determinant() > 0.0;
}

bool config_ok(const IkConfig& c) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  const auto non_negative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  return c.max_iterations >= 0 && c.max_iterations <= kMaxIterationsBound && c.max_com_iterations >= 1 &&
         c.max_com_iterations <= kMaxIterationsBound && positive(c.com_tolerance) && positive(c.hand_tolerance) &&
         non_negative(c.arm_step_tolerance) && non_negative(c.damping) && positive(c.max_arm_step) &&
         c.posture_iterations >= 0 && c.posture_iterations <= kMaxIterationsBound &&
         non_negative(c.max_posture_step) && non_negative(c.leg_damping) && !std::isnan(c.shoulder_roll_inward);
}

// Leg structure and geometry (docs/ik.md Sec. 2). False if the closed form does not apply.
bool init_leg(const model::Model& model, int side, LegChain& L) {
  int body[kLegJoints];
  for (int k = 0; k < kLegJoints; ++k) {
    L.joint[k] = model::find_joint(model, kLegJointNames[side][k]);
    if (L.joint[k] < 0) return false;
    body[k] = L.joint[k] + 1;
    if (model.parent[body[k]] != (k == 0 ? 0 : body[k - 1])) return false;  // a serial chain from the base
    if (model.elementary_axis[body[k]] != kLegAxes[k]) return false;         // axes, identity placements
  }
  // Intersecting hip axes (roll and pitch at the yaw joint) and ankle axes (roll at pitch).
  if (!model.placement_translation[body[1]].isZero(kIntersectTolerance) ||
      !model.placement_translation[body[2]].isZero(kIntersectTolerance) ||
      !model.placement_translation[body[5]].isZero(kIntersectTolerance))
    return false;
  L.sole_frame = model::find_frame(model, kSoleFrames[side]);
  if (L.sole_frame < 0 || model.frame_body[L.sole_frame] != body[5]) return false;
  L.hip = model.placement_translation[body[0]];
  L.thigh = model.placement_translation[body[3]];
  L.shank = model.placement_translation[body[4]];
  L.sole_rotation = model.frame_rotation[L.sole_frame];
  L.sole_translation = model.frame_translation[L.sole_frame];
  // |v|^2 = |t|^2 + |s|^2 + 2 t.Ry(q) s = c + 2 (P cos q + Q sin q), P, Q the in-plane (x, z)
  // products; = c + 2 rho cos(q - phi).
  const Vector3& t = L.thigh;
  const Vector3& s = L.shank;
  const double P = t.x() * s.x() + t.z() * s.z();
  const double Q = t.x() * s.z() - t.z() * s.x();
  L.knee_rho = std::hypot(P, Q);
  if (!(L.knee_rho > 1e-6)) return false;  // no knee in the pitch plane
  L.knee_phi = std::atan2(Q, P);
  L.knee_c = t.squaredNorm() + s.squaredNorm() + 2.0 * t.y() * s.y();
  L.reach_min = std::sqrt(std::fmax(L.knee_c - 2.0 * L.knee_rho, 0.0));
  L.reach_max = std::sqrt(L.knee_c + 2.0 * L.knee_rho);
  // Branches of the closed form: the ones of half-sitting.
  const double q_knee = model.half_sitting[7 + L.joint[3]];
  const double q_ankle = model.half_sitting[7 + L.joint[4]];
  L.knee_branch = wrap(q_knee - L.knee_phi) >= 0.0 ? 1.0 : -1.0;
  const Vector3 w = rot_y(-(q_knee + q_ankle)) * hip_to_ankle(L, q_knee);
  L.ankle_z_sign = w.z() > 0.0 ? 1.0 : -1.0;
  return true;
}

bool init_arm(const model::Model& model, int side, const bool* is_leg, ArmChain& A) {
  A.hand_frame = model::find_frame(model, kHandFrames[side]);
  if (A.hand_frame < 0) return false;
  const std::uint64_t path = model.support[model.frame_body[A.hand_frame]];
  int task = 0;
  A.gripper = -1;
  for (int k = 0; k < kArmJoints; ++k) {
    const int j = model::find_joint(model, kArmJointNames[side][k]);
    if (j < 0 || is_leg[j]) return false;
    if (path & (std::uint64_t{1} << (j + 1))) {
      if (task == kArmTaskJoints) return false;
      A.joint[task++] = j;
    } else {
      if (A.gripper >= 0) return false;
      A.gripper = j;
    }
  }
  // The pointing task's lever: the hand frame away from the wrist point (its body's origin).
  A.wrist_to_hand = model.frame_translation[A.hand_frame].norm();
  return task == kArmTaskJoints && A.gripper >= 0 && A.wrist_to_hand >= kMinWristToHand;
}

// Clamps joint j into this tick's box; records which limit held it.
double clamp_joint(const IkModel& m, IkData& d, int j, double value) {
  const double v = std::fmin(std::fmax(value, d.lower[j]), d.upper[j]);
  if (v != value) {
    const std::uint32_t bit = std::uint32_t{1} << j;
    if (v == m.lower_limit[j] || v == m.upper_limit[j]) {
      d.position_clamped |= bit;
    } else {
      d.velocity_clamped |= bit;
    }
  }
  return v;
}

const Pose& sole_target(const IkTargets& t, int side) { return side == kRight ? t.right_sole : t.left_sole; }
const Eigen::Vector3d& hand_target(const IkTargets& t, int side) {
  return side == kRight ? t.right_hand : t.left_hand;
}
bool hand_active(const IkTargets& t, int side) { return side == kRight ? t.right_hand_active : t.left_hand_active; }
// A pointing task counts only with its hand task.
bool pointing_active(const IkTargets& t, int side) {
  return hand_active(t, side) && (side == kRight ? t.right_hand_pointing : t.left_hand_pointing);
}
const Eigen::Vector3d& pointing_target(const IkTargets& t, int side) {
  return side == kRight ? t.right_hand_axis : t.left_hand_axis;
}

bool inputs_ok(const model::Model& model, const IkTargets& t, const model::ConfigVector& q_prev, double dt) {
  if (!(std::isfinite(dt) && dt >= 0.0)) return false;
  if (model::check_configuration(model, q_prev) != model::ModelStatus::ok) return false;
  if (!finite(t.left_sole.p) || !finite(t.right_sole.p) || !is_rotation(t.left_sole.R) ||
      !is_rotation(t.right_sole.R) || !is_rotation(t.waist_R))
    return false;
  if (!std::isfinite(t.com_x) || !std::isfinite(t.com_y) || !std::isfinite(t.waist_z)) return false;
  if (t.left_hand_active && !finite(t.left_hand)) return false;
  if (t.right_hand_active && !finite(t.right_hand)) return false;
  for (int side = 0; side < 2; ++side) {
    if (!pointing_active(t, side)) continue;
    const Eigen::Vector3d& axis = pointing_target(t, side);
    if (!finite(axis) || !(std::fabs(axis.norm() - 1.0) <= kRotationTolerance)) return false;
  }
  if (t.posture != nullptr) {
    for (int j = 0; j < model.n_joints; ++j)
      if (!std::isfinite(t.posture[j])) return false;
  }
  return true;
}

Vector3 frame_position(const model::Model& model, const model::Data& md, int frame) {
  const int b = model.frame_body[frame];
  return md.op[b] + md.oR[b] * model.frame_translation[frame];
}

// The wrist point of an arm (the origin of the body that carries the hand frame) and
// where a pointing task wants it: wrist_to_hand behind the hand target along the axis.
Vector3 wrist_position(const IkModel& m, const model::Data& md, int side) {
  return md.op[m.model->frame_body[m.arm[side].hand_frame]];
}
Vector3 wrist_target(const IkModel& m, const IkTargets& t, int side) {
  return hand_target(t, side) - m.arm[side].wrist_to_hand * pointing_target(t, side);
}

// Squared error of a hand task [m^2] (0 if inactive): the hand point, plus the wrist point
// with a pointing task.
double hand_merit(const IkModel& m, const IkData& d, const IkTargets& t, int side) {
  if (!hand_active(t, side)) return 0.0;
  double e2 = (frame_position(*m.model, d.model_data, m.arm[side].hand_frame) - hand_target(t, side)).squaredNorm();
  if (pointing_active(t, side)) e2 += (wrist_position(m, d.model_data, side) - wrist_target(m, t, side)).squaredNorm();
  return e2;
}

// Priority 1 at the current waist: both legs in closed form, clamped into the box; then
// forward kinematics and the CoM (with its Jacobian if `jacobian`). Sets d.com_error.
void evaluate(const IkModel& m, IkData& d, const IkTargets& t, const Matrix3& waist_R, bool jacobian, Vector3& com) {
  const model::Model& model = *m.model;
  for (int side = 0; side < 2; ++side) {
    const LegChain& L = m.leg[side];
    double q_leg[kLegJoints];
    d.leg_reached[side] = solve_leg(m, side, d.q.head<3>(), waist_R, sole_target(t, side), q_leg);
    for (int k = 0; k < kLegJoints; ++k) {
      const int j = L.joint[k];
      const std::uint32_t bit = std::uint32_t{1} << j;
      d.position_clamped &= ~bit;  // only the last evaluation counts for the legs
      d.velocity_clamped &= ~bit;
      d.q[7 + j] = clamp_joint(m, d, j, q_leg[k]);
    }
  }
  if (jacobian) {
    model::jacobian_center_of_mass(model, d.model_data, d.q);
  } else {
    model::center_of_mass(model, d.model_data, d.q);
  }
  com = d.model_data.com;
  d.com_error = std::hypot(com.x() - t.com_x, com.y() - t.com_y);
}

// d CoM_xy / d waist_xy with both soles held (docs/ik.md Sec. 3): a waist translation dw
// translates every body above the hips by dw (contributing I) and moves each leg by
// dq = -J_leg^-1 [dw; 0; 0; 0; 0] (the sole stays). Needs forward kinematics and the CoM
// Jacobian of the current configuration. Stores the matrix and returns its inverse.
Eigen::Matrix2d com_waist_inverse(const IkModel& m, IkData& d) {
  const model::Model& model = *m.model;
  Eigen::Matrix2d Jw = Eigen::Matrix2d::Identity();
  for (int side = 0; side < 2; ++side) {
    const LegChain& L = m.leg[side];
    model::frame_jacobian(model, d.model_data, L.sole_frame, d.J);
    Matrix6 JL;
    Eigen::Matrix<double, 2, kLegJoints> C;
    for (int k = 0; k < kLegJoints; ++k) {
      JL.col(k) = d.J.col(6 + L.joint[k]);
      C.col(k) = d.model_data.Jcom.block<2, 1>(0, 6 + L.joint[k]);
    }
    // J^-1 [e_x e_y; 0] = J^T (J J^T)^-1 [e_x e_y; 0], regularized so that a stretched knee
    // stays finite; one vector solve per column (no blocked triangular solve).
    const Eigen::LLT<Matrix6> llt(JL * JL.transpose() + m.config.leg_damping * Matrix6::Identity());
    for (int axis = 0; axis < 2; ++axis) {
      const Vector6 x = JL.transpose() * llt.solve(Vector6::Unit(axis));
      Jw.col(axis).noalias() -= C * x;
    }
  }
  d.com_waist_jacobian = Jw;
  const double det = Jw.determinant();
  // The waist carries most of the mass, so Jw is near the identity; a degenerate one (both
  // legs singular) falls back to the rigid-body guess.
  if (!(std::fabs(det) > 1e-3)) return Eigen::Matrix2d::Identity();
  return Jw.inverse();
}

struct HandStep {
  double task[2] = {HUGE_VAL, HUGE_VAL};  // [rad] largest joint change of the task part, per arm
  double posture = HUGE_VAL;              // [rad] largest joint change of the null-space posture part
};

// One step of the hand tasks (priority 2), optionally with the posture in their null
// space (priority 3), on the Jacobian reduced by the CoM loop (docs/ik.md Sec. 4). Applies
// the arm step and the waist step that keeps the CoM on target to first order.
HandStep hand_step(const IkModel& m, IkData& d, const IkTargets& t, const Eigen::Matrix2d& G, const Vector3& com,
                   bool with_posture, const double lm[2]) {
  const model::Model& model = *m.model;
  const model::Data& md = d.model_data;
  const IkConfig& cfg = m.config;
  Eigen::Matrix<double, 2, kArmColumns> Ca;  // d CoM_xy / d arm joints
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < kArmTaskJoints; ++k)
      Ca.col(kArmTaskJoints * side + k) = md.Jcom.block<2, 1>(0, 6 + m.arm[side].joint[k]);
  const Eigen::Vector2d e_com(com.x() - t.com_x, com.y() - t.com_y);
  const Eigen::Matrix<double, 2, kArmColumns> GCa = G * Ca;
  const Eigen::Vector2d Ge = G * e_com;

  // Reduced Jacobian and residual: the waist step dw = -G (e_com + Ca da) translates each
  // point by dw (the upper body moves rigidly with the waist). Per arm the hand point's
  // rows, then the wrist point's with a pointing task: v_wrist = v_hand + w x (wrist - hand).
  HandJacobian J = HandJacobian::Zero();
  HandResidual r = HandResidual::Zero();
  bool row_on[kHandRows] = {};      // rows that carry a task (the others are zero in J and r)
  ArmVector z = ArmVector::Zero();  // posture objective of the arm joints
  bool excluded[kArmColumns];       // columns out of this step (inactive arm, joint held at a limit)
  for (int side = 0; side < 2; ++side) {
    const bool active = hand_active(t, side);
    for (int k = 0; k < kArmTaskJoints; ++k) excluded[kArmTaskJoints * side + k] = !active;
    if (!active) continue;
    const ArmChain& A = m.arm[side];
    const bool pointing = pointing_active(t, side);
    const int row = kArmRows * side;
    for (int i = 0; i < (pointing ? 6 : 3); ++i) row_on[row + i] = true;
    model::frame_jacobian(model, md, A.hand_frame, d.J);
    const Vector3 hand = frame_position(model, md, A.hand_frame);
    const Vector3 wrist = wrist_position(m, md, side);
    const Vector3 lever = wrist - hand;
    for (int k = 0; k < kArmTaskJoints; ++k) {
      const int c = kArmTaskJoints * side + k;
      const int v = 6 + A.joint[k];
      J.block<3, 1>(row, c) = d.J.block<3, 1>(0, v);
      if (pointing) J.block<3, 1>(row + 3, c) = d.J.block<3, 1>(0, v) + d.J.block<3, 1>(3, v).cross(lever);
      z[c] = d.posture[A.joint[k]] - d.q[7 + A.joint[k]];
    }
    J.block<2, kArmColumns>(row, 0) -= GCa;
    r.segment<3>(row) = -(hand - hand_target(t, side));
    r.segment<2>(row) += Ge;
    if (pointing) {
      J.block<2, kArmColumns>(row + 3, 0) -= GCa;
      r.segment<3>(row + 3) = -(wrist - wrist_target(m, t, side));
      r.segment<2>(row + 3) += Ge;
    }
  }
  // Levenberg-Marquardt with Sugihara's damping, per hand: lambda^2 = |e|^2 / 2 + bias^2
  // (e: the arm's whole residual), scaled by lm >= 1 after a rejected step (solve()).
  HandMatrix damping = HandMatrix::Zero();
  for (int side = 0; side < 2; ++side)
    damping.block<kArmRows, kArmRows>(kArmRows * side, kArmRows * side).diagonal().setConstant(
        lm[side] * (0.5 * r.segment<kArmRows>(kArmRows * side).squaredNorm() + cfg.damping * cfg.damping) + 1e-24);

  // Clamping loop (Baerlocher & Boulic 2004): a joint whose step would leave this tick's box
  // is held at the bound, and the other joints are re-solved for the rest of the residual,
  // so the step of one arm accounts for what the other one really does.
  ArmVector fixed = ArmVector::Zero();  // steps of the joints held at a bound
  ArmVector step = ArmVector::Zero(), null_step = ArmVector::Zero();
  HandJacobian Jp;
  HandMatrix AA;
  // Each arm steps for its own hand: through the CoM an arm also moves the other hand, and
  // one least-squares step over both arms would let an arm trade its own hand's accuracy
  // for the other hand's when that one cannot converge (velocity limits, an unreachable
  // target). So arm s solves J_ss d_s = r_s - J_so d_o (J_ss: the diagonal block of the
  // reduced Jacobian, J_so: the coupling through the CoM, about m_arm / M of it), the two
  // coupled by a few Jacobi sweeps, which converge by the square of that ratio each: the
  // Newton step of the pair when both hands can converge. The posture uses the full J.
  HandJacobian Jd = J;
  Jd.block<kArmRows, kArmTaskJoints>(0, kArmTaskJoints).setZero();
  Jd.block<kArmRows, kArmTaskJoints>(kArmRows, 0).setZero();
  for (int pass = 0; pass < kClampPasses; ++pass) {
    Jp = Jd;
    HandJacobian coupling = J - Jd;
    for (int c = 0; c < kArmColumns; ++c) {
      if (!excluded[c]) continue;
      Jp.col(c).setZero();
      coupling.col(c).setZero();
    }
    AA.noalias() = Jp.lazyProduct(Jp.transpose());  // coefficient-based: no blocked GEMM path
    for (int i = 0; i < kHandRows; ++i)
      if (!row_on[i]) AA(i, i) = 1.0;  // rows of J are zero
    const HandResidual rp = r - J * fixed;
    const Eigen::LLT<HandMatrix> task(AA + damping);
    // The coupling acts through the other arm's step as the box will let it be (a step
    // beyond a bound would make this arm compensate a motion that does not happen).
    step.setZero();
    ArmVector boxed = ArmVector::Zero();
    for (int sweep = 0; sweep < kCouplingSweeps; ++sweep) {
      step.noalias() = Jp.transpose() * task.solve(rp - coupling * boxed);
      for (int c = 0; c < kArmColumns; ++c) {
        if (excluded[c]) continue;
        const int j = m.arm[c / kArmTaskJoints].joint[c % kArmTaskJoints];
        const double q = d.q[7 + j];
        boxed[c] = std::fmin(std::fmax(q + step[c], d.lower[j]), d.upper[j]) - q;
      }
    }
    const double task_largest = step.cwiseAbs().maxCoeff();
    if (task_largest > cfg.max_arm_step) step *= cfg.max_arm_step / task_largest;
    bool any = false;
    for (int side = 0; side < 2; ++side) {
      if (!hand_active(t, side)) continue;
      for (int k = 0; k < kArmTaskJoints; ++k) {
        const int c = kArmTaskJoints * side + k;
        if (excluded[c]) continue;
        const int j = m.arm[side].joint[k];
        const double q = d.q[7 + j], wanted = q + step[c];
        if (wanted < d.lower[j] || wanted > d.upper[j]) {
          excluded[c] = true;
          fixed[c] = std::fmin(std::fmax(wanted, d.lower[j]), d.upper[j]) - q;
          step[c] = 0.0;
          any = true;
        }
      }
    }
    if (!any) break;
  }
  if (with_posture) {
    // z - J^T (J J^T + mu)^-1 J z over the free joints: the posture in the null space of
    // the reduced task, then scaled as a whole into the box so that no clamp breaks that.
    ArmVector zp = z;
    int active_rows = 0;
    double trace = 0.0;
    Jp = J;
    for (int c = 0; c < kArmColumns; ++c) {
      if (excluded[c]) {
        Jp.col(c).setZero();
        zp[c] = 0.0;
      }
    }
    AA.noalias() = Jp.lazyProduct(Jp.transpose());  // coefficient-based: no blocked GEMM path
    for (int i = 0; i < kHandRows; ++i) {
      if (row_on[i]) {
        ++active_rows;
        trace += AA(i, i);
      } else {
        AA(i, i) = 1.0;
      }
    }
    const double mu = kProjectorRegularization * (active_rows > 0 ? trace / active_rows : 1.0) + 1e-300;
    const Eigen::LLT<HandMatrix> projector(AA + mu * HandMatrix::Identity());
    null_step = zp - Jp.transpose() * projector.solve(Jp * zp);
    const double largest = null_step.cwiseAbs().maxCoeff();
    double scale = largest > cfg.max_posture_step ? cfg.max_posture_step / largest : 1.0;
    for (int side = 0; side < 2; ++side) {
      if (!hand_active(t, side)) continue;
      for (int k = 0; k < kArmTaskJoints; ++k) {
        const int c = kArmTaskJoints * side + k;
        if (excluded[c] || null_step[c] == 0.0) continue;
        const int j = m.arm[side].joint[k];
        const double after_task = d.q[7 + j] + step[c];
        const double room = null_step[c] > 0.0 ? d.upper[j] - after_task : d.lower[j] - after_task;
        scale = std::fmin(scale, std::fmax(room / null_step[c], 0.0));
      }
    }
    null_step *= scale;
  }

  ArmVector applied = ArmVector::Zero();
  for (int side = 0; side < 2; ++side) {
    if (!hand_active(t, side)) continue;
    for (int k = 0; k < kArmTaskJoints; ++k) {
      const int c = kArmTaskJoints * side + k;
      const int j = m.arm[side].joint[k];
      const double before = d.q[7 + j];
      const double after = clamp_joint(m, d, j, before + fixed[c] + step[c] + null_step[c]);
      d.q[7 + j] = after;
      applied[c] = after - before;
    }
  }
  const Eigen::Vector2d dw = -(Ge + GCa * applied);
  d.q[0] += dw.x();
  d.q[1] += dw.y();
  HandStep out;
  const ArmVector task_step = fixed + step;
  for (int side = 0; side < 2; ++side)
    out.task[side] = task_step.segment<kArmTaskJoints>(kArmTaskJoints * side).cwiseAbs().maxCoeff();
  out.posture = null_step.cwiseAbs().maxCoeff();
  return out;
}

// Rank of a condition for the return value (ik.hpp): priority 1 before priority 2.
int severity(IkStatus s) {
  switch (s) {
    case IkStatus::invalid_model: return 0;
    case IkStatus::invalid_input: return 1;
    case IkStatus::leg_out_of_reach: return 2;
    case IkStatus::joint_limit_clamped: return 3;
    case IkStatus::velocity_limited: return 4;
    case IkStatus::com_not_converged: return 5;
    case IkStatus::hand_not_converged: return 6;
    case IkStatus::ok: return 7;
  }
  return 7;
}

double rotation_angle(const Matrix3& target, const Matrix3& actual) {
  const Matrix3 M = target.transpose() * actual;
  const Vector3 vee(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
  return std::atan2(0.5 * vee.norm(), 0.5 * (M.trace() - 1.0));
}

}  // namespace

IkStatus init_model(const model::Model& model, const IkConfig& config, IkModel& out) {
  out = IkModel{};
  out.model = &model;
  out.config = config;
  static_assert(model::kMaxJoints <= 32, "IkData's clamp masks have one bit per joint");
  if (!config_ok(config)) return IkStatus::invalid_model;
  for (int side = 0; side < 2; ++side) {
    if (!init_leg(model, side, out.leg[side])) return IkStatus::invalid_model;
    for (int k = 0; k < kLegJoints; ++k) out.is_leg_joint[out.leg[side].joint[k]] = true;
  }
  for (int side = 0; side < 2; ++side)
    if (!init_arm(model, side, out.is_leg_joint, out.arm[side])) return IkStatus::invalid_model;
  for (int j = 0; j < model.n_joints; ++j) out.lower_limit[j] = model.lower_limit[j], out.upper_limit[j] = model.upper_limit[j];
  const int roll_left = model::find_joint(model, "LARM_JOINT1"), roll_right = model::find_joint(model, "RARM_JOINT1");
  if (roll_left >= 0) out.lower_limit[roll_left] = std::fmax(out.lower_limit[roll_left], -config.shoulder_roll_inward);
  if (roll_right >= 0) out.upper_limit[roll_right] = std::fmin(out.upper_limit[roll_right], config.shoulder_roll_inward);
  for (int j = 0; j < model.n_joints; ++j)
    if (!(out.lower_limit[j] <= out.upper_limit[j])) return IkStatus::invalid_model;  // an inward limit beyond the outer one
  out.chest[0] = model::find_joint(model, "CHEST_JOINT0");
  out.chest[1] = model::find_joint(model, "CHEST_JOINT1");
  out.head[0] = model::find_joint(model, "HEAD_JOINT0");
  out.head[1] = model::find_joint(model, "HEAD_JOINT1");
  out.valid = true;
  return IkStatus::ok;
}

// Closed-form leg (docs/ik.md Sec. 2). Body 5 (ankle roll) has orientation
//   R5 = Rw Rz(q0) Rx(q1) Ry(q2 + q3 + q4) Rx(q5)
// and the ankle A = H + Rw Rz(q0) Rx(q1) Ry(q2) v(q3), v(q3) = t + Ry(q3) s, H the hip. In
// the ankle frame the hip-to-ankle vector is r = R5^T (A - H) = Rx(-q5) Ry(-(q3 + q4)) v(q3):
// |r| gives the knee, the (y, z) part of r the ankle roll (Rx leaves v_y = t_y + s_y, the
// offset along the pitch axes, unchanged), the (x, z) part the ankle pitch, and
// Rz(q0) Rx(q1) Ry(q2) = Rw^T R5 Rx(q5)^T Ry(q3 + q4)^T the hip angles (yaw-roll-pitch).
bool solve_leg(const IkModel& m, int side, const Eigen::Vector3d& waist_p, const Eigen::Matrix3d& waist_R,
               const Pose& sole, double q[kLegJoints]) {
  const LegChain& L = m.leg[side];
  const Matrix3 R5 = sole.R * L.sole_rotation.transpose();
  const Vector3 ankle = sole.p - R5 * L.sole_translation;
  const Vector3 hip = waist_p + waist_R * L.hip;
  Vector3 r = R5.transpose() * (ankle - hip);
  bool reached = true;
  double k = (r.squaredNorm() - L.knee_c) / (2.0 * L.knee_rho);  // cos(q3 - phi)
  if (k > 1.0) {
    k = 1.0;
    reached = false;
  } else if (k < -1.0) {
    k = -1.0;
    reached = false;
  }
  const double q3 = wrap(L.knee_phi + L.knee_branch * std::acos(k));
  const Vector3 v = hip_to_ankle(L, q3);
  if (!reached) {  // nearest: the ankle on the hip-ankle line at the reachable distance
    const double n = r.norm();
    if (n > 1e-12) {
      r *= v.norm() / n;
    } else {
      r = v;
    }
  }
  const double d = v.y();
  double m2 = r.y() * r.y() + r.z() * r.z() - d * d;  // w_z^2, w = Ry(-(q3 + q4)) v
  if (m2 < 0.0) {
    m2 = 0.0;
    reached = false;
  }
  const double wz = L.ankle_z_sign * std::sqrt(m2);
  const double q5 = wrap(std::atan2(wz, d) - std::atan2(r.z(), r.y()));     // angle of (y, z): w minus r
  const double q34 = wrap(std::atan2(wz, r.x()) - std::atan2(v.z(), v.x()));  // angle of (x, z): w minus v
  const double q4 = wrap(q34 - q3);
  const Matrix3 M = waist_R.transpose() * R5 * rot_x(q5).transpose() * rot_y(q34).transpose();
  // M = Rz(a) Rx(b) Ry(c): M(2,1) = sin b, M(0,1) = -sin a cos b, M(1,1) = cos a cos b,
  // M(2,0) = -cos b sin c, M(2,2) = cos b cos c; |b| < pi / 2 (hip roll).
  q[0] = std::atan2(-M(0, 1), M(1, 1));
  q[1] = std::atan2(M(2, 1), std::hypot(M(0, 1), M(1, 1)));
  q[2] = std::atan2(-M(2, 0), M(2, 2));
  q[3] = q3;
  q[4] = q4;
  q[5] = q5;
  return reached;
}

IkStatus solve(const IkModel& m, IkData& d, const IkTargets& t, const model::ConfigVector& q_prev, double dt,
               model::ConfigVector& q_out) {
  d.iterations = 0;
  d.com_iterations = 0;
  d.com_error = 0.0;
  for (int side = 0; side < 2; ++side) {
    d.foot_position_error[side] = 0.0;
    d.foot_rotation_error[side] = 0.0;
    d.hand_error[side] = 0.0;
    d.hand_axis_error[side] = 0.0;
    d.leg_reached[side] = true;
  }
  d.position_clamped = 0;
  d.velocity_clamped = 0;
  if (!m.valid || m.model == nullptr) {
    q_out = q_prev;
    d.events = event_bit(IkStatus::invalid_model);
    return IkStatus::invalid_model;
  }
  const model::Model& model = *m.model;
  if (!inputs_ok(model, t, q_prev, dt)) {
    q_out = q_prev;
    d.events = event_bit(IkStatus::invalid_input);
    return IkStatus::invalid_input;
  }
  const IkConfig& cfg = m.config;
  d.q_seed = q_prev;  // q_out may alias q_prev
  d.q = q_prev;

  // This tick's box and posture objective.
  for (int j = 0; j < model.n_joints; ++j) {
    const double q0 = d.q_seed[7 + j];
    double lo = m.lower_limit[j], hi = m.upper_limit[j];
    if (dt > 0.0) {
      const double reach = model.velocity_limit[j] * dt;
      lo = std::fmax(lo, q0 - reach);
      hi = std::fmin(hi, q0 + reach);
      if (lo > hi) lo = hi = q0 > m.upper_limit[j] ? m.upper_limit[j] : m.lower_limit[j];  // position wins
    }
    d.lower[j] = lo;
    d.upper[j] = hi;
    d.posture[j] = t.posture != nullptr ? t.posture[j] : q0;
  }

  // Base: orientation and height given (priority 1), x, y from the seed.
  Eigen::Quaterniond quat(t.waist_R);
  quat.normalize();
  d.q[2] = t.waist_z;
  d.q[3] = quat.x();
  d.q[4] = quat.y();
  d.q[5] = quat.z();
  d.q[6] = quat.w();
  const Matrix3 waist_R = model::base_rotation(d.q);  // the rotation forward kinematics will use

  // Priority 3 for the joints no higher task uses; the arms of active hand tasks start at
  // the seed (inside the box).
  for (int j = 0; j < model.n_joints; ++j) {
    if (m.is_leg_joint[j]) continue;
    d.q[7 + j] = clamp_joint(m, d, j, d.posture[j]);
  }
  const bool hands = t.left_hand_active || t.right_hand_active;
  for (int side = 0; side < 2; ++side) {
    if (!hand_active(t, side)) continue;
    for (int k = 0; k < kArmTaskJoints; ++k) {
      const int j = m.arm[side].joint[k];
      const std::uint32_t bit = std::uint32_t{1} << j;
      d.position_clamped &= ~bit;
      d.velocity_clamped &= ~bit;
      d.q[7 + j] = clamp_joint(m, d, j, d.q_seed[7 + j]);
    }
  }

  Vector3 com = Vector3::Zero();
  const double tolerance2 = cfg.hand_tolerance * cfg.hand_tolerance;
  Eigen::Matrix2d G = Eigen::Matrix2d::Identity();
  bool have_G = false;
  bool evaluated = false;
  // Phase 1: hand tasks and the CoM together (docs/ik.md Sec. 4): the first
  // posture_iterations also step the posture in the null space, then task-only
  // Levenberg-Marquardt steps until the hands and the CoM are within tolerance or the
  // task step stalls (an unreachable target).
  if (hands) {
    HandStep last;
    bool last_had_posture = false;
    double lm[2] = {1.0, 1.0};  // Levenberg-Marquardt multipliers of the damping, per hand
    double previous_merit[2] = {HUGE_VAL, HUGE_VAL};
    int no_progress[2] = {0, 0};
    int posture_steps = 0;
    for (int it = 0;; ++it) {
      evaluate(m, d, t, waist_R, true, com);
      double merit[2] = {hand_merit(m, d, t, kRight), hand_merit(m, d, t, kLeft)};
      // LM step acceptance: a task step that made a hand clearly worse is undone (the whole
      // configuration, so that the state stays one that was evaluated) and that hand's
      // damping raised; an accepted step lowers it. Small increases (the coupling through
      // the CoM while the other arm moves, a plateau at the velocity limits) are accepted.
      bool retry = false;
      if (!last_had_posture) {
        for (int side = 0; side < 2; ++side) {
          if (last.task[side] > cfg.arm_step_tolerance && merit[side] > kRejectRatio * previous_merit[side] &&
              previous_merit[side] > tolerance2) {
            lm[side] = std::fmin(lm[side] * 10.0, 1e8);
            retry = true;
          }
        }
        for (int side = 0; side < 2 && !retry; ++side) lm[side] = std::fmax(lm[side] * 0.1, 1.0);
        // Progress of each unconverged hand: a failed or a barely useful step counts
        // against it (a hand held by the limits oscillates between bounds without gain).
        for (int side = 0; side < 2; ++side) {
          if (!hand_active(t, side) || previous_merit[side] <= tolerance2 || previous_merit[side] == HUGE_VAL) continue;
          if (retry || merit[side] > kProgressRatio * previous_merit[side]) {
            ++no_progress[side];
          } else {
            no_progress[side] = 0;
          }
        }
      }
      if (retry) {
        d.q = d.q_saved;
        evaluate(m, d, t, waist_R, true, com);
        merit[kRight] = previous_merit[kRight];
        merit[kLeft] = previous_merit[kLeft];
      }
      evaluated = true;
      G = com_waist_inverse(m, d);  // exact Newton on the waist: the arms change the legs' CoM share
      have_G = true;
      const bool posture_on =
          posture_steps < cfg.posture_iterations && last.posture > cfg.arm_step_tolerance && !retry;
      // A hand is done when within tolerance, or stalled: its arm's last task step below
      // arm_step_tolerance, or kStallSteps steps without progress (unreachable, or held by
      // the limits). With a stalled hand the arms still move a little at every step, so
      // the CoM is left to phase 2 rather than waited for here.
      bool hands_done = true, stalled = false;
      for (int side = 0; side < 2; ++side) {
        if (!hand_active(t, side) || merit[side] <= tolerance2) continue;
        if (last.task[side] <= cfg.arm_step_tolerance || no_progress[side] >= kStallSteps) {
          stalled = true;
        } else {
          hands_done = false;
        }
      }
      if ((hands_done && !posture_on && (stalled || d.com_error <= cfg.com_tolerance)) || it >= cfg.max_iterations)
        break;
      d.q_saved = d.q;
      previous_merit[kRight] = merit[kRight];
      previous_merit[kLeft] = merit[kLeft];
      last = hand_step(m, d, t, G, com, posture_on, lm);
      last_had_posture = posture_on;
      if (posture_on) {
        ++posture_steps;
      } else {
        last.posture = 0.0;
      }
      d.iterations = it + 1;
    }
  }
  // Phase 2: the CoM loop on the waist x, y alone (arms fixed), so priority 1 ends exact
  // whatever the hand tasks did. Newton with the Jacobian of the first iterate, updated by
  // Broyden's rank-one formula (the leg configuration changes with the waist).
  Eigen::Matrix2d Jw = Eigen::Matrix2d::Identity();
  Eigen::Vector2d previous_e = Eigen::Vector2d::Zero(), previous_w = Eigen::Vector2d::Zero();
  for (int it = 0;; ++it) {
    if (!evaluated) evaluate(m, d, t, waist_R, false, com);
    evaluated = false;
    const Eigen::Vector2d e(com.x() - t.com_x, com.y() - t.com_y);
    const Eigen::Vector2d w(d.q[0], d.q[1]);
    if (d.com_error <= cfg.com_tolerance || it >= cfg.max_com_iterations) break;
    if (!have_G) {
      model::jacobian_center_of_mass_from_kinematics(model, d.model_data);
      G = com_waist_inverse(m, d);
      have_G = true;
      Jw = d.com_waist_jacobian;
    } else if (it == 0) {
      Jw = d.com_waist_jacobian;
    } else {
      const Eigen::Vector2d dw = w - previous_w, de = e - previous_e;
      const double n2 = dw.squaredNorm();
      if (n2 > 0.0) {
        const Eigen::Matrix2d updated = Jw + (de - Jw * dw) * dw.transpose() / n2;
        if (std::fabs(updated.determinant()) > 1e-3) {
          Jw = updated;
          G = Jw.inverse();
        }
      }
    }
    previous_e = e;
    previous_w = w;
    const Eigen::Vector2d step = -(G * e);
    d.q[0] += step.x();
    d.q[1] += step.y();
    d.com_iterations = it + 1;
  }

  // Errors of q (forward kinematics of d.q is in d.model_data).
  const model::Data& md = d.model_data;
  IkStatus status = IkStatus::ok;
  std::uint16_t events = 0;
  const auto raise = [&](IkStatus s) {
    events |= event_bit(s);
    if (status == IkStatus::ok || severity(s) < severity(status)) status = s;
  };
  std::uint32_t leg_bits = 0;
  for (int side = 0; side < 2; ++side) {
    const LegChain& L = m.leg[side];
    const Pose& target = sole_target(t, side);
    const int b = model.frame_body[L.sole_frame];
    d.foot_position_error[side] = (frame_position(model, md, L.sole_frame) - target.p).norm();
    d.foot_rotation_error[side] = rotation_angle(target.R, md.oR[b] * model.frame_rotation[L.sole_frame]);
    if (!d.leg_reached[side]) raise(IkStatus::leg_out_of_reach);
    for (int k = 0; k < kLegJoints; ++k) leg_bits |= std::uint32_t{1} << L.joint[k];
  }
  if (d.position_clamped & leg_bits) raise(IkStatus::joint_limit_clamped);
  if (d.velocity_clamped & leg_bits) raise(IkStatus::velocity_limited);
  if (d.com_error > cfg.com_tolerance) raise(IkStatus::com_not_converged);
  for (int side = 0; side < 2; ++side) {
    if (!hand_active(t, side)) continue;
    d.hand_error[side] = (frame_position(model, md, m.arm[side].hand_frame) - hand_target(t, side)).norm();
    if (d.hand_error[side] > cfg.hand_tolerance) raise(IkStatus::hand_not_converged);
    if (!pointing_active(t, side)) continue;
    const Vector3 axis = frame_position(model, md, m.arm[side].hand_frame) - wrist_position(m, md, side);
    d.hand_axis_error[side] = std::atan2(axis.cross(pointing_target(t, side)).norm(), axis.dot(pointing_target(t, side)));
    if ((wrist_position(m, md, side) - wrist_target(m, t, side)).norm() > cfg.hand_tolerance)
      raise(IkStatus::hand_not_converged);
  }
  // The arms of the hand tasks: held at a bound of the box at the end (the clamping loop
  // puts them there exactly, so clamp_joint() does not see every one).
  for (int side = 0; side < 2; ++side) {
    if (!hand_active(t, side)) continue;
    for (int j : m.arm[side].joint) {
      const std::uint32_t bit = std::uint32_t{1} << j;
      d.position_clamped &= ~bit;
      d.velocity_clamped &= ~bit;
      const double qj = d.q[7 + j];
      if (qj == m.lower_limit[j] || qj == m.upper_limit[j]) {
        d.position_clamped |= bit;
      } else if (dt > 0.0 && (qj == d.lower[j] || qj == d.upper[j])) {
        d.velocity_clamped |= bit;
      }
    }
  }
  // Clamps of the other joints (posture, arms) are events, not failures of priority 1.
  if (d.position_clamped & ~leg_bits) events |= event_bit(IkStatus::joint_limit_clamped);
  if (d.velocity_clamped & ~leg_bits) events |= event_bit(IkStatus::velocity_limited);
  d.events = events;
  q_out = d.q;
  return status;
}

}  // namespace walkreach::ik
