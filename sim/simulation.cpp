// sim::Simulation: the constructor's sequence of steps, the physics step and its redo
// state, the accessors. The steps live in the files of their seams (sim/simulation_impl.hpp).
#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/simulation_impl.hpp"

static_assert(sizeof(dReal) == sizeof(double), "walkreach needs double-precision ODE (libode-dev)");

namespace walkreach::sim {

const char* name(Stepper s) {
  switch (s) {
    case Stepper::world_step: return "world_step";
    case Stepper::quick_step: return "quick_step";
  }
  return "unknown";
}

void Simulation::Impl::save_state(const SimSensors& s) {
  for (std::size_t i = 0; i < dynamic.size(); ++i) {
    BodyState& b = saved[i];
    const dReal* p = dBodyGetPosition(dynamic[i]);
    const dReal* q = dBodyGetQuaternion(dynamic[i]);
    const dReal* l = dBodyGetLinearVel(dynamic[i]);
    const dReal* a = dBodyGetAngularVel(dynamic[i]);
    for (int k = 0; k < 3; ++k) b.pos[k] = p[k], b.lin[k] = l[k], b.ang[k] = a[k];
    for (int k = 0; k < 4; ++k) b.quat[k] = q[k];
  }
  std::copy(s.q.begin(), s.q.end(), saved_q.begin());
  std::copy(s.dq.begin(), s.dq.end(), saved_dq.begin());
  saved_time = s.time;
  saved_imu_velocity = imu_prev_velocity;
}

void Simulation::Impl::restore_state(SimSensors& s, std::vector<Eigen::Isometry3d>& link_poses) {
  for (std::size_t i = 0; i < dynamic.size(); ++i) {
    const BodyState& b = saved[i];
    dBodySetPosition(dynamic[i], b.pos[0], b.pos[1], b.pos[2]);
    dBodySetQuaternion(dynamic[i], b.quat);
    dBodySetLinearVel(dynamic[i], b.lin[0], b.lin[1], b.lin[2]);
    dBodySetAngularVel(dynamic[i], b.ang[0], b.ang[1], b.ang[2]);
  }
  std::copy(saved_q.begin(), saved_q.end(), s.q.begin());
  std::copy(saved_dq.begin(), saved_dq.end(), s.dq.begin());
  s.time = saved_time;
  imu_prev_velocity = saved_imu_velocity;
  for (std::size_t i = 0; i < pre_pose.size(); ++i) link_poses[i] = pre_pose[i];
}

void Simulation::Impl::capture_pre_step(const std::vector<Eigen::Isometry3d>& link_poses) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    pre_pose[i] = link_poses[i];
    if (!bodies[i]) continue;
    const dReal* c = dBodyGetPosition(bodies[i]);
    pre_com[i] = Eigen::Vector3d(c[0], c[1], c[2]);
  }
  for (BallCompound& c : balls) {  // geometry of the current state: from read_sensors (or creation)
    dVector3 anchor;
    dJointGetBallAnchor(c.ball, anchor);
    for (int k = 0; k < 3; ++k) {
      c.a_pre[k] = c.a[k];
      c.b_pre[k] = c.b[k];
      c.q_pre[k] = c.q[k];
      pre_axis[static_cast<std::size_t>(c.joint[k])] = c.a[k];
      pre_anchor[static_cast<std::size_t>(c.joint[k])] = v3(anchor);
    }
  }
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (slot[j] == 3) continue;  // ball compound: above
    dVector3 a, x;
    const int type = dJointGetType(joints[j]);
    if (type == dJointTypeHinge) {
      dJointGetHingeAnchor(joints[j], a);
      dJointGetHingeAxis(joints[j], x);
    } else if (type == dJointTypeUniversal) {
      dJointGetUniversalAnchor(joints[j], a);
      if (slot[j] == 1) dJointGetUniversalAxis1(joints[j], x);
      else dJointGetUniversalAxis2(joints[j], x);
    } else {
      continue;
    }
    pre_anchor[j] = Eigen::Vector3d(a[0], a[1], a[2]);
    pre_axis[j] = Eigen::Vector3d(x[0], x[1], x[2]);
  }
}

Simulation::Simulation(const SimConfig& config) : config_(config), impl_(std::make_unique<Impl>()) {
  if (!(config_.physics_dt > 0.0) || config_.physics_dt > 0.01)
    throw std::runtime_error("physics_dt must be in (0, 0.01] s");
  robot_ = load_urdf_file(config_.urdf_path);
  order_joints();
  configure_servos();
  find_frames();
  build_compound_joints();
  place_on_ground();
  create_world();
  create_contact_space();
  create_bodies();
  create_joints();
  exclude_self_collisions();
  build_scene();
  initialise_state();
}

// Every buffer the step uses, sized once (no allocation per step); the servo targets at
// the creation posture; the first sensor reading.
void Simulation::initialise_state() {
  Impl& m = *impl_;
  const std::size_t nj = joint_map_.size();
  const std::size_t nb = robot_.bodies.size();
  sensors_.q.assign(nj, 0.0);
  sensors_.dq.assign(nj, 0.0);
  sensors_.tau.assign(nj, 0.0);
  sensors_.q_ref.assign(nj, 0.0);
  m.friction_torque.assign(robot_.joints.size(), 0.0);
  m.pre_com.resize(nb);
  m.q_all.assign(robot_.joints.size(), 0.0);
  m.dq_all.assign(robot_.joints.size(), 0.0);
  m.tau_all.assign(robot_.joints.size(), 0.0);
  m.pre_pose.resize(nb);
  m.pre_anchor.assign(robot_.joints.size(), Eigen::Vector3d::Zero());
  m.pre_axis.assign(robot_.joints.size(), Eigen::Vector3d::UnitZ());
  m.capture_pre_step(body_poses_);
  m.dynamic.clear();
  for (dBodyID b : m.bodies)
    if (b) m.dynamic.push_back(b);
  if (m.drawer) m.dynamic.push_back(m.drawer);
  if (m.object) m.dynamic.push_back(m.object);
  m.saved.resize(m.dynamic.size());
  m.saved_q.assign(nj, 0.0);
  m.saved_dq.assign(nj, 0.0);
  m.bounded.assign(nj, 0);
  q_start_.resize(nj);
  q_goal_.resize(nj);
  for (std::size_t i = 0; i < nj; ++i) q_start_[i] = q_goal_[i] = m.q0[static_cast<std::size_t>(joint_map_[i])];
  read_sensors();
  {
    const Eigen::Isometry3d imu_pose = body_poses_[static_cast<std::size_t>(m.imu_body)] * m.imu_in_body;
    const Eigen::Vector3d p = imu_pose.translation();
    dVector3 v;
    dBodyGetPointVel(m.bodies[static_cast<std::size_t>(m.owner[static_cast<std::size_t>(m.imu_body)])], p.x(), p.y(), p.z(), v);
    m.imu_prev_velocity = v3(v);
  }
}

Simulation::~Simulation() = default;

const Scene& Simulation::scene() const { return impl_->scene; }

std::uint64_t Simulation::contact_feedback_overflow() const { return impl_->contact_feedback_overflow; }

void Simulation::robot_joint_positions(std::vector<double>& q) const {
  q.resize(robot_.joints.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = impl_->q0[i];
  for (std::size_t i = 0; i < joint_map_.size(); ++i) q[static_cast<std::size_t>(joint_map_[i])] = sensors_.q[i];
}

Eigen::Isometry3d Simulation::frame_pose(const std::string& frame) const {
  const Frame* f = robot_.find_frame(frame);
  if (!f) throw std::runtime_error("unknown frame '" + frame + "'");
  return body_poses_[static_cast<std::size_t>(f->body)] * f->pose;
}

void Simulation::push(const Eigen::Vector3d& force, double duration_s) {
  push_force_ = force;
  push_until_ = sensors_.time + duration_s;
}

bool Simulation::step() {
  if (stopped_) return false;
  Impl& m = *impl_;
  update_grasps();
  m.contact_count = 0;
  m.capture_pre_step(body_poses_);
  m.save_state(sensors_);
  m.collide_all();
  // Servo rows far from their torque limit are unbounded: ODE's LCP solver then factors
  // them with the joint rows at once instead of pivoting on each (docs/sim.md "Speed").
  // A row whose torque came out above its limit is bounded and the step is redone from
  // the saved state, so the limit holds exactly; it is released below 80 % of the limit.
  for (int attempt = 0; attempt < 2; ++attempt) {
    update_servos();
    if (sensors_.time < push_until_) dBodyAddForce(m.bodies[0], push_force_.x(), push_force_.y(), push_force_.z());
    if (config_.stepper == Stepper::world_step)
      dWorldStep(m.world, config_.physics_dt);
    else
      dWorldQuickStep(m.world, config_.physics_dt);
    sensors_.time = static_cast<double>(steps_ + 1) * config_.physics_dt;
    read_sensors();
    bool redo = false;
    for (std::size_t i = 0; i < servo_.size(); ++i) {
      const double ratio = std::fabs(sensors_.tau[i]) / servo_[i].torque_limit;
      if (!m.bounded[i] && ratio > 1.0) {
        m.bounded[i] = 1;
        redo = true;
      } else if (m.bounded[i] && ratio < 0.8 && attempt == 0) {
        m.bounded[i] = 0;
      }
    }
    if (!redo || !config_.unbounded_servo_rows) break;
    m.restore_state(sensors_, body_poses_);
  }
  ++steps_;
  dJointGroupEmpty(m.contact_group);
  if (sensors_.fell && config_.stop_on_fall) stopped_ = true;
  return true;
}

}  // namespace walkreach::sim
