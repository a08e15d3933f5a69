// The ODE state behind sim::Simulation, shared by the files of sim/ that build and run it
// (docs/sim.md "Source layout"). Private to sim/: nothing outside sim/ includes it.
//
// Where each seam lives:
//   simulation.cpp      the constructor's sequence of steps, step(), the step redo state
//   model_building.cpp  joint order, frames, compound joints and lumped bodies, placement
//   ode_world.cpp       the ODE world, bodies and joints
//   collision.cpp       collision shapes, the near callback, self-collision pairs
//   servos.cpp          servo parameters, targets and the servo rows
//   sensors.cpp         read_sensors
//   scene.cpp           the drawer scene and the grasps
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <ode/ode.h>

#include "sim/simulation.hpp"

namespace walkreach::sim {

constexpr int kMaxContactFeedback = 512;  // contact joints with force feedback per step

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
  bool self = false;         // the other side is a robot body too (self-collision)
  int other_body = -1;       // that robot body
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

inline Eigen::Vector3d v3(const dReal* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

inline Eigen::Matrix3d rotation_of(dBodyID b) {
  const dReal* r = dBodyGetRotation(b);  // row-major 3x4
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

inline void to_ode(const Eigen::Matrix3d& m, dMatrix3 r) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i * 4 + j] = m(i, j);
    r[i * 4 + 3] = 0.0;
  }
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

// Joint angles, rates, axes and dual basis of a ball compound from the two ODE bodies (ode_world.cpp).
void ball_geometry(BallCompound& c, dBodyID parent, dBodyID child);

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

  // Contacts of one candidate pair of geoms (collision.cpp); collide_all: every pair of the space.
  void collide(dGeomID o1, dGeomID o2);
  void collide_all();

  // Owns the ODE objects, so that a constructor that throws half way leaks nothing.
  ~Impl() {
    if (contact_group) dJointGroupDestroy(contact_group);
    if (space) dSpaceDestroy(space);  // destroys the geoms it holds
    if (world) dWorldDestroy(world);  // destroys bodies and joints
  }

  // State of every dynamic body and the sensor values the servos read, to redo a step
  // (simulation.cpp).
  struct BodyState {
    dReal pos[3], quat[4], lin[3], ang[3];
  };
  std::vector<dBodyID> dynamic;          // robot bodies, then the scene's
  std::vector<BodyState> saved;
  std::vector<double> saved_q, saved_dq;
  double saved_time = 0.0;
  Eigen::Vector3d saved_imu_velocity = Eigen::Vector3d::Zero();
  std::vector<char> bounded;             // servo rows currently bounded by their torque limit

  void save_state(const SimSensors& s);
  void restore_state(SimSensors& s, std::vector<Eigen::Isometry3d>& link_poses);
  void capture_pre_step(const std::vector<Eigen::Isometry3d>& link_poses);
};

}  // namespace walkreach::sim
