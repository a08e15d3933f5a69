// Sensors of the simulator (docs/sim.md "Sensors"): joint positions, rates and servo
// torques, link frames and CoM, ground contact wrenches and centre of pressure, ankle
// force/torque sensors and the measured ZMP, the IMU, the scene state, fall detection.
#include <algorithm>
#include <cmath>

#include "sim/simulation_impl.hpp"

namespace walkreach::sim {

void Simulation::read_sensors() {
  Impl& m = *impl_;
  const std::size_t nb = robot_.bodies.size();
  // joints first (lumped links take their pose from them)
  const double t_now = sensors_.time;
  const double s = ramp_duration_ > 0.0 ? std::clamp((t_now - ramp_start_) / ramp_duration_, 0.0, 1.0) : 1.0;
  for (BallCompound& bc : m.balls)
    ball_geometry(bc, m.bodies[static_cast<std::size_t>(bc.parent)], m.bodies[static_cast<std::size_t>(bc.child)]);
  for (std::size_t ji = 0; ji < robot_.joints.size(); ++ji) {
    dJointID j = m.joints[ji];
    if (m.slot[ji] == 3) {
      // ball compound: absolute angles; the servo torque is the generalized force a_k . t1
      // of the motor rows on the child (their force is along the dual basis, pre-step axes)
      const BallCompound& bc = m.balls[static_cast<std::size_t>(m.ball_of[ji])];
      const int k = m.ball_axis[ji];
      m.q_all[ji] = bc.q[k];
      m.dq_all[ji] = bc.dq[k];
      m.tau_all[ji] = bc.a_pre[k].dot(v3(bc.feedback.t1));
      continue;
    }
    double q = 0.0, dq = 0.0, tau = 0.0;
    const dJointFeedback* fb = dJointGetFeedback(j);
    const Eigen::Vector3d f1 = v3(fb->f1), t1 = v3(fb->t1);
    if (dJointGetType(j) == dJointTypeSlider) {
      q = dJointGetSliderPosition(j);
      dq = dJointGetSliderPositionRate(j);
      const Joint& rj = robot_.joints[ji];
      const Eigen::Vector3d axis = (m.pre_pose[static_cast<std::size_t>(rj.parent_body)] * rj.origin).linear() * rj.axis;
      tau = f1.dot(axis);
    } else {
      if (m.slot[ji] == 1) {
        q = dJointGetUniversalAngle1(j), dq = dJointGetUniversalAngle1Rate(j);
      } else if (m.slot[ji] == 2) {
        q = dJointGetUniversalAngle2(j), dq = dJointGetUniversalAngle2Rate(j);
      } else {
        q = dJointGetHingeAngle(j), dq = dJointGetHingeAngleRate(j);
      }
      // servo torque on the child about the joint axis, from the joint feedback: moment of
      // the constraint wrench on body1 about the anchor, projected on the axis (= the motor
      // row force; for a universal joint the other axis' motor and the cross row are
      // perpendicular to it). Pre-step geometry: the forces were computed on it.
      const Eigen::Vector3d& c1 = m.pre_com[static_cast<std::size_t>(m.ode_child[ji])];
      const Eigen::Vector3d moment = t1 - (m.pre_anchor[ji] - c1).cross(f1);
      tau = moment.dot(m.pre_axis[ji]);
    }
    m.q_all[ji] = m.q0[ji] + q;
    m.dq_all[ji] = dq;
    m.tau_all[ji] = tau;
  }
  for (std::size_t i = 0; i < joint_map_.size(); ++i) {
    const std::size_t ji = static_cast<std::size_t>(joint_map_[i]);
    sensors_.q_ref[i] = q_start_[i] + s * (q_goal_[i] - q_start_[i]);
    sensors_.q[i] = m.q_all[ji];
    sensors_.dq[i] = m.dq_all[ji];
    sensors_.tau[i] = m.tau_all[ji];
  }

  // link frames from the ODE bodies (ODE position = CoM of the lumped body); lumped links
  // from their parent and joint
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < nb; ++i) {
    if (!m.bodies[i]) {
      const Body& b = robot_.bodies[i];
      const Joint& jb = robot_.joints[static_cast<std::size_t>(b.joint)];
      body_poses_[i] = body_poses_[static_cast<std::size_t>(b.parent)] * jb.origin *
                       joint_motion(jb, m.q_all[static_cast<std::size_t>(b.joint)]);
      continue;
    }
    Eigen::Isometry3d link = Eigen::Isometry3d::Identity();
    link.linear() = rotation_of(m.bodies[i]);
    const Eigen::Vector3d c = v3(dBodyGetPosition(m.bodies[i]));
    link.translation() = c - link.linear() * m.lumped[i].com;
    body_poses_[i] = link;
    com += m.lumped[i].mass * c;
  }
  sensors_.com = com / mass_;
  sensors_.root_pose = body_poses_[0];
  {
    const Eigen::Vector3d o = body_poses_[0].translation();
    dVector3 v;
    dBodyGetPointVel(m.bodies[0], o.x(), o.y(), o.z(), v);
    sensors_.root_linear_velocity = v3(v);
    sensors_.root_angular_velocity = v3(dBodyGetAngularVel(m.bodies[0]));
  }

  // ground contacts: per-foot wrench about the sole frame origin, whole-robot centre of pressure
  for (int k = 0; k < 2; ++k) {
    sensors_.contact[k] = Wrench6{};
    sensors_.foot_contact[k] = false;
    if (m.foot_body[k] >= 0)
      sensors_.sole_position[k] = (body_poses_[static_cast<std::size_t>(m.foot_body[k])] * m.sole_in_body[k]).translation();
  }
  std::array<Eigen::Vector3d, 2> sole_pre;  // sole origins at the start of the step (contact moments)
  for (int k = 0; k < 2; ++k)
    if (m.foot_body[k] >= 0) sole_pre[k] = (m.pre_pose[static_cast<std::size_t>(m.foot_body[k])] * m.sole_in_body[k]).translation();
  double fz_sum = 0.0, px = 0.0, py = 0.0;
  sensors_.scene_contact_force.setZero();
  sensors_.scene_contact_body = -1;
  sensors_.scene_contact_point.setZero();
  sensors_.self_contact_force = 0.0;
  sensors_.self_contact_point.setZero();
  sensors_.self_contact_bodies = {-1, -1};
  double scene_largest = 0.0;
  for (int c = 0; c < m.contact_count; ++c) {
    const ContactRecord& rec = m.contact_rec[static_cast<std::size_t>(c)];
    if (rec.robot_body < 0) continue;
    const dJointFeedback& fb = m.contact_fb[static_cast<std::size_t>(c)];
    const Eigen::Vector3d f = rec.robot_is_first ? v3(fb.f1) : v3(fb.f2);
    const double f_norm = f.norm();
    if (rec.self) {  // one robot body against another: the largest of these contacts
      if (f_norm > sensors_.self_contact_force)
        sensors_.self_contact_force = f_norm, sensors_.self_contact_point = rec.point,
        sensors_.self_contact_bodies = {rec.robot_body, rec.other_body};
      continue;
    }
    if (!rec.ground) {  // the robot against the cabinet, the drawer, the handle or the object
      sensors_.scene_contact_force += f;
      if (f_norm > scene_largest)
        scene_largest = f_norm, sensors_.scene_contact_body = rec.robot_body, sensors_.scene_contact_point = rec.point;
      continue;
    }
    fz_sum += f.z();
    px += rec.point.x() * f.z();
    py += rec.point.y() * f.z();
    for (int k = 0; k < 2; ++k)
      if (m.foot_body[k] >= 0 && rec.robot_body == m.foot_body[k]) {
        sensors_.contact[k].force += f;
        sensors_.contact[k].torque += (rec.point - sole_pre[k]).cross(f);
        sensors_.foot_contact[k] = true;
      }
  }
  sensors_.vertical_force = fz_sum;
  if (fz_sum > 1e-6) sensors_.cop_contact = Eigen::Vector2d(px / fz_sum, py / fz_sum);

  // ankle F/T sensors from the ankle joint feedback: wrench of the foot on the shank (body2)
  double zmp_fz = 0.0, zmp_x = 0.0, zmp_y = 0.0;
  for (int k = 0; k < 2; ++k) {
    if (m.ft_joint[k] < 0) continue;
    const std::size_t ji = static_cast<std::size_t>(m.ft_joint[k]);
    const Joint& rj = robot_.joints[ji];
    const dJointFeedback& fb = *dJointGetFeedback(m.joints[ji]);
    const Eigen::Isometry3d sensor = m.pre_pose[static_cast<std::size_t>(m.ft_body[k])] * m.ft_in_body[k];
    const Eigen::Vector3d ps = sensor.translation();
    const Eigen::Vector3d& c2 = m.pre_com[static_cast<std::size_t>(m.ode_parent[ji])];
    (void)rj;
    const Eigen::Vector3d f = v3(fb.f2);
    Eigen::Vector3d n = v3(fb.t2) - (ps - c2).cross(f);
    // explicit Coulomb torque of that joint's servo acts on the shank too (dJointAddHingeTorque: -tau axis on body2)
    for (std::size_t jk = 0; jk < robot_.joints.size(); ++jk)
      if (m.joints[jk] == m.joints[ji] && m.friction_torque[jk] != 0.0) n -= m.friction_torque[jk] * m.pre_axis[jk];
    sensors_.ft[k].force = sensor.linear().transpose() * f;
    sensors_.ft[k].torque = sensor.linear().transpose() * n;

    // Measured ZMP (Kajita et al., "Introduction to humanoid robotics", Sec. 3.3, eqs. 3.26-3.30):
    // the ground reaction on the foot from the sensor wrench, the weight of the foot below the
    // sensor compensated statically; then the centre of pressure on z = 0, feet combined.
    const std::size_t foot_owner = static_cast<std::size_t>(m.owner[static_cast<std::size_t>(m.ft_body[k])]);
    const Body& foot = m.lumped[foot_owner];  // everything the F/T joint carries below it
    const Eigen::Vector3d weight(0, 0, -config_.gravity * foot.mass);
    const Eigen::Vector3d foot_com = m.pre_pose[foot_owner] * foot.com;
    const Eigen::Vector3d grf = f - weight;
    const Eigen::Vector3d grm = n - (foot_com - ps).cross(weight);  // about ps
    if (grf.z() > 1.0) {  // [N] contact threshold
      const double x = ps.x() - (grm.y() + ps.z() * grf.x()) / grf.z();
      const double y = ps.y() + (grm.x() - ps.z() * grf.y()) / grf.z();
      zmp_x += x * grf.z();
      zmp_y += y * grf.z();
      zmp_fz += grf.z();
    }
  }
  if (zmp_fz > 1.0) sensors_.zmp_measured = Eigen::Vector2d(zmp_x / zmp_fz, zmp_y / zmp_fz);

  // IMU: orientation, angular velocity and specific force in the IMU frame
  {
    dBodyID b = m.bodies[static_cast<std::size_t>(m.owner[static_cast<std::size_t>(m.imu_body)])];
    const Eigen::Isometry3d imu = body_poses_[static_cast<std::size_t>(m.imu_body)] * m.imu_in_body;
    const Eigen::Vector3d p = imu.translation();
    dVector3 v;
    dBodyGetPointVel(b, p.x(), p.y(), p.z(), v);
    const Eigen::Vector3d vel = v3(v);
    const Eigen::Vector3d acc = steps_ > 0 ? ((vel - m.imu_prev_velocity) / config_.physics_dt).eval() : Eigen::Vector3d::Zero().eval();
    m.imu_prev_velocity = vel;
    sensors_.imu_orientation = Eigen::Quaterniond(imu.linear());
    sensors_.imu_angular_velocity = imu.linear().transpose() * v3(dBodyGetAngularVel(b));
    sensors_.imu_linear_acceleration = imu.linear().transpose() * (acc + Eigen::Vector3d(0, 0, config_.gravity));
  }

  // scene state
  if (m.has_scene) {
    m.scene.drawer_opening = -dJointGetSliderPosition(m.slide);
    const Eigen::Vector3d dp = v3(dBodyGetPosition(m.drawer));
    m.scene.handle_position = dp + rotation_of(m.drawer) * m.handle_in_drawer;
    m.scene.object_position = v3(dBodyGetPosition(m.object));
  }

  // fall detection
  sensors_.waist_height = body_poses_[0].translation().z();
  sensors_.trunk_tilt = std::acos(std::clamp(body_poses_[0].linear()(2, 2), -1.0, 1.0));
  if (!config_.fixed_root &&
      (sensors_.waist_height < config_.fall.min_waist_height || sensors_.trunk_tilt > config_.fall.max_trunk_tilt))
    sensors_.fell = true;
}

}  // namespace walkreach::sim
