// The URDF reader of walkreach: a rigid-body tree read from a URDF (urdfdom) with the
// fixed links lumped, in the form the ODE builder and the kinematic tools of the simulator
// use, and the one `walkreach model build` converts into the firmware's model table
// (host/model/urdf_model.hpp, docs/model.md "Conversion rules"). Host code.
//
// Why here: the simulator needs it and sim/ must not include host/; host/ may use sim/, so
// both read URDFs through this one reader (library wr_robot_description: urdfdom and Eigen,
// no ODE). The firmware never reads a URDF: it loads the table.
//
// URDF conventions (ROS REP 103/120, urdf/XML/joint): a joint's <origin> is the pose of
// the joint frame (= child link frame at q = 0) in the parent link frame; <axis> is in
// the joint frame; <inertial><origin> is the CoM frame in the link frame and the inertia
// tensor is about the CoM, in that frame.
//
// Fixed joints are lumped: a link attached by a fixed joint is merged into its parent
// body (mass, inertia and collision shapes combined) and kept as a named Frame. Every
// movable joint (revolute, continuous, prismatic) gives one Body.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace walkreach::sim {

struct Shape {
  enum class Kind { box, sphere, cylinder } kind = Kind::box;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // in the body's link frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents [m]; sphere: (r,0,0); cylinder: (r, length, 0), axis z
};

struct Body {
  std::string name;       // URDF link name of the body's root link
  int parent = -1;        // parent body index, -1 for the root (floating base)
  int joint = -1;         // index into RobotDescription::joints of the joint to the parent
  double mass = 0.0;      // [kg], lumped over fixed children
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          // [m], link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();      // [kg m^2] about the CoM, link frame axes
  std::vector<Shape> shapes;
  bool approximated_mass = false;  // URDF gave no (or zero) mass: a small default was used
};

struct Joint {
  enum class Kind { revolute, continuous, prismatic } kind = Kind::revolute;
  std::string name;
  int parent_body = -1;
  int child_body = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // joint frame in the parent *body* link frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // unit, joint frame
  double lower = 0.0, upper = 0.0;  // [rad] or [m]; continuous: unlimited
  double effort = 0.0;              // [N m] or [N]: the servo's torque limit
  double velocity = 0.0;            // [rad/s] or [m/s]
  double damping = 0.0;             // [N m s/rad] URDF <dynamics damping>
  double friction = 0.0;            // [N m] URDF <dynamics friction> (Coulomb)
};

struct Frame {
  std::string name;  // URDF link name of a fixed-attached link (sole, sensor, hand frames), or a body's own name
  int body = -1;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // in the body's link frame
};

struct RobotDescription {
  std::string name;
  std::vector<Body> bodies;  // bodies[0] is the root; parents come before children
  std::vector<Joint> joints; // movable joints, depth-first (UrdfReadOptions::joint_order); Body::joint points here
  std::vector<Frame> frames; // every URDF link, including the bodies' own link frames
  std::vector<std::string> warnings;  // what the reader approximated (no mass, mesh shapes skipped)

  double total_mass() const;
  int find_joint(const std::string& name) const;  // -1 if absent
  int find_body(const std::string& name) const;   // -1 if absent
  const Frame* find_frame(const std::string& name) const;  // nullptr if absent
};

struct UrdfReadOptions {
  // Order of a link's child joints, hence of the bodies and joints. Empty: urdfdom's (by
  // joint name), the simulator's body order. Otherwise every joint name in URDF document
  // order: the joint order of the firmware model (docs/model.md).
  std::vector<std::string> joint_order;
  // The firmware model's requirements (docs/model.md "Conversion rules"): the root, every
  // link a joint moves and every fixed link with an <inertial> have a positive mass and a
  // positive-definite inertia; every movable joint has a <limit> with lower <= upper (but
  // continuous ones) and positive velocity and effort. Off (the simulator): a body without
  // mass gets a small default one (Body::approximated_mass), limits are optional.
  bool require_model_data = false;
};

// Reads a URDF file or string. Throws std::runtime_error with a one-line message on a
// missing file, a parse error, a tree it cannot simulate (no root, a floating/planar
// joint, a zero axis) or, with require_model_data, what the model lacks ("link 'X': ...").
RobotDescription load_urdf_file(const std::string& path, const UrdfReadOptions& options = {});
RobotDescription load_urdf_string(const std::string& xml, const UrdfReadOptions& options = {});

// Forward kinematics of the tree: link-frame poses of every body in the world, given the
// root link pose and joint positions indexed like `joints`.
void forward_kinematics(const RobotDescription& robot, const Eigen::Isometry3d& root_pose, const double* q,
                        std::vector<Eigen::Isometry3d>& body_poses);

// Transform of a joint at position q: rotation about / translation along its axis.
Eigen::Isometry3d joint_motion(const Joint& joint, double q);

}  // namespace walkreach::sim
