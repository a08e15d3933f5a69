#include "host/sim/sim_run.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "firmware/common/latency_histogram.hpp"
#include "firmware/control/controller.hpp"
#include "firmware/control/naive_player.hpp"
#include "firmware/control/tick_loop.hpp"
#include "firmware/model/hrp2_robot.hpp"
#include "firmware/control/walking.hpp"
#include "firmware/model/model.hpp"
#include "firmware/primitives/primitive_model.hpp"
#include "host/common/csv_writer.hpp"
#include "host/common/json_file.hpp"
#include "host/common/table_file.hpp"
#include "host/demos/demo_format.hpp"
#include "host/model/urdf_model.hpp"
#include "hal/sim/sim_hal.hpp"
#include "hal/linux/heap_counter.hpp"
#include "sim/multibody_zmp.hpp"

namespace walkreach::host {

using linux_support::HeapCounter;

const char* name(Motion m) {
  switch (m) {
    case Motion::stand: return "stand";
    case Motion::squat: return "squat";
    case Motion::weight_shift: return "weight-shift";
  }
  return "unknown";
}

bool parse_motion(const std::string& text, Motion& out) {
  for (Motion m : {Motion::stand, Motion::squat, Motion::weight_shift})
    if (text == name(m)) {
      out = m;
      return true;
    }
  return false;
}

std::vector<std::string> posture_names() { return {"half-sitting"}; }

bool named_posture(const std::string& posture, std::vector<double>& q) {
  if (posture == "half-sitting") {
    q.assign(model::kHrp2HalfSitting, model::kHrp2HalfSitting + model::kHrp2JointCount);
    return true;
  }
  return false;
}

namespace {

using Clock = std::chrono::steady_clock;

// Physics-rate observations: multibody ZMP, contact peaks, torque saturation.
class Observer final : public hal::SimHal::StepObserver {
 public:
  explicit Observer(const sim::Simulation& sim) : mbz_(sim.robot(), sim.config().gravity) {
    limits_.resize(static_cast<std::size_t>(sim.joint_count()));
    for (int i = 0; i < sim.joint_count(); ++i) limits_[static_cast<std::size_t>(i)] = sim.torque_limit(i);
  }
  // which joints are the legs' (the feasibility of the training loop looks at them apart)
  void set_leg_joints(std::vector<bool> legs) { legs_ = std::move(legs); }
  void on_physics_step(const sim::Simulation& sim) override {
    const sim::SimSensors& s = sim.sensors();
    sim.robot_joint_positions(q_robot_);
    Eigen::Vector3d com;
    if (mbz_.add(s.root_pose, q_robot_.data(), sim.config().physics_dt, zmp_multibody, com) && s.time > 0.5) {
      zmp_sq += (s.zmp_measured - zmp_multibody).squaredNorm();
      ++zmp_n;
    }
    for (int f = 0; f < 2; ++f) {
      const double fz = s.contact[static_cast<std::size_t>(f)].force.z();
      grf_peak = std::max(grf_peak, fz);
      if (state >= 0 && state < kStates) grf_by_state[state] = std::max(grf_by_state[state], fz);
    }
    bool saturated = false, legs_saturated = false;
    for (std::size_t i = 0; i < limits_.size(); ++i) {
      const double r = std::fabs(s.tau[i]) / limits_[i];
      ratio_max = std::max(ratio_max, r);
      saturated |= r > 0.999;
      if (i < legs_.size() && legs_[i]) legs_saturated |= r > 0.999;
    }
    saturated_steps += saturated ? 1 : 0;
    leg_saturated_steps += legs_saturated ? 1 : 0;
  }
  Eigen::Vector2d zmp_multibody = Eigen::Vector2d::Zero();
  double zmp_sq = 0.0;
  std::uint64_t zmp_n = 0;
  double grf_peak = 0.0, ratio_max = 0.0;
  std::uint64_t saturated_steps = 0, leg_saturated_steps = 0;
  // the controller state the physics steps run in (set by the loop; -1: no walk)
  static constexpr int kStates = static_cast<int>(control::WalkState::stopped) + 1;
  int state = -1;
  double grf_by_state[kStates] = {};

 private:
  sim::MultibodyZmp mbz_;
  std::vector<double> q_robot_, limits_;
  std::vector<bool> legs_;
};

LatencyHistogram g_tick_us;  // 160 KiB: static

// Median of the values (0 if none); sorts its copy.
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double upper = v[mid];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

// The walking controller's model and data: large, fixed-size, static (firmware style).
control::WalkingModel g_walk_model;
control::WalkingData g_walk;
primitives::PrimitiveModel g_primitives;
// The naive baseline (WalkRun::naive, docs/eval.md): the full-body table played as is.
control::NaiveModel g_naive_model;
control::NaiveData g_naive;

// Signed distance of p to the convex polygon of the given corners (positive inside).
double polygon_margin(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& p) {
  double best = 1e9;
  bool any = false;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (i == j) continue;
      const Eigen::Vector2d e = pts[j] - pts[i];
      const double len = e.norm();
      if (len < 1e-9) continue;
      bool edge = true;
      for (const Eigen::Vector2d& q : pts)
        if ((e.x() * (q.y() - pts[i].y()) - e.y() * (q.x() - pts[i].x())) / len < -1e-9) {
          edge = false;
          break;
        }
      if (!edge) continue;
      any = true;
      best = std::min(best, (e.x() * (p.y() - pts[i].y()) - e.y() * (p.x() - pts[i].x())) / len);
    }
  return any ? best : -1.0;
}

}  // namespace

RunResult run_simulation(const RunConfig& config) {
  if (!(config.duration_s > 0.0) || !std::isfinite(config.duration_s))
    throw std::runtime_error("duration must be a positive number of seconds");
  std::vector<double> q_posture;
  if (!named_posture(config.posture, q_posture)) {
    std::string known;
    for (const auto& n : posture_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::runtime_error("unknown posture '" + config.posture + "' (known: " + known + ")");
  }
  sim::SimConfig sc = config.sim;
  sc.initial_q = q_posture;
  const WalkRun& walk = config.walk;
  std::unique_ptr<model::Model> walk_robot;
  std::vector<std::uint8_t> model_image, primitive_image;
  if (walk.enabled) {
    model_image = read_table_file(walk.model_table);
    walk_robot = load_model_image(model_image, walk.model_table);
    tables::TableView mv;
    if (mv.parse(model_image.data(), model_image.size()) != tables::TableStatus::ok)
      throw std::runtime_error(walk.model_table + ": not a valid model table");
    primitive_image = read_table_file(walk.primitive_table);
    static tables::TableView pv;
    tables::TableStatus ts = tables::TableStatus::ok;
    const primitives::PrimitiveStatus ps = primitives::load_primitive_table(
        primitive_image.data(), primitive_image.size(), mv.header().model_hash, pv, g_primitives, &ts);
    if (ps != primitives::PrimitiveStatus::ok)
      throw std::runtime_error(walk.primitive_table + ": primitive table refused: " + primitives::name(ps) +
                               (ps == primitives::PrimitiveStatus::table_invalid ? std::string(" (") + tables::name(ts) + ")" : ""));
    if (walk.naive) {
      const Status ns = control::init_naive(*walk_robot, g_primitives, g_naive_model);
      if (ns != Status::ok)
        throw std::runtime_error(walk.primitive_table + ": the naive baseline refused it (" + name(ns) +
                                 (g_primitives.full_body ? ")" : "; it needs a full-body table: walkreach train --full-body)"));
    } else {
      const Status ws = control::init_model(walk.controller, *walk_robot, g_primitives, g_walk_model);
      if (ws != Status::ok) throw std::runtime_error(std::string("walking controller refused its model: ") + name(ws));
    }
    // The scene holds the cabinet where the last goal puts it (a goal jump moves it before
    // the robot is near: docs/sim.md "Walking to the drawer").
    sc.scene.drawer_distance = walk.jump_at_s >= 0.0 ? walk.jump_to_m : walk.goal.drawer_distance_m;
    // a cabinet closer than the robot's front (a goal the controller must refuse) would be
    // built inside the robot: the scene is then the flat ground alone
    sc.scene.enabled = sc.scene.drawer_distance >= 0.5;
    sc.scene.lateral_offset = walk.goal.lateral_offset_m;
    sc.scene.object_depth = walk.goal.object_depth_m;
  }
  if (sc.joint_names.size() != q_posture.size())
    throw std::runtime_error("posture size differs from the simulated joint count");

  RunResult result;
  result.scene = sc.scene;
  std::unique_ptr<CsvWriter> log, frames;
  if (!config.out_dir.empty()) {
    ::mkdir(config.out_dir.c_str(), 0755);  // exists already: fine; failures show on open
    if (config.write_logs) {
      result.log_path = config.out_dir + "/log.csv";
      result.frames_path = config.out_dir + "/frames.csv";
    }
    result.metrics_path = config.out_dir + "/metrics.json";
  }

  sim::Simulation simulation(sc);
  hal::SimHal hal(simulation);
  Observer observer(simulation);
  {
    std::vector<bool> legs;
    for (const std::string& n : sc.joint_names) legs.push_back(n.find("LEG_") != std::string::npos);
    observer.set_leg_joints(legs);
  }
  hal.set_observer(&observer);
  const int nj = simulation.joint_count();
  const sim::RobotDescription& robot = simulation.robot();

  // controller: the firmware library, configured from the URDF limits
  static control::ControllerConfig cc;
  cc = control::ControllerConfig{};
  cc.joint_count = nj;
  for (int i = 0; i < nj; ++i) {
    const sim::Joint& j = robot.joints[static_cast<std::size_t>(simulation.joint_map()[static_cast<std::size_t>(i)])];
    cc.velocity_limit[i] = j.velocity;
    cc.position_min[i] = j.lower;
    cc.position_max[i] = j.upper;
  }
  static control::Controller controller;
  controller = control::Controller{};
  if (controller.configure(cc) != Status::ok) throw std::runtime_error("controller configuration rejected");

  // log.csv and frames.csv columns (docs/sim.md "log.csv", "frames.csv")
  const std::vector<std::string> extra_frames = {sc.sole_frames[0], sc.sole_frames[1], sc.hand_frames[0], sc.hand_frames[1]};
  if (!result.log_path.empty()) {
    std::vector<std::string> columns = {"t"};
    for (const char* block : {"q_ref", "q", "tau"})
      for (const std::string& n : sc.joint_names) columns.push_back(std::string(block) + "." + n);
    for (const char* c :
         {"ft_r.fx", "ft_r.fy", "ft_r.fz", "ft_r.tx", "ft_r.ty", "ft_r.tz", "ft_l.fx", "ft_l.fy", "ft_l.fz", "ft_l.tx",
          "ft_l.ty", "ft_l.tz", "grf_r.fz", "grf_l.fz", "zmp_ref.x", "zmp_ref.y", "zmp.x", "zmp.y", "zmp_mb.x", "zmp_mb.y",
          "cop.x", "cop.y", "com.x", "com.y", "com.z", "fz_sum", "waist_z", "tilt", "fell",
          // the controller's side (walks only; plan frame shifted to the world by the start offset)
          "state", "com_plan.x", "com_plan.y", "com_target.x", "com_target.y", "ik_com_error", "ik_status",
          "hand_target_r.x", "hand_target_r.y", "hand_target_r.z", "hand_target_l.x", "hand_target_l.y",
          "hand_target_l.z", "hand_r.x", "hand_r.y", "hand_r.z", "hand_l.x", "hand_l.y", "hand_l.z", "drawer_opening",
          "object.x", "object.y", "object.z", "base_tilt_est.x", "base_tilt_est.y", "odometry_base.x",
          "odometry_base.y", "odometry_base.yaw", "base.x", "base.y", "base.yaw", "scene_contact.fx",
          "scene_contact.fy", "scene_contact.fz", "scene_contact_body", "scene_contact.x", "scene_contact.y",
          "scene_contact.z", "self_contact.f", "self_contact.x", "self_contact.y", "self_contact.z",
          "self_contact_body_a", "self_contact_body_b"})
      columns.push_back(c);
    log = std::make_unique<CsvWriter>(result.log_path, columns);
    std::string names = "names", parents = "parents";
    for (const sim::Body& b : robot.bodies) names += "," + b.name, parents += "," + std::to_string(b.parent);
    for (const std::string& f : extra_frames) names += "," + f, parents += "," + std::to_string(robot.find_frame(f)->body);
    std::vector<std::string> frame_columns = {"t"};
    for (std::size_t i = 0; i < robot.bodies.size() + extra_frames.size(); ++i)
      for (const char* axis : {"x", "y", "z"}) frame_columns.push_back(axis + std::to_string(i));
    frames = std::make_unique<CsvWriter>(result.frames_path, frame_columns, std::vector<std::string>{names, parents});
  }
  std::vector<Eigen::Isometry3d> extra_in_body;
  std::vector<int> extra_body;
  for (const std::string& f : extra_frames) {
    extra_in_body.push_back(robot.find_frame(f)->pose);
    extra_body.push_back(robot.find_frame(f)->body);
  }

  // scripted postures for the motions (firmware controller transitions, minimum jerk)
  std::vector<double> q_squat = q_posture, q_left = q_posture, q_right = q_posture;
  for (int leg = 0; leg < 2; ++leg) {
    const std::size_t o = static_cast<std::size_t>(6 * leg);
    q_squat[o + 2] -= 0.175, q_squat[o + 3] += 0.35, q_squat[o + 4] -= 0.175;
    // hip roll -a with the feet fixed moves the pelvis to +y (left); ankle roll +a keeps the soles flat
    q_left[o + 1] -= 0.12, q_left[o + 5] += 0.12;
    q_right[o + 1] += 0.12, q_right[o + 5] -= 0.12;
  }
  struct Cue {
    double t;
    const std::vector<double>* q;
    double duration;
  };
  std::vector<Cue> cues;
  if (config.motion == Motion::squat)
    cues = {{1.0, &q_squat, 1.5}, {3.0, &q_posture, 1.5}, {5.0, &q_squat, 1.0}, {6.5, &q_posture, 1.0}};
  else if (config.motion == Motion::weight_shift)
    cues = {{1.0, &q_left, 1.5}, {3.5, &q_right, 3.0}, {7.5, &q_posture, 1.5}};
  std::size_t next_cue = 0;

  static hal::SensorFrame sensors;
  static hal::JointCommand command;
  sensors = hal::SensorFrame{};
  command = hal::JointCommand{};
  std::uint64_t now_us = 0;
  if (hal.configure() != hal::HalStatus::ok) throw std::runtime_error("simulation backend did not configure");
  const hal::HalStatus first = control::first_tick(hal, hal.period_us(), now_us, sensors);
  if (first != hal::HalStatus::ok) throw std::runtime_error(std::string("simulation backend did not read: ") + hal::name(first));
  if (hal.activate() != hal::HalStatus::ok || controller.start(sensors) != Status::ok)
    throw std::runtime_error("could not activate the controller");
  if (walk.enabled) {
    g_walk = control::WalkingData{};
    g_naive = control::NaiveData{};
    const Status st = walk.naive ? control::start_naive(g_naive_model, g_naive, sensors)
                                 : control::start(g_walk_model, g_walk, sensors);
    if (st != Status::ok) throw std::runtime_error(std::string("walking controller did not start: ") + name(st));
    result.walk = true;
    result.state_sequence.push_back(control::name(g_walk.state));
  }
  // The plan frame (the controller's odometry frame) is the pelvis ground projection at the
  // start: world = plan + the start offset (the robot starts facing +x).
  const Eigen::Vector2d plan_origin = simulation.sensors().root_pose.translation().head<2>();
  double mb_err_sq[2] = {0.0, 0.0};
  std::uint64_t mb_count = 0;
  // |error| per tick and axis, for the medians: the RMS of the multibody ZMP is dominated by
  // the impacts (finite-difference accelerations over a heel strike)
  std::vector<double> mb_abs[2], zmp_abs[2], zmp_controller_abs;
  double margin_min = 1e9;
  // the executed motion as a demonstration (WalkRun::executed_csv): the HRP-2 joints the
  // simulation has, in the demonstration format's names
  demos::Trial executed;
  std::vector<std::size_t> executed_joint;
  Eigen::Vector3d executed_origin = Eigen::Vector3d::Zero();
  if (walk.enabled && !walk.executed_csv.empty())
    for (const std::string& n : demos::hrp2_joint_names()) {
      const auto it = std::find(sc.joint_names.begin(), sc.joint_names.end(), n);
      if (it == sc.joint_names.end()) throw std::runtime_error("executed motion: the simulation has no joint " + n);
      executed.joint_names.push_back(n);
      executed_joint.push_back(static_cast<std::size_t>(it - sc.joint_names.begin()));
    }
  int last_step_index = 0;
  bool naive_contact[2] = {true, true};
  // lateral ZMP per stance interval (Fig. 14): while walking, each stretch of ticks with
  // exactly one sole in contact (the simulator's contacts, for both modes) of at least
  // kMinStance; the measured ZMP's y minus the reference's (the WPG's; the CoM projection
  // for the naive baseline), world frame
  constexpr double kMinStance = 0.2;  // [s] shorter stretches are contact chatter at impacts
  int stance_foot = -1;
  double stance_n = 0.0, stance_sum = 0.0, stance_sq = 0.0;
  auto close_stance = [&] {
    if (stance_foot >= 0 && stance_n * hal.period_us() * 1e-6 >= kMinStance) {
      const double mean = stance_sum / stance_n;
      result.zmp_lateral_std_by_stance_mm.push_back(1e3 * std::sqrt(std::max(0.0, stance_sq / stance_n - mean * mean)));
    }
    stance_foot = -1;
    stance_n = stance_sum = stance_sq = 0.0;
  };
  wpg::SupportPhase last_phase = wpg::SupportPhase::double_support;
  bool goal_sent = false, jump_sent = false, grasp_measured = false, reach_measured = false;
  double done_since = -1.0;

  g_tick_us = LatencyHistogram{};
  // the first tick (t = one period) started the controller; the loop runs to t = duration
  const double run_s = walk.enabled ? walk.max_duration_s : config.duration_s;
  const auto total = static_cast<std::uint64_t>(std::llround(run_s * 1e6 / hal.period_us()));
  const std::uint64_t ticks = total > 0 ? total - 1 : 0;
  const double mg = simulation.robot_mass() * sc.gravity;
  double zmp_err_sq[2] = {0.0, 0.0}, lat_sum = 0.0, lat_sq = 0.0;
  double ankle_by_state[Observer::kStates] = {};
  double margin_by_state[Observer::kStates];
  for (double& v : margin_by_state) v = 1e9;
  std::uint64_t ticks_by_state[Observer::kStates] = {};
  std::vector<int> state_order;
  std::uint64_t zmp_count = 0;
  HeapCounter::reset();
  std::uint64_t heap_tick = 0, heap_sim = 0;
  const auto wall_start = Clock::now();
  // The tick loop of every backend (firmware/control/tick_loop.hpp); the simulation's
  // own work (cues, pushes, the heap and time accounting, goals, metrics, logs) is in its
  // hooks. The heap is counted apart for the simulator's step (the wait) and for the tick
  // (read, controller, write).
  std::uint64_t before_sim = 0, before_tick = 0;
  Clock::time_point t0;
  auto before_wait = [&](std::uint64_t) {
    before_sim = HeapCounter::count();
    HeapCounter::enable(true);
    return true;
  };
  auto on_wake = [&](const control::TickTime& tt, hal::HalStatus) {
    HeapCounter::enable(false);
    heap_sim += HeapCounter::count() - before_sim;
    const double t = static_cast<double>(tt.now_us) * 1e-6;
    while (next_cue < cues.size() && t >= cues[next_cue].t) {
      const Status cue = controller.request_posture(cues[next_cue].q->data(), cues[next_cue].duration);
      if (cue != Status::ok) throw std::runtime_error(std::string("scripted posture refused: ") + name(cue));
      ++next_cue;
    }
    if (config.push.time_s >= 0.0 && std::fabs(t - config.push.time_s) < 0.5 * hal.period_us() * 1e-6)
      simulation.push(config.push.force, config.push.duration_s);
    before_tick = HeapCounter::count();
    t0 = Clock::now();
    HeapCounter::enable(true);
    return true;
  };
  auto control_tick = [&](const control::TickTime& tt, hal::HalStatus, const hal::SensorFrame& in, hal::JointCommand& out) {
    hal::Goal goal;
    if (walk.enabled) {
      while (hal.poll_goal(goal)) {
        const control::GoalRefusal refusal = walk.naive ? control::submit_naive_goal(g_naive_model, g_naive, goal)
                                                        : control::submit_goal(g_walk_model, g_walk, goal);
        const control::GoalVerdict verdict = walk.naive ? g_naive.last_verdict : g_walk.last_verdict;
        // the refusal, with the frame check's reason when that refused it
        result.goal_verdict = refusal == control::GoalRefusal::invalid ? std::string("invalid: ") + control::name(verdict)
                                                                        : std::string(control::name(refusal));
      }
      const Status ts = walk.naive ? control::tick_naive(g_naive_model, g_naive, in, out)
                                   : control::tick(g_walk_model, g_walk, in, out);
      if (ts != Status::ok) ++result.tick_errors;
    } else {
      // A refused goal is counted in telemetry().rejected_goals (last_verdict says why).
      while (hal.poll_goal(goal)) static_cast<void>(controller.submit_goal(goal));
      if (controller.tick(in, tt.now_us, tt.dt_us, out) != Status::ok) ++result.tick_errors;
    }
    return true;
  };
  auto on_written = [&](const control::TickTime& tt, hal::HalStatus) {
    HeapCounter::enable(false);
    g_tick_us.add(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    heap_tick += HeapCounter::count() - before_tick;
    const sim::SimSensors& s = simulation.sensors();
    const double t = static_cast<double>(tt.now_us) * 1e-6;

    // metrics
    // the CoM projection when no WPG runs (standing tests, the naive baseline)
    Eigen::Vector2d zmp_ref = s.com.head<2>();
    const control::WalkState state_now = walk.naive ? g_naive.state : g_walk.state;
    if (walk.enabled) {
      const control::WalkingData& w = g_walk;
      if (!walk.naive) zmp_ref = plan_origin + Eigen::Vector2d(w.wpg_out.zmp[0], w.wpg_out.zmp[1]);
      // goals: the first relative to the pelvis now; a jump relative to the pelvis then
      const Eigen::Vector3d pelvis = s.root_pose.translation();
      // the pelvis' heading in the world (its x axis projected on the ground), once a tick
      const Eigen::Vector3d heading = s.root_pose.linear().col(0);
      const double pelvis_yaw = std::atan2(heading.y(), heading.x());
      if (!goal_sent && t >= walk.goal_at_s) {
        if (!hal.push_goal(walk.goal)) throw std::runtime_error("goal queue full: the scripted goal was not sent");
        goal_sent = true;
      }
      if (!jump_sent && walk.jump_at_s >= 0.0 && t >= walk.jump_at_s) {
        // in the pelvis frame (its heading wobbles by a few 0.01 rad while walking: a
        // world-aligned offset read in that frame put the drawer 5 cm aside)
        hal::Goal g = walk.goal;
        const double yaw = pelvis_yaw;
        const Eigen::Vector2d to_drawer(walk.jump_to_m - pelvis.x(), walk.goal.lateral_offset_m - pelvis.y());
        g.drawer_distance_m = std::cos(yaw) * to_drawer.x() + std::sin(yaw) * to_drawer.y();
        g.lateral_offset_m = -std::sin(yaw) * to_drawer.x() + std::cos(yaw) * to_drawer.y();
        g.sequence = static_cast<std::uint16_t>(walk.goal.sequence + 1);
        if (!hal.push_goal(g)) throw std::runtime_error("goal queue full: the scripted goal jump was not sent");
        jump_sent = true;
      }
      if (result.state_sequence.back() != control::name(state_now)) result.state_sequence.push_back(control::name(state_now));
      // heel strikes: the foot that landed, when the WPG counts a step
      // the swing foot of the single support that just ended (sim feet: [0] right, [1] left)
      const char* heel_strike = "";
      if (walk.naive) {
        // no WPG counts the steps: a heel strike is a sole that touches down again
        for (int f = 0; f < 2; ++f) {
          const bool c = s.foot_contact[static_cast<std::size_t>(f)];
          if (c && !naive_contact[f] && t > walk.goal_at_s) result.landings_x.push_back(s.sole_position[static_cast<std::size_t>(f)].x());
          naive_contact[f] = c;
        }
      } else if (w.wpg_out.step_index != last_step_index) {
        const int landed = last_phase == wpg::SupportPhase::left_support ? 0 : 1;
        result.landings_x.push_back(s.sole_position[static_cast<std::size_t>(landed)].x());
        last_step_index = w.wpg_out.step_index;
        heel_strike = landed == 0 ? "RHS" : "LHS";
      }
      {
        const bool r = s.foot_contact[0], l = s.foot_contact[1];
        const int foot = state_now == control::WalkState::walking && r != l ? (r ? 0 : 1) : -1;
        if (foot != stance_foot) close_stance();
        if (foot >= 0) {
          stance_foot = foot;
          const double y = s.zmp_measured.y() - zmp_ref.y();  // the deviation from the reference
          stance_n += 1.0, stance_sum += y, stance_sq += y * y;
        }
      }
      // the executed motion: the synthesis tick the robot plays now, in its planned action
      if (!executed_joint.empty() && w.state == control::WalkState::walking && w.consumed > 0 &&
          w.consumed <= w.synthesis.plan.total_ticks) {
        const std::uint32_t k = w.consumed - 1;
        int a = 0;
        while (a + 1 < w.synthesis.plan.count && w.synthesis.plan.actions[a + 1].start_tick <= k) ++a;
        if (executed.time.empty()) executed_origin = pelvis;
        executed.time.push_back(static_cast<double>(executed.time.size()) * hal.period_us() * 1e-6);
        executed.segment.push_back(a);
        executed.action.push_back(static_cast<int>(w.synthesis.plan.actions[a].action));
        executed.event.push_back(heel_strike);
        executed.pelvis_x.push_back(pelvis.x() - executed_origin.x());
        executed.pelvis_y.push_back(pelvis.y() - executed_origin.y());
        executed.pelvis_yaw.push_back(pelvis_yaw);
        std::vector<double> q;
        for (std::size_t j : executed_joint) q.push_back(s.q[j]);
        executed.joints.push_back(std::move(q));
      }
      if (w.wpg_out.phase != wpg::SupportPhase::double_support) last_phase = w.wpg_out.phase;
      // multibody ZMP (physics) against the WPG reference
      if (t > walk.goal_at_s) {
        const Eigen::Vector2d em = observer.zmp_multibody - zmp_ref;
        mb_err_sq[0] += em.x() * em.x(), mb_err_sq[1] += em.y() * em.y();
        ++mb_count;
        mb_abs[0].push_back(std::fabs(em.x())), mb_abs[1].push_back(std::fabs(em.y()));
      }
      // the controller's measured ZMP against the simulator's, pelvis frame
      double zmp_odo[2], zmp_pelvis[2];
      if (control::measured_zmp(g_walk_model, w, sensors, zmp_odo, zmp_pelvis) && s.vertical_force > 50.0) {
        const double yaw = pelvis_yaw;
        const Eigen::Vector2d rel = s.zmp_measured - pelvis.head<2>();
        const Eigen::Vector2d sim_pelvis(std::cos(yaw) * rel.x() + std::sin(yaw) * rel.y(),
                                         -std::sin(yaw) * rel.x() + std::cos(yaw) * rel.y());
        zmp_controller_abs.push_back((sim_pelvis - Eigen::Vector2d(zmp_pelvis[0], zmp_pelvis[1])).norm());
      }
      // measured ZMP inside the support polygon of the soles in contact
      std::vector<Eigen::Vector2d> corners;
      for (int f = 0; f < 2; ++f) {
        if (!s.foot_contact[static_cast<std::size_t>(f)]) continue;
        const Eigen::Isometry3d sole = simulation.frame_pose(sc.sole_frames[static_cast<std::size_t>(f)]);
        for (double sx : {-0.5, 0.5})
          for (double sy : {-0.5, 0.5}) {
            const Eigen::Vector3d c = sole * Eigen::Vector3d(sx * sc.sole_length, sy * sc.sole_width, 0.0);
            corners.push_back(c.head<2>());
          }
      }
      if (!corners.empty()) {
        const double margin = polygon_margin(corners, s.zmp_measured);
        margin_min = std::min(margin_min, margin);
        const int st = static_cast<int>(state_now);
        if (st >= 0 && st < Observer::kStates) margin_by_state[st] = std::min(margin_by_state[st], margin);
      }
      result.drawer_opening_m = std::max(result.drawer_opening_m, simulation.scene().drawer_opening);
      if (s.grasping[1]) result.handle_grasped = true;
      const double t_grasp = walk.controller.approach_time;
      const double t_reach_end = walk.controller.approach_time + walk.controller.grasp_time + walk.controller.pull_time +
                                 walk.controller.reach_time;
      if (w.state == control::WalkState::reaching && !grasp_measured && w.state_tick * 0.005 >= t_grasp) {
        const Eigen::Vector3d hand = simulation.frame_pose(sc.hand_frames[1]).translation();
        result.hand_error_handle_m = (hand - simulation.scene().handle_position).norm();
        grasp_measured = true;
      }
      if (!reach_measured && (w.state == control::WalkState::holding ||
                              (w.state == control::WalkState::reaching && w.state_tick * 0.005 >= t_reach_end))) {
        const Eigen::Vector3d hand = simulation.frame_pose(sc.hand_frames[0]).translation();
        result.hand_error_object_m = (hand - simulation.scene().object_position).norm();
        const double c = std::cos(w.goal_yaw), sn = std::sin(w.goal_yaw);
        const Eigen::Vector3d d = simulation.scene().object_position - pelvis;
        result.reach_distance_m = c * d.x() + sn * d.y();
        // ... and from the middle of the soles, where the planner puts the pelvis (the IK
        // moves the pelvis back to hold the CoM while the arms reach forward)
        const Eigen::Vector3d ds = simulation.scene().object_position - 0.5 * (s.sole_position[0] + s.sole_position[1]);
        result.reach_from_stance_m = c * ds.x() + sn * ds.y();
        result.drawer_opening_at_reach_m = simulation.scene().drawer_opening;
        reach_measured = true;
      }
      if (state_now == control::WalkState::standing && result.state_sequence.size() > 1 && done_since < 0.0) done_since = t;
      // a refused first goal: the robot keeps standing; the run ends after settle_s of it
      if (goal_sent && result.state_sequence.size() == 1 && result.goal_verdict != "none" && done_since < 0.0)
        done_since = t;
      if (done_since >= 0.0 && t - done_since >= walk.settle_s) {
        return false;
      }
      if (state_now == control::WalkState::stopped) {
        if (g_walk.fell && result.fell_by.empty()) result.fell_by = "controller", result.fall_time_s = t;
        return false;
      }
    }
    const Eigen::Vector2d e = s.zmp_measured - zmp_ref;
    if (t > 0.5) {
      zmp_abs[0].push_back(std::fabs(e.x())), zmp_abs[1].push_back(std::fabs(e.y()));
      zmp_err_sq[0] += e.x() * e.x();
      zmp_err_sq[1] += e.y() * e.y();
      lat_sum += e.y();
      lat_sq += e.y() * e.y();
      const double y_mm = 1e3 * s.zmp_measured.y();
      if (zmp_count == 0 || y_mm < result.zmp_measured_y_min_mm) result.zmp_measured_y_min_mm = y_mm;
      if (zmp_count == 0 || y_mm > result.zmp_measured_y_max_mm) result.zmp_measured_y_max_mm = y_mm;
      ++zmp_count;
    }
    if (config.motion == Motion::stand && t > 2.0 && (config.push.time_s < 0.0 || t < config.push.time_s))
      result.force_sum_error_max_pct = std::max(result.force_sum_error_max_pct, 100.0 * std::fabs(s.vertical_force - mg) / mg);
    const int state = walk.enabled ? static_cast<int>(state_now) : -1;
    for (int leg = 0; leg < 2; ++leg) {
      const std::size_t ankle = static_cast<std::size_t>(6 * leg + 4);
      if (ankle >= s.tau.size()) continue;
      result.ankle_pitch_torque_peak_Nm = std::max(result.ankle_pitch_torque_peak_Nm, std::fabs(s.tau[ankle]));
      if (state >= 0 && state < Observer::kStates) ankle_by_state[state] = std::max(ankle_by_state[state], std::fabs(s.tau[ankle]));
    }
    if (state >= 0 && state < Observer::kStates) {
      ++ticks_by_state[state];
      if (ticks_by_state[state] == 1) state_order.push_back(state);
    }
    observer.state = state;  // the physics steps after this tick

    if (log) {
      CsvWriter& f = *log;
      f.cell(s.time);
      for (const std::vector<double>* v : {&s.q_ref, &s.q, &s.tau})
        for (double x : *v) f.cell(x);
      for (const auto& w : s.ft) f.cells({w.force.x(), w.force.y(), w.force.z(), w.torque.x(), w.torque.y(), w.torque.z()});
      f.cells({s.contact[0].force.z(), s.contact[1].force.z(), zmp_ref.x(), zmp_ref.y(), s.zmp_measured.x(),
               s.zmp_measured.y(), observer.zmp_multibody.x(), observer.zmp_multibody.y(), s.cop_contact.x(),
               s.cop_contact.y(), s.com.x(), s.com.y(), s.com.z(), s.vertical_force, s.waist_height, s.trunk_tilt});
      f.cell(s.fell ? 1 : 0);
      const control::WalkingData& w = g_walk;
      const double ox = plan_origin.x(), oy = plan_origin.y();
      const Eigen::Vector3d hr = simulation.frame_pose(sc.hand_frames[0]).translation();
      const Eigen::Vector3d hl = simulation.frame_pose(sc.hand_frames[1]).translation();
      f.cell(walk.enabled ? static_cast<int>(state_now) : -1);
      f.cells({ox + w.wpg_out.com_pos[0], oy + w.wpg_out.com_pos[1], ox + w.targets.com_x, oy + w.targets.com_y,
               w.ik.com_error});
      f.cell(static_cast<int>(w.ik_status));
      for (const Eigen::Vector3d& h : {w.targets.right_hand, w.targets.left_hand}) f.cells({ox + h.x(), oy + h.y(), h.z()});
      for (const Eigen::Vector3d& h : {hr, hl}) f.cells({h.x(), h.y(), h.z()});
      const sim::Scene& scene = simulation.scene();
      f.cells({scene.drawer_opening, scene.object_position.x(), scene.object_position.y(), scene.object_position.z()});
      f.cells({w.odometry.base_tilt[0], w.odometry.base_tilt[1]});
      // the odometry's pelvis (odometry frame = world shifted by the start offset) and the true one
      f.cells({ox + w.odometry.base_position[0], oy + w.odometry.base_position[1], w.odometry.base_yaw,
               s.root_pose.translation().x(), s.root_pose.translation().y()});
      const Eigen::Vector3d heading = s.root_pose.linear().col(0);
      f.cells({std::atan2(heading.y(), heading.x()), s.scene_contact_force.x(), s.scene_contact_force.y(),
               s.scene_contact_force.z()});
      f.cell(s.scene_contact_body);
      f.cells({s.scene_contact_point.x(), s.scene_contact_point.y(), s.scene_contact_point.z(), s.self_contact_force,
               s.self_contact_point.x(), s.self_contact_point.y(), s.self_contact_point.z()});
      f.cell(s.self_contact_bodies[0]);
      f.cell(s.self_contact_bodies[1]);
      f.end_row();
    }
    if (frames && tt.index % static_cast<std::uint64_t>(std::max(1, config.frames_every_ticks)) == 0) {
      CsvWriter& f = *frames;
      f.cell(s.time);
      for (const Eigen::Isometry3d& p : simulation.body_poses())
        f.cells({p.translation().x(), p.translation().y(), p.translation().z()});
      for (std::size_t i = 0; i < extra_frames.size(); ++i) {
        const Eigen::Vector3d p = simulation.body_poses()[static_cast<std::size_t>(extra_body[i])] * extra_in_body[i].translation();
        f.cells({p.x(), p.y(), p.z()});
      }
      f.end_row();
    }
    return true;
  };
  auto hooks = control::callable_hooks(before_wait, on_wake, control_tick, on_written);
  const control::TickLoopResult loop = control::run_ticks(hal, ticks, now_us, sensors, command, hooks);
  HeapCounter::enable(false);  // a loop the simulation ended (stopped) ends in its wait
  close_stance();
  result.tick_errors += loop.wait_errors + loop.read_errors + loop.write_errors;
  if (log) log->close();
  if (frames) frames->close();
  result.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  if (hal.deactivate() != hal::HalStatus::ok) ++result.tick_errors;

  const sim::SimSensors& s = simulation.sensors();
  if (s.fell) result.fell_by = "simulator", result.fall_time_s = s.time;
  result.fell = !result.fell_by.empty();
  result.ticks = loop.ticks + 1;  // with the start-up tick
  result.simulated_s = s.time;
  result.real_time_factor = result.wall_s > 0.0 ? result.simulated_s / result.wall_s : 0.0;
  if (zmp_count > 0) {
    const double n = static_cast<double>(zmp_count);
    result.zmp_error_rms_mm[0] = 1e3 * std::sqrt(zmp_err_sq[0] / n);
    result.zmp_error_rms_mm[1] = 1e3 * std::sqrt(zmp_err_sq[1] / n);
    const double mean = lat_sum / n;
    result.zmp_lateral_std_mm = 1e3 * std::sqrt(std::max(0.0, lat_sq / n - mean * mean));
  }
  if (observer.zmp_n > 0) result.zmp_multibody_rms_mm = 1e3 * std::sqrt(observer.zmp_sq / static_cast<double>(observer.zmp_n));
  result.grf_peak_N = observer.grf_peak;
  for (int st : state_order) {
    RunResult::StatePeaks p;
    p.state = control::name(static_cast<control::WalkState>(st));
    p.grf_N = observer.grf_by_state[st];
    p.ankle_pitch_Nm = ankle_by_state[st];
    p.ticks = ticks_by_state[st];
    p.zmp_margin_min_mm = margin_by_state[st] < 1e8 ? 1e3 * margin_by_state[st] : std::nan("");
    result.peaks_by_state.push_back(p);
  }
  result.torque_limit_ratio_max = observer.ratio_max;
  result.torque_saturated_steps = observer.saturated_steps;
  result.leg_torque_saturated_steps = observer.leg_saturated_steps;
  result.tick_us = Statistics{g_tick_us.percentile(0.5), g_tick_us.percentile(0.99), g_tick_us.max()};
  result.heap_allocations = heap_tick;
  result.sim_heap_allocations = heap_sim;
  result.heap_counted = HeapCounter::available();
  if (walk.enabled) {
    const control::WalkingData& w = g_walk;
    result.replans = static_cast<int>(w.replans);
    result.reach_contact = w.reach_contact;
    result.reach_contact_deviation_mm = 1e3 * w.reach_contact_deviation;
    if (mb_count > 0)
      for (int a = 0; a < 2; ++a) result.zmp_multibody_error_rms_mm[a] = 1e3 * std::sqrt(mb_err_sq[a] / static_cast<double>(mb_count));
    for (int a = 0; a < 2; ++a) {
      result.zmp_multibody_error_median_mm[a] = 1e3 * median(mb_abs[a]);
      if (a == 0 && !zmp_controller_abs.empty()) {
        result.zmp_controller_error_median_mm = 1e3 * median(zmp_controller_abs);
        result.zmp_controller_error_max_mm = 1e3 * *std::max_element(zmp_controller_abs.begin(), zmp_controller_abs.end());
        result.zmp_controller_ticks = zmp_controller_abs.size();
      }
      result.zmp_error_median_mm[a] = 1e3 * median(zmp_abs[a]);
    }
    result.zmp_support_margin_min_mm = 1e3 * margin_min;
    // the footsteps the controller gave the WPG (docs/control.md "Footsteps": the planner's
    // with the lateral offset spread, in the WPG's frame); with --footsteps wpg the planner's
    if (w.footstep_plan.count > 0) {
      for (int i = 0; i < w.footstep_plan.count; ++i)
        result.planned_landings_x.push_back(plan_origin.x() + w.footstep_plan.steps[i].x);
    } else {
      const planner::Plan& plan = walk.naive ? g_naive.plan : w.plan;  // the naive baseline plans from the origin
      for (int i = 0; i < plan.footstep_count; ++i)
        result.planned_landings_x.push_back(plan_origin.x() + (walk.naive ? 0.0 : w.plan_origin_x) + plan.footsteps[i].x);
    }
    for (std::size_t i = 1; i < result.landings_x.size(); ++i) result.steps_m.push_back(result.landings_x[i] - result.landings_x[i - 1]);
    for (std::size_t i = 1; i < result.planned_landings_x.size(); ++i)
      result.planned_steps_m.push_back(result.planned_landings_x[i] - result.planned_landings_x[i - 1]);
    const planner::Plan& plan = walk.naive ? g_naive.plan : w.plan;
    result.planned_reach_m = plan.count > 0 ? plan.reach : -1.0;
    result.reached = result.hand_error_object_m >= 0.0 && result.hand_error_object_m <= 0.02;
    double worst = 0.0;
    for (int j = 0; j < nj; ++j) worst = std::max(worst, std::fabs(s.q[static_cast<std::size_t>(j)] - q_posture[static_cast<std::size_t>(j)]));
    result.final_joint_error_rad = worst;
    result.back_in_half_sitting = worst <= 0.02 && (walk.naive ? g_naive.state : w.state) == control::WalkState::standing;
    if (!executed_joint.empty()) {
      // metadata as the demonstrations carry it (docs/primitives.md), measured in this run
      auto number = [](double v) {
        char b[32];
        std::snprintf(b, sizeof b, "%.6f", v);
        return std::string(b);
      };
      executed.meta["start_distance_m"] = number(result.scene.drawer_distance - executed_origin.x());
      executed.meta["object_depth_m"] = number(result.scene.object_depth);
      // the pull as it was when the right hand reached the object (the largest opening comes
      // later, when the hands leave the drawer). No reach_distance_m: the trainer then takes
      // the reach as the planner defines it, from the pelvis where the walk ended (standoff
      // + depth - pull, docs/primitives.md); the pelvis at the end of the reach stands 5-8
      // cm further back (the IK holds the CoM while the arms reach forward), and learning
      // that reach made the planner stop that much shorter (docs/eval.md)
      if (result.drawer_opening_at_reach_m >= 0.0) executed.meta["drawer_pull_m"] = number(result.drawer_opening_at_reach_m);
      executed.meta["source"] = "walkreach sim (executed, closed loop)";
      executed.meta["fell"] = result.fell ? "1" : "0";
      if (executed.time.size() < 2) throw std::runtime_error("executed motion: the walk recorded fewer than 2 ticks");
      demos::write_trial_csv(walk.executed_csv, executed);
    }
  }
  log.reset();
  frames.reset();
  if (!result.metrics_path.empty()) write_metrics(config, result, result.metrics_path);
  return result;
}

void write_metrics(const RunConfig& config, const RunResult& r, const std::string& path) {
  // null: not measured (not a walk, or a negative "none" sentinel) or not finite
  // (docs/sim.md "metrics.json")
  auto walk_number = [&](double v, bool measured = true) { return number_or_null(v, r.walk && measured); };
  auto walk_bool = [&](bool v) { return r.walk ? Json(v) : Json(nullptr); };
  auto walk_list = [&](const std::vector<double>& v) { return r.walk ? Json(v) : Json(nullptr); };
  Json m;
  m["fell"] = r.fell;
  m["fall_time_s"] = number_or_null(r.fall_time_s, r.fell);
  m["fell_by"] = r.fell ? Json(r.fell_by) : Json(nullptr);
  m["reached"] = walk_bool(r.reached);
  m["steps_m"] = walk_list(r.steps_m);
  m["planned_steps_m"] = walk_list(r.planned_steps_m);
  m["landings_x_m"] = walk_list(r.landings_x);
  m["planned_landings_x_m"] = walk_list(r.planned_landings_x);
  m["reach_distance_m"] = walk_number(r.reach_distance_m, r.reach_distance_m >= 0);
  m["planned_reach_m"] = walk_number(r.planned_reach_m, r.planned_reach_m >= 0);
  m["reach_from_stance_m"] = walk_number(r.reach_from_stance_m, r.reach_distance_m >= 0);
  m["drawer_opening_m"] = walk_number(r.drawer_opening_m);
  m["handle_grasped"] = walk_bool(r.handle_grasped);
  m["hand_error_m"] = {{"handle", walk_number(r.hand_error_handle_m, r.hand_error_handle_m >= 0)},
                       {"object", walk_number(r.hand_error_object_m, r.hand_error_object_m >= 0)}};
  if (r.walk && r.scene.enabled) {
    // the cabinet as built (docs/sim.md "Scene"), for the plots
    const sim::SceneConfig& sc = r.scene;
    m["scene"] = {{"drawer_front_x_m", sc.drawer_distance},     {"lateral_offset_m", sc.lateral_offset},
                  {"object_depth_m", sc.object_depth},          {"drawer_top_height_m", sc.drawer_top_height},
                  {"drawer_height_m", sc.drawer_height},        {"drawer_width_m", sc.drawer_width},
                  {"drawer_depth_m", sc.drawer_depth},          {"handle_height_below_top_m", sc.handle_height_below_top}};
  } else {
    m["scene"] = nullptr;
  }
  m["goal_verdict"] = r.goal_verdict;
  m["tick_errors"] = r.tick_errors;
  m["replans"] = r.replans;
  m["reach_contact"] = r.reach_contact;
  m["reach_contact_deviation_mm"] = r.reach_contact_deviation_mm;
  m["state_sequence"] = r.state_sequence;
  m["zmp_error_rms_mm"] = {{"x", r.zmp_error_rms_mm[0]}, {"y", r.zmp_error_rms_mm[1]}};
  m["zmp_reference"] = r.walk && !config.walk.naive ? "wpg" : "com_ground_projection";
  m["mode"] = !r.walk ? "stand" : config.walk.naive ? "naive" : "closed_loop";
  m["tables"] = r.walk ? Json{{"model", config.walk.model_table}, {"primitives", config.walk.primitive_table}} : Json(nullptr);
  m["zmp_controller_error_mm"] =
      r.walk ? Json{{"median", r.zmp_controller_error_median_mm}, {"max", r.zmp_controller_error_max_mm},
                    {"ticks", r.zmp_controller_ticks}}
             : Json(nullptr);
  m["zmp_multibody_error_median_mm"] =
      r.walk ? Json{{"x", r.zmp_multibody_error_median_mm[0]}, {"y", r.zmp_multibody_error_median_mm[1]}} : Json(nullptr);
  m["zmp_error_median_mm"] =
      r.walk ? Json{{"x", r.zmp_error_median_mm[0]}, {"y", r.zmp_error_median_mm[1]}} : Json(nullptr);
  m["zmp_multibody_error_rms_mm"] =
      r.walk ? Json{{"x", r.zmp_multibody_error_rms_mm[0]}, {"y", r.zmp_multibody_error_rms_mm[1]}} : Json(nullptr);
  m["zmp_support_margin_min_mm"] = walk_number(r.zmp_support_margin_min_mm);
  m["back_in_half_sitting"] = walk_bool(r.back_in_half_sitting);
  m["final_joint_error_rad"] = walk_number(r.final_joint_error_rad);
  m["zmp_lateral_std_mm"] = r.zmp_lateral_std_mm;
  m["zmp_lateral_std_by_stance_mm"] = walk_list(r.zmp_lateral_std_by_stance_mm);
  m["zmp_multibody_rms_mm"] = r.zmp_multibody_rms_mm;
  m["force_sum_error_max_pct"] = r.force_sum_error_max_pct;
  m["ankle_pitch_torque_peak_Nm"] = r.ankle_pitch_torque_peak_Nm;
  m["grf_peak_N"] = r.grf_peak_N;
  Json by_state = Json::object();
  for (const RunResult::StatePeaks& p : r.peaks_by_state)
    by_state[p.state] = {{"grf_peak_N", p.grf_N},
                         {"ankle_pitch_torque_peak_Nm", p.ankle_pitch_Nm},
                         {"zmp_support_margin_min_mm", number_or_null(p.zmp_margin_min_mm, std::isfinite(p.zmp_margin_min_mm))},
                         {"ticks", p.ticks}};
  m["peaks_by_state"] = by_state;
  m["torque_limit_ratio_max"] = r.torque_limit_ratio_max;
  m["torque_saturated_steps"] = r.torque_saturated_steps;
  m["leg_torque_saturated_steps"] = r.leg_torque_saturated_steps;
  m["tick_us"] = {{"median", r.tick_us.median}, {"p99", r.tick_us.p99}, {"max", r.tick_us.max}};
  // null under sanitizers, whose allocator the counter cannot see (docs/sim.md)
  m["heap_allocations"] = r.heap_counted ? Json(r.heap_allocations) : Json(nullptr);
  m["sim_heap_allocations"] = r.heap_counted ? Json(r.sim_heap_allocations) : Json(nullptr);
  m["ticks"] = r.ticks;
  m["simulated_s"] = r.simulated_s;
  m["real_time_factor"] = r.real_time_factor;
  m["posture"] = config.posture;
  m["motion"] = name(config.motion);
  m["stepper"] = sim::name(config.sim.stepper);
  if (config.sim.stepper == sim::Stepper::quick_step) m["quick_iterations"] = config.sim.quick_iterations;
  m["physics_dt_s"] = config.sim.physics_dt;
  m["control_period_s"] = capacity::kControlPeriodUs * 1e-6;
  write_json(path, m);
}

}  // namespace walkreach::host
