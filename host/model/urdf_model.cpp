#include "host/model/urdf_model.hpp"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cmath>
#include <console_bridge/console.h>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "firmware/model/model_table.hpp"
#include "host/common/table_file.hpp"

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

Matrix3d to_matrix(const urdf::Rotation& r) {
  const Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  return q.normalized().toRotationMatrix();
}
Vector3d to_vector(const urdf::Vector3& v) { return Vector3d(v.x, v.y, v.z); }

Matrix3d rpy_matrix(double roll, double pitch, double yaw) {  // URDF: Rz(yaw) Ry(pitch) Rx(roll)
  return (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Vector3d::UnitX()))
      .toRotationMatrix();
}

bool positive_definite(const Matrix3d& I) {
  return I(0, 0) > 0.0 && I(0, 0) * I(1, 1) - I(0, 1) * I(1, 0) > 0.0 && I.determinant() > 0.0;
}

// A link's inertial in the body frame, given the link's pose in the body.
void link_inertial(const std::string& source, const urdf::Link& link, const Matrix3d& R, const Vector3d& p,
                   double& mass, Vector3d& com, Matrix3d& inertia) {
  const urdf::Inertial& in = *link.inertial;
  const std::string where = "link '" + link.name + "'";
  mass = in.mass;
  if (!(mass > 0.0)) fail(source, where + ": non-positive mass " + std::to_string(mass));
  Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) fail(source, where + ": non-finite inertia");
  if (!positive_definite(I))
    fail(source, where + ": non-positive inertia (the inertia matrix is not positive definite)");
  const Matrix3d Ro = R * to_matrix(in.origin.rotation);
  com = p + R * to_vector(in.origin.position);
  inertia = Ro * I * Ro.transpose();
}

// Two bodies -> one: total mass, combined CoM, inertia about it (parallel axes, RBDA Eq. 2.63).
void merge_inertial(double& m1, Vector3d& c1, Matrix3d& I1, double m2, const Vector3d& c2, const Matrix3d& I2) {
  const double m = m1 + m2;
  const Vector3d c = (m1 * c1 + m2 * c2) / m;
  auto shift = [&](double mi, const Vector3d& ci, const Matrix3d& Ii) {
    const Vector3d d = ci - c;
    return Matrix3d(Ii + mi * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose()));
  };
  I1 = shift(m1, c1, I1) + shift(m2, c2, I2);
  c1 = c;
  m1 = m;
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

  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // errors are ours, one line
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) fail(source, "urdfdom could not parse the URDF");

  RobotDescription out;
  out.name = urdf->getName();
  std::vector<FrameDescription> fixed_frames;
  struct Item {
    std::string link;
    int body;
    Matrix3d R;  // link frame in the body frame
    Vector3d p;
  };
  auto root_link = urdf->getLink(pre.root);
  if (!root_link->inertial) fail(source, "link '" + pre.root + "': missing <inertial> (the floating base needs one)");
  BodyDescription base;
  base.link = pre.root;
  base.joint = "root_joint";
  link_inertial(source, *root_link, Matrix3d::Identity(), Vector3d::Zero(), base.mass, base.com, base.inertia);
  out.bodies.push_back(base);
  // Depth-first, children in document order: the body order is the URDF's joint order.
  std::function<void(const Item&)> visit = [&](const Item& item) {
    const auto it = pre.child_joints.find(item.link);
    if (it == pre.child_joints.end()) return;
    for (const std::string& jname : it->second) {
      const urdf::JointConstSharedPtr joint = urdf->getJoint(jname);
      const std::string where = "joint '" + jname + "'";
      const urdf::LinkConstSharedPtr child = urdf->getLink(joint->child_link_name);
      const Matrix3d Rj = item.R * to_matrix(joint->parent_to_joint_origin_transform.rotation);
      const Vector3d pj = item.p + item.R * to_vector(joint->parent_to_joint_origin_transform.position);
      if (joint->type == urdf::Joint::FIXED) {
        FrameDescription f;
        f.name = child->name;
        f.body = item.body;
        f.rotation = Rj;
        f.translation = pj;
        fixed_frames.push_back(f);
        if (child->inertial) {
          double m;
          Vector3d c;
          Matrix3d I;
          link_inertial(source, *child, Rj, pj, m, c, I);
          BodyDescription& b = out.bodies[item.body];
          merge_inertial(b.mass, b.com, b.inertia, m, c, I);
        }
        visit({child->name, item.body, Rj, pj});
        continue;
      }
      BodyDescription b;
      b.link = child->name;
      b.joint = jname;
      b.parent = item.body;
      b.rotation = Rj;
      b.translation = pj;
      Vector3d axis = to_vector(joint->axis);
      if (!axis.allFinite() || axis.norm() < 1e-12) fail(source, where + ": zero or non-finite axis");
      axis.normalize();
      b.axis = axis;
      if (joint->type == urdf::Joint::PRISMATIC) {
        b.type = model::JointType::prismatic;
      } else if (axis == Vector3d::UnitX()) {
        b.type = model::JointType::revolute_x;
      } else if (axis == Vector3d::UnitY()) {
        b.type = model::JointType::revolute_y;
      } else if (axis == Vector3d::UnitZ()) {
        b.type = model::JointType::revolute_z;
      } else {
        b.type = model::JointType::revolute;
      }
      if (!joint->limits) fail(source, where + ": missing <limit> (velocity and effort limits are required)");
      b.lower = joint->type == urdf::Joint::CONTINUOUS ? -kUnbounded : joint->limits->lower;
      b.upper = joint->type == urdf::Joint::CONTINUOUS ? kUnbounded : joint->limits->upper;
      b.velocity = joint->limits->velocity;
      b.effort = joint->limits->effort;
      if (!(b.lower <= b.upper)) fail(source, where + ": lower limit above upper limit");
      if (!(b.velocity > 0.0)) fail(source, where + ": non-positive velocity limit");
      if (!(b.effort > 0.0)) fail(source, where + ": non-positive effort limit");
      if (!child->inertial)
        fail(source, "link '" + child->name + "': missing <inertial> (a link moved by a joint needs one)");
      link_inertial(source, *child, Matrix3d::Identity(), Vector3d::Zero(), b.mass, b.com, b.inertia);
      out.bodies.push_back(b);
      visit({child->name, static_cast<int>(out.bodies.size()) - 1, Matrix3d::Identity(), Vector3d::Zero()});
    }
  };
  visit({pre.root, 0, Matrix3d::Identity(), Vector3d::Zero()});
  for (std::size_t i = 0; i < out.bodies.size(); ++i) {
    FrameDescription f;
    f.name = out.bodies[i].link;
    f.body = static_cast<int>(i);
    out.frames.push_back(f);
  }
  out.frames.insert(out.frames.end(), fixed_frames.begin(), fixed_frames.end());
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
