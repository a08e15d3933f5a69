// ODE simulation of a URDF humanoid (HRP-2 by default, sim/hrp2.hpp): rigid bodies and
// hinges from the URDF, position-controlled servos, box feet with soft ground contact,
// ankle force/torque sensors from ODE joint feedback, a trunk IMU, the measured ZMP, fall
// detection and an optional drawer scene (sim/scene.hpp). Host code, documented in
// docs/sim.md. Frames: world z up, x forward (the robot starts at the origin facing +x).
//
// Lockstep: nothing here reads a clock. step() advances one physics step of
// config.physics_dt; the HAL adapter (hal/sim) calls it period/physics_dt times per tick.
// The same config and the same sequence of targets give bit-identical states (ODE is
// deterministic single-threaded; no randomness is used).
//
// No allocation per step: every buffer is sized in the constructor. (ODE itself keeps its
// step working memory between steps once it has grown; docs/sim.md, "heap".)
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim/robot_description.hpp"
#include "sim/scene.hpp"

namespace walkreach::sim {

enum class Stepper : std::uint8_t {
  world_step = 0,  // dWorldStep: exact LCP (Dantzig), O(rows^3)
  quick_step = 1,  // dWorldQuickStep: projected Gauss-Seidel, `quick_iterations` sweeps
};
const char* name(Stepper s);

// Servo of one joint: position PD around the (linearly interpolated) target with velocity
// feed-forward, reflected rotor inertia, viscous and Coulomb friction, torque limit.
// Integrated implicitly through ODE's joint motor row (docs/sim.md "Servo model").
struct ServoParams {
  double kp = 1000.0;         // [N m/rad]
  double kd = 20.0;           // [N m s/rad]
  double rotor_inertia = 0.0; // [kg m^2] reflected to the joint (rotor inertia x gear ratio^2)
  double viscous = 0.0;       // [N m s/rad]
  double coulomb = 0.0;       // [N m]
  double torque_limit = 0.0;  // [N m]; 0: from the URDF <limit effort>
};

// Ground and object contact (ODE soft contact, ODE manual "Soft constraint and constraint
// force mixing": ERP = h k / (h k + c), CFM = 1 / (h k + c) for a spring k and damper c).
struct ContactParams {
  double mu = 1.0;               // Coulomb friction coefficient (friction pyramid, dContactApprox1)
  double stiffness = 1.0e6;      // [N/m] per contact point
  double damping = 5.0e3;        // [N s/m] per contact point
  int max_points_per_pair = 4;   // box-plane gives the 4 sole corners
};

struct FallThresholds {
  double min_waist_height = 0.40;  // [m] root link origin above the ground
  double max_trunk_tilt = 0.60;    // [rad] root z axis from the world vertical
};

struct SimConfig {
  std::string urdf_path;
  double physics_dt = 0.001;              // [s] 1 kHz
  Stepper stepper = Stepper::world_step;
  int quick_iterations = 50;
  bool unbounded_servo_rows = true;       // servo rows unbounded unless near their limit (exact; faster LCP)
  // Two co-located perpendicular hinges whose middle link is rotationally symmetric about
  // one of them become one universal joint (6 constraint rows instead of 12; exact
  // dynamics). docs/sim.md "Speed".
  bool compound_joints = true;
  // Three co-located hinges with mutually perpendicular axes (hip yaw-roll-pitch) become one
  // ODE ball joint with a 3-axis angular motor whose rows are the dual basis of the hinge
  // axes, so each row is one joint's rate and force (6 rows instead of 12). The first middle
  // link is lumped into the parent and the second into the child; exact where they are
  // symmetric about the axis they turn on, else approximate (the lumped inertia keeps the
  // orientation of the creation posture). Only where the middle joint's range stays within
  // ball_max_middle_angle (gimbal lock at 90 deg). Needs compound_joints. docs/sim.md "Speed".
  bool ball_joints = true;
  double ball_max_middle_angle = 1.05;   // [rad]
  double quick_sor = 1.3;                 // successive over-relaxation of QuickStep
  double gravity = 9.81;                  // [m/s^2]
  double joint_erp = 0.2;                 // ODE global ERP / CFM for the joints
  double joint_cfm = 1e-10;
  ContactParams contact;
  FallThresholds fall;
  bool stop_on_fall = true;

  // Joints driven by the servos, in the caller's order (the HAL joint order). Empty: URDF order.
  std::vector<std::string> joint_names;
  std::vector<ServoParams> servos;        // per joint_names entry; empty: ServoParams{} each
  std::vector<double> initial_q;          // [rad] per joint_names entry; empty: zeros
  double initial_yaw = 0.0;               // [rad] of the root about z; the soles are put flat on z = 0
  double initial_height = 1.0;            // [m] root height when there are no sole frames
  bool fixed_root = false;                // root body welded to the world (test rigs, pendulums)
  double initial_lift = 0.0;              // [m] the soles start this far above the ground (a hanging rig)

  // Frames (URDF link names; "" disables the feature). Feet: [0] right, [1] left.
  std::array<std::string, 2> sole_frames;      // sole centre, z up; foot box and ZMP
  std::array<std::string, 2> ft_frames;        // ankle force/torque sensors
  std::string imu_frame;
  std::array<std::string, 2> hand_frames;      // grasp points
  std::array<std::string, 2> gripper_joints;   // "" for none
  double sole_length = 0.2172, sole_width = 0.1380, sole_thickness = 0.02;  // [m]

  // Self-collision: bodies whose names start with one of `arm_prefixes` collide with the
  // bodies starting with `trunk_prefixes` and with the legs (`leg_prefixes`); feet collide
  // with each other. Pairs already overlapping in the initial posture are excluded.
  std::vector<std::string> arm_prefixes, trunk_prefixes, leg_prefixes;

  // Grasp: a hand is closed while its gripper target is below `gripper_closed_below`.
  double gripper_closed_below = 0.0;  // [rad]
  double grasp_radius = 0.04;         // [m] hand frame to grasp point, to attach

  SceneConfig scene;  // scene.enabled = false: flat ground only
};

struct Wrench6 {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // [N]
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // [N m]
};

struct SimSensors {
  double time = 0.0;                    // [s] simulation time
  std::vector<double> q, dq, tau;       // [rad], [rad/s], [N m] joint order of SimConfig::joint_names
  std::vector<double> q_ref;            // [rad] servo target at this instant (interpolated)
  std::array<Wrench6, 2> ft;            // ankle F/T, sensor frame: wrench of the foot on the shank (standing: f_z > 0)
  std::array<Wrench6, 2> contact;       // ground reaction on each foot, world axes, about the sole frame origin
  Eigen::Quaterniond imu_orientation = Eigen::Quaterniond::Identity();  // IMU frame in the world
  Eigen::Vector3d imu_angular_velocity = Eigen::Vector3d::Zero();        // [rad/s], IMU frame
  Eigen::Vector3d imu_linear_acceleration = Eigen::Vector3d::Zero();     // [m/s^2], IMU frame, specific force
  Eigen::Vector2d zmp_measured = Eigen::Vector2d::Zero();  // [m] world, from the F/T readings (foot weight compensated)
  Eigen::Vector2d cop_contact = Eigen::Vector2d::Zero();   // [m] world, centre of pressure of the ground contacts
  double vertical_force = 0.0;           // [N] sum of the ground contact normal forces on the robot
  // [N] world: contact force of the scene (cabinet, drawer, handle, object) on the robot, the
  // grasps' joints not included; the robot body (robot().bodies index) that takes most of it, or
  // -1, and that contact's point [m] world
  Eigen::Vector3d scene_contact_force = Eigen::Vector3d::Zero();
  int scene_contact_body = -1;
  Eigen::Vector3d scene_contact_point = Eigen::Vector3d::Zero();
  // [N] the largest self-collision contact force (one robot body against another), its point
  // [m] world and its two bodies (robot().bodies indices, -1 for none)
  double self_contact_force = 0.0;
  Eigen::Vector3d self_contact_point = Eigen::Vector3d::Zero();
  std::array<int, 2> self_contact_bodies = {-1, -1};
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // [m] world, whole robot
  Eigen::Isometry3d root_pose = Eigen::Isometry3d::Identity();  // root link frame in the world
  Eigen::Vector3d root_linear_velocity = Eigen::Vector3d::Zero();   // [m/s] of the root link origin, world
  Eigen::Vector3d root_angular_velocity = Eigen::Vector3d::Zero();  // [rad/s] world
  std::array<Eigen::Vector3d, 2> sole_position;  // [m] world
  std::array<bool, 2> foot_contact = {false, false};
  std::array<bool, 2> grasping = {false, false};
  bool fell = false;
  double waist_height = 0.0;  // [m]
  double trunk_tilt = 0.0;    // [rad]
};

class Simulation {
 public:
  // Throws std::runtime_error (one-line message) on a bad URDF, an unknown joint or frame name.
  explicit Simulation(const SimConfig& config);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Servo targets [rad] in joint order, applied from now on; the servos ramp linearly to
  // them over `ramp_s` (the control period: CiA 402 cyclic synchronous position drives
  // interpolate between SYNCs) and use the ramp slope as velocity feed-forward.
  void set_targets(const double* q_ref, double ramp_s);
  // Drives enabled (true) or holding their current measured position with the same gains (false).
  void set_enabled(bool enabled);

  // One physics step. Returns false (and does nothing) once stopped (fall with stop_on_fall).
  bool step();
  const SimSensors& sensors() const { return sensors_; }
  bool stopped() const { return stopped_; }
  double time() const { return sensors_.time; }
  std::uint64_t step_count() const { return steps_; }

  // A push: force [N] (world) applied at the root body's CoM for `duration_s` from now.
  void push(const Eigen::Vector3d& force, double duration_s);

  const RobotDescription& robot() const { return robot_; }
  const SimConfig& config() const { return config_; }
  int joint_count() const { return static_cast<int>(joint_map_.size()); }
  // joint order index -> robot().joints index
  const std::vector<int>& joint_map() const { return joint_map_; }
  // Joint positions [rad] in robot().joints order (undriven joints: their creation value).
  void robot_joint_positions(std::vector<double>& q) const;
  // Contact joints whose force feedback did not fit the fixed buffer (should stay 0).
  std::uint64_t contact_feedback_overflow() const;
  double robot_mass() const { return mass_; }
  double torque_limit(int joint) const { return servo_[joint].torque_limit; }
  // Link-frame poses of every body (robot().bodies order) and of named frames, world.
  const std::vector<Eigen::Isometry3d>& body_poses() const { return body_poses_; }
  Eigen::Isometry3d frame_pose(const std::string& frame) const;
  const Scene& scene() const;
  // Moves the cabinet: the middle of its front to world (x, y) = (drawer_distance,
  // lateral_offset), turned by `yaw` about the vertical (0: the front faces -x, as built),
  // the drawer closed in it and the object to object_depth behind the front, at rest: the
  // scene of a goal that arrives while the robot stands or walks far from it, facing the
  // robot's heading then (docs/can.md "The virtual robot's scene"). false (nothing moved)
  // without a scene or while a hand grasps.
  bool move_scene(double drawer_distance, double lateral_offset, double object_depth, double yaw = 0.0);
  // Excluded self-collision pairs (overlapping in the initial posture), body names.
  const std::vector<std::pair<std::string, std::string>>& excluded_pairs() const { return excluded_pairs_; }
  // Joint pairs simulated as one universal joint (SimConfig::compound_joints).
  const std::vector<std::pair<std::string, std::string>>& compound_pairs() const { return compound_pairs_; }
  // Joint triples simulated as one ball joint with an angular motor (SimConfig::ball_joints),
  // parent side first; ball_lumping_error: per triple, |R I R^T - I| of the middle links at a
  // quarter turn about their axis [kg m^2] (0: exact).
  struct BallTriple {
    std::string joints[3];
    double lumping_error = 0.0;
  };
  const std::vector<BallTriple>& compound_balls() const { return compound_balls_; }

  struct Impl;

 private:
  // The constructor's steps, in their order; each in the file of its seam (sim/simulation_impl.hpp).
  void order_joints();           // model_building.cpp: joint_map_, creation posture
  void configure_servos();       // servos.cpp: servo parameters, defaults from the URDF
  void find_frames();            // model_building.cpp: feet, F/T sensors, hands, grippers, IMU
  void build_compound_joints();  // model_building.cpp: ball and universal compounds, lumped bodies
  void place_on_ground();        // model_building.cpp: forward kinematics, soles on z = 0
  void create_world();           // ode_world.cpp: ODE world and its parameters
  void create_contact_space();   // collision.cpp: collision space, contact parameters, ground plane
  void create_bodies();          // ode_world.cpp: one ODE body per owner, with its collision shapes
  void add_collision_shapes(std::size_t body);  // collision.cpp: the shapes an ODE body carries
  void create_joints();          // ode_world.cpp: hinges, sliders, universal and ball compounds
  void exclude_self_collisions();  // collision.cpp: self-collision pairs without initial overlaps
  void build_scene();            // scene.cpp: cabinet, drawer on its slide, object
  void initialise_state();       // simulation.cpp: buffers, targets, first sensor reading

  void update_servos();
  void read_sensors();
  void update_grasps();

  SimConfig config_;
  RobotDescription robot_;
  std::unique_ptr<Impl> impl_;
  std::vector<int> joint_map_;  // joint order -> robot_.joints index
  std::vector<ServoParams> servo_;
  std::vector<double> q_start_, q_goal_;  // target ramp
  double ramp_start_ = 0.0, ramp_duration_ = 0.0;
  bool enabled_ = true;
  SimSensors sensors_;
  std::vector<Eigen::Isometry3d> body_poses_;
  std::vector<std::pair<std::string, std::string>> excluded_pairs_;
  std::vector<std::pair<std::string, std::string>> compound_pairs_;
  std::vector<BallTriple> compound_balls_;
  double mass_ = 0.0;
  std::uint64_t steps_ = 0;
  bool stopped_ = false;
  Eigen::Vector3d push_force_ = Eigen::Vector3d::Zero();
  double push_until_ = -1.0;
};

}  // namespace walkreach::sim
