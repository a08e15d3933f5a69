#include "host/eval/eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "firmware/common/checksum.hpp"
#include "host/common/files.hpp"
#include "host/common/plot_script.hpp"
#include "host/common/process_pool.hpp"
#include "host/eval/train_loop.hpp"
#include "sim/hrp2.hpp"

namespace walkreach::host {

namespace {

// The paper's ranges of the novel goals (Sec. 4.5) [m].
constexpr double kStep1[2] = {0.505, 0.561};
constexpr double kStep2[2] = {0.163, 0.359};
constexpr double kDepth[2] = {0.124, 0.273};
constexpr int kFullGoals = 30, kQuickGoals = 6;

// The paper's figures, for the report (Table 1; Fig. 9, 14-16 lines).
struct PaperFalls {
  const char* mode;
  int falls[3];
};
constexpr PaperFalls kPaperTable1[] = {
    {"ours", {0, 0, 0}}, {"naive_3+2", {0, 10, 7}}, {"naive_4+3", {1, 0, 2}}, {"naive_5+4", {0, 5, 10}}};
// "ours" walks on the optimized primitives (the paper's); "ours_demo" on the primitives
// learned from the demonstrations, the training loop's input (docs/eval.md)
constexpr double kAnkleLimitNm = 30.0, kGrfLimitN = 800.0, kZmpStdLimitMm = 2.0, kReconstructionGoalMm = 5.0;
const std::vector<std::string> kModes = {"ours", "ours_demo", "naive_3+2", "naive_4+3", "naive_5+4"};

// SplitMix64: the same sequence everywhere (std::uniform_real_distribution is not).
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

struct RunSpec {
  std::string id, mode;
  int goal = 0;
  std::string filter = "legs";
  bool log = false;
};

std::string run_dir(const std::string& dir, const std::string& id) { return dir + "/runs/" + id; }

// Every run of an evaluation, in a fixed order (the shards split this list).
std::vector<RunSpec> run_list(const std::vector<EvalGoal>& goals, bool keep_logs) {
  std::vector<RunSpec> runs;
  for (const EvalGoal& g : goals)
    for (const std::string& mode : kModes) {
      char id[48];
      std::snprintf(id, sizeof id, "g%02d_%s", g.id, mode.c_str());
      runs.push_back({id, mode, g.id, "legs", keep_logs || (g.id == 0 && mode == "ours")});
    }
  // Fig. 11: the first goal without the dynamic filter and with the full one
  for (const char* f : {"off", "full"}) runs.push_back({std::string("g00_ours_filter_") + f, "ours", 0, f, true});
  return runs;
}

Json goals_json(const std::vector<EvalGoal>& goals) {
  Json a = Json::array();
  for (const EvalGoal& g : goals)
    a.push_back({{"id", g.id}, {"step1_m", g.step1_m}, {"step2_m", g.step2_m}, {"depth_m", g.depth_m},
                 {"reach_m", g.reach_m}, {"distance_m", g.distance_m}, {"third", g.third}});
  return a;
}

std::vector<EvalGoal> goals_from_json(const Json& a) {
  std::vector<EvalGoal> goals;
  for (const Json& j : a) {
    EvalGoal g;
    g.id = j.at("id").get<int>();
    g.step1_m = j.at("step1_m").get<double>();
    g.step2_m = j.at("step2_m").get<double>();
    g.depth_m = j.at("depth_m").get<double>();
    g.reach_m = j.at("reach_m").get<double>();
    g.distance_m = j.at("distance_m").get<double>();
    g.third = j.at("third").get<int>();
    goals.push_back(g);
  }
  return goals;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double max_of(const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()); }

std::vector<double> numbers(const Json& j) {
  std::vector<double> v;
  if (j.is_array())
    for (const Json& x : j)
      if (x.is_number()) v.push_back(x.get<double>());
  return v;
}
double number(const Json& j, double missing = std::nan("")) { return j.is_number() ? j.get<double>() : missing; }

// Training for the evaluation: the given train-loop directory, or one made in DIR.
std::string ensure_training(const EvalOptions& o) {
  if (!o.training_dir.empty()) {
    if (!file_exists(o.training_dir + "/training_loop.json"))
      throw std::runtime_error(o.training_dir + ": no training_loop.json (run walkreach train-loop first)");
    return o.training_dir;
  }
  const std::string exe = self_executable();
  const std::string model = o.out_dir + "/hrp2.model", demos = o.out_dir + "/demos";
  std::vector<ProcessJob> prep;
  if (!file_exists(model))
    prep.push_back({{exe, "model", "build", "--urdf", sim::default_hrp2_urdf(), "--out", model}, o.out_dir + "/model.log"});
  if (!std::filesystem::is_directory(demos) || list_files(demos, "trial", ".csv").empty()) {
    make_directories(demos);
    prep.push_back({{exe, "demos", "generate", "--out", demos}, o.out_dir + "/demos.log"});
  }
  run_processes(prep, o.jobs, [&](std::size_t i, const ProcessOutcome& out) {
    if (out.exit_code != 0) throw std::runtime_error("evaluation set-up failed: see " + prep[i].log_path);
  });
  TrainLoopOptions t;
  t.demos_dir = demos;
  t.model_table = model;
  t.out_dir = o.out_dir + "/training";
  t.jobs = o.jobs;
  const TrainLoopResult r = run_train_loop(t);
  std::fprintf(stderr, "evaluation: training loop %s, %d runs kept\n", r.cached ? "cached" : "done", r.kept);
  return t.out_dir;
}

void write_report(const std::string& dir, const Json& r, const Json& timing);

}  // namespace

std::vector<EvalGoal> make_eval_goals(int count, std::uint64_t seed, double reach0, double reach_per_depth,
                                      double reach_per_step, double pull) {
  SplitMix64 rng{seed};
  std::vector<EvalGoal> goals;
  for (int i = 0; i < count; ++i) {
    EvalGoal g;
    g.id = i;
    g.step1_m = rng.uniform(kStep1[0], kStep1[1]);
    g.step2_m = rng.uniform(kStep2[0], kStep2[1]);
    g.depth_m = rng.uniform(kDepth[0], kDepth[1]);
    g.reach_m = reach0 + reach_per_depth * g.depth_m + reach_per_step * g.step2_m;
    g.distance_m = 2.0 * g.step1_m + g.step2_m + g.reach_m - g.depth_m + pull;
    goals.push_back(g);
  }
  // thirds by walking speed (the normal step's length over its fixed 1.6 s)
  std::vector<int> order(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) order[static_cast<std::size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return goals[static_cast<std::size_t>(a)].step1_m < goals[static_cast<std::size_t>(b)].step1_m;
  });
  for (int k = 0; k < count; ++k) goals[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])].third = 3 * k / count;
  return goals;
}

Json eval_results(const std::string& dir) {
  const Json cfg = read_json(dir + "/eval.json");
  const std::vector<EvalGoal> goals = goals_from_json(cfg.at("goals"));
  const std::vector<RunSpec> runs = run_list(goals, false);
  Json out;
  out["seed"] = cfg.at("seed");
  out["quick"] = cfg.at("quick");
  out["goals"] = cfg.at("goals");
  // ---- every run, as its own metrics.json says
  Json per_run = Json::array();
  std::map<std::string, Json> by_id;
  for (const RunSpec& rs : runs) {
    const std::string rd = run_dir(dir, rs.id);
    Json e = {{"id", rs.id}, {"mode", rs.mode}, {"goal", rs.goal}, {"filter", rs.filter}};
    if (!file_exists(rd + "/exit.json")) {
      e["status"] = "missing";
    } else {
      const Json ex = read_json(rd + "/exit.json");
      e["exit_code"] = ex.at("exit_code");
      if (!file_exists(rd + "/metrics.json")) {
        e["status"] = "crashed";
      } else {
        const Json m = read_json(rd + "/metrics.json");
        const bool refused = m.at("goal_verdict").get<std::string>() != "none";
        e["status"] = refused ? "refused" : run_faulted(m) ? "faulted" : "ok";
        e["goal_verdict"] = m.at("goal_verdict");
        e["fell"] = m.at("fell");
        e["fall_time_s"] = m.at("fall_time_s");
        e["reached"] = m.at("reached");
        e["hand_error_m"] = m.at("hand_error_m");
        e["state_sequence"] = m.at("state_sequence");
        // the controller state the robot fell in (the last one it reached; before "stopped"
        // when the controller's fall detection stopped it)
        e["fell_by"] = m.at("fell_by");
        const Json& seq = m.at("state_sequence");
        const bool fall_stop = fall_stopped(m) && seq.size() >= 2;
        e["fall_state"] = m.at("fell").get<bool>() && !seq.empty() ? (fall_stop ? seq[seq.size() - 2] : seq.back())
                                                                   : Json(nullptr);
        e["steps_m"] = m.at("steps_m");
        e["planned_steps_m"] = m.at("planned_steps_m");
        e["reach_distance_m"] = m.at("reach_distance_m");
        e["planned_reach_m"] = m.at("planned_reach_m");
        e["reach_from_stance_m"] = m.at("reach_from_stance_m");
        const Json& w = m.at("peaks_by_state").contains("walking") ? m.at("peaks_by_state").at("walking") : Json();
        e["ankle_pitch_walking_peak_Nm"] = w.is_object() ? w.at("ankle_pitch_torque_peak_Nm") : Json(nullptr);
        e["grf_walking_peak_N"] = w.is_object() ? w.at("grf_peak_N") : Json(nullptr);
        e["zmp_lateral_std_by_stance_mm"] = m.at("zmp_lateral_std_by_stance_mm");
        e["zmp_error_rms_x_mm"] = m.at("zmp_error_rms_mm").at("x");
      }
    }
    by_id[rs.id] = e;
    per_run.push_back(e);
  }
  out["runs"] = per_run;
  auto main_runs = [&](const std::string& mode) {
    std::vector<const Json*> v;
    for (const RunSpec& rs : runs)
      if (rs.mode == mode && rs.filter == "legs") v.push_back(&by_id[rs.id]);
    return v;
  };
  // ---- Table 1: falls per speed third
  Json table1 = Json::object();
  for (const std::string& mode : kModes) {
    int falls[3] = {0, 0, 0}, walked[3] = {0, 0, 0}, not_run[3] = {0, 0, 0}, falls_walking[3] = {0, 0, 0};
    for (const Json* e : main_runs(mode)) {
      const int third = goals[static_cast<std::size_t>(e->at("goal").get<int>())].third;
      // only a walk that ran as planned counts; a refused goal, a fault, a crash or a
      // missing run is "not run", never a run without a fall
      if (e->at("status") == "ok") {
        ++walked[third];
        if (e->at("fell").get<bool>()) ++falls[third];
        if (e->at("fell").get<bool>() && e->at("fall_state") == "walking") ++falls_walking[third];
      } else {
        ++not_run[third];
      }
    }
    Json paper = nullptr;
    for (const PaperFalls& p : kPaperTable1)
      if (mode == p.mode) paper = {p.falls[0], p.falls[1], p.falls[2]};
    table1[mode] = {{"falls", {falls[0], falls[1], falls[2]}},
                    {"falls_while_walking", {falls_walking[0], falls_walking[1], falls_walking[2]}},
                    {"runs", {walked[0], walked[1], walked[2]}},
                    {"not_run", {not_run[0], not_run[1], not_run[2]}},
                    {"paper_falls_of_10", paper}};
  }
  out["table1"] = table1;
  // ---- the task itself (not in the paper's tables): the object reached, the hand errors
  Json task = Json::object();
  for (const std::string& mode : kModes) {
    if (mode.rfind("naive", 0) == 0) {
      task[mode] = nullptr;  // the naive player has no reach of its own: nothing to measure
      continue;
    }
    int reached = 0, runs_ok = 0;
    std::vector<double> object_err, handle_err;
    for (const Json* e : main_runs(mode)) {
      if (e->at("status") != "ok") continue;
      ++runs_ok;
      if (e->at("reached").is_boolean() && e->at("reached").get<bool>()) ++reached;
      const double ho = number(e->at("hand_error_m").at("object")), hh = number(e->at("hand_error_m").at("handle"));
      if (std::isfinite(ho)) object_err.push_back(1e3 * ho);
      if (std::isfinite(hh)) handle_err.push_back(1e3 * hh);
    }
    task[mode] = {{"runs", runs_ok},
                  {"reached", reached},
                  {"object_error_mm", {{"median", number_or_null(median_of(object_err), !object_err.empty())},
                                       {"max", number_or_null(max_of(object_err), !object_err.empty())}}},
                  {"handle_error_mm", {{"median", number_or_null(median_of(handle_err), !handle_err.empty())},
                                       {"max", number_or_null(max_of(handle_err), !handle_err.empty())}}}};
  }
  out["task"] = task;
  // ---- Fig. 9: planned against executed step lengths and reach (ours, no fall)
  std::vector<double> step_err, reach_err, reach_stance_err;
  Json fig13 = Json::array();
  for (const Json* e : main_runs("ours")) {
    if (e->at("status") != "ok") continue;
    const std::vector<double> s = numbers(e->at("steps_m")), p = numbers(e->at("planned_steps_m"));
    if (!e->at("fell").get<bool>()) {
      for (std::size_t i = 0; i < std::min(s.size(), p.size()); ++i) step_err.push_back(1e3 * std::fabs(s[i] - p[i]));
      const double r = number(e->at("reach_distance_m")), pr = number(e->at("planned_reach_m"));
      if (std::isfinite(r) && std::isfinite(pr)) reach_err.push_back(1e3 * std::fabs(r - pr));
      const double rs = number(e->at("reach_from_stance_m"));
      if (std::isfinite(rs) && std::isfinite(pr)) reach_stance_err.push_back(1e3 * std::fabs(rs - pr));
    }
    const EvalGoal& g = goals[static_cast<std::size_t>(e->at("goal").get<int>())];
    fig13.push_back({{"goal", g.id}, {"distance_m", g.distance_m}, {"steps_m", e->at("steps_m")},
                     {"planned_steps_m", e->at("planned_steps_m")}});
  }
  auto below = [](const std::vector<double>& v, double limit) {
    return static_cast<double>(std::count_if(v.begin(), v.end(), [&](double x) { return x < limit; })) /
           static_cast<double>(std::max<std::size_t>(1, v.size()));
  };
  auto summary = [&](const std::vector<double>& v) {
    return Json{{"median", number_or_null(median_of(v), !v.empty())},
                {"max", number_or_null(max_of(v), !v.empty())},
                {"fraction_below_5mm", below(v, 5.0)},
                {"count", v.size()},
                {"values", v}};
  };
  out["fig9"] = {{"step_error_mm", summary(step_err)},
                 {"reach_error_mm", summary(reach_err)},
                 {"reach_from_stance_error_mm", summary(reach_stance_err)}};
  out["fig13"] = fig13;
  // ---- Fig. 14-16 per mode: lateral ZMP std per stance, ankle pitch and GRF peaks while walking
  Json fig14 = Json::object(), fig15 = Json::object(), fig16 = Json::object();
  for (const std::string& mode : kModes) {
    std::vector<double> stds, ankle, grf;
    for (const Json* e : main_runs(mode)) {
      if (e->at("status") != "ok") continue;
      const std::vector<double> s = numbers(e->at("zmp_lateral_std_by_stance_mm"));
      stds.insert(stds.end(), s.begin(), s.end());
      if (e->at("ankle_pitch_walking_peak_Nm").is_number()) ankle.push_back(e->at("ankle_pitch_walking_peak_Nm").get<double>());
      if (e->at("grf_walking_peak_N").is_number()) grf.push_back(e->at("grf_walking_peak_N").get<double>());
    }
    fig14[mode] = {{"median_mm", number_or_null(median_of(stds), !stds.empty())},
                   {"max_mm", number_or_null(max_of(stds), !stds.empty())},
                   {"intervals", stds.size()},
                   {"values", stds}};
    fig15[mode] = {{"max_Nm", number_or_null(max_of(ankle), !ankle.empty())}, {"per_run", ankle}};
    fig16[mode] = {{"max_N", number_or_null(max_of(grf), !grf.empty())}, {"per_run", grf}};
  }
  // the training runs' lateral ZMP, for "novel goals no worse than training"
  std::vector<double> train_std;
  const std::string training = cfg.at("training_dir").get<std::string>();
  const Json tl = read_json(training + "/training_loop.json");
  for (const Json& ex : tl.at("examples"))
    if (ex.at("kept").get<bool>()) {
      const Json m = read_json(ex.at("run").get<std::string>() + "/metrics.json");
      const std::vector<double> s = numbers(m.at("zmp_lateral_std_by_stance_mm"));
      train_std.insert(train_std.end(), s.begin(), s.end());
    }
  fig14["training"] = {{"median_mm", number_or_null(median_of(train_std), !train_std.empty())},
                       {"max_mm", number_or_null(max_of(train_std), !train_std.empty())},
                       {"intervals", train_std.size()},
                       {"values", train_std}};
  out["fig14"] = fig14;
  out["fig15"] = fig15;
  out["fig16"] = fig16;
  // ---- Fig. 11: the first goal's ZMP x error by filter mode (the traces are the runs' logs)
  Json fig11 = Json::object();
  for (const char* id : {"g00_ours_filter_off", "g00_ours", "g00_ours_filter_full"}) {
    const Json& e = by_id[id];
    fig11[id] = {{"filter", e.at("filter")},
                 {"zmp_error_rms_x_mm", e.contains("zmp_error_rms_x_mm") ? e.at("zmp_error_rms_x_mm") : Json(nullptr)},
                 {"fell", e.contains("fell") ? e.at("fell") : Json(nullptr)},
                 {"log", std::string("runs/") + id + "/log.csv"}};
  }
  out["fig11"] = fig11;
  // ---- Fig. 4 from the training loop
  out["fig4"] = tl.at("fig4");
  out["training"] = {{"runs", tl.at("runs")}, {"kept", tl.at("kept")}, {"inputs_hash", tl.at("inputs_hash")}};
  // ---- the goals of the issue, met or not
  const Json& ours_falls = table1["ours"]["falls"];
  const int ours_fall_total = ours_falls[0].get<int>() + ours_falls[1].get<int>() + ours_falls[2].get<int>();
  const int ours_not_run = table1["ours"]["not_run"][0].get<int>() + table1["ours"]["not_run"][1].get<int>() +
                           table1["ours"]["not_run"][2].get<int>();
  auto max_or = [](const Json& j, const char* key) { return j.at(key).is_number() ? j.at(key).get<double>() : std::nan(""); };
  const double z_novel = max_or(fig14["ours"], "max_mm"), z_med = max_or(fig14["ours"], "median_mm"),
               z_train = max_or(fig14["training"], "median_mm");
  out["goals_met"] = {
      {"ours_no_falls", ours_fall_total == 0 && ours_not_run == 0},
      {"reconstruction_below_5mm", !step_err.empty() && max_of(step_err) < kReconstructionGoalMm &&
                                       (reach_err.empty() || max_of(reach_err) < kReconstructionGoalMm)},
      {"zmp_lateral_std_below_2mm", z_novel < kZmpStdLimitMm},
      {"zmp_lateral_novel_no_worse_than_training", z_med <= z_train},
      {"ankle_pitch_below_30Nm", max_or(fig15["ours"], "max_Nm") < kAnkleLimitNm},
      {"grf_below_800N", max_or(fig16["ours"], "max_N") < kGrfLimitN}};
  return out;
}

Json run_eval(const EvalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.out_dir.empty()) throw std::runtime_error("--out is required");
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards) throw std::runtime_error("--shard K/N needs 1 <= K <= N");
  make_directories(o.out_dir + "/runs");
  Json timing = Json::object();
  if (!o.merge_dirs.empty()) {
    // the shards must be of one evaluation: the same goals and training
    Json cfg;
    for (const std::string& d : o.merge_dirs) {
      const Json c = read_json(d + "/eval.json");
      if (cfg.is_null()) cfg = c;
      else if (c.at("goals") != cfg.at("goals") || c.at("training_dir") != cfg.at("training_dir") ||
               c.at("inputs_hash") != cfg.at("inputs_hash") || c.at("binary_hash") != cfg.at("binary_hash"))
        throw std::runtime_error(d + ": a shard of another evaluation (goals or training differ)");
    }
    cfg["shard"] = "merged";
    write_json(o.out_dir + "/eval.json", cfg);
    double run_wall = 0.0;
    for (const RunSpec& rs : run_list(goals_from_json(cfg.at("goals")), false)) {
      bool found = false;
      for (const std::string& d : o.merge_dirs)
        if (file_exists(run_dir(d, rs.id) + "/exit.json")) {
          if (!std::filesystem::equivalent(d, o.out_dir))
            std::filesystem::copy(run_dir(d, rs.id), run_dir(o.out_dir, rs.id),
                                  std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
          run_wall += number(read_json(run_dir(d, rs.id) + "/exit.json").at("wall_s"), 0.0);
          found = true;
          break;
        }
      if (!found) throw std::runtime_error("merge: run " + rs.id + " is in none of the shards");
    }
    timing["runs_wall_s_sum"] = run_wall;
  } else {
    const std::string training = std::filesystem::absolute(ensure_training(o)).string();
    const Json tl = read_json(training + "/training_loop.json");
    const Json& planner = tl.at("optimized_table").at("summary").at("planner");
    const std::vector<EvalGoal> goals =
        make_eval_goals(o.quick ? kQuickGoals : kFullGoals, o.seed, planner.at("reach0_m").get<double>(),
                        planner.at("reach_per_depth").get<double>(), planner.at("reach_per_step_m").get<double>(),
                        planner.at("drawer_pull_m").get<double>());
    // the runs depend on the walkreach binary too: a rebuilt one starts a new evaluation
    const std::string exe_bytes = read_text_file(self_executable());
    char binary_hash[24];
    std::snprintf(binary_hash, sizeof binary_hash, "%016llx",
                  static_cast<unsigned long long>(fnv1a64(exe_bytes.data(), exe_bytes.size())));
    Json cfg = {{"seed", o.seed},
                {"quick", o.quick},
                {"goals", goals_json(goals)},
                {"training_dir", training},
                {"model_table", tl.at("model_table")},
                {"inputs_hash", tl.at("inputs_hash")},
                {"binary_hash", binary_hash}};
    const std::string cfg_path = o.out_dir + "/eval.json";
    if (file_exists(cfg_path)) {
      const Json old = read_json(cfg_path);
      if (old.at("goals") != cfg.at("goals") || old.at("inputs_hash") != cfg.at("inputs_hash"))
        throw std::runtime_error(o.out_dir + " holds an evaluation of other goals or another training; use a new --out");
      if (old.value("binary_hash", std::string()) != binary_hash)
        throw std::runtime_error(o.out_dir + " holds runs of another walkreach binary; use a new --out");
    }
    write_json(cfg_path, cfg);
    // the runs of this shard not done yet (a run is done when its exit.json exists)
    const std::string exe = self_executable();
    const std::string model = tl.at("model_table").get<std::string>();
    std::vector<RunSpec> todo;
    const std::vector<RunSpec> all = run_list(goals, o.keep_logs);
    for (std::size_t i = 0; i < all.size(); ++i)
      if (static_cast<int>(i % static_cast<std::size_t>(o.shards)) == o.shard - 1 &&
          !file_exists(run_dir(o.out_dir, all[i].id) + "/exit.json"))
        todo.push_back(all[i]);
    std::vector<ProcessJob> jobs;
    for (const RunSpec& rs : todo) {
      const EvalGoal& g = goals[static_cast<std::size_t>(rs.goal)];
      const std::string rd = run_dir(o.out_dir, rs.id);
      make_directories(rd);
      std::remove((rd + "/metrics.json").c_str());  // an interrupted run starts again
      ProcessJob job;
      job.argv = {exe, "sim", "--distance", format_number(g.distance_m), "--depth", format_number(g.depth_m), "--model",
                  model, "--out", rd, "--no-plots"};
      if (rs.mode == "ours" || rs.mode == "ours_demo") {
        const std::string table = rs.mode == "ours" ? "/primitives.table" : "/demo_primitives.table";
        job.argv.insert(job.argv.end(), {"--table", training + table, "--filter", rs.filter});
      } else {
        job.argv.insert(job.argv.end(), {"--mode", "naive", "--table", training + "/" + rs.mode + ".table"});
      }
      if (!rs.log) job.argv.push_back("--no-logs");
      job.log_path = rd + "/sim.log";
      jobs.push_back(job);
    }
    std::fprintf(stderr, "evaluation: %zu goals, %zu runs in this shard, %zu to do\n", goals.size(),
                 all.size() / static_cast<std::size_t>(o.shards), todo.size());
    ProgressBar bar("evaluation", jobs.size());
    std::size_t done = 0;
    bar.update(0);
    run_processes(jobs, o.jobs, [&](std::size_t i, const ProcessOutcome& out) {
      write_json(run_dir(o.out_dir, todo[i].id) + "/exit.json",
                 {{"exit_code", out.exit_code}, {"signal", out.signal}, {"wall_s", out.wall_s}});
      bar.update(++done);
    });
    bar.finish();
    if (o.shards > 1) return Json(nullptr);
  }
  const Json results = eval_results(o.out_dir);
  write_json(o.out_dir + "/results.json", results);
  timing["eval_wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_json(o.out_dir + "/timing.json", timing);
  write_report(o.out_dir, results, timing);
  return results;
}

namespace {

std::string fmt(const Json& j, const char* f = "%.1f") {
  if (!j.is_number()) return "null";
  char b[48];
  std::snprintf(b, sizeof b, f, j.get<double>());
  return b;
}

void write_report(const std::string& dir, const Json& r, const Json& timing) {
  const PlotResult plotted = run_plot_script("host/eval/plot_eval.py", dir, true);
  std::ofstream md(dir + "/report.md");
  md << "# walkreach eval: the paper's comparison (Mukovskiy et al. 2017, Sec. 4.5)\n\n";
  md << "Every number below is computed from the runs in `runs/` by `walkreach eval` "
        "(results.json); the paper's are quoted. docs/eval.md says how each is measured and where we differ.\n\n";
  md << "Goals: " << r.at("goals").size() << (r.at("quick").get<bool>() ? " (--quick)" : "")
     << ", seed " << r.at("seed").dump() << "; training loop: " << r.at("training").at("kept").dump() << " of "
     << r.at("training").at("runs").dump() << " closed-loop runs kept.\n\n";
  md << "## Table 1: falls per speed third (slow / middle / fast)\n\n| | paper (of 10 each) | walkreach | of which while walking | runs |\n|---|---|---|---|---|\n";
  for (const auto& [mode, t] : r.at("table1").items()) {
    auto trio = [](const Json& a) { return a.is_null() ? std::string("-") : a[0].dump() + " / " + a[1].dump() + " / " + a[2].dump(); };
    md << "| " << mode << " | " << trio(t.at("paper_falls_of_10")) << " | " << trio(t.at("falls")) << " | "
       << trio(t.at("falls_while_walking")) << " | " << trio(t.at("runs")) << " |\n";
  }
  md << "\n## The task (walkreach's own measure): the right hand at the object (within 2 cm) at the end of the reach\n\n"
        "| mode | reached | object error median / max [mm] | handle error median / max [mm] |\n|---|---|---|---|\n";
  for (auto [mode, t] : r.at("task").items()) {
    if (t.is_null()) {
      md << "| " << mode << " | not measured (the naive player has no reach of its own) | - | - |\n";
      continue;
    }
    md << "| " << mode << " | " << t.at("reached").dump() << " of " << t.at("runs").dump() << " | "
       << fmt(t["object_error_mm"]["median"]) << " / " << fmt(t["object_error_mm"]["max"]) << " | "
       << fmt(t["handle_error_mm"]["median"]) << " / " << fmt(t["handle_error_mm"]["max"]) << " |\n";
  }
  const Json& f9 = r.at("fig9");
  md << "\n## Fig. 9: planned against executed (ours)\n\n| | paper | walkreach median | max | below 5 mm |\n|---|---|---|---|---|\n";
  md << "| step length [mm] | < 10, mostly < 5 | " << fmt(f9["step_error_mm"]["median"]) << " | "
     << fmt(f9["step_error_mm"]["max"]) << " | " << fmt(f9["step_error_mm"]["fraction_below_5mm"], "%.2f") << " |\n";
  md << "| reach [mm] | < 10, mostly < 5 | " << fmt(f9["reach_error_mm"]["median"]) << " | "
     << fmt(f9["reach_error_mm"]["max"]) << " | " << fmt(f9["reach_error_mm"]["fraction_below_5mm"], "%.2f") << " |\n";
  md << "| reach from the soles' middle [mm] | - | " << fmt(f9["reach_from_stance_error_mm"]["median"]) << " | "
     << fmt(f9["reach_from_stance_error_mm"]["max"]) << " | "
     << fmt(f9["reach_from_stance_error_mm"]["fraction_below_5mm"], "%.2f") << " |\n";
  md << "\n## Fig. 14-16: while walking\n\n| mode | lateral ZMP std per stance, median / max [mm] (paper < 2) | "
        "ankle pitch peak, max [N m] (paper: ours < 30) | GRF peak, max [N] (paper: ours < 800) |\n|---|---|---|---|\n";
  for (const auto& [mode, z] : r.at("fig14").items()) {
    md << "| " << mode << " | " << fmt(z["median_mm"], "%.2f") << " / " << fmt(z["max_mm"], "%.2f") << " | ";
    md << (r.at("fig15").contains(mode) ? fmt(r.at("fig15")[mode]["max_Nm"]) : std::string("-")) << " | ";
    md << (r.at("fig16").contains(mode) ? fmt(r.at("fig16")[mode]["max_N"], "%.0f") : std::string("-")) << " |\n";
  }
  md << "\n## Fig. 11: ZMP x on the first goal, by dynamic filter mode\n\n| run | filter | ZMP x RMS vs reference [mm] | fell |\n|---|---|---|---|\n";
  for (const auto& [id, e] : r.at("fig11").items())
    md << "| " << id << " | " << e.at("filter").get<std::string>() << " | " << fmt(e.at("zmp_error_rms_x_mm")) << " | "
       << e.at("fell").dump() << " |\n";
  md << "\n## Fig. 4: Q against the number of sources (upper body, executed runs)\n\n| sources | components | Q anechoic (actions 1-3) | Q PCA |\n|---|---|---|---|\n";
  for (const Json& q : r.at("fig4"))
    md << "| " << q.at("sources").get<std::string>() << " | " << q.at("components").dump() << " | "
       << fmt(q["Q_anechoic"][0], "%.4f") << " " << fmt(q["Q_anechoic"][1], "%.4f") << " " << fmt(q["Q_anechoic"][2], "%.4f")
       << " | " << fmt(q["Q_pca"][0], "%.4f") << " " << fmt(q["Q_pca"][1], "%.4f") << " " << fmt(q["Q_pca"][2], "%.4f") << " |\n";
  md << "\n## The goals, met or not\n\n| goal | met |\n|---|---|\n";
  for (const auto& [k, v] : r.at("goals_met").items()) md << "| " << k << " | " << (v.get<bool>() ? "yes" : "**no**") << " |\n";
  md << "| whole evaluation <= 15 min | ";
  if (timing.contains("eval_wall_s") && timing.at("eval_wall_s").is_number())
    md << (timing.at("eval_wall_s").get<double>() <= 900.0 ? "yes" : "**no**") << " (" << fmt(timing.at("eval_wall_s")) << " s this call)";
  else md << "null";
  md << " |\n\n## Figures\n\n";
  if (plotted == PlotResult::written)
    for (const char* f : {"table1.png", "fig4_q.png", "fig9_errors.png", "fig11_zmp_x.png", "fig13_steps.png",
                          "fig14_zmp_lateral.png", "fig15_ankle.png", "fig16_grf.png"})
      md << "![" << f << "](" << f << ")\n";
  else
    md << "Not drawn: " << name(plotted) << ".\n";
}

}  // namespace

}  // namespace walkreach::host
