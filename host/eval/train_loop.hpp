// The training loop of the paper's Sec. 4.3 (docs/eval.md "The training loop"): the
// demonstrations' goals, at the three forward-speed scalings, walked by the closed loop in
// the ODE simulation; the dynamically feasible runs kept; the "optimized primitives"
// learned again from the joint trajectories the simulated robot executed, and the naive
// baseline's full-body tables (Sec. 4.5) from the same runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/common/json_file.hpp"

namespace walkreach::host {

struct TrainLoopOptions {
  std::string demos_dir;       // walkreach-demo v1 trials (walkreach demos generate)
  std::string model_table;     // kind model
  std::string out_dir;
  int jobs = 2;                // simulations at once
  // Feasibility (Sec. 4.3: "dynamically feasible"): no fall, no leg joint's torque at its
  // limit (the URDF's effort), and the ground reaction on one foot while walking within
  // the paper's 800 N (Fig. 16). The arms' servos do reach their torque limits (pulling the
  // drawer, fast hand-task motions): counted in the summary, not a cut (docs/eval.md).
  double grf_limit_N = 800.0;
  std::vector<std::string> naive_sources{"3+2", "4+3", "5+4"};
  bool force = false;          // ignore a cached result
};

struct TrainLoopExample {
  int trial = 0;
  double scale = 1.0;          // forward-speed scaling of the demonstration
  double distance_m = 0.0, depth_m = 0.0;  // the goal walked
  bool ran = false, fell = false, reached = false, kept = false;
  double grf_walking_N = 0.0, ankle_walking_Nm = 0.0, hand_error_object_m = -1.0;
  std::uint64_t torque_saturated_steps = 0, leg_torque_saturated_steps = 0;
  std::string reason;          // why it was not kept ("" if kept)
  std::string run_dir;
};

struct TrainLoopResult {
  bool cached = false;
  std::uint64_t inputs_hash = 0;
  std::vector<TrainLoopExample> examples;
  int kept = 0;
  std::string demo_table, optimized_table;   // files
  std::vector<std::string> naive_tables;     // in naive_sources order
  double seconds = 0.0;
  Json summary;                              // DIR/training_loop.json
};

// A run the controller ended in a fault (the stopped state) or with failed ticks, from its
// metrics.json (docs/sim.md): not a walk, for the training loop and the evaluation alike.
bool run_faulted(const Json& metrics);
// The run ended in the walking controller's own fall stop (metrics.json fell_by
// "controller", docs/control.md "Falls"): a fall, not a fault.
bool fall_stopped(const Json& metrics);

// Runs the loop into out_dir, or returns the cached result when out_dir holds one made
// from the same inputs (demonstrations, model table, options and walkreach binary). Throws
// std::runtime_error on bad input or when fewer than 3 runs are feasible.
TrainLoopResult run_train_loop(const TrainLoopOptions& options);

}  // namespace walkreach::host
