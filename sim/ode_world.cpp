// The ODE world of the simulator: its parameters, one ODE body per owner body (lumped
// links ride on their owner's), and the joints: hinges, sliders, universal joints for the
// compound pairs and ball joints with an angular motor for the compound triples
// (docs/sim.md "Model", "Speed").
#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "sim/simulation_impl.hpp"

namespace walkreach::sim {
namespace {

double signed_angle(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& axis) {
  return std::atan2(axis.dot(from.cross(to)), from.dot(to));
}

void init_ode_once() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  dAllocateODEDataForThread(dAllocateMaskAll);
}

}  // namespace

// Joint angles, rates, axes and dual basis of a ball compound from the two ODE bodies.
void ball_geometry(BallCompound& c, dBodyID parent, dBodyID child) {
  const Eigen::Matrix3d F = rotation_of(parent) * c.frame_in_parent;
  const Eigen::Matrix3d R = F.transpose() * rotation_of(child);
  const Eigen::Vector3d a1 = c.u[0], a3 = R * c.u[2];
  const Eigen::Vector3d a2 = (c.sign2 * a1.cross(a3)).normalized();
  c.q[0] = signed_angle(c.u[1], a2, a1);
  const Eigen::Vector3d u3_before = Eigen::AngleAxisd(c.q[0], a1) * c.u[2];  // a3 with q2 = 0
  c.q[1] = signed_angle(u3_before, a3, a2);
  c.q[2] = signed_angle(a2, R * c.u[1], a3);
  Eigen::Matrix3d A;
  A.col(0) = F * a1;
  A.col(1) = F * a2;
  A.col(2) = F * a3;
  const Eigen::Matrix3d B = A.inverse().transpose();  // columns: the dual basis
  const Eigen::Vector3d w = v3(dBodyGetAngularVel(child)) - v3(dBodyGetAngularVel(parent));
  for (int k = 0; k < 3; ++k) {
    c.a[k] = A.col(k);
    c.b[k] = B.col(k);
    c.dq[k] = c.b[k].dot(w);
  }
}

void Simulation::create_world() {
  Impl& m = *impl_;
  init_ode_once();
  dRandSetSeed(0);  // QuickStep reorders constraints with ODE's generator: fixed seed, deterministic
  m.world = dWorldCreate();
  dWorldSetGravity(m.world, 0, 0, -config_.gravity);
  dWorldSetERP(m.world, config_.joint_erp);
  dWorldSetCFM(m.world, config_.joint_cfm);
  dWorldSetQuickStepNumIterations(m.world, config_.quick_iterations);
  dWorldSetQuickStepW(m.world, config_.quick_sor);
  dWorldSetAutoDisableFlag(m.world, 0);
  dWorldSetContactSurfaceLayer(m.world, 0.0);
  dWorldSetContactMaxCorrectingVel(m.world, dInfinity);
}

// Mass, CoM and inertia of the lumped body; ODE body position = CoM, rotation = link frame.
void Simulation::create_bodies() {
  Impl& m = *impl_;
  const std::size_t nb = robot_.bodies.size();
  m.bodies.assign(nb, nullptr);
  for (std::size_t i = 0; i < nb; ++i) {
    if (m.owner[i] != static_cast<int>(i)) continue;  // lumped: after its owner exists
    const Body& b = m.lumped[i];
    dBodyID body = dBodyCreate(m.world);
    dMass mass;
    dMassSetZero(&mass);
    dMassSetParameters(&mass, b.mass, 0, 0, 0, b.inertia(0, 0), b.inertia(1, 1), b.inertia(2, 2), b.inertia(0, 1),
                       b.inertia(0, 2), b.inertia(1, 2));
    dBodySetMass(body, &mass);
    const Eigen::Isometry3d& link = body_poses_[i];
    const Eigen::Vector3d c = link * b.com;  // ODE body position = CoM
    dBodySetPosition(body, c.x(), c.y(), c.z());
    dMatrix3 r;
    to_ode(link.linear(), r);
    dBodySetRotation(body, r);
    m.bodies[i] = body;
    for (std::size_t k = 0; k < nb; ++k)
      if (m.owner[k] == static_cast<int>(i) && k != i) m.bodies[k] = nullptr;
    mass_ += b.mass;
    add_collision_shapes(i);
  }
}

// Joint frames from the creation posture; ODE angle 0 is the creation posture, so the
// stops are relative to it (docs/sim.md "Model").
void Simulation::create_joints() {
  Impl& m = *impl_;
  m.joints.resize(robot_.joints.size());
  m.joint_fb.resize(robot_.joints.size());
  for (std::size_t ji = 0; ji < robot_.joints.size(); ++ji) {
    const Joint& j = robot_.joints[ji];
    const Eigen::Isometry3d jf = body_poses_[static_cast<std::size_t>(j.parent_body)] * j.origin;
    const Eigen::Vector3d anchor = jf.translation();
    const Eigen::Vector3d axis = jf.linear() * j.axis;
    dBodyID child = m.bodies[static_cast<std::size_t>(m.ode_child[ji])];
    dBodyID parent = m.bodies[static_cast<std::size_t>(m.ode_parent[ji])];
    dJointID joint;
    const double q0 = m.q0[ji];
    if (m.slot[ji] == 2) continue;  // created with its partner (slot 1), which comes later
    if (m.slot[ji] == 3) {  // ball compound: created at its first joint (the parent side)
      BallCompound& bc = m.balls[static_cast<std::size_t>(m.ball_of[ji])];
      if (bc.joint[0] != static_cast<int>(ji)) continue;
      dBodyID c = m.bodies[static_cast<std::size_t>(bc.child)], p = m.bodies[static_cast<std::size_t>(bc.parent)];
      bc.ball = dJointCreateBall(m.world, nullptr);
      dJointAttach(bc.ball, c, p);
      dJointSetBallAnchor(bc.ball, anchor.x(), anchor.y(), anchor.z());
      bc.motor = dJointCreateAMotor(m.world, nullptr);
      dJointAttach(bc.motor, c, p);  // body1 = child: rates and torques of the child
      dJointSetAMotorMode(bc.motor, dAMotorUser);
      dJointSetAMotorNumAxes(bc.motor, 3);
      dJointSetFeedback(bc.motor, &bc.feedback);
      ball_geometry(bc, p, c);
      for (int k = 0; k < 3; ++k) {
        const std::size_t jk = static_cast<std::size_t>(bc.joint[k]);
        if (std::fabs(bc.q[k] - m.q0[jk]) > 1e-9)
          throw std::runtime_error("ball compound " + robot_.joints[jk].name + ": angle extraction disagrees with the posture");
        m.joints[jk] = bc.motor;
        const Joint& rj = robot_.joints[jk];
        if (rj.kind == Joint::Kind::revolute && rj.upper > rj.lower) {  // stops on the absolute angle
          dJointSetAMotorParam(bc.motor, dParamHiStop + dParamGroup * k, std::min(rj.upper, M_PI));
          dJointSetAMotorParam(bc.motor, dParamLoStop + dParamGroup * k, std::max(rj.lower, -M_PI));
        }
      }
      continue;
    }
    if (m.slot[ji] == 1) {
      // universal: body1 = b's child with axis 1 = b's axis; body2 = a's parent with axis 2 = a's axis
      const std::size_t ja = static_cast<std::size_t>(robot_.bodies[static_cast<std::size_t>(j.parent_body)].joint);
      const Joint& a = robot_.joints[ja];
      const Eigen::Vector3d axis_a =
          (body_poses_[static_cast<std::size_t>(a.parent_body)] * a.origin).linear() * a.axis;
      joint = dJointCreateUniversal(m.world, nullptr);
      dJointAttach(joint, child, parent);
      dJointSetUniversalAnchor(joint, anchor.x(), anchor.y(), anchor.z());
      // Setting one axis while the other still has its default direction can make them
      // parallel for a moment; ODE then reports a zero vector. Silence that, set both.
      dMessageFunction* handler = dGetMessageHandler();
      dSetMessageHandler([](int, const char*, va_list) {});
      dJointSetUniversalAxis1(joint, axis.x(), axis.y(), axis.z());
      dJointSetUniversalAxis2(joint, axis_a.x(), axis_a.y(), axis_a.z());
      dJointSetUniversalAxis1(joint, axis.x(), axis.y(), axis.z());
      dSetMessageHandler(handler);
      // angle 1 = q_b - q0_b, angle 2 = q_a - q0_a (both: the child against the parent; checked
      // against hinges in sim_builder_test)
      if (j.kind == Joint::Kind::revolute && j.upper > j.lower) {
        dJointSetUniversalParam(joint, dParamLoStop, std::max(j.lower - q0, -M_PI));
        dJointSetUniversalParam(joint, dParamHiStop, std::min(j.upper - q0, M_PI));
      }
      if (a.kind == Joint::Kind::revolute && a.upper > a.lower) {
        const double qa0 = m.q0[ja];
        dJointSetUniversalParam(joint, dParamLoStop2, std::max(a.lower - qa0, -M_PI));
        dJointSetUniversalParam(joint, dParamHiStop2, std::min(a.upper - qa0, M_PI));
      }
      dJointSetFeedback(joint, &m.joint_fb[ji]);
      m.joints[ji] = m.joints[ja] = joint;
      continue;
    }
    if (j.kind == Joint::Kind::prismatic) {
      joint = dJointCreateSlider(m.world, nullptr);
      dJointAttach(joint, child, parent);
      dJointSetSliderAxis(joint, axis.x(), axis.y(), axis.z());
      if (j.upper > j.lower) {
        dJointSetSliderParam(joint, dParamLoStop, j.lower - q0);
        dJointSetSliderParam(joint, dParamHiStop, j.upper - q0);
      }
    } else {
      joint = dJointCreateHinge(m.world, nullptr);
      dJointAttach(joint, child, parent);  // body1 = child: the hinge angle is the child's rotation
      dJointSetHingeAnchor(joint, anchor.x(), anchor.y(), anchor.z());
      dJointSetHingeAxis(joint, axis.x(), axis.y(), axis.z());
      if (j.kind == Joint::Kind::revolute && j.upper > j.lower) {
        // ODE stops are relative to the creation posture and must lie in [-pi, pi]
        const double lo = std::max(j.lower - q0, -M_PI), hi = std::min(j.upper - q0, M_PI);
        if (lo < hi) {
          dJointSetHingeParam(joint, dParamLoStop, lo);
          dJointSetHingeParam(joint, dParamHiStop, hi);
        }
      }
    }
    dJointSetFeedback(joint, &m.joint_fb[ji]);
    m.joints[ji] = joint;
  }

  if (config_.fixed_root) {
    dJointID weld = dJointCreateFixed(m.world, nullptr);
    dJointAttach(weld, m.bodies[0], nullptr);
    dJointSetFixed(weld);
  }
}

}  // namespace walkreach::sim
