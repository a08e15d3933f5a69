#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <ode/ode.h>

static_assert(sizeof(dReal) == sizeof(double), "walkreach needs double-precision ODE (libode-dev)");

namespace walkreach::sim {

const char* name(Stepper s) {
  switch (s) {
    case Stepper::world_step: return "world_step";
    case Stepper::quick_step: return "quick_step";
  }
  return "unknown";
}

namespace {

constexpr int kMaxContactFeedback = 512;   // contact joints with force feedback per step
constexpr double kCoulombVelocityBand = 0.02;  // [rad/s] below: Coulomb friction as implicit viscous (stiction)

// handle: the drawer's handle bar, its posts and the front panel (drawer body); see Impl::hand_link
enum class GeomKind : std::uint8_t { ground, robot, cabinet, drawer, object, handle };

struct GeomInfo {
  GeomKind kind = GeomKind::robot;
  int body = -1;  // robot body index for robot geoms
};

struct ContactRecord {
  int robot_body = -1;       // robot body touched (-1: none)
  bool robot_is_first = true;
  bool ground = false;       // the other side is the ground plane
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

Eigen::Vector3d v3(const dReal* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

Eigen::Matrix3d rotation_of(dBodyID b) {
  const dReal* r = dBodyGetRotation(b);  // row-major 3x4
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

void to_ode(const Eigen::Matrix3d& m, dMatrix3 r) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i * 4 + j] = m(i, j);
    r[i * 4 + 3] = 0.0;
  }
}

bool starts_with_any(const std::string& s, const std::vector<std::string>& prefixes, int& which) {
  for (std::size_t i = 0; i < prefixes.size(); ++i)
    if (!prefixes[i].empty() && s.rfind(prefixes[i], 0) == 0) {
      which = static_cast<int>(i);
      return true;
    }
  return false;
}

// Three co-located hinges j1 -> j2 -> j3 with perpendicular axes as one ODE ball joint and
// a user-mode angular motor (SimConfig::ball_joints). The child's rotation relative to the
// frame F of j1 is R = Rot(u1, q1) Rot(u2, q2) Rot(u3, q3). The motor rows are the dual
// basis b_i of the current hinge axes a_i (b_i . a_j = delta_ij): the relative angular
// velocity w gives q'_i = b_i . w, and a torque lambda_i b_i on the child is the
// generalized force lambda_i on joint i alone. ODE normalises motor axes, so the row
// parameters are scaled by |b_i| (docs/sim.md "Speed").
struct BallCompound {
  int joint[3] = {-1, -1, -1};  // robot joints, parent side first
  int parent = -1, child = -1;  // robot bodies carried by ODE body2 / body1
  dJointID ball = nullptr, motor = nullptr;
  Eigen::Matrix3d frame_in_parent = Eigen::Matrix3d::Identity();  // rotation of F in the parent link frame
  Eigen::Vector3d u[3];         // hinge axes in F at q = 0 (orthonormal)
  double sign2 = 1.0;           // u2 = sign2 (u1 x u3)
  dJointFeedback feedback{};
  // geometry of the current ODE state (world axes)
  Eigen::Vector3d a[3], b[3];
  double q[3] = {0, 0, 0}, dq[3] = {0, 0, 0};
  // at the start of the step (the rows and their forces were built on it)
  Eigen::Vector3d a_pre[3], b_pre[3];
  double q_pre[3] = {0, 0, 0};
};

double signed_angle(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& axis) {
  return std::atan2(axis.dot(from.cross(to)), from.dot(to));
}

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

void init_ode_once() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  dAllocateODEDataForThread(dAllocateMaskAll);
}

}  // namespace

struct Simulation::Impl {
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contact_group = nullptr;
  std::vector<dBodyID> bodies;             // robot bodies (nullptr: carried by owner[i]'s ODE body)
  // Compound joints (SimConfig::compound_joints): two co-located perpendicular hinges a -> b
  // become one ODE universal joint between b's child and a's parent; the link between them
  // is lumped into one of those two, whichever it is invariant under (exact dynamics).
  std::vector<int> owner;                  // robot body -> robot body whose ODE body carries it
  std::vector<Body> lumped;                // per robot body: mass, CoM, inertia of its ODE body (link frame)
  std::vector<int> slot;                   // robot joint -> 0 hinge/slider, 1 universal axis 1, 2 universal axis 2, 3 ball
  std::vector<BallCompound> balls;         // SimConfig::ball_joints
  std::vector<int> ball_of, ball_axis;     // robot joint -> index in balls, axis 0..2 (parent side first)
  std::vector<int> ode_child, ode_parent;  // robot joint -> robot body of the ODE joint's body1 / body2
  std::vector<double> q_all, dq_all, tau_all;  // robot joint order
  std::vector<dJointID> joints;            // robot joints (robot_.joints order)
  std::vector<dJointFeedback> joint_fb;
  std::vector<double> q0;                  // joint position at creation (ODE angle 0), robot_.joints order
  std::vector<GeomInfo> geom_info;         // owned; geoms point into it (reserved, never reallocates)
  std::vector<dGeomID> geoms;
  std::vector<char> self_allowed;          // bodies x bodies
  std::vector<dJointFeedback> contact_fb;
  std::vector<ContactRecord> contact_rec;
  int contact_count = 0;
  std::uint64_t contact_feedback_overflow = 0;
  std::vector<double> friction_torque;     // explicit Coulomb torque applied this step, robot joint order
  // Geometry at the start of the step: ODE computes the constraint forces (joint and contact
  // feedback) on it, so moments of those forces are taken about these points.
  std::vector<Eigen::Vector3d> pre_com;       // body CoM [m], world
  std::vector<Eigen::Isometry3d> pre_pose;    // body link frames
  std::vector<Eigen::Vector3d> pre_anchor, pre_axis;  // hinge anchor (body1) and axis, robot joints
  ContactParams contact;
  double soft_erp = 0.2, soft_cfm = 1e-5;  // from contact stiffness and damping at physics_dt
  double scene_mu = 0.8;
  bool recording_overlaps = false;         // initial-posture pass: record overlapping pairs
  std::vector<std::pair<int, int>> overlaps;

  // feet, sensors
  std::array<int, 2> foot_body = {-1, -1};
  std::array<Eigen::Isometry3d, 2> sole_in_body, ft_in_body;
  std::array<int, 2> ft_body = {-1, -1};
  std::array<int, 2> ft_joint = {-1, -1};  // robot_.joints index of the joint above the F/T body
  int imu_body = -1;
  Eigen::Isometry3d imu_in_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d imu_prev_velocity = Eigen::Vector3d::Zero();
  std::array<int, 2> hand_body = {-1, -1};
  std::vector<char> hand_link;  // robot body: a hand's body or its gripper (no contact with what it grasps)
  std::array<Eigen::Isometry3d, 2> hand_in_body;
  std::array<int, 2> gripper = {-1, -1};  // joint order index
  std::array<dJointID, 2> grasp_joint = {nullptr, nullptr};

  // scene
  bool has_scene = false;
  dBodyID drawer = nullptr, object = nullptr;
  dJointID slide = nullptr;
  Eigen::Vector3d handle_in_drawer = Eigen::Vector3d::Zero();  // relative to the drawer body position
  Scene scene;

  dGeomID add_geom(dGeomID g, GeomKind kind, int body) {
    geom_info.push_back(GeomInfo{kind, body});
    dGeomSetData(g, &geom_info.back());
    geoms.push_back(g);
    return g;
  }

  void collide(dGeomID o1, dGeomID o2);

  // Owns the ODE objects, so that a constructor that throws half way leaks nothing.
  ~Impl() {
    if (contact_group) dJointGroupDestroy(contact_group);
    if (space) dSpaceDestroy(space);  // destroys the geoms it holds
    if (world) dWorldDestroy(world);  // destroys bodies and joints
  }

  // State of every dynamic body and the sensor values the servos read, to redo a step.
  struct BodyState {
    dReal pos[3], quat[4], lin[3], ang[3];
  };
  std::vector<dBodyID> dynamic;          // robot bodies, then the scene's
  std::vector<BodyState> saved;
  std::vector<double> saved_q, saved_dq;
  double saved_time = 0.0;
  Eigen::Vector3d saved_imu_velocity = Eigen::Vector3d::Zero();
  std::vector<char> bounded;             // servo rows currently bounded by their torque limit

  void save_state(const SimSensors& s) {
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
  void restore_state(SimSensors& s, std::vector<Eigen::Isometry3d>& link_poses) {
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

  void capture_pre_step(const std::vector<Eigen::Isometry3d>& link_poses) {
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
};

namespace {

void near_callback(void* data, dGeomID o1, dGeomID o2) { static_cast<Simulation::Impl*>(data)->collide(o1, o2); }

}  // namespace

void Simulation::Impl::collide(dGeomID o1, dGeomID o2) {
  const auto* i1 = static_cast<const GeomInfo*>(dGeomGetData(o1));
  const auto* i2 = static_cast<const GeomInfo*>(dGeomGetData(o2));
  dBodyID b1 = dGeomGetBody(o1), b2 = dGeomGetBody(o2);
  if (!b1 && !b2) return;  // static vs static
  if (b1 && b1 == b2) return;
  const bool r1 = i1->kind == GeomKind::robot, r2 = i2->kind == GeomKind::robot;
  if (r1 && r2) {
    const std::size_t n = bodies.size();
    if (!self_allowed[static_cast<std::size_t>(i1->body) * n + static_cast<std::size_t>(i2->body)]) return;
  }
  // the drawer runs in the cabinet on its slide; neither touches the ground
  auto pair_is = [&](GeomKind a, GeomKind b) {
    return (i1->kind == a && i2->kind == b) || (i1->kind == b && i2->kind == a);
  };
  if (pair_is(GeomKind::drawer, GeomKind::cabinet) || pair_is(GeomKind::drawer, GeomKind::ground)) return;
  if (pair_is(GeomKind::handle, GeomKind::cabinet) || pair_is(GeomKind::handle, GeomKind::ground)) return;
  if (pair_is(GeomKind::handle, GeomKind::robot) || pair_is(GeomKind::object, GeomKind::robot)) {
    const int rb = r1 ? i1->body : i2->body;
    if (rb >= 0 && static_cast<std::size_t>(rb) < hand_link.size() && hand_link[static_cast<std::size_t>(rb)]) return;
  }
  if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;  // jointed neighbours, grasps

  dContactGeom cg[8];
  const int max_points = std::min(8, std::max(1, contact.max_points_per_pair));
  const int n = dCollide(o1, o2, max_points, cg, sizeof(dContactGeom));
  if (n <= 0) return;
  if (recording_overlaps) {
    if (r1 && r2) overlaps.emplace_back(i1->body, i2->body);
    return;
  }
  const bool ground = i1->kind == GeomKind::ground || i2->kind == GeomKind::ground;
  const bool robot_ground = ground && (r1 || r2);
  const double mu = robot_ground ? contact.mu : scene_mu;
  for (int k = 0; k < n; ++k) {
    dContact c{};
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    c.surface.mu = mu;
    c.surface.soft_erp = soft_erp;
    c.surface.soft_cfm = soft_cfm;
    c.geom = cg[k];
    dJointID j = dJointCreateContact(world, contact_group, &c);
    dJointAttach(j, b1, b2);
    if (contact_count < kMaxContactFeedback) {
      dJointSetFeedback(j, &contact_fb[static_cast<std::size_t>(contact_count)]);
      ContactRecord& rec = contact_rec[static_cast<std::size_t>(contact_count)];
      rec.ground = ground;
      rec.robot_body = r1 ? i1->body : (r2 ? i2->body : -1);
      rec.robot_is_first = r1;
      rec.point = v3(cg[k].pos);
      ++contact_count;
    } else {
      ++contact_feedback_overflow;
    }
  }
}

namespace {

// Solid box with the same mass and inertia as the body: the collision shape of a link the
// URDF gives no <collision> for. Box of edges (a, b, c): I_xx = m (b^2 + c^2) / 12, ...
bool equivalent_box(const Body& body, Shape& out) {
  if (body.approximated_mass || !(body.mass > 0.0)) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(body.inertia);
  const Eigen::Vector3d I = eig.eigenvalues();
  const double m = body.mass;
  Eigen::Vector3d size;
  for (int k = 0; k < 3; ++k) {
    const double sq = 6.0 * (I.sum() - 2.0 * I[k]) / m;
    size[k] = std::sqrt(std::max(sq, 1e-4));  // at least 1 cm
  }
  out.kind = Shape::Kind::box;
  out.size = size;
  out.pose = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  out.pose.linear() = axes;
  out.pose.translation() = body.com;
  return true;
}

}  // namespace

Simulation::Simulation(const SimConfig& config) : config_(config), impl_(std::make_unique<Impl>()) {
  if (!(config_.physics_dt > 0.0) || config_.physics_dt > 0.01)
    throw std::runtime_error("physics_dt must be in (0, 0.01] s");
  robot_ = load_urdf_file(config_.urdf_path);
  Impl& m = *impl_;
  init_ode_once();
  dRandSetSeed(0);  // QuickStep reorders constraints with ODE's generator: fixed seed, deterministic

  // ---- joint order ----------------------------------------------------------------------
  if (config_.joint_names.empty())
    for (const Joint& j : robot_.joints) config_.joint_names.push_back(j.name);
  const std::size_t nj = config_.joint_names.size();
  for (const std::string& jn : config_.joint_names) {
    const int idx = robot_.find_joint(jn);
    if (idx < 0) throw std::runtime_error("joint '" + jn + "' is not a movable joint of the URDF");
    joint_map_.push_back(idx);
  }
  if (!config_.servos.empty() && config_.servos.size() != nj)
    throw std::runtime_error("servo parameter count differs from the joint count");
  if (!config_.initial_q.empty() && config_.initial_q.size() != nj)
    throw std::runtime_error("initial posture size differs from the joint count");
  servo_ = config_.servos.empty() ? std::vector<ServoParams>(nj) : config_.servos;
  for (std::size_t i = 0; i < nj; ++i) {
    const Joint& j = robot_.joints[static_cast<std::size_t>(joint_map_[i])];
    if (!(servo_[i].torque_limit > 0.0)) servo_[i].torque_limit = j.effort > 0.0 ? j.effort : 1e9;
    if (!(servo_[i].viscous > 0.0)) servo_[i].viscous = j.damping;
    if (!(servo_[i].coulomb > 0.0)) servo_[i].coulomb = j.friction;
  }

  // joint positions at creation (all movable joints; undriven ones at 0)
  m.q0.assign(robot_.joints.size(), 0.0);
  for (std::size_t i = 0; i < nj; ++i)
    if (!config_.initial_q.empty()) m.q0[static_cast<std::size_t>(joint_map_[i])] = config_.initial_q[i];

  // ---- frames -------------------------------------------------------------------------------
  auto frame = [&](const std::string& fname, const char* what) -> const Frame& {
    const Frame* f = robot_.find_frame(fname);
    if (!f) throw std::runtime_error(std::string(what) + " frame '" + fname + "' is not a link of the URDF");
    return *f;
  };
  // Every frame is optional (a test URDF may have none): an empty name disables the feature.
  for (int k = 0; k < 2; ++k) {
    if (!config_.sole_frames[k].empty()) {
      const Frame& sole = frame(config_.sole_frames[k], "sole");
      m.foot_body[k] = sole.body;
      m.sole_in_body[k] = sole.pose;
    }
    if (!config_.ft_frames[k].empty()) {
      const Frame& ft = frame(config_.ft_frames[k], "force sensor");
      m.ft_body[k] = ft.body;
      m.ft_in_body[k] = ft.pose;
      m.ft_joint[k] = robot_.bodies[static_cast<std::size_t>(ft.body)].joint;
      if (m.ft_joint[k] < 0) throw std::runtime_error("force sensor frame on the root body: no joint to measure");
    }
    if (!config_.hand_frames[k].empty()) {
      const Frame& hand = frame(config_.hand_frames[k], "hand");
      m.hand_body[k] = hand.body;
      m.hand_in_body[k] = hand.pose;
    }
    if (!config_.gripper_joints[k].empty()) {
      auto it = std::find(config_.joint_names.begin(), config_.joint_names.end(), config_.gripper_joints[k]);
      if (it == config_.joint_names.end()) throw std::runtime_error("gripper joint '" + config_.gripper_joints[k] + "' not driven");
      m.gripper[k] = static_cast<int>(it - config_.joint_names.begin());
    }
  }
  // The fingers are not modelled (docs/sim.md "Scene and grasp"): the hand's and the
  // gripper's collision boxes (the links' equivalent boxes, 5.6 x 7 x 14 cm at the wrist)
  // are thicker than the fingers that close around the handle bar or the object, and do
  // not collide with the bar, its posts, the drawer front they stand on, or the object.
  m.hand_link.assign(robot_.bodies.size(), 0);
  for (int k = 0; k < 2; ++k)
    for (std::size_t b = 0; b < robot_.bodies.size() && m.hand_body[k] >= 0; ++b)
      if (static_cast<int>(b) == m.hand_body[k] || robot_.bodies[b].parent == m.hand_body[k]) m.hand_link[b] = 1;
  m.imu_body = 0;  // no IMU frame: the root link origin
  if (!config_.imu_frame.empty()) {
    const Frame& imu = frame(config_.imu_frame, "IMU");
    m.imu_body = imu.body;
    m.imu_in_body = imu.pose;
  }

  // ---- compound joints and lumped bodies ------------------------------------------------------
  const std::size_t nb = robot_.bodies.size();
  m.owner.resize(nb);
  for (std::size_t i = 0; i < nb; ++i) m.owner[i] = static_cast<int>(i);
  m.lumped = robot_.bodies;
  m.slot.assign(robot_.joints.size(), 0);
  m.ball_of.assign(robot_.joints.size(), -1);
  m.ball_axis.assign(robot_.joints.size(), -1);
  m.ode_child.resize(robot_.joints.size());
  m.ode_parent.resize(robot_.joints.size());
  for (std::size_t ji = 0; ji < robot_.joints.size(); ++ji) {
    m.ode_child[ji] = robot_.joints[ji].child_body;
    m.ode_parent[ji] = robot_.joints[ji].parent_body;
  }
  if (config_.compound_joints) {
    std::vector<int> children(nb, 0);
    for (std::size_t i = 1; i < nb; ++i) ++children[static_cast<std::size_t>(robot_.bodies[i].parent)];
    std::vector<int> frames_on(nb, 0);
    for (const Frame& f : robot_.frames) ++frames_on[static_cast<std::size_t>(f.body)];
    // rotationally symmetric about `axis` through the link origin: CoM on the axis, the
    // inertia unchanged by a rotation about it
    auto invariant = [](const Body& b, const Eigen::Vector3d& axis) {
      if (b.com.cross(axis).norm() > 1e-9) return false;
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, axis).toRotationMatrix();
      return (R * b.inertia * R.transpose() - b.inertia).norm() <= 1e-9 * (1.0 + b.inertia.norm());
    };
    // lump link M's inertial (already lumped ones included) into `into` (parallel-axis theorem)
    auto lump = [&](int M, int into, const Eigen::Isometry3d& m_in_into) {
      const Body& mb = m.lumped[static_cast<std::size_t>(M)];
      Body& t = m.lumped[static_cast<std::size_t>(into)];
      const Eigen::Vector3d c2 = m_in_into * mb.com;
      const Eigen::Matrix3d I2 = m_in_into.linear() * mb.inertia * m_in_into.linear().transpose();
      const double m1 = t.mass, m2 = mb.mass, mt = m1 + m2;
      const Eigen::Vector3d c = (m1 * t.com + m2 * c2) / mt;
      auto shift = [](double mass, const Eigen::Vector3d& d) {
        return (mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose())).eval();
      };
      t.inertia = t.inertia + shift(m1, t.com - c) + I2 + shift(m2, c2 - c);
      t.com = c;
      t.mass = mt;
      for (Shape sh : robot_.bodies[static_cast<std::size_t>(M)].shapes) {  // URDF shapes of M ride on `into`
        sh.pose = m_in_into * sh.pose;
        t.shapes.push_back(sh);
      }
      m.owner[static_cast<std::size_t>(M)] = into;
      m.lumped[static_cast<std::size_t>(M)].mass = 0.0;
    };
    auto anisotropy = [](const Body& b, const Eigen::Vector3d& axis) {  // 0: invariant about axis
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5 * M_PI, axis).toRotationMatrix();
      return (R * b.inertia * R.transpose() - b.inertia).norm();
    };
    auto revolute_free = [&](int ji) {
      const Joint& j = robot_.joints[static_cast<std::size_t>(ji)];
      return j.kind != Joint::Kind::prismatic && m.slot[static_cast<std::size_t>(ji)] == 0;
    };
    auto at_origin = [](const Joint& j) {
      return j.origin.translation().norm() <= 1e-12 && j.origin.linear().isIdentity(1e-12);
    };
    // Ball compounds first (SimConfig::ball_joints): j1 (parent P -> M1), j2 (M1 -> M2),
    // j3 (M2 -> C), co-located, axes u1 _|_ u2 _|_ u3 _|_ u1 (all in M1's frame at q2 = 0, as j2
    // and j3 sit at their link origins). M1 turns with P about u1 and is lumped into P; M2
    // turns with C about u3 and is lumped into C. M2 must be symmetric about u3 (exact); M1
    // needs its centre of mass on u1, its inertia is kept at the creation orientation.
    for (std::size_t j3 = 0; config_.ball_joints && j3 < robot_.joints.size(); ++j3) {
      const Joint& c3 = robot_.joints[j3];
      const int M2 = c3.parent_body;
      if (M2 <= 0 || !revolute_free(static_cast<int>(j3)) || !at_origin(c3)) continue;
      const int j2 = robot_.bodies[static_cast<std::size_t>(M2)].joint;
      const Joint& c2 = robot_.joints[static_cast<std::size_t>(j2)];
      const int M1 = c2.parent_body;
      if (M1 <= 0 || !revolute_free(j2) || !at_origin(c2)) continue;
      const int j1 = robot_.bodies[static_cast<std::size_t>(M1)].joint;
      const Joint& c1 = robot_.joints[static_cast<std::size_t>(j1)];
      if (!revolute_free(j1)) continue;
      const Eigen::Vector3d u1 = c1.axis.normalized(), u2 = c2.axis.normalized(), u3 = c3.axis.normalized();
      if (std::fabs(u1.dot(u2)) > 1e-9 || std::fabs(u2.dot(u3)) > 1e-9 || std::fabs(u1.dot(u3)) > 1e-9) continue;
      if (children[static_cast<std::size_t>(M1)] != 1 || frames_on[static_cast<std::size_t>(M1)] != 1 ||
          children[static_cast<std::size_t>(M2)] != 1 || frames_on[static_cast<std::size_t>(M2)] != 1)
        continue;
      if (!(c2.upper > c2.lower) || std::max(std::fabs(c2.lower), std::fabs(c2.upper)) > config_.ball_max_middle_angle)
        continue;  // away from gimbal lock over the whole range
      const int P = c1.parent_body, C = c3.child_body;
      if (m.owner[static_cast<std::size_t>(P)] != P || m.owner[static_cast<std::size_t>(C)] != C) continue;
      const Body& b1 = m.lumped[static_cast<std::size_t>(M1)];
      const Body& b2 = m.lumped[static_cast<std::size_t>(M2)];
      if (b1.com.cross(u1).norm() > 1e-9 || !invariant(b2, u3)) continue;
      BallTriple triple;
      triple.joints[0] = c1.name, triple.joints[1] = c2.name, triple.joints[2] = c3.name;
      triple.lumping_error = anisotropy(b1, u1);
      lump(M1, P, c1.origin * joint_motion(c1, m.q0[static_cast<std::size_t>(j1)]));
      lump(M2, C, Eigen::Isometry3d::Identity());  // same origin; symmetric about u3
      BallCompound bc;
      bc.joint[0] = j1, bc.joint[1] = j2, bc.joint[2] = static_cast<int>(j3);
      bc.parent = P, bc.child = C;
      bc.frame_in_parent = c1.origin.linear();
      bc.u[0] = u1, bc.u[1] = u2, bc.u[2] = u3;
      bc.sign2 = u2.dot(u1.cross(u3)) > 0 ? 1.0 : -1.0;
      const int index = static_cast<int>(m.balls.size());
      for (int k = 0; k < 3; ++k) {
        const std::size_t jk = static_cast<std::size_t>(bc.joint[k]);
        m.slot[jk] = 3;
        m.ball_of[jk] = index;
        m.ball_axis[jk] = k;
        m.ode_child[jk] = C;
        m.ode_parent[jk] = P;
      }
      m.balls.push_back(bc);
      compound_balls_.push_back(triple);
    }
    for (std::size_t jb = 0; jb < robot_.joints.size(); ++jb) {
      const Joint& b = robot_.joints[jb];
      const int M = b.parent_body;
      if (M <= 0 || b.kind == Joint::Kind::prismatic || m.slot[jb] != 0) continue;
      const int ja = robot_.bodies[static_cast<std::size_t>(M)].joint;
      const Joint& a = robot_.joints[static_cast<std::size_t>(ja)];
      if (a.kind == Joint::Kind::prismatic || m.slot[static_cast<std::size_t>(ja)] != 0) continue;
      if (b.origin.translation().norm() > 1e-12 || !b.origin.linear().isIdentity(1e-12)) continue;  // co-located
      if (std::fabs(a.axis.dot(b.axis)) > 1e-9) continue;  // perpendicular (both in M's frame)
      if (children[static_cast<std::size_t>(M)] != 1 || frames_on[static_cast<std::size_t>(M)] != 1) continue;
      const Body& mb = robot_.bodies[static_cast<std::size_t>(M)];
      int into = -1;
      Eigen::Isometry3d m_in_into = Eigen::Isometry3d::Identity();
      if (invariant(mb, b.axis)) {
        into = b.child_body;  // M turns with the child about b's axis: indistinguishable
      } else if (invariant(mb, a.axis)) {
        into = a.parent_body;  // M turns with the parent about a's axis
        m_in_into = a.origin;
      }
      if (into < 0 || m.owner[static_cast<std::size_t>(into)] != into) continue;
      lump(M, into, m_in_into);
      m.slot[jb] = 1;                          // axis 1: b's axis, on b's child (body1)
      m.slot[static_cast<std::size_t>(ja)] = 2;  // axis 2: a's axis, on a's parent (body2)
      m.ode_child[jb] = m.ode_child[static_cast<std::size_t>(ja)] = b.child_body;
      m.ode_parent[jb] = m.ode_parent[static_cast<std::size_t>(ja)] = a.parent_body;
      compound_pairs_.emplace_back(a.name, b.name);
    }
  }

  // ---- placement: forward kinematics, soles on z = 0 ------------------------------------------
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.linear() = Eigen::AngleAxisd(config_.initial_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  forward_kinematics(robot_, root, m.q0.data(), body_poses_);
  double lowest = 1e9;
  for (int k = 0; k < 2; ++k)
    if (m.foot_body[k] >= 0)
      lowest = std::min(lowest, (body_poses_[static_cast<std::size_t>(m.foot_body[k])] * m.sole_in_body[k]).translation().z());
  root.translation().z() = lowest < 1e9 ? config_.initial_lift - lowest : config_.initial_height;  // no soles: root at initial_height
  forward_kinematics(robot_, root, m.q0.data(), body_poses_);

  // ---- ODE world ---------------------------------------------------------------------------
  m.world = dWorldCreate();
  dWorldSetGravity(m.world, 0, 0, -config_.gravity);
  dWorldSetERP(m.world, config_.joint_erp);
  dWorldSetCFM(m.world, config_.joint_cfm);
  dWorldSetQuickStepNumIterations(m.world, config_.quick_iterations);
  dWorldSetQuickStepW(m.world, config_.quick_sor);
  dWorldSetAutoDisableFlag(m.world, 0);
  dWorldSetContactSurfaceLayer(m.world, 0.0);
  dWorldSetContactMaxCorrectingVel(m.world, dInfinity);
  m.space = dSimpleSpaceCreate(nullptr);  // insertion-ordered pair tests: deterministic contact order
  m.contact_group = dJointGroupCreate(0);
  m.contact = config_.contact;
  m.scene_mu = config_.scene.mu;
  {
    const double h = config_.physics_dt, k = config_.contact.stiffness, c = config_.contact.damping;
    m.soft_erp = h * k / (h * k + c);
    m.soft_cfm = 1.0 / (h * k + c);
  }
  m.geom_info.reserve(256);
  m.contact_fb.resize(kMaxContactFeedback);
  m.contact_rec.resize(kMaxContactFeedback);
  m.add_geom(dCreatePlane(m.space, 0, 0, 1, 0), GeomKind::ground, -1);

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

    // collision shapes: the sole box for the feet, URDF shapes or the equivalent box otherwise
    std::vector<Shape> shapes;
    const int foot = (m.foot_body[0] >= 0 && static_cast<int>(i) == m.foot_body[0])   ? 0
                     : (m.foot_body[1] >= 0 && static_cast<int>(i) == m.foot_body[1]) ? 1
                                                                                      : -1;
    if (foot >= 0) {
      Shape s;
      s.kind = Shape::Kind::box;
      s.size = Eigen::Vector3d(config_.sole_length, config_.sole_width, config_.sole_thickness);
      s.pose = m.sole_in_body[static_cast<std::size_t>(foot)] *
               Eigen::Translation3d(0, 0, 0.5 * config_.sole_thickness);
      shapes.push_back(s);
    } else if (!b.shapes.empty()) {
      shapes = b.shapes;
    } else {
      Shape s;
      if (equivalent_box(robot_.bodies[i], s)) shapes.push_back(s);
    }
    // equivalent boxes of lumped links without URDF shapes (approximate: they turn with the owner)
    for (std::size_t k = 0; k < nb; ++k) {
      if (k == i || m.owner[k] != static_cast<int>(i) || !robot_.bodies[k].shapes.empty()) continue;
      Shape s;
      if (!equivalent_box(robot_.bodies[k], s)) continue;
      const Joint& jk = robot_.joints[static_cast<std::size_t>(robot_.bodies[k].joint)];
      if (jk.parent_body == static_cast<int>(i)) s.pose = jk.origin * s.pose;  // lumped into the parent
      shapes.push_back(s);
    }
    for (const Shape& s : shapes) {
      dGeomID g = nullptr;
      switch (s.kind) {
        case Shape::Kind::box: g = dCreateBox(m.space, s.size.x(), s.size.y(), s.size.z()); break;
        case Shape::Kind::sphere: g = dCreateSphere(m.space, s.size.x()); break;
        case Shape::Kind::cylinder: g = dCreateCylinder(m.space, s.size.x(), s.size.y()); break;
      }
      m.add_geom(g, GeomKind::robot, static_cast<int>(i));
      dGeomSetBody(g, body);
      const Eigen::Vector3d off = s.pose.translation() - b.com;
      dGeomSetOffsetPosition(g, off.x(), off.y(), off.z());
      dMatrix3 gr;
      to_ode(s.pose.linear(), gr);
      dGeomSetOffsetRotation(g, gr);
    }
  }

  // ---- joints ------------------------------------------------------------------------------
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

  // ---- self-collision pairs ----------------------------------------------------------------
  m.self_allowed.assign(nb * nb, 0);
  auto group = [&](const std::string& n, int& limb) -> int {  // 1 arm, 2 trunk, 3 leg, 0 other
    if (starts_with_any(n, config_.arm_prefixes, limb)) return 1;
    if (starts_with_any(n, config_.trunk_prefixes, limb)) return 2;
    if (starts_with_any(n, config_.leg_prefixes, limb)) return 3;
    limb = -1;
    return 0;
  };
  for (std::size_t a = 0; a < nb; ++a)
    for (std::size_t b = 0; b < nb; ++b) {
      if (a == b) continue;
      int la = -1, lb = -1;
      const int ga = group(robot_.bodies[a].name, la), gb = group(robot_.bodies[b].name, lb);
      bool allowed = false;
      if ((ga == 1 && (gb == 2 || gb == 3)) || (gb == 1 && (ga == 2 || ga == 3))) allowed = true;  // arm vs trunk / legs
      if (ga == 1 && gb == 1 && la != lb) allowed = true;  // right arm vs left arm
      if (ga == 3 && gb == 3 && la != lb) allowed = true;  // right leg vs left leg (feet included)
      m.self_allowed[a * nb + b] = allowed ? 1 : 0;
    }
  m.recording_overlaps = true;
  dSpaceCollide(m.space, impl_.get(), &near_callback);
  m.recording_overlaps = false;
  for (const auto& [a, b] : m.overlaps) {
    if (!m.self_allowed[static_cast<std::size_t>(a) * nb + static_cast<std::size_t>(b)]) continue;
    m.self_allowed[static_cast<std::size_t>(a) * nb + static_cast<std::size_t>(b)] = 0;
    m.self_allowed[static_cast<std::size_t>(b) * nb + static_cast<std::size_t>(a)] = 0;
    excluded_pairs_.emplace_back(robot_.bodies[static_cast<std::size_t>(a)].name, robot_.bodies[static_cast<std::size_t>(b)].name);
  }

  // ---- scene -------------------------------------------------------------------------------
  if (config_.scene.enabled) {
    const SceneConfig& sc = config_.scene;
    m.has_scene = true;
    m.scene.config = sc;
    const double d = sc.drawer_distance, yc = sc.lateral_offset, zt = sc.drawer_top_height, H = sc.drawer_height;
    const double W = sc.drawer_width, D = sc.drawer_depth, wall = task::kDrawerWall;
    auto static_box = [&](double x0, double x1, double y0, double y1, double z0, double z1) {
      dGeomID g = dCreateBox(m.space, x1 - x0, y1 - y0, z1 - z0);
      dGeomSetPosition(g, 0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1));
      m.add_geom(g, GeomKind::cabinet, -1);
    };
    const double cw = W / 2 + 0.03;  // cabinet half width
    static_box(d, d + D + 0.04, yc - cw, yc + cw, zt + 0.01, zt + 0.05);             // top
    static_box(d, d + D + 0.04, yc - cw, yc - W / 2 - 0.005, 0.0, zt + 0.01);        // right side
    static_box(d, d + D + 0.04, yc + W / 2 + 0.005, yc + cw, 0.0, zt + 0.01);        // left side
    static_box(d + D + 0.01, d + D + 0.04, yc - cw, yc + cw, 0.0, zt + 0.01);        // back
    static_box(d, d + D + 0.01, yc - W / 2 - 0.005, yc + W / 2 + 0.005, 0.0, zt - H - 0.005);  // base

    // drawer: one body, its position at the centre of its envelope
    const Eigen::Vector3d centre(d + 0.5 * (D - 0.02), yc, zt - 0.5 * H);
    m.drawer = dBodyCreate(m.world);
    dMass dm;
    dMassSetBoxTotal(&dm, sc.drawer_mass, D + 0.02, W, H);
    dBodySetMass(m.drawer, &dm);
    dBodySetPosition(m.drawer, centre.x(), centre.y(), centre.z());
    auto drawer_box = [&](double x0, double x1, double y0, double y1, double z0, double z1,
                          GeomKind kind = GeomKind::drawer) {
      dGeomID g = dCreateBox(m.space, x1 - x0, y1 - y0, z1 - z0);
      m.add_geom(g, kind, -1);
      dGeomSetBody(g, m.drawer);
      dGeomSetOffsetWorldPosition(g, 0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1));
    };
    drawer_box(d - 0.02, d, yc - W / 2, yc + W / 2, zt - H, zt, GeomKind::handle);    // front panel
    drawer_box(d, d + D, yc - W / 2, yc + W / 2, zt - H, zt - H + wall);              // bottom
    drawer_box(d, d + D, yc - W / 2, yc - W / 2 + wall, zt - H, zt - 0.03);           // right wall
    drawer_box(d, d + D, yc + W / 2 - wall, yc + W / 2, zt - H, zt - 0.03);           // left wall
    drawer_box(d + D - wall, d + D, yc - W / 2, yc + W / 2, zt - H, zt - 0.03);       // back wall
    // handle bar 0.12 m wide on two posts from the front panel (d - 0.02) to the bar
    const double hy = yc + sc.handle_lateral;
    const Eigen::Vector3d handle(d - sc.handle_protrusion, hy, zt - sc.handle_height_below_top);
    drawer_box(handle.x() - 0.015, handle.x() + 0.015, hy - 0.06, hy + 0.06, handle.z() - 0.0125, handle.z() + 0.0125,
               GeomKind::handle);
    drawer_box(handle.x() + 0.015, d - 0.02, hy - 0.06, hy - 0.045, handle.z() - 0.0125, handle.z() + 0.0125,
               GeomKind::handle);  // posts
    drawer_box(handle.x() + 0.015, d - 0.02, hy + 0.045, hy + 0.06, handle.z() - 0.0125, handle.z() + 0.0125,
               GeomKind::handle);
    m.handle_in_drawer = handle - centre;
    m.slide = dJointCreateSlider(m.world, nullptr);
    dJointAttach(m.slide, m.drawer, nullptr);
    dJointSetSliderAxis(m.slide, 1, 0, 0);  // position = drawer x displacement; opening is negative
    dJointSetSliderParam(m.slide, dParamLoStop, -sc.drawer_travel);
    dJointSetSliderParam(m.slide, dParamHiStop, 0.0);
    dJointSetSliderParam(m.slide, dParamVel, 0.0);
    dJointSetSliderParam(m.slide, dParamFMax, sc.drawer_friction);  // Coulomb friction of the slide

    // object resting on the drawer bottom
    const double s = sc.object_size;
    const double depth = std::clamp(sc.object_depth, 0.5 * s + wall, D - 0.5 * s - wall);
    m.object = dBodyCreate(m.world);
    dMass om;
    dMassSetBoxTotal(&om, sc.object_mass, s, s, s);
    dBodySetMass(m.object, &om);
    const double oy = std::clamp(yc + sc.object_lateral, yc - 0.5 * W + wall + 0.5 * s, yc + 0.5 * W - wall - 0.5 * s);
    dBodySetPosition(m.object, d + depth, oy, zt - H + wall + 0.5 * s + 1e-4);
    dGeomID og = dCreateBox(m.space, s, s, s);
    m.add_geom(og, GeomKind::object, -1);
    dGeomSetBody(og, m.object);
  }

  // ---- buffers and initial state -------------------------------------------------------------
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

void Simulation::push(const Eigen::Vector3d& force, double duration_s) {
  push_force_ = force;
  push_until_ = sensors_.time + duration_s;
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

void Simulation::update_grasps() {
  Impl& m = *impl_;
  if (!m.has_scene) return;
  for (int k = 0; k < 2; ++k) {
    if (m.gripper[k] < 0 || m.hand_body[k] < 0) continue;
    const bool closed = q_goal_[static_cast<std::size_t>(m.gripper[k])] < config_.gripper_closed_below;
    if (closed && !m.grasp_joint[k]) {
      const Eigen::Vector3d hand =
          (body_poses_[static_cast<std::size_t>(m.hand_body[k])] * m.hand_in_body[k]).translation();
      dBodyID target = nullptr;
      if ((hand - m.scene.handle_position).norm() < config_.grasp_radius) target = m.drawer;
      else if ((hand - m.scene.object_position).norm() < config_.grasp_radius) target = m.object;
      if (target) {
        // A ball joint at the grasp frame: the fingers (not modelled) hold the bar or the
        // object in place, but the hand may turn in them. The controller's hand tasks are
        // positions only; a fixed joint made every change of hand orientation along the pull
        // a fight between the stiff arm servos and the drawer's slide (docs/sim.md "Scene and grasp").
        m.grasp_joint[k] = dJointCreateBall(m.world, nullptr);
        dJointAttach(m.grasp_joint[k], m.bodies[static_cast<std::size_t>(m.owner[static_cast<std::size_t>(m.hand_body[k])])], target);
        dJointSetBallAnchor(m.grasp_joint[k], hand.x(), hand.y(), hand.z());
      }
    } else if (!closed && m.grasp_joint[k]) {
      dJointDestroy(m.grasp_joint[k]);
      m.grasp_joint[k] = nullptr;
    }
    sensors_.grasping[k] = m.grasp_joint[k] != nullptr;
  }
}

bool Simulation::step() {
  if (stopped_) return false;
  Impl& m = *impl_;
  update_grasps();
  m.contact_count = 0;
  m.capture_pre_step(body_poses_);
  m.save_state(sensors_);
  dSpaceCollide(m.space, impl_.get(), &near_callback);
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
  for (int c = 0; c < m.contact_count; ++c) {
    const ContactRecord& rec = m.contact_rec[static_cast<std::size_t>(c)];
    if (!rec.ground || rec.robot_body < 0) continue;
    const dJointFeedback& fb = m.contact_fb[static_cast<std::size_t>(c)];
    const Eigen::Vector3d f = rec.robot_is_first ? v3(fb.f1) : v3(fb.f2);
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
