#include "sim/hrp2.hpp"

#include "firmware/model/hrp2_robot.hpp"

#ifndef WALKREACH_SOURCE_DIR
#error "WALKREACH_SOURCE_DIR must be defined (sim/CMakeLists.txt)"
#endif

namespace walkreach::sim {

std::string default_hrp2_urdf() { return std::string(WALKREACH_SOURCE_DIR) + "/sim/robot/hrp2.urdf"; }

const std::vector<std::string>& hrp2_joint_names() {
  static const std::vector<std::string> names(std::begin(model::kHrp2JointNames), std::end(model::kHrp2JointNames));
  return names;
}

ServoParams hrp2_servo(const std::string& joint) {
  // Gains: stiff position servos as on HRP-2's high-gain PD drives; damping near critical
  // for the link inertias; reflected rotor inertia of the order of harmonic-drive actuators
  // (rotor 1e-5..1e-4 kg m^2 x gear ratio 100..200 squared); friction a few % of the limit.
  ServoParams p;
  auto is = [&](const char* prefix) { return joint.rfind(prefix, 0) == 0; };
  if (is("RLEG") || is("LLEG")) {
    // kp: of the order of a size-32 harmonic drive's torsional stiffness (~5e4 N m/rad):
    // HRP-2's position loop is stiffer than its gears, so the gear bounds the joint. With
    // 5000 N m/rad the loaded hip and knee sagged in single support and the open-loop walk's
    // steps came out 0.17-0.29 m for a planned 0.248 m (docs/control.md).
    // kd: the whole-body sway about the ankles (I ~ 57 kg x 0.8^2 m^2 ~ 36 kg m^2 against
    // 2 x 5e4 N m/rad) gets a damping ratio of about 0.5
    p.kp = 5.0e4, p.kd = 1000.0, p.rotor_inertia = 0.5, p.viscous = 0.5, p.coulomb = 1.0;
  } else if (is("CHEST")) {
    // the upper body (~2.5 kg m^2 about the chest joints): damping ratio about 0.4
    p.kp = 5.0e4, p.kd = 300.0, p.rotor_inertia = 0.5, p.viscous = 0.5, p.coulomb = 1.0;
  } else if (is("HEAD")) {
    p.kp = 300.0, p.kd = 6.0, p.rotor_inertia = 0.02, p.viscous = 0.05, p.coulomb = 0.1;
  } else if (joint == "RARM_JOINT6" || joint == "LARM_JOINT6") {  // gripper
    p.kp = 50.0, p.kd = 1.0, p.rotor_inertia = 0.002, p.viscous = 0.01, p.coulomb = 0.05;
  } else if (joint.size() > 6 && (joint.back() == '4' || joint.back() == '5')) {  // wrist
    p.kp = 300.0, p.kd = 6.0, p.rotor_inertia = 0.02, p.viscous = 0.05, p.coulomb = 0.1;
  } else {  // shoulder, elbow
    p.kp = 2000.0, p.kd = 40.0, p.rotor_inertia = 0.2, p.viscous = 0.2, p.coulomb = 0.5;
  }
  return p;
}

SimConfig hrp2_config(const std::string& urdf_path) {
  SimConfig c;
  c.urdf_path = urdf_path;
  c.joint_names = hrp2_joint_names();
  for (const std::string& n : c.joint_names) c.servos.push_back(hrp2_servo(n));
  c.initial_q.assign(model::kHrp2HalfSitting, model::kHrp2HalfSitting + model::kHrp2JointCount);
  c.sole_frames = {"RLEG_SOLE", "LLEG_SOLE"};
  c.ft_frames = {"RLEG_FORCE_SENSOR", "LLEG_FORCE_SENSOR"};
  c.imu_frame = "CHEST_IMU";
  c.hand_frames = {"RARM_HAND", "LARM_HAND"};
  c.gripper_joints = {"RARM_JOINT6", "LARM_JOINT6"};
  c.arm_prefixes = {"RARM", "LARM"};
  c.trunk_prefixes = {"BODY", "CHEST"};
  c.leg_prefixes = {"RLEG", "LLEG"};
  return c;
}

}  // namespace walkreach::sim
