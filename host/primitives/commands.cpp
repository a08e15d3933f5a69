// walkreach train / walkreach plan. docs/primitives.md, docs/planner.md.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "firmware/planner/planner.hpp"
#include "firmware/primitives/synthesis.hpp"
#include "host/cli/command.hpp"
#include "host/common/csv_writer.hpp"
#include "host/common/json_file.hpp"
#include "host/common/plot_script.hpp"
#include "host/common/table_file.hpp"
#include "host/primitives/model_check.hpp"
#include "host/primitives/training.hpp"

namespace {

using namespace walkreach;

std::string source_path(const std::string& rel) { return std::string(WALKREACH_SOURCE_DIR) + "/" + rel; }

std::uint64_t model_hash_of(const std::string& path) { return primitives::read_model_table_file(path).hash; }

bool describe_primitives(const tables::TableView& view, std::string& error) {
  static primitives::PrimitiveModel m;
  const auto st = primitives::load_primitive_model(view, m);
  if (st != primitives::PrimitiveStatus::ok) {
    error = primitives::name(st);
    return false;
  }
  std::printf("  primitives    %d joints%s, sources %d+%d (+ s0), phase table %d, period %.3f s\n", m.nj,
              m.full_body ? " (full body)" : "", m.sources_action[0], m.sources - m.sources_action[0], m.phase_size,
              m.period);
  std::printf("  LWLR memory   action1 %d, action2 %d, action3 %d examples\n", m.lwlr_count[0], m.lwlr_count[1],
              m.lwlr_count[2]);
  planner::PlannerModel p;
  if (primitives::load_planner_model(m, p) != planner::PlannerStatus::ok) {
    error = "planner section not bound";
    return false;
  }
  std::printf("  planner       reach = %.3f + %.3f depth %+.3f L2 [m]; L1 %.3f [%.3f, %.3f], L2 %.3f [%.3f, %.3f]\n",
              p.reach0, p.reach_depth, p.reach_step, p.l1_nominal, p.l1_min, p.l1_max, p.l2_nominal, p.l2_min,
              p.l2_max);
  return true;
}
const bool registered_describer = host::register_table_describer(tables::TableKind::primitives, &describe_primitives);

void run_plot(const std::string& script, const std::string& dir) {
  const host::PlotResult plotted = host::run_plot_script("host/primitives/" + script, dir);
  if (plotted != host::PlotResult::written)
    std::fprintf(stderr, "warning: %s: plots not written (%s)\n", script.c_str(), host::name(plotted));
}

struct TrainCommandOptions {
  std::string demos, sources = "4+3", out, summary, model, urdf, plots;
  bool full_body = false;
};

int train_table(const TrainCommandOptions& o) {
  primitives::TrainOptions opt;
  primitives::parse_sources(o.sources, opt.k1, opt.k2);
  opt.full_body = o.full_body;
  const bool tty = isatty(2);
  opt.progress = [tty](const std::string& stage, double f) {
    static std::string last;
    if (tty) {
      std::fprintf(stderr, "\r  %-24s [%-20s] %3.0f%%", stage.c_str(), std::string(static_cast<int>(20 * f), '#').c_str(), 100 * f);
      if (f >= 1) std::fprintf(stderr, "\n");
    } else if (stage != last || f >= 1) {
      static const auto t0 = std::chrono::steady_clock::now();
      if (f >= 1)
        std::fprintf(stderr, "  %s: done (%.1f s)\n", stage.c_str(),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    last = stage;
  };
  std::uint64_t hash = 0;
  std::vector<demos::JointLimit> limits;
  if (!o.model.empty()) {
    const auto info = primitives::read_model_table_file(o.model);
    hash = info.hash;
    limits = info.limits;
  } else {
    std::fprintf(stderr, "warning: no --model: the table carries model hash 0; a controller with a model loaded refuses it\n");
    limits = demos::load_joint_limits(o.urdf.empty() ? source_path("sim/robot/hrp2.urdf") : o.urdf);
  }
  const std::string& dir = o.demos;
  std::vector<demos::Trial> trials;
  {
    auto t = demos::read_trials(dir, opt.min_trials);
    trials = std::move(t);
  }
  std::fprintf(stderr, "walkreach train: %zu trials from %s, sources %d+%d%s\n", trials.size(), dir.c_str(), opt.k1,
               opt.k2, opt.full_body ? ", full body" : "");
  const auto res = primitives::train(trials, limits, hash, opt);
  host::write_file_atomic(o.out, res.table);
  if (!o.summary.empty()) host::write_json(o.summary, res.summary);
  const auto& dm = res.demixing;
  std::printf("primitive table %s: %zu bytes, model hash %016" PRIx64 ", %.2f s\n", o.out.c_str(),
              res.table.size(), hash, res.seconds);
  std::printf("  Q anechoic  action1 %.4f  action2 %.4f  action3 %.4f\n", dm.Q[0], dm.Q[1], dm.Q[2]);
  std::printf("  Q PCA       action1 %.4f  action2 %.4f  action3 %.4f  (same number of components)\n", dm.Q_pca[0],
              dm.Q_pca[1], dm.Q_pca[2]);
  if (!o.plots.empty()) {
    // Fig. 4 and Fig. 5: Q against the number of sources for 3+2, 4+3, 5+4, and the sources.
    const std::string& pd = o.plots;
    ::mkdir(pd.c_str(), 0755);
    host::CsvWriter q(pd + "/q_vs_sources.csv", {"config", "total_sources", "action", "q_anechoic", "q_pca"});
    const auto data = primitives::preprocess(trials, opt);
    for (auto [k1, k2] : {std::pair{3, 2}, std::pair{4, 3}, std::pair{5, 4}}) {
      primitives::TrainOptions po = opt;
      po.k1 = k1, po.k2 = k2;
      po.progress = nullptr;
      const auto d = (k1 == opt.k1 && k2 == opt.k2) ? dm : primitives::demix(data, po);
      for (int a = 0; a < 3; ++a) {
        q.cell(std::to_string(k1) + "+" + std::to_string(k2)).cell(1 + (a == 0 ? k1 : k1 + k2)).cell(a + 1);
        q.cells({d.Q[a], d.Q_pca[a]}).end_row();
      }
      std::fprintf(stderr, "  %d+%d: Q anechoic %.4f %.4f %.4f | PCA %.4f %.4f %.4f\n", k1, k2, d.Q[0], d.Q[1], d.Q[2],
                   d.Q_pca[0], d.Q_pca[1], d.Q_pca[2]);
    }
    {
      host::CsvWriter pc(pd + "/q_pca_curve.csv", {"components", "action", "q_pca"});
      for (int c = 1; c <= 10; ++c)
        for (int a = 1; a <= 3; ++a) pc.cell(c).cell(a).cell(primitives::pca_q(data, planner::action_at(a - 1), c)).end_row();
    }
    {
      std::vector<std::string> columns = {"t_s"};
      for (int j = 0; j < opt.k1 + opt.k2; ++j) columns.push_back("s" + std::to_string(j + 1));
      columns.push_back("s0");
      host::CsvWriter s(pd + "/sources.csv", columns);
      for (int n = 0; n <= 200; ++n) {
        const double t = dm.period * n / 200;
        s.cell(t);
        for (int j = 0; j < opt.k1 + opt.k2; ++j) s.cell(dm.source(j, t));
        s.cell(std::cos(3.14159265358979323846 * t / dm.period)).end_row();
      }
    }
    q.close();
    run_plot("plot_training.py", pd);
  }
  return 0;
}

struct PlanOptions {
  std::string table, model, out;
  double distance = 0, depth = 0;
  double jump_at = -1, jump_to = 0;  // a goal jump: at this time [s] (< 0: none), to this distance [m]
};

int plan_approach(const PlanOptions& o) {
  const std::string& path = o.table;
  const auto image = host::read_table_file(path);
  std::uint64_t hash = 0;
  if (!o.model.empty()) {
    hash = model_hash_of(o.model);
  } else {  // no model given: accept the table's own claim (host tool, no robot attached)
    tables::TableView v;
    if (v.parse(image.data(), image.size()) == tables::TableStatus::ok) hash = v.header().model_hash;
  }
  static primitives::PrimitiveModel model;
  static primitives::SynthesisData data;
  tables::TableView view;
  tables::TableStatus ts;
  const auto st = primitives::load_primitive_table(image.data(), image.size(), hash, view, model, &ts);
  if (st != primitives::PrimitiveStatus::ok) {
    std::fprintf(stderr, "%s: refused: %s%s%s\n", path.c_str(), primitives::name(st),
                 st == primitives::PrimitiveStatus::table_invalid ? ": " : "",
                 st == primitives::PrimitiveStatus::table_invalid ? tables::describe(ts) : "");
    return 1;
  }
  static planner::PlannerModel planner_model;
  static planner::Plan plan;
  const auto ms = primitives::load_planner_model(model, planner_model);
  if (ms != planner::PlannerStatus::ok) {
    std::fprintf(stderr, "%s: planner model refused: %s\n", path.c_str(), planner::name(ms));
    return 1;
  }
  const planner::PlanGoal goal{o.distance, o.depth};
  const auto gs = planner::plan_goal(planner_model, goal, plan);
  if (gs != planner::PlannerStatus::ok) {
    std::fprintf(stderr, "plan refused: %s\n", planner::name(gs));
    return 1;
  }
  const auto ps = primitives::start_plan(model, plan, data);
  if (ps != primitives::PrimitiveStatus::ok) {
    std::fprintf(stderr, "plan refused: %s\n", primitives::name(ps));
    return 1;
  }
  const double jump_at = o.jump_at;
  const double jump_to = o.jump_to;
  const std::string& dir = o.out;
  ::mkdir(dir.c_str(), 0755);
  std::vector<std::string> columns = {"time_s", "action_index", "action", "v_ref_mps", "omega_ref_radps", "pelvis_x_m"};
  const auto& names = demos::hrp2_joint_names();
  for (int i = 0; i < model.nj; ++i) {
    if (model.joint_index[i] >= names.size())
      throw std::runtime_error("table drives joint index " + std::to_string(model.joint_index[i]) + ", the model has " +
                               std::to_string(names.size()) + " joints");
    columns.push_back(names[model.joint_index[i]]);
  }
  host::CsvWriter csv(dir + "/trajectory.csv", columns);
  const int first_normal = data.plan.normal_steps;
  auto plan_json = [](const planner::Plan& p) {
    host::Json actions = host::Json::array(), footsteps = host::Json::array();
    for (int c = 0; c < p.count; ++c)
      actions.push_back({{"action", static_cast<int>(p.actions[c].action)},
                         {"step_length_m", p.actions[c].step_length},
                         {"start_x_m", p.actions[c].start_x},
                         {"start_s", p.actions[c].start_tick * 0.005}});
    for (int f = 0; f < p.footstep_count; ++f)
      footsteps.push_back({{"side", walkreach::name(p.footsteps[f].side)},
                           {"t_s", p.footsteps[f].time},
                           {"x_m", p.footsteps[f].x},
                           {"y_m", p.footsteps[f].y}});
    return host::Json{{"normal_steps", p.normal_steps}, {"reach_m", p.reach}, {"standoff_m", p.standoff},
                      {"duration_s", p.total_ticks * 0.005}, {"actions", actions}, {"footsteps", footsteps}};
  };
  const host::Json initial_plan = plan_json(data.plan);
  bool jumped = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (!primitives::finished(data)) {
    if (!jumped && jump_at >= 0 && data.tick * 0.005 >= jump_at) {
      jumped = true;
      const auto rs = planner::replan(planner_model, {jump_to, goal.depth}, data.tick, plan);
      if (rs != planner::PlannerStatus::ok) {
        std::fprintf(stderr, "re-plan refused: %s (old plan kept)\n", planner::name(rs));
      } else {
        const auto us = primitives::update_plan(model, plan, data);
        if (us != primitives::PrimitiveStatus::ok)
          std::fprintf(stderr, "re-plan refused: %s (old plan kept)\n", primitives::name(us));
      }
    }
    const double t = data.tick * 0.005;
    const auto ss = primitives::synthesize_tick(model, data);
    if (ss != primitives::PrimitiveStatus::ok) {  // the tick did not advance: the loop would not end
      std::fprintf(stderr, "synthesis stopped at tick %u: %s\n", data.tick, primitives::name(ss));
      return 1;
    }
    csv.cell(t).cell(data.action_index).cell(static_cast<int>(data.plan.actions[data.action_index].action));
    csv.cells({data.v_ref, data.omega_ref, data.pelvis_x});
    for (int i = 0; i < model.nj; ++i) csv.cell(data.q[i]);
    csv.end_row();
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  csv.close();
  host::Json doc;
  doc["goal"] = {{"distance_m", goal.distance}, {"depth_m", goal.depth}};
  if (jumped) doc["jump"] = {{"at_s", jump_at}, {"to_m", jump_to}};
  doc["initial_plan"] = initial_plan;
  doc["plan"] = plan_json(data.plan);
  doc["rate_limited_ticks"] = data.rate_limited_ticks;
  doc["position_limited_ticks"] = data.position_limited_ticks;
  doc["synthesis_us"] = us;
  host::write_json(dir + "/plan.json", doc);
  std::printf("plan: %d normal steps%s, reach %.3f m, %u ticks (%.1f s), synthesized and written in %.0f us\n",
              data.plan.normal_steps, jumped ? (" (" + std::to_string(first_normal) + " before the jump)").c_str() : "",
              data.plan.reach, data.plan.total_ticks, data.plan.total_ticks * 0.005, us);
  run_plot("plot_plan.py", dir);
  return 0;
}

}  // namespace

WALKREACH_COMMAND(train, "train", "learn the primitive table from demonstrations (docs/primitives.md)") {
  auto o = std::make_shared<TrainCommandOptions>();
  app.add_option("--demos", o->demos, "directory of demonstration trials (walkreach demos generate)")->required();
  app.add_option("--sources", o->sources, "sources K1+K2: action 1, then shared by actions 2 and 3");
  app.add_option("--out", o->out, "the primitive table to write")->required();
  app.add_option("--summary", o->summary, "write the training summary here (JSON)");
  auto* model = app.add_option("--model", o->model, "the model table the primitives are bound to (its hash, limits)");
  app.add_option("--urdf", o->urdf, "joint limits from this URDF when no --model is given")->excludes(model);
  app.add_flag("--full-body", o->full_body, "learn all joints, legs included (the naive baseline)");
  app.add_option("--plots", o->plots, "write the Fig. 4 / Fig. 5 CSVs and PNGs into this directory");
  return [o] { return train_table(*o); };
}

WALKREACH_COMMAND(plan, "plan", "synthesize a drawer approach; write DIR/trajectory.csv, plan.json and the plot") {
  auto o = std::make_shared<PlanOptions>();
  app.add_option("--table", o->table, "the primitive table")->required();
  cli::add_number(app, "--distance", o->distance, "distance to the drawer [m]")->required();
  cli::add_number(app, "--depth", o->depth, "depth of the object in the drawer [m]")->required();
  auto* jump_at = cli::add_number(app, "--jump-at", o->jump_at, "the goal jumps at this time [s]");
  auto* jump_to = cli::add_number(app, "--jump-to", o->jump_to, "the goal jumps to this distance [m]");
  jump_at->needs(jump_to);
  jump_to->needs(jump_at);
  app.add_option("--model", o->model, "check the table against this model table (default: trust its hash)");
  app.add_option("--out", o->out, "the directory to write")->required();
  return [o] { return plan_approach(*o); };
}
