// URDF -> walkreach model (host side; heap and exceptions allowed). Reads the URDF with
// the one URDF reader (sim/robot_description.hpp: urdfdom, massive links on fixed joints
// merged into their body, the model's requirements checked), after a pre-scan with
// tinyxml2 that names the problem in one line (unknown joint type, kinematic loop, NaN,
// ...) and gives the document order of the joints; turns every link into an operational
// frame, reads the named half-sitting
// configuration (<walkreach:configuration name="half_sitting">, ignored by urdfdom), and
// writes the model table (firmware/model/model_table.hpp). docs/model.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/model/model.hpp"

namespace walkreach::host {

// Thrown with a one-line message naming the file, the link/joint and the problem.
struct UrdfError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct BodyDescription {
  std::string link;                  // URDF link name
  std::string joint;                 // URDF joint moving it ("root_joint" for the base)
  int parent = -1;                   // body index
  model::JointType type = model::JointType::free_flyer;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // joint frame in the parent body
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // [m]
  double mass = 0.0;                                        // [kg] incl. merged fixed links
  Eigen::Vector3d com = Eigen::Vector3d::Zero();            // [m] body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();        // [kg m^2] about the CoM
  double lower = 0.0, upper = 0.0, velocity = 0.0, effort = 0.0;  // joints only
};

struct FrameDescription {
  std::string name;
  int body = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // in the body frame
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // [m]
};

struct RobotDescription {
  std::string name;
  std::vector<BodyDescription> bodies;  // topological order; body 0 the root link
  std::vector<FrameDescription> frames; // every body link first (same order), then fixed links
  std::vector<double> half_sitting;     // nq = 7 + joints: base xyz, quaternion xyzw, joints
  bool has_half_sitting = false;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  int joint_count() const { return static_cast<int>(bodies.size()) - 1; }
  double total_mass() const;
};

RobotDescription parse_urdf_file(const std::string& path);
RobotDescription parse_urdf_string(const std::string& xml, const std::string& source = "<urdf>");

// Model table image (kind model, layout kModelTableVersion); the model hash is its content hash.
std::vector<std::uint8_t> build_model_table(const RobotDescription& robot, const std::string& label = "");

// Parses and loads a model table image; throws UrdfError with the status and section.
std::unique_ptr<model::Model> load_model_image(const std::vector<std::uint8_t>& image, const std::string& source);

}  // namespace walkreach::host
