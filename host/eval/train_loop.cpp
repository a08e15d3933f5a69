#include "host/eval/train_loop.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "firmware/common/checksum.hpp"
#include "host/common/process_pool.hpp"
#include "host/common/table_file.hpp"
#include "host/demos/demo_format.hpp"
#include "host/common/files.hpp"
#include "host/primitives/model_check.hpp"
#include "host/primitives/training.hpp"
#include "sim/hrp2.hpp"

namespace walkreach::host {

namespace {

constexpr const char* kSummaryFile = "training_loop.json";
constexpr const char* kDemoTable = "demo_primitives.table";
constexpr const char* kOptimizedTable = "primitives.table";
constexpr int kVersion = 1;  // of the loop's recipe: bump when the recipe changes

std::string naive_table_name(const std::string& sources) { return "naive_" + sources + ".table"; }

// Everything the loop's result depends on: the demonstrations, the model table, the
// options and the walkreach binary that simulates and trains.
std::uint64_t inputs_hash(const TrainLoopOptions& o, const std::vector<std::string>& demo_files) {
  std::uint64_t h = fnv1a64(&kVersion, sizeof kVersion);
  auto add_file = [&](const std::string& path) {
    const std::string bytes = read_text_file(path);
    h = fnv1a64(bytes.data(), bytes.size(), h);
  };
  for (const std::string& f : demo_files) add_file(f);
  add_file(o.model_table);
  add_file(self_executable());
  add_file(sim::default_hrp2_urdf());  // the simulated robot (and its torque limits) the runs load
  h = fnv1a64(&o.grf_limit_N, sizeof o.grf_limit_N, h);
  for (const std::string& s : o.naive_sources) h = fnv1a64(s.data(), s.size(), h);
  return h;
}

primitives::TrainResult train_from(const std::vector<demos::Trial>& trials, const primitives::ModelInfo& model,
                                   const std::string& sources, bool full_body, bool executed) {
  primitives::TrainOptions opt;
  primitives::parse_sources(sources, opt.k1, opt.k2);
  opt.full_body = full_body;
  if (executed) {
    // each executed run is already one forward-speed scaling of a demonstration, and its
    // pelvis yaw is the robot's own (the chest already carries the compensated half)
    opt.speed_scales = {1.0};
    opt.yaw_keep = 1.0;
  }
  return primitives::train(trials, model.limits, model.hash, opt);
}

}  // namespace

bool fall_stopped(const Json& m) { return m.contains("fell_by") && m.at("fell_by") == "controller"; }

bool run_faulted(const Json& m) {
  // a stop on the controller's own fall detection is a fall, not a fault (docs/eval.md)
  return m.at("tick_errors").get<std::uint64_t>() > 0 ||
         (!m.at("state_sequence").empty() && m.at("state_sequence").back() == "stopped" && !fall_stopped(m));
}

TrainLoopResult run_train_loop(const TrainLoopOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.demos_dir.empty() || o.model_table.empty() || o.out_dir.empty())
    throw std::runtime_error("the training loop needs the demonstrations, the model table and an output directory");
  make_directories(o.out_dir);
  const std::vector<std::string> demo_files = list_files(o.demos_dir, "trial", ".csv");
  TrainLoopResult res;
  res.inputs_hash = inputs_hash(o, demo_files);
  res.demo_table = o.out_dir + "/" + kDemoTable;
  res.optimized_table = o.out_dir + "/" + kOptimizedTable;
  for (const std::string& s : o.naive_sources) res.naive_tables.push_back(o.out_dir + "/" + naive_table_name(s));
  char hash_text[24];
  std::snprintf(hash_text, sizeof hash_text, "%016" PRIx64, res.inputs_hash);

  // the cache: the same inputs, every table present
  const std::string summary_path = o.out_dir + "/" + kSummaryFile;
  if (!o.force && file_exists(summary_path)) {
    const Json old = read_json(summary_path);
    bool complete = old.value("inputs_hash", std::string()) == hash_text && file_exists(res.demo_table) &&
                    file_exists(res.optimized_table);
    for (const std::string& t : res.naive_tables) complete = complete && file_exists(t);
    if (complete) {
      res.cached = true;
      res.summary = old;
      res.kept = old.value("kept", 0);
      return res;
    }
  }

  const primitives::ModelInfo model = primitives::read_model_table_file(o.model_table);
  const std::vector<demos::Trial> trials = demos::read_trials(o.demos_dir);

  // 1. the primitives learned from the demonstrations (docs/primitives.md)
  std::fprintf(stderr, "training loop: primitives from %zu demonstrations\n", trials.size());
  const primitives::TrainResult demo = train_from(trials, model, "4+3", false, false);
  write_file_atomic(res.demo_table, demo.table);

  // 2. the goals: every demonstration at every forward-speed scaling (Sec. 3.2), as the
  // trainer's preprocessing builds them: the drawer where the scaled example ends
  primitives::TrainOptions popt;
  const primitives::Dataset ds = primitives::preprocess(trials, popt);
  make_directories(o.out_dir + "/runs");
  std::vector<ProcessJob> jobs;
  const std::string exe = self_executable();
  for (const primitives::Example& ex : ds.examples) {
    TrainLoopExample e;
    e.trial = ex.trial;
    e.scale = ex.scale;
    e.distance_m = ex.distance;
    e.depth_m = ex.depth;
    char name[48];
    std::snprintf(name, sizeof name, "trial%02d_x%.2f", ex.trial, ex.scale);
    e.run_dir = o.out_dir + "/runs/" + name;
    make_directories(e.run_dir);
    for (const char* stale : {"/metrics.json", "/executed.csv"}) std::remove((e.run_dir + stale).c_str());
    ProcessJob job;
    job.argv = {exe, "sim", "--distance", format_number(e.distance_m), "--depth", format_number(e.depth_m), "--model",
                o.model_table, "--table", res.demo_table, "--out", e.run_dir, "--no-logs", "--executed",
                e.run_dir + "/executed.csv"};
    job.log_path = e.run_dir + "/sim.log";
    jobs.push_back(job);
    res.examples.push_back(e);
  }

  // 3. the closed loop on every goal, N at a time
  ProgressBar bar("training loop: closed-loop runs", jobs.size());
  std::size_t finished = 0;
  bar.update(0);
  run_processes(jobs, o.jobs, [&](std::size_t i, const ProcessOutcome& out) {
    TrainLoopExample& e = res.examples[i];
    e.ran = out.signal == 0 && file_exists(e.run_dir + "/metrics.json") && file_exists(e.run_dir + "/executed.csv");
    if (!e.ran) {
      e.reason = out.signal != 0 ? "the simulation ended by signal " + std::to_string(out.signal)
                                 : "the simulation wrote no result (" + jobs[i].log_path + ")";
    } else {
      const Json m = read_json(e.run_dir + "/metrics.json");
      e.fell = m.at("fell").get<bool>();
      e.reached = m.at("reached").is_boolean() && m.at("reached").get<bool>();
      e.torque_saturated_steps = m.at("torque_saturated_steps").get<std::uint64_t>();
      e.leg_torque_saturated_steps = m.at("leg_torque_saturated_steps").get<std::uint64_t>();
      const Json& by_state = m.at("peaks_by_state");
      if (by_state.contains("walking")) {
        e.grf_walking_N = by_state["walking"].at("grf_peak_N").get<double>();
        e.ankle_walking_Nm = by_state["walking"].at("ankle_pitch_torque_peak_Nm").get<double>();
      }
      const Json& h = m.at("hand_error_m").at("object");
      e.hand_error_object_m = h.is_number() ? h.get<double>() : -1.0;
      if (m.at("goal_verdict").get<std::string>() != "none") e.reason = "goal refused: " + m.at("goal_verdict").get<std::string>();
      else if (run_faulted(m)) e.reason = "the controller faulted (stopped or failed ticks)";
      else if (e.fell) e.reason = "fell";
      else if (e.leg_torque_saturated_steps > 0) e.reason = "a leg joint's torque at its limit";
      else if (!(e.grf_walking_N <= o.grf_limit_N)) e.reason = "ground reaction over the limit while walking";
      else if (out.exit_code != 0) e.reason = "the simulation exited with " + std::to_string(out.exit_code);
    }
    e.kept = e.ran && e.reason.empty();
    bar.update(++finished);
  });
  bar.finish();

  // 4. the kept runs as demonstrations; the optimized primitives and the naive baseline's
  // full-body tables learned from them
  const std::string executed_dir = o.out_dir + "/executed";
  make_directories(executed_dir);
  for (const std::string& old : list_files(executed_dir, "trial", ".csv")) std::remove(old.c_str());
  int index = 0;
  for (TrainLoopExample& e : res.examples)
    if (e.kept) {
      char name[32];
      std::snprintf(name, sizeof name, "/trial%02d.csv", index++);
      copy_file(e.run_dir + "/executed.csv", executed_dir + name);
    }
  res.kept = index;
  if (res.kept < 3)
    throw std::runtime_error("training loop: only " + std::to_string(res.kept) + " of " +
                             std::to_string(res.examples.size()) + " runs were feasible; 3 are needed to train");
  const std::vector<demos::Trial> executed = demos::read_trials(executed_dir);
  std::fprintf(stderr, "training loop: optimized primitives (4+3) from %d executed runs\n", res.kept);
  const primitives::TrainResult optimized = train_from(executed, model, "4+3", false, true);
  write_file_atomic(res.optimized_table, optimized.table);
  Json naive = Json::object();
  for (std::size_t k = 0; k < o.naive_sources.size(); ++k) {
    std::fprintf(stderr, "training loop: naive baseline, full body %s\n", o.naive_sources[k].c_str());
    const primitives::TrainResult t = train_from(executed, model, o.naive_sources[k], true, true);
    write_file_atomic(res.naive_tables[k], t.table);
    naive[o.naive_sources[k]] = t.summary;
  }

  // Fig. 4: Q against the number of sources, anechoic and PCA, of the upper body learned
  // from the executed runs (the 4+3 from the optimized table's own demixing)
  Json fig4 = Json::array();
  for (const char* sources : {"3+2", "4+3", "5+4"}) {
    primitives::TrainOptions opt;
    primitives::parse_sources(sources, opt.k1, opt.k2);
    opt.speed_scales = {1.0};
    opt.yaw_keep = 1.0;
    const primitives::Demixing dm = std::string(sources) == "4+3" ? optimized.demixing
                                                                   : primitives::demix(primitives::preprocess(executed, opt), opt);
    fig4.push_back({{"sources", sources},
                    {"components", {1 + opt.k1, 1 + opt.k1 + opt.k2, 1 + opt.k1 + opt.k2}},
                    {"Q_anechoic", {dm.Q[0], dm.Q[1], dm.Q[2]}},
                    {"Q_pca", {dm.Q_pca[0], dm.Q_pca[1], dm.Q_pca[2]}}});
  }

  // 5. the summary (docs/eval.md "training_loop.json")
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json examples = Json::array();
  for (const TrainLoopExample& e : res.examples)
    examples.push_back({{"trial", e.trial},
                        {"speed_scale", e.scale},
                        {"distance_m", e.distance_m},
                        {"depth_m", e.depth_m},
                        {"ran", e.ran},
                        {"fell", e.fell},
                        {"reached", e.reached},
                        {"grf_walking_peak_N", e.grf_walking_N},
                        {"ankle_pitch_walking_peak_Nm", e.ankle_walking_Nm},
                        {"torque_saturated_steps", e.torque_saturated_steps},
                        {"leg_torque_saturated_steps", e.leg_torque_saturated_steps},
                        {"hand_error_object_m", number_or_null(e.hand_error_object_m, e.hand_error_object_m >= 0.0)},
                        {"kept", e.kept},
                        {"reason", e.reason},
                        {"run", std::filesystem::absolute(e.run_dir).string()}});
  Json s;
  s["inputs_hash"] = hash_text;
  s["demonstrations"] = trials.size();
  s["model_table"] = std::filesystem::absolute(o.model_table).string();  // read from other directories
  s["runs"] = res.examples.size();
  s["kept"] = res.kept;
  s["feasibility"] = {{"fall", false}, {"leg_torque_at_limit", false}, {"grf_walking_limit_N", o.grf_limit_N}};
  s["examples"] = examples;
  s["demo_table"] = {{"file", res.demo_table}, {"summary", demo.summary}};
  s["optimized_table"] = {{"file", res.optimized_table}, {"summary", optimized.summary}};
  s["naive_tables"] = naive;
  s["fig4"] = fig4;
  s["seconds"] = res.seconds;
  write_json(summary_path, s);
  res.summary = s;
  return res;
}

}  // namespace walkreach::host
