// Servos of the simulator (docs/sim.md "Servo model"): the servo parameters, the target
// ramp of set_targets() and set_enabled(), and the ODE motor rows each step.
#include <algorithm>
#include <cmath>

#include "sim/simulation_impl.hpp"

namespace walkreach::sim {
namespace {

constexpr double kCoulombVelocityBand = 0.02;  // [rad/s] below: Coulomb friction as implicit viscous (stiction)

}  // namespace

// Per driven joint: SimConfig::servos, its unset torque limit, viscous and Coulomb friction
// from the URDF (<limit effort>, <dynamics damping friction>).
void Simulation::configure_servos() {
  const std::size_t nj = joint_map_.size();
  servo_ = config_.servos.empty() ? std::vector<ServoParams>(nj) : config_.servos;
  for (std::size_t i = 0; i < nj; ++i) {
    const Joint& j = robot_.joints[static_cast<std::size_t>(joint_map_[i])];
    if (!(servo_[i].torque_limit > 0.0)) servo_[i].torque_limit = j.effort > 0.0 ? j.effort : 1e9;
    if (!(servo_[i].viscous > 0.0)) servo_[i].viscous = j.damping;
    if (!(servo_[i].coulomb > 0.0)) servo_[i].coulomb = j.friction;
  }
}

void Simulation::set_targets(const double* q_ref, double ramp_s) {
  const std::size_t nj = joint_map_.size();
  for (std::size_t i = 0; i < nj; ++i) {
    // start the new ramp where the servo target is now
    q_start_[i] = sensors_.q_ref[i];
    q_goal_[i] = enabled_ ? q_ref[i] : q_start_[i];
  }
  ramp_start_ = sensors_.time;
  ramp_duration_ = std::max(ramp_s, 0.0);
}

void Simulation::set_enabled(bool enabled) {
  if (enabled == enabled_) return;
  enabled_ = enabled;
  if (!enabled_) {
    for (std::size_t i = 0; i < joint_map_.size(); ++i) q_start_[i] = q_goal_[i] = sensors_.q[i];
    ramp_duration_ = 0.0;
  }
}

void Simulation::update_servos() {
  Impl& m = *impl_;
  const double h = config_.physics_dt;
  const double t_next = sensors_.time + h;
  const double s = ramp_duration_ > 0.0 ? std::clamp((t_next - ramp_start_) / ramp_duration_, 0.0, 1.0) : 1.0;
  // the step [t, t + h] lies inside the ramp: feed its slope forward (half a step of margin
  // against rounding of the step times)
  const bool ramping = ramp_duration_ > 0.0 && (sensors_.time - ramp_start_) < ramp_duration_ - 0.5 * h;
  for (std::size_t i = 0; i < joint_map_.size(); ++i) {
    const ServoParams& p = servo_[i];
    const std::size_t ji = static_cast<std::size_t>(joint_map_[i]);
    double q_ref = q_start_[i] + s * (q_goal_[i] - q_start_[i]);       // target at t + h
    double dq_ref = ramping ? (q_goal_[i] - q_start_[i]) / ramp_duration_ : 0.0;
    const double q = sensors_.q[i], dq = sensors_.dq[i];
    // The drive's software position limits (CiA 402 0x607D): the target is clamped to the
    // URDF range, so a servo never pushes into its joint stop at rest.
    const Joint& rj = robot_.joints[ji];
    const bool limited = rj.kind != Joint::Kind::continuous && rj.upper > rj.lower;
    if (limited && (q_ref < rj.lower || q_ref > rj.upper)) {
      q_ref = std::clamp(q_ref, rj.lower, rj.upper);
      dq_ref = 0.0;
    }
    // At a stop ODE applies the motor's force limit as a constant torque into the stop, so
    // the row must be bounded there (an unbounded row would apply an infinite torque).
    const double band = 0.01 + 2.0 * std::fabs(dq) * h;  // [rad] or [m]
    const bool near_stop = limited && (q <= rj.lower + band || q >= rj.upper - band);
    // Implicit PD (Tan, Liu, Turk, "Stable proportional-derivative controllers", IEEE CGA 2011)
    // with reflected rotor inertia J_a, through ODE's motor row: J v+ = v_motor - CFM * tau,
    // i.e. tau = D (v_motor - dq+), D = 1 / CFM:
    //   tau = kp (q_ref - q - h dq+) + kd (dq_ref - dq+) - b dq+ - J_a (dq+ - dq) / h
    const double ja = p.rotor_inertia;
    double D = h * p.kp + p.kd + p.viscous + ja / h;
    double friction = 0.0;
    if (p.coulomb > 0.0) {
      if (std::fabs(dq) < kCoulombVelocityBand) D += p.coulomb / kCoulombVelocityBand;  // stiction band, implicit
      else friction = dq > 0 ? -p.coulomb : p.coulomb;                                  // sliding, explicit
    }
    const double v_motor = D > 0.0 ? (p.kp * (q_ref - q) + p.kd * dq_ref + ja / h * dq) / D : 0.0;
    dJointID j = m.joints[ji];
    const bool passive = !(D > 0.0);  // no gains, no rotor, no friction: a free joint
    const bool unbounded = config_.unbounded_servo_rows && !m.bounded[i] && !near_stop;
    const double fmax = passive ? 0.0 : (unbounded ? dInfinity : p.torque_limit);
    const double cfm = passive ? config_.joint_cfm : 1.0 / D;
    if (m.slot[ji] == 3) {  // ball compound axis k: the row along b_k, scaled by |b_k| (BallCompound)
      const BallCompound& bc = m.balls[static_cast<std::size_t>(m.ball_of[ji])];
      const int k = m.ball_axis[ji];
      const Eigen::Vector3d& b = bc.b_pre[k];
      const double nb = b.norm();
      const int group = dParamGroup * k;
      dJointSetAMotorAxis(bc.motor, k, 0, b.x(), b.y(), b.z());
      dJointSetAMotorAngle(bc.motor, k, bc.q_pre[k]);  // for the stops (a redone step: the saved state's)
      dJointSetAMotorParam(bc.motor, dParamVel + group, passive ? 0.0 : v_motor / nb);
      dJointSetAMotorParam(bc.motor, dParamFMax + group, fmax * nb);
      dJointSetAMotorParam(bc.motor, dParamCFM + group, cfm / (nb * nb));
    } else if (m.slot[ji] == 1) {  // universal axis 1 (b's axis): like a hinge on the child
      dJointSetUniversalParam(j, dParamVel, passive ? 0.0 : v_motor);
      dJointSetUniversalParam(j, dParamFMax, fmax);
      dJointSetUniversalParam(j, dParamCFM, cfm);
    } else if (m.slot[ji] == 2) {  // universal axis 2 (a's axis)
      dJointSetUniversalParam(j, dParamVel2, passive ? 0.0 : v_motor);
      dJointSetUniversalParam(j, dParamFMax2, fmax);
      dJointSetUniversalParam(j, dParamCFM2, cfm);
    } else if (dJointGetType(j) == dJointTypeSlider) {
      dJointSetSliderParam(j, dParamVel, passive ? 0.0 : v_motor);
      dJointSetSliderParam(j, dParamFMax, fmax);
      dJointSetSliderParam(j, dParamCFM, cfm);
      if (friction != 0.0) dJointAddSliderForce(j, friction);
    } else {
      dJointSetHingeParam(j, dParamVel, passive ? 0.0 : v_motor);
      dJointSetHingeParam(j, dParamFMax, fmax);
      dJointSetHingeParam(j, dParamCFM, cfm);
      if (friction != 0.0) dJointAddHingeTorque(j, friction);
    }
    m.friction_torque[ji] = friction;
  }
  // explicit Coulomb torques of universal joints: both axes in one call (torque on body1 = child)
  for (std::size_t ji = 0; ji < robot_.joints.size(); ++ji) {
    if (m.slot[ji] != 1) continue;
    const std::size_t ja = static_cast<std::size_t>(robot_.bodies[static_cast<std::size_t>(robot_.joints[ji].parent_body)].joint);
    const double fb = m.friction_torque[ji], fa = m.friction_torque[ja];
    if (fb != 0.0 || fa != 0.0) dJointAddUniversalTorques(m.joints[ji], fb, fa);
  }
  // ... and of ball compounds: the generalized torque tau_k is the torque tau_k b_k on the child
  for (const BallCompound& bc : m.balls) {
    double t[3];
    for (int k = 0; k < 3; ++k) t[k] = m.friction_torque[static_cast<std::size_t>(bc.joint[k])] * bc.b_pre[k].norm();
    if (t[0] != 0.0 || t[1] != 0.0 || t[2] != 0.0) dJointAddAMotorTorques(bc.motor, t[0], t[1], t[2]);
  }
}

}  // namespace walkreach::sim
