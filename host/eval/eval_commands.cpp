// `walkreach train-loop` and `walkreach eval` (docs/eval.md).
#include <cstdio>
#include <memory>
#include <string>

#include "host/cli/command.hpp"
#include "host/eval/eval.hpp"
#include "host/eval/train_loop.hpp"

namespace {

using namespace walkreach;

void print_train_loop(const host::TrainLoopResult& r) {
  if (r.cached) {
    std::printf("training loop: cached (inputs %s): %d of %zu runs kept\n",
                r.summary.value("inputs_hash", std::string()).c_str(), r.kept, r.summary.at("examples").size());
    return;
  }
  std::printf("training loop: %d of %zu closed-loop runs feasible and kept (%.1f s)\n", r.kept, r.examples.size(), r.seconds);
  for (const host::TrainLoopExample& e : r.examples)
    if (!e.kept)
      std::printf("  not kept: trial %d x%.2f (%.3f m / %.3f m): %s\n", e.trial, e.scale, e.distance_m, e.depth_m,
                  e.reason.c_str());
  std::printf("  optimized primitives: %s\n  naive baseline:", r.optimized_table.c_str());
  for (const std::string& t : r.naive_tables) std::printf(" %s", t.c_str());
  std::printf("\n");
}

}  // namespace

WALKREACH_COMMAND(train_loop, "train-loop",
                  "Sec. 4.3: walk the demonstrations' goals in the closed loop, keep the feasible runs, learn the "
                  "optimized primitives and the naive baseline from them") {
  auto o = std::make_shared<host::TrainLoopOptions>();
  app.add_option("--demos", o->demos_dir, "the demonstrations (walkreach demos generate)")->required();
  app.add_option("--model", o->model_table, "the model table")->required();
  app.add_option("--out", o->out_dir, "output directory (also the cache)")->required();
  app.add_option("--jobs", o->jobs, "simulations at once")->check(CLI::Range(1, 256));
  app.add_flag("--force", o->force, "run again even if the directory holds a result of the same inputs");
  return [o] {
    print_train_loop(host::run_train_loop(*o));
    return 0;
  };
}

WALKREACH_COMMAND(eval, "eval",
                  "Sec. 4.5: novel goals walked by ours and by the naive baseline; report with the paper's numbers beside ours") {
  auto o = std::make_shared<host::EvalOptions>();
  auto shard = std::make_shared<std::string>();
  auto seed = std::make_shared<std::uint64_t>(13);
  app.add_option("--out", o->out_dir, "output directory: runs/, results.json, report.md, the figures")->required();
  app.add_option("--training", o->training_dir, "a walkreach train-loop directory (default: made in DIR/training)");
  app.add_option("--jobs", o->jobs, "simulations at once")->check(CLI::Range(1, 256));
  app.add_flag("--quick", o->quick, "6 goals instead of 30");
  app.add_option("--seed", *seed, "seed of the goals");
  app.add_flag("--keep-logs", o->keep_logs, "keep every run's log.csv (default: the Fig. 11 runs only)");
  auto* sh = app.add_option("--shard", *shard, "K/N: run only this share of the runs into DIR (merge with --merge)");
  app.add_option("--merge", o->merge_dirs, "build DIR's report from these shard directories")->excludes(sh);
  return [o, shard, seed] {
    host::EvalOptions opt = *o;
    opt.seed = *seed;
    if (!shard->empty()) {
      const auto slash = shard->find('/');
      try {
        if (slash == std::string::npos) throw std::invalid_argument("no slash");
        opt.shard = std::stoi(shard->substr(0, slash));
        opt.shards = std::stoi(shard->substr(slash + 1));
      } catch (const std::exception&) {
        throw cli::UsageError{"--shard must look like 2/4"};
      }
      if (opt.shards < 1 || opt.shard < 1 || opt.shard > opt.shards) throw cli::UsageError{"--shard K/N needs 1 <= K <= N"};
    }
    const host::Json r = host::run_eval(opt);
    if (r.is_null()) {
      std::printf("evaluation shard %d/%d done in %s; build the report with walkreach eval --merge DIR... --out DIR\n",
                  opt.shard, opt.shards, opt.out_dir.c_str());
      return 0;
    }
    const host::Json& t1 = r.at("table1");
    std::printf("evaluation: %zu goals; falls per speed third (slow/middle/fast):\n", r.at("goals").size());
    for (const auto& [mode, t] : t1.items())
      std::printf("  %-10s %s of %s  (paper, of 10: %s)\n", mode.c_str(), t.at("falls").dump().c_str(),
                  t.at("runs").dump().c_str(), t.at("paper_falls_of_10").dump().c_str());
    std::printf("goals met:");
    for (const auto& [k, v] : r.at("goals_met").items()) std::printf(" %s=%s", k.c_str(), v.get<bool>() ? "yes" : "no");
    std::printf("\nwrote %s/report.md, results.json and the figures\n", opt.out_dir.c_str());
    return 0;
  };
}
