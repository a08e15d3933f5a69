#include "firmware/control/walking.hpp"

#include <cmath>

#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"

namespace walkreach::control {
namespace {

constexpr double kDt = capacity::kControlPeriodUs * 1e-6;  // [s]

// The transition table (docs/control.md "State machine"). Numbers are stable.
constexpr WalkTransition kTransitions[] = {
    {1, WalkState::standing, WalkEvent::goal_accepted, WalkState::walking},
    {2, WalkState::walking, WalkEvent::goal_changed, WalkState::walking},
    {3, WalkState::walking, WalkEvent::walk_done, WalkState::reaching},
    {4, WalkState::reaching, WalkEvent::reach_done, WalkState::holding},
    {5, WalkState::holding, WalkEvent::hold_done, WalkState::returning},
    {6, WalkState::returning, WalkEvent::returned, WalkState::standing},
    {7, WalkState::standing, WalkEvent::fault, WalkState::stopped},
    {7, WalkState::walking, WalkEvent::fault, WalkState::stopped},
    {7, WalkState::reaching, WalkEvent::fault, WalkState::stopped},
    {7, WalkState::holding, WalkEvent::fault, WalkState::stopped},
    {7, WalkState::returning, WalkEvent::fault, WalkState::stopped},
};

double min_jerk(double u) {  // 0 -> 1 with zero velocity and acceleration at both ends
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

Eigen::Matrix3d yaw_rotation(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

double yaw_of(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

void raise(WalkingData& d, WalkEvent e) {
  const WalkTransition* t = find_transition(d.state, e);
  if (t == nullptr) return;
  d.last_event = e;
  if (t->to != d.state) d.state_tick = 0;
  d.state = t->to;
}

// ---- synthesis run ahead of the robot ------------------------------------------------------
const AheadSample& ahead_at(const WalkingData& d, std::uint32_t synthesis_tick) {
  return d.ahead[synthesis_tick % kAheadTicks];
}

void fill_ahead(const WalkingModel& m, WalkingData& d) {
  const primitives::PrimitiveModel& p = *m.primitives;
  while (d.synthesis_active && d.produced < d.consumed + static_cast<std::uint32_t>(m.ahead_ticks)) {
    AheadSample& a = d.ahead[d.produced % kAheadTicks];
    if (primitives::finished(d.synthesis) ||
        primitives::synthesize_tick(p, d.synthesis) != primitives::PrimitiveStatus::ok) {
      // plan over: the last posture held, no motion
      a = d.produced > 0 ? ahead_at(d, d.produced - 1) : AheadSample{};
      a.v_ref = 0.0, a.omega_ref = 0.0, a.action = -1;
    } else {
      for (int j = 0; j < m.robot->n_joints; ++j) a.posture[j] = m.half_sitting[7 + j];
      for (int i = 0; i < p.nj; ++i) a.posture[p.joint_index[i]] = d.synthesis.q[i];
      a.v_ref = d.synthesis.v_ref;
      a.omega_ref = d.synthesis.omega_ref;
      a.action = static_cast<std::int16_t>(d.synthesis.action_index);
    }
    ++d.produced;
  }
}

// Upper body over the filter's window: the run-ahead ring, held after its end. The hand
// tasks of the current tick are held over the window (docs/control.md "Filter").
struct UpperContext {
  const WalkingModel* m;
  const WalkingData* d;
};
bool upper_sample(const void* context, double t_ahead, filter::UpperBodyTargets& out) {
  const auto* c = static_cast<const UpperContext*>(context);
  const WalkingData& d = *c->d;
  out = d.upper_now;
  if (d.state != WalkState::walking || d.produced == 0) return true;
  std::uint32_t k = d.consumed + static_cast<std::uint32_t>(std::lround(t_ahead / kDt));
  if (k >= d.produced) k = d.produced - 1;
  if (k + 1 < d.consumed) k = d.consumed - 1;
  const AheadSample& a = ahead_at(d, k);
  for (int j = 0; j < c->m->robot->n_joints; ++j) out.posture[j] = a.posture[j];
  return true;
}

// The base orientation in the odometry frame: the IMU's yaw relative to the start, and its
// tilt (measured about the IMU's world axes) turned into the odometry frame's axes.
Eigen::Matrix3d base_rotation(const Odometry& o) {
  const Eigen::Vector3d tilt_vector = yaw_rotation(-o.imu_yaw_offset) * Eigen::Vector3d(o.base_tilt[0], o.base_tilt[1], 0.0);
  const double tilt_angle = tilt_vector.norm();
  const Eigen::Matrix3d tilt = tilt_angle > 1e-12 ? Eigen::AngleAxisd(tilt_angle, tilt_vector / tilt_angle).toRotationMatrix()
                                                  : Eigen::Matrix3d::Identity();
  return tilt * yaw_rotation(o.base_yaw);
}

// ---- odometry (docs/control.md "Odometry"): base yaw from the trunk IMU, base position
// from the stance sole held fixed on the ground and the measured leg joints. -------------
void update_odometry(const WalkingModel& m, WalkingData& d, const hal::SensorFrame& s, bool reset) {
  const model::Model& r = *m.robot;
  model::ConfigVector q = m.half_sitting;
  q.head<3>().setZero();
  q.segment<4>(3) << 0.0, 0.0, 0.0, 1.0;
  for (int j = 0; j < r.n_joints && j < s.joint_count; ++j)
    if (std::isfinite(s.q[j])) q[7 + j] = s.q[j];
  model::Data& md = d.odometry_data;  // not the IK's: that one holds the plan-frame FK the reach reads
  model::forward_kinematics(r, md, q);
  model::update_frame_placements(r, md);
  Odometry& o = d.odometry;
  if (reset) o.base_tilt[0] = o.base_tilt[1] = 0.0;  // nothing of an earlier start carried over
  // IMU yaw, relative to the start; the chest joints between base and IMU taken out by the
  // IMU frame's yaw in the base frame.
  const Eigen::Quaterniond qi(s.imu.orientation_wxyz[0], s.imu.orientation_wxyz[1], s.imu.orientation_wxyz[2],
                              s.imu.orientation_wxyz[3]);
  double imu_yaw = 0.0;
  const int imu = m.imu_frame;
  if (qi.norm() > 0.5 && std::isfinite(qi.norm())) {
    const Eigen::Matrix3d r_world_imu = qi.normalized().toRotationMatrix();
    const Eigen::Matrix3d r_base_imu = imu >= 0 ? md.oRf[imu] : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d r_world_base = r_world_imu * r_base_imu.transpose();
    imu_yaw = yaw_of(r_world_base);
    // tilt: the rotation vector of the base orientation with its yaw taken out, world axes
    const Eigen::AngleAxisd tilt(r_world_base * yaw_rotation(imu_yaw).transpose());
    const Eigen::Vector3d tv = tilt.angle() * tilt.axis();
    const bool finite = std::isfinite(tv.x()) && std::isfinite(tv.y());
    o.base_tilt[0] = finite ? tv.x() : 0.0, o.base_tilt[1] = finite ? tv.y() : 0.0;
  }
  if (reset) o.imu_yaw_offset = imu_yaw;
  o.base_yaw = imu_yaw - o.imu_yaw_offset;
  const Eigen::Matrix3d rb = base_rotation(o);
  const int sole[2] = {m.ik.leg[ik::kRight].sole_frame, m.ik.leg[ik::kLeft].sole_frame};
  // stance: the foot carrying clearly more weight (hysteresis: 60 %)
  const double fz[2] = {s.foot_wrench[0].force[2], s.foot_wrench[1].force[2]};
  int stance = o.stance;
  const double total = fz[0] + fz[1];
  if (total > 50.0) {
    if (fz[1 - stance] > 0.6 * total) stance = 1 - stance;
  }
  Eigen::Vector3d base(o.base_position[0], o.base_position[1], o.base_position[2]);
  if (reset) {
    base = rb * (-md.opf[sole[stance]]);  // the stance sole at the ground origin below
    base.x() = 0.0, base.y() = 0.0;       // odometry origin: the pelvis ground projection
    const Eigen::Vector3d sp = base + rb * md.opf[sole[stance]];
    for (int i = 0; i < 3; ++i) o.stance_position[i] = sp[i];
  } else if (stance != o.stance) {
    // the new stance sole from the base of this tick's joints on the old stance sole (not
    // the last tick's base: the pelvis moves by about 1.5 mm per tick while walking)
    const Eigen::Vector3d old_sp(o.stance_position[0], o.stance_position[1], o.stance_position[2]);
    const Eigen::Vector3d base_now = old_sp - rb * md.opf[sole[o.stance]];
    const Eigen::Vector3d sp = base_now + rb * md.opf[sole[stance]];
    for (int i = 0; i < 3; ++i) o.stance_position[i] = sp[i];
  }
  o.stance = stance;
  const Eigen::Vector3d sp(o.stance_position[0], o.stance_position[1], o.stance_position[2]);
  base = sp - rb * md.opf[sole[stance]];
  for (int i = 0; i < 3; ++i) o.base_position[i] = base[i];
}

// Odometry frame -> the WPG's frame: the stance foot as the WPG has it, composed with the
// inverse of the stance foot as the odometry has it (drift since start).
// A heading [rad] of the odometry frame in the plan frame: turned by the stance foot's plan
// yaw against the foot yaw the odometry sees (the heading the feet slipped on the ground
// since the controller started), as odometry_to_plan turns positions.
double odometry_to_plan_yaw(const WalkingData& d, double yaw) {
  const Odometry& o = d.odometry;
  const wpg::FootPose& f = o.stance == ik::kLeft ? d.wpg_out.left : d.wpg_out.right;
  const double yaw_odo = o.base_yaw - (d.wpg_out.trunk_yaw - f.yaw);  // foot yaw seen by odometry
  return yaw + f.yaw - yaw_odo;
}

Eigen::Vector3d odometry_to_plan(const WalkingData& d, const Eigen::Vector3d& p) {
  const Odometry& o = d.odometry;
  const wpg::FootPose& f = o.stance == ik::kLeft ? d.wpg_out.left : d.wpg_out.right;
  const Eigen::Vector3d so(o.stance_position[0], o.stance_position[1], 0.0);
  const Eigen::Vector3d sw(f.x, f.y, 0.0);
  return sw + yaw_rotation(odometry_to_plan_yaw(d, 0.0)) * (p - so);
}

// The hand as measured (the measured arm and chest joints), placed on the commanded base:
// where the hand is relative to the body the IK commands (plan frame).
void measured_hand_position(const WalkingModel& m, const WalkingData& d, int side, double out[3]) {
  // the odometry's frame placements: FK of the measured joints, base at the origin
  const Eigen::Vector3d& in_base = d.odometry_data.opf[m.hand_frame[side]];
  const Eigen::Quaterniond base(d.q[6], d.q[3], d.q[4], d.q[5]);  // q: x y z, then qx qy qz qw
  const Eigen::Vector3d p = Eigen::Vector3d(d.q[0], d.q[1], d.q[2]) + base.normalized() * in_base;
  for (int i = 0; i < 3; ++i) out[i] = p[i];
}

// The hand frame's offset from its body's origin (the wrist point; the IK's pointing
// lever), by the IK's forward kinematics of the commanded q (plan frame).
Eigen::Vector3d hand_lever(const WalkingModel& m, const WalkingData& d, int side) {
  const model::Model& r = *m.robot;
  const int f = m.hand_frame[side], b = r.frame_body[f];
  return d.ik.model_data.oR[b] * r.frame_translation[f];
}

void hand_position(const WalkingModel& m, const WalkingData& d, int side, double out[3]) {
  // the IK's forward kinematics of the commanded q (body placements, plan frame)
  const Eigen::Vector3d p = hand_lever(m, d, side) + d.ik.model_data.op[m.robot->frame_body[m.hand_frame[side]]];
  for (int i = 0; i < 3; ++i) out[i] = p[i];
}

// ---- reach schedule (docs/control.md "Reach") -----------------------------------------------
// The reach posture (priority 3; docs/control.md "Reach"), with the hand tasks: the chest
// yaw that turns the right shoulder toward the drawer and the right arm's posture (in the
// null space of its hand task) of the over-the-front reach, blended from the walk's last
// posture (w = 0) to them (w = 1).
void reach_posture(const WalkingModel& m, WalkingData& d, double w) {
  const WalkingConfig& c = m.config;
  filter::UpperBodyTargets& up = d.upper_now;
  const int yaw = m.ik.chest[0];
  if (yaw >= 0) up.posture[yaw] = d.upper_last[yaw] + w * (c.reach_chest_yaw - d.upper_last[yaw]);
  for (int k = 0; k < ik::kArmTaskJoints; ++k) {
    const int j = m.ik.arm[ik::kRight].joint[k];
    up.posture[j] = d.upper_last[j] + w * (c.reach_arm_posture[k] - d.upper_last[j]);
  }
}

void hold_grasp_posture(const WalkingModel& m, WalkingData& d) {
  for (int k = 0; k < ik::kArmTaskJoints; ++k) d.upper_now.posture[m.ik.arm[ik::kLeft].joint[k]] = d.grasp_arm[k];
}

void reach_targets(const WalkingModel& m, WalkingData& d) {
  const WalkingConfig& c = m.config;
  const double t = d.state_tick * kDt;
  const double t1 = c.approach_time, t2 = t1 + c.grasp_time, t3 = t2 + c.pull_time, t4 = t3 + c.reach_time;
  const int L = ik::kLeft, R = ik::kRight;
  const double pull = c.pull_distance * min_jerk((t - t2) / c.pull_time);
  // while the left hand approaches, grasps and pulls, the upper body goes to the reach posture
  if (c.hands == HandMode::ik) reach_posture(m, d, min_jerk(t / t3));
  // along the drawer axis, toward the robot: the goal's walking direction reversed, in the
  // plan frame of the hand targets
  const double ax = -std::cos(d.drawer_yaw), ay = -std::sin(d.drawer_yaw);
  const double u = min_jerk(t / t1);
  d.hand_active[L] = c.hands == HandMode::ik;
  // Once the gripper closes, the hand is held by the handle: its task is anchored where the
  // hand is measured to be (not where the odometry put the handle), so that the stiff arm
  // servos do not push or pull the robot against the drawer by the odometry's error; the
  // pull moves the anchor along the drawer axis.
  if (t >= t1 && !d.grasp_anchored) {
    measured_hand_position(m, d, L, d.grasp_anchor);
    for (int k = 0; k < ik::kArmTaskJoints; ++k) d.grasp_arm[k] = d.q[7 + m.ik.arm[L].joint[k]];
    d.grasp_anchored = true;
  }
  // Held by the handle, the left arm keeps the configuration it grasped in: its posture
  // (priority 3, the hand task's null space) is the grasp's, not the walk's. Toward the
  // walk's, the null space turned the arm about the hand once the IK converged again after
  // the right hand's fast start (a 0.1 rad shoulder-roll swing in 25 ms); the rigid grasp
  // resisted the hand's rotation, and the handle's reaction lifted the left foot (0 N, on
  // and off over 0.7 s, 0.275 s at a stretch under 50 N) and slipped the feet in yaw (8 mrad
  // per reach; docs/control.md "Reach").
  if (d.grasp_anchored && c.hands == HandMode::ik) hold_grasp_posture(m, d);
  for (int i = 0; i < 3; ++i)
    d.hand_target[L][i] = d.grasp_anchored ? d.grasp_anchor[i]
                                           : d.reach_start_hand[L][i] + u * (d.handle[i] - d.reach_start_hand[L][i]);
  d.hand_target[L][0] += ax * pull;
  d.hand_target[L][1] += ay * pull;
  d.gripper_target[L] = t >= t1 ? c.gripper_closed : d.gripper_open[L];
  // The right hand: from where it is when the reach begins to the via point above the
  // pulled drawer's front while the left hand opens the drawer (the front comes toward the
  // robot by the pull: the arm is kept above it), then down to the object where the pull
  // put it (both minimum jerk; via point and end fixed at the reach's start, walk_done).
  d.hand_active[R] = c.hands == HandMode::ik;
  d.hand_pointing[R] = d.hand_active[R] && c.reach_pointing;
  // The object is where the pull put the drawer: when the pull ends, the left hand's
  // measured displacement since the grasp (its arm's measured joints) is the pull that
  // happened (the drawer lags the commanded pull by the grasp's and the arm's compliance:
  // 1-2 cm measured), and the reach end moves by the difference.
  if (t >= t3 && !d.pull_measured && d.grasp_anchored) {
    double p[3];
    measured_hand_position(m, d, L, p);
    const double measured_pull = ax * (p[0] - d.grasp_anchor[0]) + ay * (p[1] - d.grasp_anchor[1]);
    // bounded: a wrong measurement must not send the hand elsewhere
    const double lag = std::fmin(std::fmax(c.pull_distance - measured_pull, -c.max_pull_correction), c.max_pull_correction);
    d.reach_end[0] -= ax * lag;
    d.reach_end[1] -= ay * lag;
    d.pull_measured = true;
  }
  const double v = t < t3 ? min_jerk(t / t3) : min_jerk((t - t3) / c.reach_time);
  // The guarded reach: on the way down, the right hand measured away from where it is
  // commanded by more than reach_contact_distance has met the object, the drawer's bottom or
  // a side; from then on it stays where it is measured, and the reach ends there (pressing
  // on, the stiff arm servos set the robot against the drawer: the feet slipped 12 mrad in
  // yaw and the hand was pushed 3 cm aside; docs/control.md "Reach").
  // Armed for the second half of the way down, and while the IK meets the hand task: before,
  // the arm's lag behind a fast or unconverged commanded motion (velocity limits, the way
  // in's start) is as large as a contact.
  // The measured joints may be a few ticks old (over CAN the drives answer the SYNC before
  // the command they were sent takes effect): the deviation is the distance to the nearest
  // of the last kReachRecent commanded hand positions.
  if (t >= t3 && c.hands == HandMode::ik) {
    double commanded[3];
    hand_position(m, d, R, commanded);
    for (int k = WalkingData::kReachRecent - 1; k > 0; --k)
      for (int i = 0; i < 3; ++i) d.reach_recent[k][i] = d.reach_recent[k - 1][i];
    for (int i = 0; i < 3; ++i) d.reach_recent[0][i] = commanded[i];
    if (d.reach_recent_count < WalkingData::kReachRecent) ++d.reach_recent_count;
  }
  if (t >= t3 && v >= 0.5 && d.ik_status == ik::IkStatus::ok && !d.reach_contact && c.hands == HandMode::ik) {
    double measured[3];
    measured_hand_position(m, d, R, measured);
    const Eigen::Map<const Eigen::Vector3d> at(measured);
    double deviation = 1e9;
    for (int k = 0; k < d.reach_recent_count; ++k)
      deviation = std::fmin(deviation, (at - Eigen::Map<const Eigen::Vector3d>(d.reach_recent[k])).norm());
    d.reach_contact_deviation = std::fmax(d.reach_contact_deviation, deviation);
    if (deviation > c.reach_contact_distance) {
      d.reach_contact = true;
      for (int i = 0; i < 3; ++i) d.reach_end[i] = measured[i];
    }
  }
  for (int i = 0; i < 3; ++i)
    d.hand_target[R][i] = t < t3         ? d.reach_start_hand[R][i] + v * (d.via[i] - d.reach_start_hand[R][i])
                          : d.reach_contact ? d.reach_end[i]
                                            : d.via[i] + v * (d.reach_end[i] - d.via[i]);
  // the pointing axis: the way in's from the reach's start. Known: switched on at once, it
  // moves the wrist target by 4-7 cm in one tick (the IK then moves the arm at its velocity
  // limits for a few ticks); blending it in from reach_axis_start with the hand's progress
  // (blend_pointing) is implemented and measured, not the default (docs/control.md "Reach")
  const double wa = c.blend_pointing && t < t3 ? v : 1.0;
  Eigen::Vector3d axis;
  for (int i = 0; i < 3; ++i) axis[i] = d.reach_axis_start[i] + wa * (d.reach_axis[i] - d.reach_axis_start[i]);
  const double na = axis.norm();
  for (int i = 0; i < 3; ++i) d.hand_axis[R][i] = na > 1e-9 ? axis[i] / na : d.reach_axis[i];
  if (t >= t4) raise(d, WalkEvent::reach_done);
}

// An odometry-frame offset (dx, dy) in the plan's axes: along the plan's heading, and
// lateral to it (to the left).
Eigen::Vector2d in_plan_axes(const WalkingData& d, double dx, double dy) {
  const double c = std::cos(d.plan_yaw), s = std::sin(d.plan_yaw);
  return Eigen::Vector2d(c * dx + s * dy, -s * dx + c * dy);
}

// The planner's footsteps fixed in the WPG (docs/control.md "Footsteps"): the plan's x
// along the plan's axis from the pelvis at the plan's start, its y beside the pelvis line,
// plus the goal's lateral offset spread over the footsteps (the last two, side by side,
// carry all of it); placed in the odometry frame, then mapped into the WPG's frame (the plan
// frame) by odometry_to_plan, which takes out the drift since the controller started.
// False (nothing set) for a plan without footsteps or one the WPG refuses.
bool set_planned_footsteps(WalkingData& d) {
  wpg::FootstepPlan& fp = d.footstep_plan;
  const planner::Plan& p = d.plan;
  const double c = std::cos(d.plan_yaw), s = std::sin(d.plan_yaw);
  const double ox = d.plan_origin_x, oy = d.plan_origin_y;
  const double lateral = in_plan_axes(d, d.goal_drawer_x - ox, d.goal_drawer_y - oy).y();
  const int n = p.footstep_count < wpg::kMaxFixedFootsteps ? p.footstep_count : wpg::kMaxFixedFootsteps;
  if (n <= 0) return false;
  fp.count = n;
  fp.close_on_last = true;
  for (int i = 0; i < n; ++i) {
    const planner::Footstep& f = p.footsteps[i];
    const double share = n >= 2 ? (i + 1 >= n - 1 ? 1.0 : (i + 1.0) / (n - 1.0)) : 1.0;
    const double y = f.y + share * lateral;
    wpg::FixedFootstep& w = fp.steps[i];
    w.step = d.walk_start_step + 1 + i;
    w.foot = f.side;
    const Eigen::Vector3d in_plan = odometry_to_plan(d, Eigen::Vector3d(ox + c * f.x - s * y, oy + s * f.x + c * y, 0.0));
    w.x = in_plan.x();
    w.y = in_plan.y();
  }
  return wpg::set_footstep_plan(d.wpg, fp) == Status::ok;
}

}  // namespace

const char* name(FootstepSource s) {
  switch (s) {
    case FootstepSource::planner: return "planner";
    case FootstepSource::wpg: return "wpg";
  }
  return "unknown";
}

const char* name(WalkState s) {
  switch (s) {
    case WalkState::standing: return "standing";
    case WalkState::walking: return "walking";
    case WalkState::reaching: return "reaching";
    case WalkState::holding: return "holding";
    case WalkState::returning: return "returning";
    case WalkState::stopped: return "stopped";
  }
  return "unknown";
}

const char* name(WalkEvent e) {
  switch (e) {
    case WalkEvent::none: return "none";
    case WalkEvent::goal_accepted: return "goal_accepted";
    case WalkEvent::goal_changed: return "goal_changed";
    case WalkEvent::walk_done: return "walk_done";
    case WalkEvent::reach_done: return "reach_done";
    case WalkEvent::hold_done: return "hold_done";
    case WalkEvent::returned: return "returned";
    case WalkEvent::fault: return "fault";
  }
  return "unknown";
}

const char* name(GoalRefusal r) {
  switch (r) {
    case GoalRefusal::none: return "none";
    case GoalRefusal::invalid: return "invalid";
    case GoalRefusal::behind: return "behind";
    case GoalRefusal::unreachable: return "unreachable";
    case GoalRefusal::not_ready: return "not_ready";
    case GoalRefusal::busy: return "busy";
  }
  return "unknown";
}

const WalkTransition* find_transition(WalkState state, WalkEvent event) {
  for (const WalkTransition& t : kTransitions)
    if (t.from == state && t.event == event) return &t;
  return nullptr;
}

Status init_model(const WalkingConfig& config, const model::Model& robot,
                  const primitives::PrimitiveModel& primitives, WalkingModel& out) {
  out.valid = false;
  out.config = config;
  out.robot = &robot;
  out.primitives = &primitives;
  if (primitives.nj <= 0) return Status::not_ready;
  if (primitives::load_planner_model(primitives, out.planner) != planner::PlannerStatus::ok) return Status::not_ready;
  // planned footsteps: the plan must fit the WPG's reachable region (docs/planner.md "Longest step")
  if (config.footsteps == FootstepSource::planner) out.planner.max_step = config.wpg.step_x_max;
  if (ik::init_model(robot, config.ik, out.ik) != ik::IkStatus::ok) return Status::invalid_argument;
  // half-sitting with the soles on z = 0 (the model table's configuration, base lowered)
  static model::Data data;  // init only
  out.half_sitting = robot.half_sitting;
  model::forward_kinematics(robot, data, out.half_sitting);
  model::update_frame_placements(robot, data);
  const double sole_z = 0.5 * (data.opf[out.ik.leg[0].sole_frame].z() + data.opf[out.ik.leg[1].sole_frame].z());
  out.half_sitting[2] -= sole_z;
  out.waist_height = out.half_sitting[2];
  out.com_height = model::center_of_mass(robot, data, out.half_sitting).z();
  // The LIPM height is the model's CoM height in half-sitting (docs/control.md).
  out.config.wpg.com_height = out.com_height;
  out.config.wpg.control_period = kDt;
  if (wpg::init_model(out.config.wpg, out.wpg) != Status::ok) return Status::invalid_argument;
  out.config.filter.com_height = out.com_height;
  out.config.filter.control_period = kDt;
  if (filter::init_model(out.config.filter, robot, out.ik, out.filter) != filter::FilterStatus::ok)
    return Status::invalid_argument;
  out.gripper[ik::kRight] = out.ik.arm[ik::kRight].gripper;
  out.gripper[ik::kLeft] = out.ik.arm[ik::kLeft].gripper;
  out.hand_frame[ik::kRight] = out.ik.arm[ik::kRight].hand_frame;
  out.hand_frame[ik::kLeft] = out.ik.arm[ik::kLeft].hand_frame;
  out.imu_frame = model::find_frame(robot, "CHEST_IMU");
  out.ft_frame[ik::kRight] = model::find_frame(robot, "RLEG_FORCE_SENSOR");
  out.ft_frame[ik::kLeft] = model::find_frame(robot, "LLEG_FORCE_SENSOR");
  out.ahead_ticks = out.filter.window_ticks + 2;
  if (out.ahead_ticks >= kAheadTicks) return Status::capacity_exceeded;
  out.valid = true;
  return Status::ok;
}

Status start(const WalkingModel& m, WalkingData& d, const hal::SensorFrame& sensors) {
  if (!m.valid) return Status::not_ready;
  if (sensors.joint_count != m.robot->n_joints) return Status::invalid_argument;
  for (int j = 0; j < sensors.joint_count; ++j)
    if (!std::isfinite(sensors.q[j])) return Status::invalid_argument;
  d.state = WalkState::standing;
  d.last_event = WalkEvent::none;
  d.tick = d.state_tick = 0;
  d.has_goal = false;
  d.synthesis_active = false;
  d.produced = d.consumed = 0;
  d.stop_requested = false;
  d.replans = d.refused = 0;
  d.fell = false;
  d.footstep_plan.count = 0;
  d.steps_completed = 0;
  d.q = m.half_sitting;
  for (int j = 0; j < m.robot->n_joints; ++j) d.q[7 + j] = sensors.q[j];
  // feet where the measured posture has them, the base at the odometry origin
  model::forward_kinematics(*m.robot, d.ik.model_data, d.q);
  model::update_frame_placements(*m.robot, d.ik.model_data);
  const Eigen::Vector3d& pl = d.ik.model_data.opf[m.ik.leg[ik::kLeft].sole_frame];
  const Eigen::Vector3d& pr = d.ik.model_data.opf[m.ik.leg[ik::kRight].sole_frame];
  const wpg::FootPose left{pl.x(), pl.y(), 0.0, 0.0}, right{pr.x(), pr.y(), 0.0, 0.0};
  if (wpg::init(m.wpg, d.wpg, left, right) != Status::ok) return Status::numerical_failure;
  d.wpg_out = wpg::WpgOutput{};
  d.wpg_out.left = left, d.wpg_out.right = right;  // odometry_to_plan before the first tick
  if (filter::init(m.filter, d.filter) != filter::FilterStatus::ok && m.filter.config.mode != filter::FilterMode::off)
    return Status::numerical_failure;
  for (int j = 0; j < m.robot->n_joints; ++j) d.upper_now.posture[j] = sensors.q[j];
  d.upper_now.waist_z = m.waist_height;
  for (int side = 0; side < 2; ++side) {
    d.hand_active[side] = false;
    d.hand_pointing[side] = false;
    d.gripper_open[side] = m.gripper[side] >= 0 ? sensors.q[m.gripper[side]] : 0.0;
    d.gripper_target[side] = d.gripper_open[side];
  }
  for (int j = 0; j < m.robot->n_joints; ++j) d.upper_last[j] = sensors.q[j];
  update_odometry(m, d, sensors, true);
  d.initialized = true;
  return Status::ok;
}

GoalRefusal screen_goal(const hal::Goal& goal, bool ready, bool accepting, bool has_goal,
                        std::uint16_t active_sequence, GoalVerdict& verdict) {
  verdict = check_goal(goal, has_goal, active_sequence);
  // a drawer behind the pelvis or closer than the shortest reach is "behind", before the
  // range check that would call it out of range
  const bool behind = std::isfinite(goal.drawer_distance_m) && goal.drawer_distance_m < kMinDrawerDistance;
  if (!ready) return GoalRefusal::not_ready;
  if (behind) return GoalRefusal::behind;
  if (verdict != GoalVerdict::accepted) return GoalRefusal::invalid;
  if (!accepting) return GoalRefusal::busy;
  return GoalRefusal::none;
}

GoalRefusal submit_goal(const WalkingModel& m, WalkingData& d, const hal::Goal& goal) {
  GoalRefusal refusal = screen_goal(goal, m.valid && d.initialized,
                                    d.state == WalkState::standing || d.state == WalkState::walking, d.has_goal,
                                    d.goal.sequence, d.last_verdict);
  if (refusal == GoalRefusal::none) {
    // pelvis frame at arrival -> odometry frame
    const Odometry& o = d.odometry;
    const double c = std::cos(o.base_yaw), s = std::sin(o.base_yaw);
    const double dx = o.base_position[0] + c * goal.drawer_distance_m - s * goal.lateral_offset_m;
    const double dy = o.base_position[1] + s * goal.drawer_distance_m + c * goal.lateral_offset_m;
    planner::PlanGoal pg;
    pg.depth = goal.object_depth_m;
    int before_footsteps = 0;
    double before_last = 0.0;
    bool plan_changed = true;
    planner::PlannerStatus ps;
    primitives::PrimitiveStatus ss = primitives::PrimitiveStatus::ok;
    if (d.state == WalkState::standing) {
      pg.distance = goal.drawer_distance_m;
      ps = planner::plan_goal(m.planner, pg, d.plan);
      if (ps == planner::PlannerStatus::ok) ss = primitives::start_plan(*m.primitives, d.plan, d.synthesis);
    } else {
      // the plan's frame: along the plan's axis from the pelvis at its start
      before_footsteps = d.plan.footstep_count;
      before_last = before_footsteps > 0 ? d.plan.footsteps[before_footsteps - 1].x : 0.0;
      pg.distance = in_plan_axes(d, dx - d.plan_origin_x, dy - d.plan_origin_y).x();
      ps = planner::replan(m.planner, pg, d.synthesis.tick, d.plan);
      plan_changed = d.plan.footstep_count != before_footsteps ||
                     (before_footsteps > 0 && d.plan.footsteps[before_footsteps - 1].x != before_last);
      if (ps == planner::PlannerStatus::ok) ss = primitives::update_plan(*m.primitives, d.plan, d.synthesis);
    }
    if (ps == planner::PlannerStatus::goal_behind) refusal = GoalRefusal::behind;
    else if (ps != planner::PlannerStatus::ok || ss != primitives::PrimitiveStatus::ok) refusal = GoalRefusal::unreachable;
    if (refusal == GoalRefusal::none) {
      d.goal_drawer_x = dx, d.goal_drawer_y = dy, d.goal_depth = goal.object_depth_m;
      // The drawer faces the pelvis' heading at arrival when standing; a goal changed while
      // walking keeps the plan's axis (the heading wobbles by a few 0.01 rad in the gait)
      d.goal_yaw = d.state == WalkState::standing ? o.base_yaw : d.plan_yaw;
      d.goal = goal;
      d.has_goal = true;
      const bool planned_footsteps = m.config.footsteps == FootstepSource::planner;
      if (d.state == WalkState::standing) {
        d.plan_origin_x = o.base_position[0];
        d.plan_origin_y = o.base_position[1];
        d.plan_yaw = o.base_yaw;
        d.walk_start_step = d.wpg.step;
        d.produced = d.consumed = 0;
        d.synthesis_active = true;
        // planned footsteps: the stop is the plan's last footstep (no request_stop)
        d.stop_requested = planned_footsteps;
        if (planned_footsteps && d.plan.footstep_count > 0) wpg::request_start(d.wpg, d.plan.footsteps[0].side);
        else wpg::request_start(d.wpg);
        raise(d, WalkEvent::goal_accepted);
      } else {
        ++d.replans;
        raise(d, WalkEvent::goal_changed);
      }
      // A re-plan that kept the plan (the approach already ending) leaves the footsteps as
      // they are. Otherwise the new footsteps, and the stop is the plan's last footstep; if
      // they cannot be set, the WPG places them and the stop is requested from the
      // synthesis, as for FootstepSource::wpg.
      if (planned_footsteps && (d.state == WalkState::walking ? plan_changed : true)) {
        if (set_planned_footsteps(d)) {
          d.stop_requested = true;
        } else {
          wpg::clear_footstep_plan(d.wpg);
          d.footstep_plan.count = 0;
          d.stop_requested = false;
        }
      }
      // side steps: the lateral offset spread over the planned walk (docs/control.md "Lateral").
      // Lateral to the plan's axis, the trunk's frame in which the WPG takes it: not the
      // odometry frame's y, which is the plan's lateral only at heading 0 (at heading h a
      // drawer straight ahead was D sin h to the side, and the WPG was asked to side-step it).
      const std::uint32_t walk_ticks = d.synthesis.plan.count > 1
                                           ? d.synthesis.plan.actions[d.synthesis.plan.count - 1].start_tick
                                           : d.synthesis.plan.total_ticks;
      const double remaining = (walk_ticks > d.consumed ? walk_ticks - d.consumed : 1) * kDt;
      d.lateral_velocity = in_plan_axes(d, dx - o.base_position[0], dy - o.base_position[1]).y() / remaining;
    }
  }
  d.last_refusal = refusal;
  if (refusal != GoalRefusal::none) ++d.refused;
  return refusal;
}

void stop(WalkingData& d) { raise(d, WalkEvent::fault); }

Status tick(const WalkingModel& m, WalkingData& d, const hal::SensorFrame& sensors, hal::JointCommand& out) {
  const int nj = m.robot->n_joints;
  out.joint_count = nj;
  if (!m.valid || !d.initialized) {
    out.enable = false;
    for (int j = 0; j < nj; ++j) out.q_ref[j] = sensors.q[j];
    return Status::not_ready;
  }
  ++d.tick;
  ++d.state_tick;
  bool sensors_ok = sensors.joint_count == nj;
  for (int j = 0; sensors_ok && j < nj; ++j) sensors_ok = std::isfinite(sensors.q[j]);
  if (sensors_ok) update_odometry(m, d, sensors, false);
  // A fall: stop (hold the last targets) instead of walking, reaching or taking goals on
  // (docs/control.md "Falls").
  if (d.state != WalkState::stopped && std::hypot(d.odometry.base_tilt[0], d.odometry.base_tilt[1]) > m.config.fall_tilt) {
    d.fell = true;
    raise(d, WalkEvent::fault);
  }
  if (d.state == WalkState::stopped) {
    out.enable = false;
    for (int j = 0; j < nj; ++j) out.q_ref[j] = d.q[7 + j];
    return Status::ok;
  }

  // 1. synthesis (ahead) and this tick's sample
  wpg::WpgInput in;
  filter::UpperBodyTargets& up = d.upper_now;
  up.waist_z = m.waist_height;
  up.waist_tilt.setIdentity();
  if (d.state == WalkState::walking) {
    fill_ahead(m, d);
    const AheadSample& a = ahead_at(d, d.consumed < d.produced ? d.consumed : d.produced - 1);
    if (d.consumed < d.produced) ++d.consumed;
    for (int j = 0; j < nj; ++j) up.posture[j] = a.posture[j];
    const bool last_action = a.action < 0 || a.action >= d.synthesis.plan.count - 1;
    if (!last_action) {
      in.vx = a.v_ref;
      in.omega = a.omega_ref;
      // lateral reference in the trunk frame
      const double yaw = d.wpg_out.trunk_yaw;
      in.vx += std::sin(yaw) * d.lateral_velocity;
      in.vy = std::cos(yaw) * d.lateral_velocity;
    } else if (!d.stop_requested) {
      wpg::request_stop(d.wpg, 0);
      d.stop_requested = true;
    }
    // With the hand tasks, the right arm stays where the walking actions left it once the
    // synthesis begins the standing reach: the primitives' reach (learned without the
    // drawer) would put the hand against the still closed drawer's front, where the pull
    // traps it; the priority-2 task takes the hand over the front instead (docs/control.md
    // "Reach").
    if (last_action && m.config.hands == HandMode::ik)
      for (int k = 0; k < ik::kArmTaskJoints; ++k) {
        const int j = m.ik.arm[ik::kRight].joint[k];
        up.posture[j] = d.upper_last[j];
      }
    for (int j = 0; j < nj; ++j) d.upper_last[j] = up.posture[j];
  } else if (d.state == WalkState::returning) {
    // With the hand tasks, the right hand leaves the drawer first (its task still on): up
    // to the via point above the front, then out to the way-out point in front of it, each
    // half of lift_time (the joint-space return from inside the drawer swept the forearm
    // through the front panel and dragged the drawer out); then the joint-space return to
    // half-sitting from wherever the IK left the joints (docs/control.md "Reach").
    const double t = d.state_tick * kDt;
    const double half_lift = 0.5 * m.config.lift_time;
    double u = 0.0;
    const WalkingConfig& c = m.config;
    if (c.hands == HandMode::ik && t < c.lift_time + c.stow_time) {
      // the posture stays the reach's (reach_targets) during the lift; then the right hand
      // goes back to where the walk left it (reach_start_hand, beside the body) while the
      // chest and the right arm's posture go back to the walk's, so that the joint-space
      // return starts near the walk's posture (from the reach posture, its joint path swept
      // the hand forward and down through the drawer front)
      const double* from = t < half_lift ? d.reach_end : t < c.lift_time ? d.via : d.way_out;
      const double* to = t < half_lift ? d.via : t < c.lift_time ? d.way_out : d.reach_start_hand[ik::kRight];
      const double w = min_jerk(t < half_lift    ? t / half_lift
                                : t < c.lift_time ? (t - half_lift) / half_lift
                                                  : (t - c.lift_time) / c.stow_time);
      for (int i = 0; i < 3; ++i) d.hand_target[ik::kRight][i] = from[i] + w * (to[i] - from[i]);
      // the pointing ends at the via point: on the way out toward the body it asked the arm
      // to fold with the forearm still along the way into the drawer, which it cannot
      // (hand_not_converged, the hand stuck above the front; docs/eval.md section 4)
      if (t >= half_lift) d.hand_pointing[ik::kRight] = false;
      reach_posture(m, d, t < c.lift_time ? 1.0 : 1.0 - w);
      const double wl = min_jerk(t / c.lift_time);
      for (int i = 0; i < 3; ++i) d.hand_target[ik::kLeft][i] = d.left_release[i] + wl * (d.left_exit[i] - d.left_release[i]);
    } else {
      if (!d.return_started) {
        for (int j = 0; j < nj; ++j) d.return_from[j] = d.q[7 + j];
        d.hand_active[ik::kRight] = false;
        d.hand_active[ik::kLeft] = false;
        d.hand_pointing[ik::kRight] = d.hand_pointing[ik::kLeft] = false;
        d.return_started = true;
        d.return_start_tick = d.state_tick;
      }
      u = min_jerk((d.state_tick - d.return_start_tick) * kDt / m.config.return_time);
      for (int j = 0; j < nj; ++j) up.posture[j] = d.return_from[j] + u * (m.half_sitting[7 + j] - d.return_from[j]);
    }
    if (u >= 1.0) {
      raise(d, WalkEvent::returned);
      // standing holds upper_last: from now on half-sitting, not the reach's posture
      for (int j = 0; j < nj; ++j) d.upper_last[j] = m.half_sitting[7 + j];
    }
  } else {
    for (int j = 0; j < nj; ++j) up.posture[j] = d.upper_last[j];
    if (d.state == WalkState::holding && m.config.hands == HandMode::ik) {
      reach_posture(m, d, 1.0);
      if (d.grasp_anchored) hold_grasp_posture(m, d);
    }
  }

  // 2. WPG
  d.wpg_status = wpg::tick(m.wpg, d.wpg, in, d.wpg_out);
  d.steps_completed = d.wpg_out.step_index;
  if (d.state == WalkState::walking && d.stop_requested && d.wpg_out.gait == wpg::GaitState::standing &&
      d.wpg_out.phase == wpg::SupportPhase::double_support && primitives::finished(d.synthesis) &&
      d.consumed >= d.synthesis.plan.total_ticks) {
    raise(d, WalkEvent::walk_done);
    if (d.state == WalkState::reaching) {
      // targets in the plan frame, from the goal in the odometry frame (docs/control.md)
      const double c = std::cos(d.goal_yaw), s = std::sin(d.goal_yaw);
      // along the goal's x axis (c, s) and its left axis (-s, c)
      const WalkingConfig& k = m.config;
      const double hx = d.goal_drawer_x - c * k.handle_protrusion - s * k.handle_lateral;
      const double hy = d.goal_drawer_y - s * k.handle_protrusion + c * k.handle_lateral;
      const Eigen::Vector3d handle = odometry_to_plan(d, Eigen::Vector3d(hx, hy, k.handle_height));
      const double ox = d.goal_drawer_x + c * d.goal_depth - s * k.object_lateral;
      const double oy = d.goal_drawer_y + s * d.goal_depth + c * k.object_lateral;
      const Eigen::Vector3d object = odometry_to_plan(d, Eigen::Vector3d(ox, oy, k.object_height));
      for (int i = 0; i < 3; ++i) d.handle[i] = handle[i], d.object[i] = object[i];
      // the right hand's way (docs/control.md "Reach"): the object where the pull puts it,
      // and the via point above the pulled drawer's front, via_inset behind it (at most
      // via_max_back back from the reach end)
      // along the drawer axis, toward the robot, in the plan frame of reach_end, via and
      // way_out (the goal's axis turned as odometry_to_plan turns positions: in the goal's
      // odometry-frame direction the pull ran askew of the drawer's slide by the heading the
      // feet had slipped, 0.13 rad after 16 goals of the soak, and the slide pushed the hand
      // and the robot aside: docs/control.md "Reach" item 8)
      d.drawer_yaw = odometry_to_plan_yaw(d, d.goal_yaw);
      const double ax = -std::cos(d.drawer_yaw), ay = -std::sin(d.drawer_yaw);
      for (int i = 0; i < 3; ++i) d.reach_end[i] = d.object[i];
      d.reach_end[2] = std::fmax(d.reach_end[2], k.drawer_bottom_height + k.reach_end_above_bottom);
      d.reach_end[0] += ax * k.pull_distance;
      d.reach_end[1] += ay * k.pull_distance;
      const double back = std::fmin(d.goal_depth - k.via_inset, k.via_max_back);
      d.via[0] = d.reach_end[0] + ax * back, d.via[1] = d.reach_end[1] + ay * back;
      d.via[2] = k.drawer_top_height + k.reach_clearance;
      // the way out: at the via point's height, exit_clearance in front of the pulled front
      d.way_out[2] = d.via[2];
      d.way_out[0] = d.reach_end[0] + ax * (d.goal_depth + k.exit_clearance);
      d.way_out[1] = d.reach_end[1] + ay * (d.goal_depth + k.exit_clearance);
      // the right hand's pointing: along its way in, from the via point to the reach end
      const Eigen::Vector3d way_in(d.reach_end[0] - d.via[0], d.reach_end[1] - d.via[1], d.reach_end[2] - d.via[2]);
      const double n = way_in.norm();
      for (int i = 0; i < 3; ++i) d.reach_axis[i] = n > 1e-6 ? way_in[i] / n : (i == 2 ? -1.0 : 0.0);
      hand_position(m, d, ik::kLeft, d.reach_start_hand[ik::kLeft]);
      hand_position(m, d, ik::kRight, d.reach_start_hand[ik::kRight]);
      // where the right hand points now (wrist to hand, the IK's forward kinematics): the
      // pointing task blends from it to reach_axis on the way to the via point
      const Eigen::Vector3d lever = hand_lever(m, d, ik::kRight);
      const double n0 = lever.norm();
      for (int i = 0; i < 3; ++i) d.reach_axis_start[i] = n0 > 1e-9 ? lever[i] / n0 : d.reach_axis[i];
      d.grasp_anchored = false;
      d.pull_measured = false;
      d.reach_contact = false;
      d.reach_contact_deviation = 0.0;
      d.reach_recent_count = 0;
    }
  }
  if (d.state == WalkState::reaching) reach_targets(m, d);
  if (d.state == WalkState::holding && d.state_tick * kDt >= m.config.hold_time) {
    raise(d, WalkEvent::hold_done);
    if (d.state == WalkState::returning) {
      for (int j = 0; j < nj; ++j) d.return_from[j] = d.q[7 + j];
      // with the hand tasks both stay on for the lift: the right hand leaves the drawer, the
      // left one backs off the released handle along the drawer axis (a joint-space return
      // from the handle hooked the bar with the wrist and dragged the drawer out)
      d.hand_active[ik::kLeft] = m.config.hands == HandMode::ik;
      const double ax = -std::cos(d.drawer_yaw), ay = -std::sin(d.drawer_yaw);  // toward the robot, plan frame
      for (int i = 0; i < 3; ++i) d.left_release[i] = d.left_exit[i] = d.hand_target[ik::kLeft][i];
      d.left_exit[0] += ax * m.config.exit_clearance, d.left_exit[1] += ay * m.config.exit_clearance;
      d.return_started = false;
      for (int side = 0; side < 2; ++side) d.gripper_target[side] = d.gripper_open[side];
    }
  }
  for (int side = 0; side < 2; ++side)
    if (m.gripper[side] >= 0 && d.state != WalkState::walking && d.state != WalkState::returning)
      up.posture[m.gripper[side]] = d.gripper_target[side];
  up.left_hand_active = d.hand_active[ik::kLeft];
  up.right_hand_active = d.hand_active[ik::kRight];
  up.left_hand = Eigen::Vector3d(d.hand_target[ik::kLeft][0], d.hand_target[ik::kLeft][1], d.hand_target[ik::kLeft][2]);
  up.right_hand = Eigen::Vector3d(d.hand_target[ik::kRight][0], d.hand_target[ik::kRight][1], d.hand_target[ik::kRight][2]);
  up.left_hand_pointing = d.hand_pointing[ik::kLeft] && d.hand_active[ik::kLeft];
  up.right_hand_pointing = d.hand_pointing[ik::kRight] && d.hand_active[ik::kRight];
  up.right_hand_axis = Eigen::Vector3d(d.hand_axis[ik::kRight][0], d.hand_axis[ik::kRight][1], d.hand_axis[ik::kRight][2]);

  // 3. dynamic filter
  UpperContext context{&m, &d};
  filter::FilterInput fin;
  fin.wpg_model = &m.wpg;
  fin.wpg_data = &d.wpg;
  fin.upper.sample = upper_sample;
  fin.upper.context = &context;
  d.filter_status = filter::tick(m.filter, d.filter, fin, d.filter_out);

  // 4. IK: feet, CoM + correction, waist (priority 1); hands (2); posture (3)
  wpg::WpgSample now;
  now.com_pos[0] = d.wpg_out.com_pos[0], now.com_pos[1] = d.wpg_out.com_pos[1];
  now.left = d.wpg_out.left, now.right = d.wpg_out.right;
  now.trunk_yaw = d.wpg_out.trunk_yaw;
  filter::make_targets(now, up, d.filter_out.com_correction[0], d.filter_out.com_correction[1], d.targets);
  d.ik_status = ik::solve(m.ik, d.ik, d.targets, d.q, kDt, d.q);

  out.enable = true;
  for (int j = 0; j < nj; ++j) out.q_ref[j] = d.q[7 + j];
  return sensors_ok ? Status::ok : Status::invalid_argument;
}


// Measured ZMP from the ankle F/T sensors (Kajita et al., "Introduction to humanoid
// robotics", Sec. 3.3, eqs. 3.26-3.30), as the simulator computes it from its own sensors:
// per foot, the ground reaction from the sensor wrench with the weight of the body below
// the sensor (the ankle-roll link, which carries the sole) taken out statically, then the
// centre of pressure on the ground, the feet weighted by their normal forces. The sensor
// placements come from the forward kinematics of the measured joints (the odometry's),
// the base orientation from the odometry (IMU tilt and yaw); the ground is the odometry
// frame's z = 0, the stance sole's height.
bool measured_zmp(const WalkingModel& m, const WalkingData& d, const hal::SensorFrame& s, double zmp_odometry[2],
                  double zmp_pelvis[2]) {
  if (!m.valid || !d.initialized) return false;
  const model::Model& r = *m.robot;
  const model::Data& md = d.odometry_data;
  const Odometry& o = d.odometry;
  const Eigen::Matrix3d rb = base_rotation(o);
  const Eigen::Vector3d base(o.base_position[0], o.base_position[1], o.base_position[2]);
  const Eigen::Vector3d weight_dir(0.0, 0.0, -1.0);
  double sx = 0.0, sy = 0.0, sf = 0.0;
  for (int foot = 0; foot < 2; ++foot) {
    const int fr = m.ft_frame[foot];
    if (fr < 0) return false;
    const int body = r.frame_body[fr];
    const Eigen::Matrix3d rs = rb * md.oRf[fr];
    const Eigen::Vector3d ps = base + rb * md.opf[fr];
    const hal::Wrench& w = s.foot_wrench[foot];
    const Eigen::Vector3d f = rs * Eigen::Vector3d(w.force[0], w.force[1], w.force[2]);
    const Eigen::Vector3d n = rs * Eigen::Vector3d(w.torque[0], w.torque[1], w.torque[2]);
    if (!f.allFinite() || !n.allFinite()) return false;
    const Eigen::Vector3d weight = (r.mass[body] * r.gravity.norm()) * weight_dir;
    const Eigen::Vector3d foot_com = base + rb * (md.op[body] + md.oR[body] * r.com[body]);
    const Eigen::Vector3d grf = f - weight;
    const Eigen::Vector3d grm = n - (foot_com - ps).cross(weight);  // about ps
    if (grf.z() > 1.0) {  // [N] contact threshold
      sx += (ps.x() - (grm.y() + ps.z() * grf.x()) / grf.z()) * grf.z();
      sy += (ps.y() + (grm.x() - ps.z() * grf.y()) / grf.z()) * grf.z();
      sf += grf.z();
    }
  }
  if (!(sf > 1.0)) return false;
  zmp_odometry[0] = sx / sf, zmp_odometry[1] = sy / sf;
  const Eigen::Vector3d rel = yaw_rotation(-o.base_yaw) * Eigen::Vector3d(zmp_odometry[0] - base.x(), zmp_odometry[1] - base.y(), 0.0);
  zmp_pelvis[0] = rel.x(), zmp_pelvis[1] = rel.y();
  return true;
}

}  // namespace walkreach::control
