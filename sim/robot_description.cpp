#include "sim/robot_description.hpp"

#include <cmath>
#include <fstream>
#include <functional>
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

// Adds a link's inertial (given in its own frame) to a body, the link frame being at
// `link_in_body` in the body's link frame. Parallel-axis theorem for the combination.
void add_inertial(Body& body, const urdf::Link& link, const Eigen::Isometry3d& link_in_body) {
  if (!link.inertial || !(link.inertial->mass > 0.0)) return;
  const urdf::Inertial& in = *link.inertial;
  const Eigen::Isometry3d com_frame = link_in_body * to_iso(in.origin);
  Eigen::Matrix3d inertia_local;
  inertia_local << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Matrix3d inertia_b = com_frame.linear() * inertia_local * com_frame.linear().transpose();
  const double m1 = body.mass, m2 = in.mass, m = m1 + m2;
  const Eigen::Vector3d c1 = body.com, c2 = com_frame.translation();
  const Eigen::Vector3d c = (m1 * c1 + m2 * c2) / m;
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return (mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose())).eval();
  };
  body.inertia = body.inertia + shift(m1, c1 - c) + inertia_b + shift(m2, c2 - c);
  body.com = c;
  body.mass = m;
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

RobotDescription build(const urdf::ModelInterfaceSharedPtr& model) {
  if (!model) throw std::runtime_error("URDF parse error");
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw std::runtime_error("URDF has no root link");
  RobotDescription robot;
  robot.name = model->getName();

  // Depth-first over the link tree; children sorted as urdfdom keeps them (document order).
  std::function<void(const urdf::Link&, int, const Eigen::Isometry3d&)> visit =
      [&](const urdf::Link& link, int body_index, const Eigen::Isometry3d& link_in_body) {
        Body& body = robot.bodies[body_index];
        add_inertial(body, link, link_in_body);
        add_shapes(body, link, link_in_body, robot.warnings);
        robot.frames.push_back(Frame{link.name, body_index, link_in_body});
        for (const auto& child_joint : link.child_joints) {
          const urdf::Joint& j = *child_joint;
          const urdf::LinkConstSharedPtr child = model->getLink(j.child_link_name);
          if (!child) throw std::runtime_error("URDF joint " + j.name + ": missing child link");
          const Eigen::Isometry3d origin = link_in_body * to_iso(j.parent_to_joint_origin_transform);
          if (j.type == urdf::Joint::FIXED) {
            visit(*child, body_index, origin);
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
          if (!(axis.norm() > 0.0)) throw std::runtime_error("URDF joint " + j.name + ": zero axis");
          joint.axis = axis.normalized();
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
          visit(*child, child_index, Eigen::Isometry3d::Identity());
        }
      };
  Body root_body;
  root_body.name = root->name;
  robot.bodies.push_back(root_body);
  visit(*root, 0, Eigen::Isometry3d::Identity());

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

RobotDescription load_urdf_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read URDF file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_urdf_string(ss.str());
}

RobotDescription load_urdf_string(const std::string& xml) { return build(urdf::parseURDF(xml)); }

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
