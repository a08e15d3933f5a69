#include "host/model/urdf_model.hpp"

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <cmath>
#include <console_bridge/console.h>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "firmware/model/model_table.hpp"
#include "host/common/table_file.hpp"
#include "sim/robot_description.hpp"

namespace walkreach::host {

double RobotDescription::total_mass() const {
  double m = 0.0;
  for (const BodyDescription& b : bodies) m += b.mass;
  return m;
}

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr const char* kConfigurationElement = "walkreach:configuration";
constexpr const char* kConfigurationJoint = "walkreach:joint";
constexpr double kUnbounded = 1e9;  // [rad] position limit stored for continuous joints

struct Prescan {
  std::vector<std::string> links;                              // document order
  std::vector<std::string> joints;                             // document order
  std::map<std::string, std::vector<std::string>> child_joints;  // link -> joints, document order
  std::map<std::string, std::string> joint_type, joint_parent, joint_child;
  std::map<std::string, std::string> parent_joint_of;          // child link -> joint
  std::string root;
  int movable = 0;
};

[[noreturn]] void fail(const std::string& source, const std::string& message) {
  throw UrdfError(source + ": " + message);
}

// Every number in a space-separated attribute must parse and be finite.
void check_numbers(const std::string& source, const std::string& where, const tinyxml2::XMLElement* e,
                   const char* attribute) {
  if (!e) return;
  const char* text = e->Attribute(attribute);
  if (!text) return;
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0')
      fail(source, where + ": <" + e->Name() + " " + attribute + "> is not a number: '" + token + "'");
    if (!std::isfinite(x))
      fail(source, where + ": <" + e->Name() + " " + attribute + "> is not finite: '" + token + "'");
  }
}

Prescan prescan(const tinyxml2::XMLElement* robot, const std::string& source) {
  Prescan p;
  std::set<std::string> link_set;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (!name || !*name) fail(source, "a <link> without a name");
    if (!link_set.insert(name).second) fail(source, std::string("link '") + name + "' is defined twice");
    if (std::strlen(name) >= static_cast<std::size_t>(model::kNameBytes))
      fail(source, std::string("link '") + name + "': name longer than " + std::to_string(model::kNameBytes - 1) +
                       " characters");
    p.links.push_back(name);
    const std::string where = std::string("link '") + name + "'";
    if (auto* in = l->FirstChildElement("inertial")) {
      check_numbers(source, where, in->FirstChildElement("origin"), "xyz");
      check_numbers(source, where, in->FirstChildElement("origin"), "rpy");
      check_numbers(source, where, in->FirstChildElement("mass"), "value");
      for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
        check_numbers(source, where, in->FirstChildElement("inertia"), a);
    }
  }
  std::set<std::string> joint_set;
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    if (!name || !*name) fail(source, "a <joint> without a name");
    const std::string where = std::string("joint '") + name + "'";
    if (!joint_set.insert(name).second) fail(source, where + " is defined twice");
    if (std::strlen(name) >= static_cast<std::size_t>(model::kNameBytes))
      fail(source, where + ": name longer than " + std::to_string(model::kNameBytes - 1) + " characters");
    const char* type = j->Attribute("type");
    const std::string t = type ? type : "";
    if (t == "floating" || t == "planar")
      fail(source, where + ": unsupported joint type '" + t + "' (revolute, continuous, prismatic, fixed)");
    if (t != "revolute" && t != "continuous" && t != "prismatic" && t != "fixed")
      fail(source, where + ": unknown joint type '" + t + "'");
    const auto* parent = j->FirstChildElement("parent");
    const auto* child = j->FirstChildElement("child");
    const char* pl = parent ? parent->Attribute("link") : nullptr;
    const char* cl = child ? child->Attribute("link") : nullptr;
    if (!pl || !cl) fail(source, where + ": missing <parent link> or <child link>");
    if (!link_set.count(pl)) fail(source, where + ": unknown parent link '" + pl + "'");
    if (!link_set.count(cl)) fail(source, where + ": unknown child link '" + cl + "'");
    if (std::string(pl) == cl) fail(source, "kinematic loop: " + where + " connects link '" + pl + "' to itself");
    const auto previous = p.parent_joint_of.find(cl);
    if (previous != p.parent_joint_of.end())
      fail(source, std::string("kinematic loop: link '") + cl + "' is the child of joints '" + previous->second +
                       "' and '" + name + "'");
    p.parent_joint_of[cl] = name;
    p.joints.push_back(name);
    p.joint_type[name] = t;
    p.joint_parent[name] = pl;
    p.joint_child[name] = cl;
    p.child_joints[pl].push_back(name);
    if (t != "fixed") ++p.movable;
    check_numbers(source, where, j->FirstChildElement("origin"), "xyz");
    check_numbers(source, where, j->FirstChildElement("origin"), "rpy");
    check_numbers(source, where, j->FirstChildElement("axis"), "xyz");
    for (const char* a : {"lower", "upper", "velocity", "effort"})
      check_numbers(source, where, j->FirstChildElement("limit"), a);
  }
  if (p.links.empty()) fail(source, "no <link>");
  std::vector<std::string> roots;
  for (const std::string& l : p.links)
    if (!p.parent_joint_of.count(l)) roots.push_back(l);
  if (roots.empty()) fail(source, "kinematic loop: every link has a parent joint (no root link)");
  if (roots.size() > 1) fail(source, "more than one root link: '" + roots[0] + "' and '" + roots[1] + "'");
  p.root = roots[0];
  // With one parent per link and one root, a link the root does not reach sits on a cycle.
  std::set<std::string> reached{p.root};
  std::vector<std::string> stack{p.root};
  while (!stack.empty()) {
    const std::string l = stack.back();
    stack.pop_back();
    for (const std::string& j : p.child_joints[l])
      if (reached.insert(p.joint_child[j]).second) stack.push_back(p.joint_child[j]);
  }
  for (const std::string& l : p.links)
    if (!reached.count(l))
      fail(source, "kinematic loop: link '" + l + "' is on a cycle of joints not connected to the root '" + p.root + "'");
  if (p.movable > model::kMaxJoints)
    fail(source, "too many joints: " + std::to_string(p.movable) + " movable joints, the firmware capacity is " +
                     std::to_string(model::kMaxJoints));
  if (static_cast<int>(p.links.size()) > model::kMaxFrames)
    fail(source, "too many links: " + std::to_string(p.links.size()) + " links (frames), the firmware capacity is " +
                     std::to_string(model::kMaxFrames));
  return p;
}

Matrix3d rpy_matrix(double roll, double pitch, double yaw) {  // URDF: Rz(yaw) Ry(pitch) Rx(roll)
  return (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Vector3d::UnitX()))
      .toRotationMatrix();
}

// A revolute or continuous joint about exactly x, y or z: the specialized path; else general.
model::JointType joint_type(const sim::Joint& joint) {
  if (joint.kind == sim::Joint::Kind::prismatic) return model::JointType::prismatic;
  if (joint.axis == Vector3d::UnitX()) return model::JointType::revolute_x;
  if (joint.axis == Vector3d::UnitY()) return model::JointType::revolute_y;
  if (joint.axis == Vector3d::UnitZ()) return model::JointType::revolute_z;
  return model::JointType::revolute;
}

void read_configuration(const tinyxml2::XMLElement* robot, const std::string& source, RobotDescription& out) {
  const int nj = out.joint_count();
  out.half_sitting.assign(7 + nj, 0.0);
  out.half_sitting[6] = 1.0;
  for (auto* c = robot->FirstChildElement(kConfigurationElement); c;
       c = c->NextSiblingElement(kConfigurationElement)) {
    const char* name = c->Attribute("name");
    if (!name || std::string(name) != "half_sitting") continue;
    const std::string where = "configuration 'half_sitting'";
    check_numbers(source, where, c, "base_xyz");
    check_numbers(source, where, c, "base_rpy");
    double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0};
    if (const char* t = c->Attribute("base_xyz")) {
      std::istringstream in(t);
      if (!(in >> xyz[0] >> xyz[1] >> xyz[2])) fail(source, where + ": base_xyz needs 3 numbers");
    }
    if (const char* t = c->Attribute("base_rpy")) {
      std::istringstream in(t);
      if (!(in >> rpy[0] >> rpy[1] >> rpy[2])) fail(source, where + ": base_rpy needs 3 numbers");
    }
    const Eigen::Quaterniond quat(rpy_matrix(rpy[0], rpy[1], rpy[2]));
    out.half_sitting[0] = xyz[0];
    out.half_sitting[1] = xyz[1];
    out.half_sitting[2] = xyz[2];
    out.half_sitting[3] = quat.x();
    out.half_sitting[4] = quat.y();
    out.half_sitting[5] = quat.z();
    out.half_sitting[6] = quat.w();
    std::vector<bool> seen(nj, false);
    for (auto* j = c->FirstChildElement(kConfigurationJoint); j; j = j->NextSiblingElement(kConfigurationJoint)) {
      const char* jn = j->Attribute("name");
      const std::string jname = jn ? jn : "";
      int index = -1;
      for (int k = 0; k < nj; ++k)
        if (out.bodies[k + 1].joint == jname) index = k;
      if (index < 0) fail(source, where + ": unknown or fixed joint '" + jname + "'");
      check_numbers(source, where + " joint '" + jname + "'", j, "position");
      double value = 0.0;
      if (j->QueryDoubleAttribute("position", &value) != tinyxml2::XML_SUCCESS)
        fail(source, where + ": joint '" + jname + "' needs a position");
      const BodyDescription& b = out.bodies[index + 1];
      if (value < b.lower - 1e-9 || value > b.upper + 1e-9)
        fail(source, where + ": joint '" + jname + "' position " + std::to_string(value) + " is outside its limits");
      out.half_sitting[7 + index] = value;
      seen[index] = true;
    }
    for (int k = 0; k < nj; ++k)
      if (!seen[k]) fail(source, where + ": joint '" + out.bodies[k + 1].joint + "' is missing");
    out.has_half_sitting = true;
  }
}

}  // namespace

RobotDescription parse_urdf_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_urdf_string(text.str(), path);
}

RobotDescription parse_urdf_string(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    fail(source, std::string("XML error: ") + (doc.ErrorStr() ? doc.ErrorStr() : "unknown"));
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) fail(source, "no <robot> element");
  const Prescan pre = prescan(robot, source);

  // The one URDF reader (sim/robot_description.hpp): bodies and joints in document order,
  // fixed links lumped, with what the firmware model needs checked.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // errors are ours, one line
  sim::UrdfReadOptions options;
  options.joint_order = pre.joints;
  options.require_model_data = true;
  sim::RobotDescription tree;
  try {
    tree = sim::load_urdf_string(xml, options);
  } catch (const std::runtime_error& e) {
    fail(source, e.what());
  }

  RobotDescription out;
  out.name = tree.name;
  for (const sim::Body& body : tree.bodies) {
    BodyDescription b;
    b.link = body.name;
    b.parent = body.parent;
    b.mass = body.mass;
    b.com = body.com;
    b.inertia = body.inertia;
    if (body.joint < 0) {
      b.joint = "root_joint";
    } else {
      const sim::Joint& joint = tree.joints[static_cast<std::size_t>(body.joint)];
      b.joint = joint.name;
      b.rotation = joint.origin.linear();
      b.translation = joint.origin.translation();
      b.axis = joint.axis;
      b.type = joint_type(joint);
      const bool continuous = joint.kind == sim::Joint::Kind::continuous;
      b.lower = continuous ? -kUnbounded : joint.lower;
      b.upper = continuous ? kUnbounded : joint.upper;
      b.velocity = joint.velocity;
      b.effort = joint.effort;
    }
    out.bodies.push_back(b);
  }
  // every body's own link first (body order), then the fixed links (depth-first)
  for (std::size_t i = 0; i < out.bodies.size(); ++i) {
    FrameDescription f;
    f.name = out.bodies[i].link;
    f.body = static_cast<int>(i);
    out.frames.push_back(f);
  }
  for (const sim::Frame& frame : tree.frames) {
    if (frame.name == tree.bodies[static_cast<std::size_t>(frame.body)].name) continue;  // a body's own link
    FrameDescription f;
    f.name = frame.name;
    f.body = frame.body;
    f.rotation = frame.pose.linear();
    f.translation = frame.pose.translation();
    out.frames.push_back(f);
  }
  read_configuration(robot, source, out);
  return out;
}

std::vector<std::uint8_t> build_model_table(const RobotDescription& robot, const std::string& label) {
  using model::ModelSection;
  const auto id = [](ModelSection s) { return static_cast<std::uint16_t>(s); };
  const int nb = static_cast<int>(robot.bodies.size());
  const int nj = nb - 1;
  const int nf = static_cast<int>(robot.frames.size());
  const std::uint32_t name_bytes = model::kNameBytes;
  std::vector<std::int32_t> parent, frame_body;
  std::vector<std::uint8_t> type, body_names(nb * name_bytes, 0), joint_names(nb * name_bytes, 0),
      frame_names(nf * name_bytes, 0);
  std::vector<double> axis, placement, inertia, limits, frame_placement;
  auto put_name = [&](std::vector<std::uint8_t>& v, int row, const std::string& s) {
    if (s.empty() || s.size() >= name_bytes) throw UrdfError("name '" + s + "' is empty or too long");
    std::memcpy(v.data() + row * name_bytes, s.data(), s.size());
  };
  auto put_placement = [](std::vector<double>& v, const Matrix3d& R, const Vector3d& p) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v.push_back(R(r, c));
    for (int k = 0; k < 3; ++k) v.push_back(p[k]);
  };
  for (int i = 0; i < nb; ++i) {
    const BodyDescription& b = robot.bodies[i];
    parent.push_back(b.parent);
    type.push_back(static_cast<std::uint8_t>(b.type));
    for (int k = 0; k < 3; ++k) axis.push_back(b.axis[k]);
    put_placement(placement, b.rotation, b.translation);
    inertia.insert(inertia.end(), {b.mass, b.com.x(), b.com.y(), b.com.z(), b.inertia(0, 0), b.inertia(0, 1),
                                   b.inertia(0, 2), b.inertia(1, 1), b.inertia(1, 2), b.inertia(2, 2)});
    if (i > 0) limits.insert(limits.end(), {b.lower, b.upper, b.velocity, b.effort});
    put_name(body_names, i, b.link);
    put_name(joint_names, i, b.joint);
  }
  for (int k = 0; k < nf; ++k) {
    const FrameDescription& f = robot.frames[k];
    frame_body.push_back(f.body);
    put_placement(frame_placement, f.rotation, f.translation);
    put_name(frame_names, k, f.name);
  }
  std::vector<double> half = robot.half_sitting;
  if (half.size() != static_cast<std::size_t>(7 + nj)) {
    half.assign(7 + nj, 0.0);
    half[6] = 1.0;
  }
  TableBuilder t;
  t.add_u32(id(ModelSection::dims), {static_cast<std::uint32_t>(nj), static_cast<std::uint32_t>(nb),
                                     static_cast<std::uint32_t>(nf), 0u});
  t.add_i32(id(ModelSection::body_parent), parent);
  t.add_u8(id(ModelSection::joint_type), type);
  t.add_f64(id(ModelSection::joint_axis), axis, 3);
  t.add_f64(id(ModelSection::joint_placement), placement, 12);
  t.add_f64(id(ModelSection::body_inertia), inertia, 10);
  t.add_f64(id(ModelSection::joint_limits), limits, 4);
  t.add_i32(id(ModelSection::frame_body), frame_body);
  t.add_f64(id(ModelSection::frame_placement), frame_placement, 12);
  t.add_u8(id(ModelSection::body_names), body_names, name_bytes);
  t.add_u8(id(ModelSection::joint_names), joint_names, name_bytes);
  t.add_u8(id(ModelSection::frame_names), frame_names, name_bytes);
  t.add_f64(id(ModelSection::half_sitting), half);
  t.add_f64(id(ModelSection::gravity), {robot.gravity.x(), robot.gravity.y(), robot.gravity.z()});
  std::string l = label.empty() ? "urdf " + robot.name : label;
  if (l.size() >= tables::kLabelBytes) l.resize(tables::kLabelBytes - 1);
  return t.finish(tables::TableKind::model, model::kModelTableVersion, 0, l);
}

std::unique_ptr<model::Model> load_model_image(const std::vector<std::uint8_t>& image, const std::string& source) {
  tables::TableView view;
  const tables::TableStatus ts = view.parse(image.data(), image.size(), {tables::TableKind::model, 0, false, 0});
  if (ts != tables::TableStatus::ok)
    throw UrdfError(source + ": invalid table: " + tables::name(ts) + ": " + tables::describe(ts));
  auto m = std::make_unique<model::Model>();
  model::ModelLoadError error;
  const model::ModelStatus ms = model::load_model(view, *m, &error);
  if (ms != model::ModelStatus::ok)
    throw UrdfError(source + ": invalid model table: " + model::name(ms) + " in section " + model::name(error.section) +
                    (error.index >= 0 ? " element " + std::to_string(error.index) : std::string()));
  return m;
}

}  // namespace walkreach::host
