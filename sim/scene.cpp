// The drawer scene of the task (paper Sec. 3.1; sim/scene.hpp): the static cabinet, the
// drawer on its slide with the handle, the object inside, and the grasps that attach a
// closed hand to the handle or the object (docs/sim.md "Scene and grasp").
#include <algorithm>
#include <array>

#include "sim/simulation_impl.hpp"

namespace walkreach::sim {

void Simulation::build_scene() {
  if (!config_.scene.enabled) return;
  Impl& m = *impl_;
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

bool Simulation::move_scene(double drawer_distance, double lateral_offset, double object_depth, double yaw) {
  Impl& m = *impl_;
  if (!m.has_scene || m.grasp_joint[0] || m.grasp_joint[1]) return false;
  SceneConfig& sc = m.scene.config;
  // a cabinet point p: p_new = front_new + R(yaw) R(yaw_old)^T (p - front_old)
  const Eigen::Matrix3d turn_new = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d turn = turn_new * Eigen::AngleAxisd(-sc.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d front_old(sc.drawer_distance, sc.lateral_offset, 0.0), front_new(drawer_distance, lateral_offset, 0.0);
  for (std::size_t i = 0; i < m.geoms.size(); ++i) {
    if (m.geom_info[i].kind != GeomKind::cabinet) continue;
    const dReal* p = dGeomGetPosition(m.geoms[i]);
    const Eigen::Vector3d q = front_new + turn * (Eigen::Vector3d(p[0], p[1], p[2]) - front_old);
    dGeomSetPosition(m.geoms[i], q.x(), q.y(), q.z());
    const dReal* r = dGeomGetRotation(m.geoms[i]);  // 3x4, row-major
    Eigen::Matrix3d rot;
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) rot(row, col) = r[4 * row + col];
    const Eigen::Matrix3d rn = turn * rot;
    dMatrix3 out;
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) out[4 * row + col] = rn(row, col);
      out[4 * row + 3] = 0.0;
    }
    dGeomSetRotation(m.geoms[i], out);
  }
  // the drawer closed and at rest at its new place, the slide re-anchored there along the
  // cabinet's axis
  dJointAttach(m.slide, nullptr, nullptr);
  const dReal* c = dBodyGetPosition(m.drawer);
  const double W = sc.drawer_width, D = sc.drawer_depth, wall = task::kDrawerWall, s = sc.object_size;
  const Eigen::Vector3d centre = front_new + turn_new * Eigen::Vector3d(0.5 * (D - 0.02), 0.0, 0.0) + Eigen::Vector3d(0, 0, c[2]);
  dBodySetPosition(m.drawer, centre.x(), centre.y(), centre.z());
  const Eigen::Quaterniond qd(turn_new);
  dBodySetQuaternion(m.drawer, std::array<dReal, 4>{qd.w(), qd.x(), qd.y(), qd.z()}.data());
  dBodySetLinearVel(m.drawer, 0, 0, 0);
  dBodySetAngularVel(m.drawer, 0, 0, 0);
  dJointAttach(m.slide, m.drawer, nullptr);
  dJointSetSliderAxis(m.slide, std::cos(yaw), std::sin(yaw), 0);
  // the object on the drawer bottom at its new depth
  const double depth = std::clamp(object_depth, 0.5 * s + wall, D - 0.5 * s - wall);
  const double oy = std::clamp(sc.object_lateral, -0.5 * W + wall + 0.5 * s, 0.5 * W - wall - 0.5 * s);
  const dReal* o = dBodyGetPosition(m.object);
  const Eigen::Vector3d op = front_new + turn_new * Eigen::Vector3d(depth, oy, 0.0) + Eigen::Vector3d(0, 0, o[2]);
  dBodySetPosition(m.object, op.x(), op.y(), op.z());
  dBodySetQuaternion(m.object, std::array<dReal, 4>{qd.w(), qd.x(), qd.y(), qd.z()}.data());
  dBodySetLinearVel(m.object, 0, 0, 0);
  dBodySetAngularVel(m.object, 0, 0, 0);
  sc.drawer_distance = drawer_distance, sc.lateral_offset = lateral_offset, sc.object_depth = object_depth, sc.yaw = yaw;
  config_.scene = sc;
  m.scene.handle_position = Eigen::Vector3d(dBodyGetPosition(m.drawer)[0], dBodyGetPosition(m.drawer)[1],
                                            dBodyGetPosition(m.drawer)[2]) + rotation_of(m.drawer) * m.handle_in_drawer;
  m.scene.object_position = op;
  return true;
}

}  // namespace walkreach::sim
