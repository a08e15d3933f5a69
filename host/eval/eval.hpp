// `walkreach eval` (docs/eval.md): the paper's comparison reproduced in one command. Novel
// four-action goals, seeded, in the paper's ranges (Sec. 4.5); each walked by ours (the
// closed loop on the optimized primitives of the training loop) and by the naive baseline
// (full-body primitives played to the servos) at 3+2, 4+3 and 5+4 sources, every run a
// separate `walkreach sim` process; a report with the paper's numbers beside ours.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/common/json_file.hpp"

namespace walkreach::host {

struct EvalOptions {
  std::string out_dir;
  // A `walkreach train-loop` directory; empty: the training loop runs into DIR/training
  // on demonstrations and a model table made there (cached like any training loop).
  std::string training_dir;
  int jobs = 2;
  bool quick = false;          // 6 goals instead of 30
  int shard = 1, shards = 1;   // run only the runs with index % shards == shard - 1
  std::uint64_t seed = 13;
  bool keep_logs = false;      // log.csv of every run (default: the Fig. 11 runs only)
  std::vector<std::string> merge_dirs;  // --merge: build DIR's report from these shards' runs
};

// One novel goal: the paper's task parameters and the drawer distance they make.
struct EvalGoal {
  int id = 0;
  double step1_m = 0.0;   // normal step (one action, 1.6 s), paper: 50.5-56.1 cm
  double step2_m = 0.0;   // shortened step, paper: 16.3-35.9 cm
  double depth_m = 0.0;   // object behind the drawer front, paper: 12.4-27.3 cm
  double reach_m = 0.0;   // pelvis to object at the end, from the trained end-state comfort regression
  double distance_m = 0.0;  // drawer front from the pelvis at the start
  int third = 0;          // 0 slow, 1 middle, 2 fast (by step1)
};

// The goals: `count` draws of (step1, step2, depth) from a seeded generator whose output
// does not depend on the standard library; distance = 2 step1 + step2 + reach - depth +
// pull (two normal steps, the shortened step, the reach: four actions). Thirds by step1.
std::vector<EvalGoal> make_eval_goals(int count, std::uint64_t seed, double reach0, double reach_per_depth,
                                      double reach_per_step, double pull);

// Runs (or resumes) the evaluation, or merges shards; writes DIR/results.json,
// DIR/report.md and the figures unless this is one shard of several. Returns the
// results (null for a shard). Throws std::runtime_error on bad input.
Json run_eval(const EvalOptions& options);

// The results from the runs in DIR/runs (docs/eval.md "results.json"): also what a test
// recomputes against.
Json eval_results(const std::string& dir);

}  // namespace walkreach::host
