#include "sim/robot_description.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

namespace walkreach::sim {
namespace {

constexpr double kDefaultMass = 1e-3;  // [kg] for a movable link without <inertial> (ODE needs m > 0)

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

bool positive_definite(const Eigen::Matrix3d& I) {
  return I(0, 0) > 0.0 && I(0, 0) * I(1, 1) - I(0, 1) * I(1, 0) > 0.0 && I.determinant() > 0.0;
}

// Adds a link's inertial (given in its own frame) to a body, the link frame being at
// `link_in_body` in the body's link frame: the first one is the body's, the next ones are
// combined with it (parallel-axis theorem, RBDA Eq. 2.63). `moved`: the link is a body's
// own (the root or moved by a joint), not a fixed link lumped into it.
void add_inertial(Body& body, const urdf::Link& link, const Eigen::Isometry3d& link_in_body, bool moved,
                  const UrdfReadOptions& options) {
  const std::string where = "link '" + link.name + "'";
  if (options.require_model_data && moved && !link.inertial)
    throw std::runtime_error(where + ": missing <inertial> (" +
                             (body.parent < 0 ? "the floating base needs one)" : "a link moved by a joint needs one)"));
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  Eigen::Matrix3d inertia_local;
  inertia_local << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (options.require_model_data) {
    if (!(in.mass > 0.0)) throw std::runtime_error(where + ": non-positive mass " + std::to_string(in.mass));
    if (!inertia_local.allFinite()) throw std::runtime_error(where + ": non-finite inertia");
    if (!positive_definite(inertia_local))
      throw std::runtime_error(where + ": non-positive inertia (the inertia matrix is not positive definite)");
  }
  if (!(in.mass > 0.0)) return;
  const Eigen::Isometry3d com_frame = link_in_body * to_iso(in.origin);
  const Eigen::Matrix3d R = com_frame.linear();
  // Assigned, not initialised: Eigen then evaluates the product through a temporary, which
  // rounds as the model table has always been built (the two differ in the last bits).
  Eigen::Matrix3d inertia_b;
  inertia_b = R * inertia_local * R.transpose();
  const Eigen::Vector3d c2 = com_frame.translation();
  if (!(body.mass > 0.0)) {
    body.mass = in.mass;
    body.com = c2;
    body.inertia = inertia_b;
    return;
  }
  const double m1 = body.mass, m2 = in.mass, m = m1 + m2;
  const Eigen::Vector3d c = (m1 * body.com + m2 * c2) / m;
  auto shifted = [&](double mi, const Eigen::Vector3d& ci, const Eigen::Matrix3d& Ii) {
    const Eigen::Vector3d d = ci - c;
    return Eigen::Matrix3d(Ii + mi * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  body.inertia = shifted(m1, body.com, body.inertia) + shifted(m2, c2, inertia_b);
  body.com = c;
  body.mass = m;
}

// A movable joint's <limit> as the firmware model needs it (UrdfReadOptions::require_model_data).
void check_limits(const urdf::Joint& j) {
  const std::string where = "joint '" + j.name + "'";
  if (!j.limits) throw std::runtime_error(where + ": missing <limit> (velocity and effort limits are required)");
  if (j.type != urdf::Joint::CONTINUOUS && !(j.limits->lower <= j.limits->upper))
    throw std::runtime_error(where + ": lower limit above upper limit");
  if (!(j.limits->velocity > 0.0)) throw std::runtime_error(where + ": non-positive velocity limit");
  if (!(j.limits->effort > 0.0)) throw std::runtime_error(where + ": non-positive effort limit");
}

// A link's child joints in the order of UrdfReadOptions::joint_order (urdfdom's if empty).
std::vector<urdf::JointSharedPtr> ordered_children(const urdf::Link& link, const std::map<std::string, int>& rank) {
  std::vector<urdf::JointSharedPtr> children = link.child_joints;
  if (rank.empty()) return children;
  auto rank_of = [&](const urdf::JointSharedPtr& j) {
    const auto it = rank.find(j->name);
    return it == rank.end() ? static_cast<int>(rank.size()) : it->second;
  };
  std::stable_sort(children.begin(), children.end(),
                   [&](const urdf::JointSharedPtr& a, const urdf::JointSharedPtr& b) { return rank_of(a) < rank_of(b); });
  return children;
}

void add_shapes(Body& body, const urdf::Link& link, const Eigen::Isometry3d& link_in_body,
                std::vector<std::string>& warnings) {
  for (const auto& collision : link.collision_array) {
    if (!collision || !collision->geometry) continue;
    Shape s;
    s.pose = link_in_body * to_iso(collision->origin);
    switch (collision->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*collision->geometry);
        s.kind = Shape::Kind::box;
        s.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& b = static_cast<const urdf::Sphere&>(*collision->geometry);
        s.kind = Shape::Kind::sphere;
        s.size = Eigen::Vector3d(b.radius, 0, 0);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& b = static_cast<const urdf::Cylinder&>(*collision->geometry);
        s.kind = Shape::Kind::cylinder;
        s.size = Eigen::Vector3d(b.radius, b.length, 0);
        break;
      }
      default:
        warnings.push_back("link " + link.name + ": mesh collision geometry skipped (simple shapes only)");
        continue;
    }
    body.shapes.push_back(s);
  }
}

RobotDescription build(const urdf::ModelInterfaceSharedPtr& model, const UrdfReadOptions& options) {
  if (!model) throw std::runtime_error("urdfdom could not parse the URDF");
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw std::runtime_error("URDF has no root link");
  RobotDescription robot;
  robot.name = model->getName();

  std::map<std::string, int> rank;  // joint name -> place in options.joint_order
  for (std::size_t i = 0; i < options.joint_order.size(); ++i)
    rank.emplace(options.joint_order[i], static_cast<int>(i));
  // Depth-first over the link tree, children in options.joint_order.
  std::function<void(const urdf::Link&, int, const Eigen::Isometry3d&, bool)> visit =
      [&](const urdf::Link& link, int body_index, const Eigen::Isometry3d& link_in_body, bool moved) {
        Body& body = robot.bodies[body_index];
        add_inertial(body, link, link_in_body, moved, options);
        add_shapes(body, link, link_in_body, robot.warnings);
        robot.frames.push_back(Frame{link.name, body_index, link_in_body});
        for (const auto& child_joint : ordered_children(link, rank)) {
          const urdf::Joint& j = *child_joint;
          const urdf::LinkConstSharedPtr child = model->getLink(j.child_link_name);
          if (!child) throw std::runtime_error("URDF joint " + j.name + ": missing child link");
          const Eigen::Isometry3d origin = link_in_body * to_iso(j.parent_to_joint_origin_transform);
          if (j.type == urdf::Joint::FIXED) {
            visit(*child, body_index, origin, false);
            continue;
          }
          if (j.type == urdf::Joint::FLOATING || j.type == urdf::Joint::PLANAR || j.type == urdf::Joint::UNKNOWN)
            throw std::runtime_error("URDF joint " + j.name + ": type not supported by the simulator");
          Joint joint;
          joint.name = j.name;
          joint.kind = j.type == urdf::Joint::PRISMATIC    ? Joint::Kind::prismatic
                       : j.type == urdf::Joint::CONTINUOUS ? Joint::Kind::continuous
                                                           : Joint::Kind::revolute;
          joint.parent_body = body_index;
          joint.origin = origin;
          Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
          if (!axis.allFinite() || axis.norm() < 1e-12)
            throw std::runtime_error("joint '" + j.name + "': zero or non-finite axis");
          joint.axis = axis.normalized();
          if (options.require_model_data) check_limits(j);
          if (j.limits) {
            joint.lower = j.limits->lower;
            joint.upper = j.limits->upper;
            joint.effort = j.limits->effort;
            joint.velocity = j.limits->velocity;
          }
          if (j.dynamics) {
            joint.damping = j.dynamics->damping;
            joint.friction = j.dynamics->friction;
          }
          const int child_index = static_cast<int>(robot.bodies.size());
          joint.child_body = child_index;
          robot.joints.push_back(joint);
          Body child_body;
          child_body.name = child->name;
          child_body.parent = body_index;
          child_body.joint = static_cast<int>(robot.joints.size()) - 1;
          robot.bodies.push_back(child_body);
          visit(*child, child_index, Eigen::Isometry3d::Identity(), true);
        }
      };
  Body root_body;
  root_body.name = root->name;
  robot.bodies.push_back(root_body);
  visit(*root, 0, Eigen::Isometry3d::Identity(), true);

  for (Body& b : robot.bodies) {
    if (!(b.mass > 0.0)) {
      b.mass = kDefaultMass;
      b.com.setZero();
      b.inertia = Eigen::Matrix3d::Identity() * 1e-6;
      b.approximated_mass = true;
      robot.warnings.push_back("link " + b.name + ": no mass in the URDF, " + std::to_string(kDefaultMass) + " kg used");
    }
  }
  return robot;
}

}  // namespace

double RobotDescription::total_mass() const {
  double m = 0.0;
  for (const Body& b : bodies) m += b.mass;
  return m;
}

int RobotDescription::find_joint(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

int RobotDescription::find_body(const std::string& body_name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == body_name) return static_cast<int>(i);
  return -1;
}

const Frame* RobotDescription::find_frame(const std::string& frame_name) const {
  for (const Frame& f : frames)
    if (f.name == frame_name) return &f;
  return nullptr;
}

RobotDescription load_urdf_file(const std::string& path, const UrdfReadOptions& options) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read URDF file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_urdf_string(ss.str(), options);
}

RobotDescription load_urdf_string(const std::string& xml, const UrdfReadOptions& options) {
  return build(urdf::parseURDF(xml), options);
}

Eigen::Isometry3d joint_motion(const Joint& joint, double q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (joint.kind == Joint::Kind::prismatic)
    t.translation() = joint.axis * q;
  else
    t.linear() = Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
  return t;
}

void forward_kinematics(const RobotDescription& robot, const Eigen::Isometry3d& root_pose, const double* q,
                        std::vector<Eigen::Isometry3d>& body_poses) {
  body_poses.resize(robot.bodies.size());
  body_poses[0] = root_pose;
  for (std::size_t i = 1; i < robot.bodies.size(); ++i) {
    const Body& b = robot.bodies[i];
    const Joint& j = robot.joints[b.joint];
    body_poses[i] = body_poses[b.parent] * j.origin * joint_motion(j, q[b.joint]);
  }
}

}  // namespace walkreach::sim
