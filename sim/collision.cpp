// Collision and contact of the simulator (docs/sim.md "Model", "Contact"): the collision
// space and the ground plane, the collision shapes of the robot bodies (sole boxes, URDF
// shapes, equivalent boxes), the near callback that makes the contact joints, and the
// self-collision pairs.
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "sim/simulation_impl.hpp"

namespace walkreach::sim {
namespace {

void near_callback(void* data, dGeomID o1, dGeomID o2) { static_cast<Simulation::Impl*>(data)->collide(o1, o2); }

bool starts_with_any(const std::string& s, const std::vector<std::string>& prefixes, int& which) {
  for (std::size_t i = 0; i < prefixes.size(); ++i)
    if (!prefixes[i].empty() && s.rfind(prefixes[i], 0) == 0) {
      which = static_cast<int>(i);
      return true;
    }
  return false;
}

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

// The friction pyramid's first direction for a contact of `normal` on a body of rotation R
// (ODE's row-major 3x4): the body's x axis on the contact plane, or its y axis when x lies
// along the normal. False if neither does (then ODE's own direction stays).
bool friction_along_body(const dReal* R, const dReal* normal, dReal fdir[3]) {
  const Eigen::Vector3d n(normal[0], normal[1], normal[2]);
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d a(R[axis], R[4 + axis], R[8 + axis]);  // the body's axis in the world: a column
    const Eigen::Vector3d tangent = a - a.dot(n) * n;
    if (tangent.norm() < 1e-3) continue;
    const Eigen::Vector3d t = tangent.normalized();
    fdir[0] = t.x(), fdir[1] = t.y(), fdir[2] = t.z();
    return true;
  }
  return false;
}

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
  // Robot on the ground: the friction pyramid's first direction along the robot body's x
  // axis (the sole's), not ODE's default from the normal alone, which is fixed to the world
  // for a level ground: a world-fixed pyramid makes the friction depend on which way the
  // robot faces (docs/sim.md "Contact"). Scene contacts (object, drawer, hand) keep ODE's
  // default: turned with the drawer, the object's friction in it changed how far it slid
  // in sim_scene_test's pull (11.6 mm against the drawer instead of 3.8).
  const dReal* body_rotation = robot_ground ? dBodyGetRotation(r1 ? b1 : b2) : nullptr;
  for (int k = 0; k < n; ++k) {
    dContact c{};
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    c.surface.mu = mu;
    c.surface.soft_erp = soft_erp;
    c.surface.soft_cfm = soft_cfm;
    c.geom = cg[k];
    if (body_rotation != nullptr && friction_along_body(body_rotation, cg[k].normal, c.fdir1)) c.surface.mode |= dContactFDir1;
    dJointID j = dJointCreateContact(world, contact_group, &c);
    dJointAttach(j, b1, b2);
    if (contact_count < kMaxContactFeedback) {
      dJointSetFeedback(j, &contact_fb[static_cast<std::size_t>(contact_count)]);
      ContactRecord& rec = contact_rec[static_cast<std::size_t>(contact_count)];
      rec.ground = ground;
      rec.self = r1 && r2;
      rec.other_body = rec.self ? i2->body : -1;
      rec.robot_body = r1 ? i1->body : (r2 ? i2->body : -1);
      rec.robot_is_first = r1;
      rec.point = v3(cg[k].pos);
      ++contact_count;
    } else {
      ++contact_feedback_overflow;
    }
  }
}

void Simulation::Impl::collide_all() { dSpaceCollide(space, this, &near_callback); }

// Soft contact from the spring and damper per contact point (sim/simulation.hpp ContactParams).
void Simulation::create_contact_space() {
  Impl& m = *impl_;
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
}

// Collision shapes of ODE body i: the sole box for the feet, URDF shapes or the equivalent
// box otherwise, and the equivalent boxes of the links lumped into it.
void Simulation::add_collision_shapes(std::size_t i) {
  Impl& m = *impl_;
  const std::size_t nb = robot_.bodies.size();
  const Body& b = m.lumped[i];
  dBodyID body = m.bodies[i];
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

// Self-collision: arms against the trunk and the legs, right against left limbs; pairs
// already overlapping in the initial posture are excluded (SimConfig::arm_prefixes).
void Simulation::exclude_self_collisions() {
  Impl& m = *impl_;
  const std::size_t nb = robot_.bodies.size();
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
  m.collide_all();
  m.recording_overlaps = false;
  for (const auto& [a, b] : m.overlaps) {
    if (!m.self_allowed[static_cast<std::size_t>(a) * nb + static_cast<std::size_t>(b)]) continue;
    m.self_allowed[static_cast<std::size_t>(a) * nb + static_cast<std::size_t>(b)] = 0;
    m.self_allowed[static_cast<std::size_t>(b) * nb + static_cast<std::size_t>(a)] = 0;
    excluded_pairs_.emplace_back(robot_.bodies[static_cast<std::size_t>(a)].name, robot_.bodies[static_cast<std::size_t>(b)].name);
  }
}

}  // namespace walkreach::sim
