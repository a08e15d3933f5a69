// The rigid-body model of the robot with Pinocchio's Model / Data split: a
// constant `Model` (topology, placements, inertias, limits, frames; loaded from the model
// table by load_model(), firmware/model/model_table.hpp) and a `Data` workspace holding
// every buffer the algorithms need, sized at compile time. No heap, no exceptions.
//
// Conventions (the same as Pinocchio's, so that numbers can be compared):
//  - Body 0 is the floating base (BODY on HRP-2). Body i >= 1 is moved by joint i - 1; its
//    parent has a smaller index (topological order). The body frame is the URDF child-link
//    frame, which is the joint frame.
//  - Configuration q (size nq = 7 + n_joints): base position in the world [m], base
//    orientation as a unit quaternion (x, y, z, w), then joint positions [rad or m].
//  - Velocity v and acceleration a (size nv = 6 + n_joints): base linear then angular
//    velocity [m/s, rad/s] EXPRESSED IN THE BASE FRAME (the base's spatial velocity in
//    local coordinates) and its time derivative in the same coordinates; then joint rates.
//  - Generalized forces tau (size nv): base wrench, force then torque [N, Nm], in the base
//    frame at the base origin; then joint torques [Nm or N].
//  - World frame: z up, gravity (0, 0, -g) with g from the table.
//  - Spatial vectors in the API are (linear, angular), 6-vectors.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <Eigen/LU>        // 3x3 determinants
#include <cstdint>

#include "firmware/common/capacity.hpp"

namespace walkreach::model {

inline constexpr int kMaxJoints = capacity::kMaxJoints;
inline constexpr int kMaxBodies = capacity::kMaxBodies;
inline constexpr int kMaxFrames = capacity::kMaxFrames;
inline constexpr int kMaxNq = 7 + kMaxJoints;
inline constexpr int kMaxNv = 6 + kMaxJoints;
inline constexpr int kNameBytes = 32;  // NUL-terminated names (URDF link / joint names)
static_assert(kMaxBodies <= 64, "support masks are 64-bit");

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using ConfigVector = Eigen::Matrix<double, kMaxNq, 1>;   // first nq entries used
using TangentVector = Eigen::Matrix<double, kMaxNv, 1>;  // first nv entries used
using Matrix6x = Eigen::Matrix<double, 6, kMaxNv>;       // first nv columns used
using Matrix3x = Eigen::Matrix<double, 3, kMaxNv>;       // first nv columns used
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Joint of body i >= 1. Numbers are stable (stored in the model table).
enum class JointType : std::uint8_t {
  free_flyer = 0,  // body 0 only
  revolute_x = 1,  // about the joint frame's x axis (specialized: Featherstone RBDA Table 4.1)
  revolute_y = 2,
  revolute_z = 3,
  revolute = 4,    // about a general unit axis
  prismatic = 5,   // along a general unit axis
};
const char* name(JointType type);

// Why a model, a table or an algorithm call was refused. Names are stable.
enum class [[nodiscard]] ModelStatus : std::uint8_t {
  ok = 0,
  wrong_kind = 1,            // the table is not a model table / unsupported layout version
  missing_section = 2,
  section_shape = 3,         // a section has the wrong type or element count
  too_many_joints = 4,       // above capacity::kMaxJoints
  too_many_frames = 5,       // above capacity::kMaxFrames
  bad_topology = 6,          // a parent index not smaller than its child, or out of range
  bad_joint_type = 7,
  bad_axis = 8,              // a joint axis that is not a unit vector
  bad_rotation = 9,          // a placement rotation that is not orthonormal
  bad_inertia = 10,          // non-positive mass, or an inertia not positive definite
  bad_limits = 11,           // lower > upper, or a non-positive velocity / effort limit
  bad_name = 12,             // a name that is empty or not NUL-terminated
  bad_configuration = 13,    // half-sitting outside the limits or a non-unit quaternion
  unknown_frame = 14,        // find_frame / find_joint: no such name
  no_support = 15,           // multibody ZMP: vertical ground reaction <= 0 (no contact)
  non_finite = 16,           // a NaN or infinity in an argument
};
const char* name(ModelStatus status);

struct Model {
  int n_joints = 0;  // actuated joints = n_bodies - 1
  int n_bodies = 0;
  int n_frames = 0;
  int nq = 7;
  int nv = 6;
  Vector3 gravity{0.0, 0.0, -9.81};  // [m/s^2] world frame

  // ---- per body (index 0: floating base) ----
  std::int16_t parent[kMaxBodies] = {};    // -1 for the base
  JointType joint_type[kMaxBodies] = {};
  Vector3 joint_axis[kMaxBodies];          // unit, joint (= body) frame
  // Joint placement: the joint frame in the parent body frame at q = 0.
  Matrix3 placement_rotation[kMaxBodies];
  Vector3 placement_translation[kMaxBodies];  // [m]
  bool placement_rotation_identity[kMaxBodies] = {};
  // 0, 1, 2: revolute about x, y, z with an identity placement rotation (the specialized
  // path of the algorithms); -1: any other joint (general 3x3 path). Set by load_model().
  std::int8_t elementary_axis[kMaxBodies] = {};
  bool placement_translation_zero[kMaxBodies] = {};  // joint at its parent's origin
  // Inertia in the body frame: mass [kg], CoM [m], rotational inertia about the CoM [kg m^2].
  double mass[kMaxBodies] = {};
  Vector3 com[kMaxBodies];
  Matrix3 inertia_com[kMaxBodies];
  // Precomputed for the algorithms (load_model): first moment h = m c [kg m], rotational
  // inertia about the body origin I_o = I_c + m [c]x^T [c]x [kg m^2], subtree mass [kg],
  // bit k of support[i] set iff body k is on the path from the base to body i (inclusive).
  Vector3 first_moment[kMaxBodies];
  Matrix3 inertia_origin[kMaxBodies];
  double subtree_mass[kMaxBodies] = {};
  std::uint64_t support[kMaxBodies] = {};
  double total_mass = 0.0;  // [kg]
  char body_name[kMaxBodies][kNameBytes] = {};   // URDF link names
  char joint_name[kMaxBodies][kNameBytes] = {};  // URDF joint names (base: "root_joint")

  // ---- per actuated joint j = body j + 1: limits ----
  double lower_limit[kMaxJoints] = {};     // [rad or m]
  double upper_limit[kMaxJoints] = {};
  double velocity_limit[kMaxJoints] = {};  // [rad/s or m/s]
  double effort_limit[kMaxJoints] = {};    // [Nm or N]

  // ---- operational frames: every link (including bodies) and fixed sub-links ----
  std::int16_t frame_body[kMaxFrames] = {};
  Matrix3 frame_rotation[kMaxFrames];     // frame in its body's frame
  Vector3 frame_translation[kMaxFrames];  // [m]
  char frame_name[kMaxFrames][kNameBytes] = {};

  // ---- named configuration: half-sitting (q layout above) ----
  ConfigVector half_sitting = ConfigVector::Zero();
};

// Workspace of the algorithms. Construct once (no allocation), reuse every tick.
struct Data {
  // Per joint: one sin/cos of the joint angle (compute_joint_placements), shared by every
  // algorithm that runs on the same q.
  double sin_q[kMaxBodies] = {};
  double cos_q[kMaxBodies] = {};
  // Local placement of body i in its parent: rotation liR (parent <- body) and translation;
  // set for the general joints only (elementary_axis < 0): the specialized path uses
  // sin_q / cos_q and the model's placement translation directly.
  Matrix3 liR[kMaxBodies];
  Vector3 lip[kMaxBodies];
  // World placement of every body: oR (world <- body), op [m].
  Matrix3 oR[kMaxBodies];
  Vector3 op[kMaxBodies];
  // World placement of every operational frame.
  Matrix3 oRf[kMaxFrames];
  Vector3 opf[kMaxFrames];

  // Body spatial velocity / acceleration / force in body coordinates (RNEA, Featherstone
  // RBDA Sec. 5.3): angular w, linear v (of the body origin); alpha, a; moment n, force f.
  Vector3 w[kMaxBodies];
  Vector3 v[kMaxBodies];
  Vector3 alpha[kMaxBodies];
  Vector3 a[kMaxBodies];
  Vector3 n[kMaxBodies];
  Vector3 f[kMaxBodies];

  // Subtree first moments in the world, sum m_k c_k over the subtree [kg m].
  Vector3 subtree_moment[kMaxBodies];

  TangentVector tau = TangentVector::Zero();  // rnea / gravity_torques result
  Vector3 com = Vector3::Zero();              // [m] world
  Matrix3x Jcom = Matrix3x::Zero();           // d com / d v
  Vector6 hg = Vector6::Zero();               // centroidal momentum: linear [kg m/s], angular about the CoM [kg m^2/s], world
};

// Finds a frame, a body or an actuated joint by name; returns -1 if absent.
int find_frame(const Model& model, const char* name);
int find_body(const Model& model, const char* name);
int find_joint(const Model& model, const char* name);  // actuated joint index (0..n_joints-1)

// Checks that q (nq entries) is finite with a unit quaternion (|1 - |quat|| <= 1e-6), and
// v / a (nv entries) finite. Algorithms assume these preconditions and do not check them.
ModelStatus check_configuration(const Model& model, const ConfigVector& q);
ModelStatus check_tangent(const Model& model, const TangentVector& v);

}  // namespace walkreach::model
