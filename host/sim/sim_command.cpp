// `walkreach sim`: runs the firmware controller against the ODE model of HRP-2 in lockstep
// and writes DIR/metrics.json, DIR/log.csv, DIR/frames.csv and the plots (docs/sim.md).
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "host/cli/command.hpp"
#include "host/common/json_file.hpp"
#include "host/common/plot_script.hpp"
#include "host/sim/sim_run.hpp"
#include "sim/hrp2.hpp"

namespace {

using namespace walkreach;
using cli::UsageError;

struct SimOptions {
  std::string urdf, posture = "half-sitting", out, motion = "stand", stepper = "world";
  double duration_s = 10.0;
  double push_N = 0.0, push_at_s = 2.0;
  int iterations = 50;
  double physics_dt_s = 0.001;
  double drawer_distance_m = 0.0, lateral_offset_m = 0.0, object_depth_m = 0.2;  // scene only (no walk)
  // the walk to the drawer
  double distance_m = 0.0, depth_m = 0.2, lateral_m = 0.0;
  double jump_at_s = 0.0, jump_to_m = 0.0;
  std::string filter = "legs", hands = "ik", footsteps = "planner", pointing = "on", mode = "closed-loop", model, table, executed, training, sources = "4+3";
  double max_duration_s = 40.0;
  bool no_plots = false, no_logs = false;
  // which options were given (CLI11 counts)
  bool push = false, scene = false, walk = false, jump = false;
};

int simulate(const SimOptions& o) {
  host::RunConfig rc;
  rc.sim = sim::hrp2_config(o.urdf.empty() ? sim::default_hrp2_urdf() : o.urdf);
  rc.posture = o.posture;
  rc.duration_s = o.duration_s;
  rc.out_dir = o.out;
  rc.write_logs = !o.no_logs;
  if (!host::parse_motion(o.motion, rc.motion)) throw UsageError{"unknown --motion '" + o.motion + "'"};
  if (o.push) {
    rc.push.force = Eigen::Vector3d(o.push_N, 0.0, 0.0);
    rc.push.time_s = o.push_at_s;
  }
  rc.sim.stepper = o.stepper == "quick" ? sim::Stepper::quick_step : sim::Stepper::world_step;
  rc.sim.quick_iterations = o.iterations;
  rc.sim.physics_dt = o.physics_dt_s;
  if (o.scene) {
    rc.sim.scene.enabled = true;
    rc.sim.scene.drawer_distance = o.drawer_distance_m;
    rc.sim.scene.lateral_offset = o.lateral_offset_m;
    rc.sim.scene.object_depth = o.object_depth_m;
  }
  if (o.walk) {
    host::WalkRun& w = rc.walk;
    w.enabled = true;
    w.model_table = o.model;
    w.primitive_table = o.table;
    // a training loop's directory (docs/eval.md): its optimized primitives, or for
    // --mode naive its full-body table of --sources, and the model table it trained on
    if (!o.training.empty()) {
      if (w.primitive_table.empty())
        w.primitive_table = o.training + (o.mode == "naive" ? "/naive_" + o.sources + ".table" : "/primitives.table");
      if (w.model_table.empty()) w.model_table = host::read_json(o.training + "/training_loop.json").at("model_table");
    }
    if (w.model_table.empty() || w.primitive_table.empty())
      throw UsageError{"a walk needs --model and --table, or --training DIR (a walkreach train-loop directory)"};
    w.goal.drawer_distance_m = o.distance_m;
    w.goal.object_depth_m = o.depth_m;
    w.goal.lateral_offset_m = o.lateral_m;
    w.goal.sequence = 1;
    // a goal the controller refuses is reported by the run (goal_verdict); a scene the
    // simulator cannot build is refused here
    if (o.jump) {
      w.jump_at_s = o.jump_at_s;
      w.jump_to_m = o.jump_to_m;
      if (!(w.jump_at_s > w.goal_at_s)) throw UsageError{"--jump-at must be after 0.5 s"};
    }
    // docs/control.md "Filter mode of the walk"
    w.controller.filter.mode = o.filter == "full" ? filter::FilterMode::full
                               : o.filter == "off" ? filter::FilterMode::off
                                                   : filter::FilterMode::legs;
    w.controller.hands = o.hands == "primitives" ? control::HandMode::primitives : control::HandMode::ik;
    // docs/control.md "Footsteps"
    w.controller.footsteps = o.footsteps == "wpg" ? control::FootstepSource::wpg : control::FootstepSource::planner;
    w.controller.reach_pointing = o.pointing == "on";  // docs/control.md "Reach"
    w.max_duration_s = o.max_duration_s;
    w.executed_csv = o.executed;
    w.naive = o.mode == "naive";  // docs/eval.md "The naive baseline"
    if (w.naive && !o.executed.empty()) throw UsageError{"--executed records the closed loop, not --mode naive"};
  }
  const host::RunResult r = host::run_simulation(rc);
  if (r.walk) {
    std::printf("goal %s; states:", r.goal_verdict.c_str());
    for (const auto& st : r.state_sequence) std::printf(" %s", st.c_str());
    std::printf("\nreached %s, handle error %.1f mm, object error %.1f mm, drawer opened %.3f m, replans %d\n",
                r.reached ? "yes" : "no", 1e3 * r.hand_error_handle_m, 1e3 * r.hand_error_object_m, r.drawer_opening_m,
                r.replans);
  }
  const bool refused = r.walk && r.goal_verdict != "none";
  if (refused) std::fprintf(stderr, "walkreach sim: goal refused: %s (the robot kept standing)\n", r.goal_verdict.c_str());
  std::printf("simulated %.3f s in %.3f s (x%.2f real time), %s%s\n", r.simulated_s, r.wall_s, r.real_time_factor,
              r.fell ? "FELL at t = " : "no fall", r.fell ? std::to_string(r.fall_time_s).c_str() : "");
  std::printf("ZMP error rms x %.3f mm y %.3f mm, measured vs multibody %.3f mm, GRF peak %.1f N, ankle pitch peak %.2f N m\n",
              r.zmp_error_rms_mm[0], r.zmp_error_rms_mm[1], r.zmp_multibody_rms_mm, r.grf_peak_N,
              r.ankle_pitch_torque_peak_Nm);
  if (!rc.out_dir.empty()) {
    std::printf("wrote %s%s%s%s%s\n", r.metrics_path.c_str(), r.log_path.empty() ? "" : ", ", r.log_path.c_str(),
                r.frames_path.empty() ? "" : ", ", r.frames_path.c_str());
    if (!o.no_plots && !o.no_logs) {
      const host::PlotResult plotted = host::run_plot_script("host/sim/plot_sim.py", rc.out_dir);
      if (plotted != host::PlotResult::written) {
        std::fprintf(stderr, "walkreach sim: plots not written (%s)\n", host::name(plotted));
        return 1;
      }
    }
  }
  return refused ? 1 : 0;
}

}  // namespace

WALKREACH_COMMAND(sim, "sim", "simulate HRP-2 in ODE: stand, a motion, or the walk to the drawer (--distance)") {
  auto o = std::make_shared<SimOptions>();
  app.add_option("--out", o->out, "write metrics.json, log.csv, frames.csv and the plots here");
  app.add_option("--urdf", o->urdf, "the robot's URDF (default: the shipped HRP-2)");
  app.add_option("--posture", o->posture, "the initial posture");
  app.add_option("--stepper", o->stepper, "ODE stepper")->check(CLI::IsMember({"world", "quick"}));
  app.add_option("--iterations", o->iterations, "quick-step iterations")->check(CLI::Range(1, 10000));
  cli::add_number(app, "--physics-dt", o->physics_dt_s, "physics step [s]")->check(CLI::Range(1e-6, 0.005));
  app.add_flag("--no-plots", o->no_plots, "do not run the plot script");
  app.add_flag("--no-logs", o->no_logs, "write metrics.json only (no log.csv, frames.csv or plots)");
  // standing, a motion, a push, a scene without a walk
  auto* duration = cli::add_number(app, "--duration", o->duration_s, "simulated time [s]")->check(CLI::Range(1e-6, 3600.0));
  auto* motion = app.add_option("--motion", o->motion, "stand, squat or weight-shift");
  auto* push = cli::add_number(app, "--push", o->push_N, "push the pelvis with this force along x [N]");
  cli::add_number(app, "--push-at", o->push_at_s, "time of the push [s]")->check(CLI::Range(0.0, 3600.0))->needs(push);
  auto* scene = cli::add_number(app, "--drawer-distance", o->drawer_distance_m, "place the cabinet this far ahead [m] (no walk)")
                    ->check(CLI::Range(0.3, 100.0));
  cli::add_number(app, "--lateral-offset", o->lateral_offset_m, "cabinet lateral offset [m] (with --drawer-distance)")
      ->needs(scene);
  cli::add_number(app, "--object-depth", o->object_depth_m, "object depth in the drawer [m] (with --drawer-distance)")
      ->needs(scene);
  // the walk to the drawer
  auto* distance = cli::add_number(app, "--distance", o->distance_m, "walk: the goal, distance to the drawer [m]");
  distance->excludes(duration)->excludes(motion)->excludes(scene);
  app.add_option("--model", o->model, "walk: the model table")->needs(distance);
  auto* table = app.add_option("--table", o->table, "walk: the primitive table")->needs(distance);
  auto* training = app.add_option("--training", o->training,
                                  "walk: a walkreach train-loop directory: its optimized primitives (--mode naive: its "
                                  "full-body table of --sources) and its model table, unless --table / --model say")
                       ->needs(distance);
  app.add_option("--sources", o->sources, "walk, --mode naive with --training: which full-body table")
      ->check(CLI::IsMember({"3+2", "4+3", "5+4"}))
      ->needs(training)
      ->excludes(table);
  cli::add_number(app, "--depth", o->depth_m, "walk: depth of the object in the drawer [m]")->needs(distance);
  cli::add_number(app, "--lateral", o->lateral_m, "walk: lateral offset of the drawer, +y left [m]")->needs(distance);
  auto* jump_at = cli::add_number(app, "--jump-at", o->jump_at_s, "walk: the goal moves at this time [s]")->needs(distance);
  auto* jump_to = cli::add_number(app, "--jump-to", o->jump_to_m, "walk: the goal moves to this distance [m]")->needs(distance);
  jump_at->needs(jump_to);
  jump_to->needs(jump_at);
  app.add_option("--filter", o->filter, "walk: dynamic filter mode (docs/control.md)")
      ->check(CLI::IsMember({"full", "legs", "off"}))
      ->needs(distance);
  app.add_option("--hands", o->hands, "walk: hand tasks by the IK, or the primitives' arms as planned")
      ->check(CLI::IsMember({"ik", "primitives"}))
      ->needs(distance);
  app.add_option("--footsteps", o->footsteps, "walk: the planner's footsteps fixed in the WPG, or the WPG's own (docs/control.md)")
      ->check(CLI::IsMember({"planner", "wpg"}))
      ->needs(distance);
  app.add_option("--pointing", o->pointing, "walk: with --hands ik, the right hand points along its way into the drawer (docs/control.md)")
      ->check(CLI::IsMember({"on", "off"}))
      ->needs(distance);
  app.add_option("--mode", o->mode,
                 "walk: the closed loop (planner, synthesis, WPG, filter, IK), or the naive baseline: a full-body table "
                 "played to the servos (docs/eval.md)")
      ->check(CLI::IsMember({"closed-loop", "naive"}))
      ->needs(distance);
  app.add_option("--executed", o->executed,
                 "walk: write the executed motion as a demonstration CSV (walkreach-demo v1, docs/eval.md)")
      ->needs(distance);
  cli::add_number(app, "--max-duration", o->max_duration_s, "walk: stop the run after this long [s]")
      ->check(CLI::Range(1.0, 3600.0))
      ->needs(distance);
  return [o, push, scene, distance, jump_at] {
    SimOptions given = *o;
    given.push = push->count() > 0;
    given.scene = scene->count() > 0;
    given.walk = distance->count() > 0;
    given.jump = jump_at->count() > 0;
    return simulate(given);
  };
}
