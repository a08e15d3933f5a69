// `walkreach sim`: runs the firmware controller against the ODE model of HRP-2 in lockstep
// and writes DIR/metrics.json, DIR/log.csv, DIR/frames.csv and the plots (docs/sim.md).
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <string>

#include "host/cli/command.hpp"
#include "host/sim/sim_run.hpp"
#include "sim/hrp2.hpp"

#ifndef WALKREACH_SOURCE_DIR
#error "WALKREACH_SOURCE_DIR must be defined (host/sim/CMakeLists.txt)"
#endif

namespace {

using walkreach::cli::UsageError;

}  // namespace

WALKREACH_COMMAND(sim, "sim",
                  "--posture half-sitting --duration S --out DIR  [--motion stand|squat|weight-shift] "
                  "[--push FX_N --push-at T_S] [--stepper world|quick] [--iterations N] [--physics-dt S] [--urdf FILE] "
                  "[--drawer-distance M --lateral-offset M --object-depth M] [--no-plots]  simulate HRP-2;  walk to the drawer: "
                  "--distance D --depth d [--lateral y] [--jump-at T --jump-to D2] [--filter full|legs|off] "
                  "[--hands ik|primitives] --model MODEL_TABLE --table PRIMITIVE_TABLE --out DIR") {
  using namespace walkreach;
  cli::Options o(args, {"no-plots"});
  o.only({"posture", "duration", "out", "motion", "push", "push-at", "stepper", "iterations", "physics-dt", "urdf",
          "drawer-distance", "lateral-offset", "object-depth", "no-plots", "distance", "depth", "lateral", "jump-at",
          "jump-to", "filter", "hands", "model", "table", "max-duration"});
  if (!o.positional().empty()) throw UsageError{"unexpected argument '" + o.positional().front() + "'"};
  host::RunConfig rc;
  rc.sim = sim::hrp2_config(o.get("urdf", sim::default_hrp2_urdf()));
  rc.posture = o.get("posture", "half-sitting");
  rc.duration_s = o.number("duration", 10.0);
  if (!(rc.duration_s > 0.0) || rc.duration_s > 3600.0) throw UsageError{"--duration must be in (0, 3600] s"};
  rc.out_dir = o.get("out", "");
  if (!host::parse_motion(o.get("motion", "stand"), rc.motion)) throw UsageError{"unknown --motion '" + o.get("motion") + "'"};
  if (o.has("push")) {
    rc.push.force = Eigen::Vector3d(o.number("push"), 0.0, 0.0);
    rc.push.time_s = o.number("push-at", 2.0);
    if (rc.push.time_s < 0.0) throw UsageError{"--push-at must be >= 0"};
  }
  const std::string stepper = o.get("stepper", "world");
  if (stepper == "world") rc.sim.stepper = sim::Stepper::world_step;
  else if (stepper == "quick") rc.sim.stepper = sim::Stepper::quick_step;
  else throw UsageError{"unknown --stepper '" + stepper + "' (world, quick)"};
  const double iterations = o.number("iterations", 50);
  if (!(iterations >= 1 && iterations <= 10000)) throw UsageError{"--iterations must be in [1, 10000]"};
  rc.sim.quick_iterations = static_cast<int>(iterations);
  rc.sim.physics_dt = o.number("physics-dt", 0.001);
  if (!(rc.sim.physics_dt > 0.0) || rc.sim.physics_dt > 0.005) throw UsageError{"--physics-dt must be in (0, 0.005] s"};
  if (o.has("drawer-distance")) {
    rc.sim.scene.enabled = true;
    rc.sim.scene.drawer_distance = o.number("drawer-distance");
    rc.sim.scene.lateral_offset = o.number("lateral-offset", 0.0);
    rc.sim.scene.object_depth = o.number("object-depth", 0.2);
    if (rc.sim.scene.drawer_distance < 0.3) throw UsageError{"--drawer-distance must be >= 0.3 m"};
  }

  if (o.has("distance")) {
    host::WalkRun& w = rc.walk;
    w.enabled = true;
    if (!o.has("model") || !o.has("table")) throw UsageError{"the walk needs --model MODEL_TABLE and --table PRIMITIVE_TABLE"};
    if (o.has("drawer-distance") || o.has("motion") || o.has("duration"))
      throw UsageError{"--distance (the walk) does not combine with --drawer-distance, --motion or --duration"};
    w.model_table = o.get("model");
    w.primitive_table = o.get("table");
    w.goal.drawer_distance_m = o.number("distance");
    w.goal.object_depth_m = o.number("depth", 0.2);
    w.goal.lateral_offset_m = o.number("lateral", 0.0);
    w.goal.sequence = 1;
    // a goal the controller refuses is reported by the run (goal_verdict); a scene the
    // simulator cannot build is refused here
    for (double v : {w.goal.drawer_distance_m, w.goal.object_depth_m, w.goal.lateral_offset_m})
      if (!std::isfinite(v)) throw UsageError{"goal values must be finite numbers"};
    if (o.has("jump-at") != o.has("jump-to")) throw UsageError{"--jump-at and --jump-to go together"};
    if (o.has("jump-at")) {
      w.jump_at_s = o.number("jump-at");
      w.jump_to_m = o.number("jump-to");
      if (!(w.jump_at_s > w.goal_at_s) || !std::isfinite(w.jump_to_m)) throw UsageError{"--jump-at must be after 0.5 s"};
    }
    const std::string f = o.get("filter", "legs");  // docs/control.md "Filter mode of the walk"
    if (f == "full") w.controller.filter.mode = filter::FilterMode::full;
    else if (f == "legs") w.controller.filter.mode = filter::FilterMode::legs;
    else if (f == "off") w.controller.filter.mode = filter::FilterMode::off;
    else throw UsageError{"unknown --filter '" + f + "' (full, legs, off)"};
    const std::string h = o.get("hands", "ik");
    if (h == "ik") w.controller.hands = control::HandMode::ik;
    else if (h == "primitives") w.controller.hands = control::HandMode::primitives;
    else throw UsageError{"unknown --hands '" + h + "' (ik, primitives)"};
    w.max_duration_s = o.number("max-duration", 40.0);
  } else {
    for (const char* walk_only : {"depth", "lateral", "jump-at", "jump-to", "filter", "hands", "model", "table",
                                  "max-duration"})
      if (o.has(walk_only)) throw UsageError{std::string("--") + walk_only + " applies to the walk only (--distance D)"};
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
    std::printf("wrote %s, %s, %s\n", r.metrics_path.c_str(), r.log_path.c_str(), r.frames_path.c_str());
    if (!o.has("no-plots")) {
      // Debian's interpreter carries python3-matplotlib (toolchain/install-deps.sh); a PATH
      // python3 (pyenv, venv) may not
      const char* python = std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0 ? "/usr/bin/python3" : "python3";
      const std::string cmd = std::string(python) + " '" + std::string(WALKREACH_SOURCE_DIR) + "/host/sim/plot_sim.py' '" + rc.out_dir + "'";
      std::fflush(stdout);
      if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "walkreach sim: plotting failed (%s)\n", cmd.c_str());
        return 1;
      }
    }
  }
  return refused ? 1 : 0;
}
