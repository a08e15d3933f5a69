// Trained primitives end to end: demonstrations -> training -> table -> firmware
// synthesis, checked against independent truths: the host reference synthesis, the
// explained-variance definition, PCA, joint limits from the URDF, the planner's geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <utility>
#include <string>
#include <vector>

#include "firmware/planner/planner.hpp"
#include "firmware/primitives/synthesis.hpp"
#include "firmware/tables/table.hpp"
#include "host/demos/demo_format.hpp"
#include "host/demos/generator.hpp"
#include "host/model/urdf_model.hpp"
#include "host/primitives/model_check.hpp"
#include "tests/primitives/synthesis_reference.hpp"
#include "host/primitives/training.hpp"

namespace walkreach::primitives {
namespace {

constexpr double kDt = 0.005;

// The model table of the URDF, as `walkreach model build` makes it.
std::vector<std::uint8_t> model_table(host::RobotDescription robot) {
  return host::build_model_table(robot, "test model");
}
std::string urdf_path() { return std::string(WALKREACH_SOURCE_DIR) + "/sim/robot/hrp2.urdf"; }

struct Trained {
  std::vector<demos::Trial> trials;
  std::vector<demos::JointLimit> limits;
  TrainResult result;
  std::uint64_t hash = 0;
  PrimitiveModel model;
  tables::TableView view;
  planner::PlannerModel planner;
};

Trained& trained() {
  static std::unique_ptr<Trained> t = [] {
    auto p = std::make_unique<Trained>();
    demos::GeneratorOptions g;
    p->trials = demos::generate_demonstrations(g);
    const ModelInfo info = read_model_table(model_table(host::parse_urdf_file(urdf_path())), "hrp2 model");
    p->limits = info.limits;
    p->hash = info.hash;
    // the URDF limits KDL/urdfdom read are the model table's
    const auto urdf_limits = demos::load_joint_limits(g.urdf);
    for (std::size_t j = 0; j < urdf_limits.size(); ++j) {
      EXPECT_DOUBLE_EQ(urdf_limits[j].lower, info.limits[j].lower);
      EXPECT_DOUBLE_EQ(urdf_limits[j].velocity, info.limits[j].velocity);
    }
    TrainOptions o;  // 4+3
    p->result = train(p->trials, p->limits, p->hash, o);
    const auto& img = p->result.table;
    EXPECT_EQ(load_primitive_table(img.data(), img.size(), p->hash, p->view, p->model), PrimitiveStatus::ok);
    EXPECT_EQ(primitives::load_planner_model(p->model, p->planner), planner::PlannerStatus::ok);
    return p;
  }();
  return *t;
}

SynthesisData& scratch() {
  static SynthesisData d;
  return d;
}

planner::Plan& plan_scratch() {
  static planner::Plan p;
  return p;
}

TEST(PrimitivesTraining, thirty_examples_from_ten_trials_with_speed_scaling) {
  const Trained& t = trained();
  EXPECT_EQ(t.trials.size(), 10u);
  EXPECT_EQ(t.result.data.examples.size(), 30u);
  for (const auto& tr : t.trials) {
    EXPECT_GE(tr.meta_number("start_distance_m"), 2.28);
    EXPECT_LE(tr.meta_number("start_distance_m"), 2.92);
    EXPECT_GE(tr.meta_number("object_depth_m"), 0.12 - 1e-9);
    EXPECT_LE(tr.meta_number("object_depth_m"), 0.27 + 1e-9);
  }
  // predictive structure: the shortened step absorbs most of the change in distance
  std::vector<double> l1, l2;
  for (const auto& tr : t.trials) {
    std::string steps = tr.meta.at("step_lengths_m");
    std::vector<double> v;
    for (std::size_t p = 0; p != std::string::npos;) {
      const std::size_t q = steps.find(';', p);
      v.push_back(std::stod(steps.substr(p, q == std::string::npos ? q : q - p)));
      p = q == std::string::npos ? q : q + 1;
    }
    l2.push_back(v.back());
    l1.push_back(v.front());
  }
  auto spread = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
  };
  EXPECT_GT(spread(l2), 2.0 * spread(l1));
  // pelvis speed cap (Sec. 3.2)
  for (const auto& in : t.result.data.instances) EXPECT_LE(in.speed.maxCoeff(), 0.5 + 1e-9);
}

TEST(PrimitivesTraining, table_within_capacity_and_budget) {
  const Trained& t = trained();
  EXPECT_LE(t.result.table.size(), capacity::kMaxTableBytes);
  EXPECT_EQ(t.view.header().model_hash, t.hash);
  EXPECT_EQ(t.model.nj, 18);
  EXPECT_EQ(t.model.sources, 7);
}

// Independent PCA reference: explained variance of the best rank-c approximation of the
// centred joint-space data = sum of its c largest squared singular values over the sum of
// all (Eckart-Young), from an SVD rather than the trainer's covariance eigen-decomposition.
double pca_q_by_svd(const Dataset& ds, planner::Action action, int components) {
  std::vector<const Eigen::MatrixXd*> x;
  for (const auto& in : ds.instances)
    if (in.action == action) x.push_back(&in.q);
  const auto nj = x[0]->rows(), n = x[0]->cols();
  Eigen::MatrixXd M(nj, static_cast<Eigen::Index>(x.size()) * n);
  for (std::size_t e = 0; e < x.size(); ++e) M.middleCols(static_cast<Eigen::Index>(e) * n, n) = *x[e];
  const Eigen::MatrixXd Z = M.colwise() - M.rowwise().mean();
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(Z).singularValues();  // descending
  const int c = std::min<int>(components, static_cast<int>(sigma.size()));
  return sigma.head(c).squaredNorm() / sigma.squaredNorm();
}

TEST(PrimitivesTraining, anechoic_beats_pca_at_equal_source_count) {
  const Demixing& dm = trained().result.demixing;
  for (int a = 0; a < 3; ++a) {
    EXPECT_GT(dm.Q[a], dm.Q_pca[a]) << "action " << a + 1;
    EXPECT_NEAR(dm.Q_pca[a], pca_q_by_svd(trained().result.data, planner::action_at(a), 1 + (a == 0 ? dm.k1 : dm.k1 + dm.k2)), 1e-9);
    // Q recomputed here from its definition, on the model's reconstruction
    std::vector<Eigen::MatrixXd> x, xh;
    const Dataset& ds = trained().result.data;
    for (std::size_t e = 0; e < ds.instances.size(); ++e)
      if (planner::index(ds.instances[e].action) == a) {
        x.push_back(ds.instances[e].q);
        xh.push_back(reconstruct(dm, ds, static_cast<int>(e)));
      }
    double sse = 0, sst = 0;
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(x[0].rows());
    double n = 0;
    for (auto& m : x) mean += m.rowwise().sum(), n += m.cols();
    mean /= n;
    for (std::size_t e = 0; e < x.size(); ++e)
      for (int i = 0; i < x[e].rows(); ++i)
        for (int k = 0; k < x[e].cols(); ++k) {
          sse += std::pow(x[e](i, k) - xh[e](i, k), 2);
          sst += std::pow(x[e](i, k) - mean(i), 2);
        }
    EXPECT_NEAR(1 - sse / sst, dm.Q[a], 1e-12);
  }
}

// Fig. 4 at the other source counts, 3+2 and 5+4 (demixing only).
TEST(PrimitivesTraining, anechoic_beats_pca_at_3_plus_2_and_5_plus_4) {
  const Dataset& ds = trained().result.data;
  for (auto [k1, k2] : {std::pair{3, 2}, std::pair{5, 4}}) {
    TrainOptions o;
    o.k1 = k1;
    o.k2 = k2;
    const Demixing dm = demix(ds, o);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(dm.Q[a], dm.Q_pca[a]) << k1 << "+" << k2 << " action " << a + 1;
      EXPECT_NEAR(dm.Q_pca[a], pca_q_by_svd(ds, planner::action_at(a), 1 + (a == 0 ? k1 : k1 + k2)), 1e-9);
    }
  }
}

TEST(PrimitivesTraining, svr_fits_sources_and_bake_is_no_less_accurate) {
  for (const auto& s : trained().result.sources) {
    EXPECT_LT(s.fit_max, 0.02);
    EXPECT_LT(s.bake_max, 0.25 * s.fit_max + 1e-4);
  }
}

TEST(PrimitivesSynthesis, firmware_equals_host_reference) {
  const Trained& t = trained();
  SynthesisData& d = scratch();
  planner::Plan& plan = plan_scratch();
  for (double D : {1.6, 2.5, 3.7}) {
    ASSERT_EQ(planner::plan_goal(t.planner, {D, 0.2}, plan), planner::PlannerStatus::ok);
    ASSERT_EQ(start_plan(t.model, plan, d), PrimitiveStatus::ok);
    const ReferenceTrajectory ref = reference_synthesis(t.model, d.plan);
    ASSERT_EQ(ref.q.size(), d.plan.total_ticks);
    double worst = 0;
    for (std::uint32_t k = 0; k < d.plan.total_ticks; ++k) {
      ASSERT_EQ(synthesize_tick(t.model, d), PrimitiveStatus::ok);
      for (int i = 0; i < t.model.nj; ++i) worst = std::max(worst, std::abs(d.q[i] - ref.q[k][i]));
      worst = std::max(worst, std::abs(d.v_ref - ref.v_ref[k]));
      worst = std::max(worst, std::abs(d.omega_ref - ref.omega_ref[k]));
    }
    EXPECT_LT(worst, 1e-9) << "distance " << D;
  }
}

// Training examples re-synthesized from their own step lengths (LWLR + oscillators +
// baked sources + blending) against the resampled demonstrations.
TEST(PrimitivesSynthesis, training_examples_reconstructed_with_q_above_095) {
  const Trained& t = trained();
  const Dataset& ds = t.result.data;
  SynthesisData& d = scratch();
  planner::Plan& plan = plan_scratch();
  const int tpa = static_cast<int>(std::lround(t.model.period / kDt));
  std::vector<Eigen::MatrixXd> x, xh;
  for (const Example& ex : ds.examples) {
    std::vector<double> normal;
    double l2 = 0;
    for (int i : ex.instances) {
      if (ds.instances[i].action == planner::Action::normal_step) normal.push_back(ds.instances[i].step_length);
      if (ds.instances[i].action == planner::Action::shortened_step) l2 = ds.instances[i].step_length;
    }
    ASSERT_EQ(planner::plan_steps(t.planner, normal.data(), static_cast<int>(normal.size()), l2, ex.depth, plan),
              planner::PlannerStatus::ok);
    ASSERT_EQ(start_plan(t.model, plan, d), PrimitiveStatus::ok);
    // the reach the planner regression gives must be close to the demonstrated one
    EXPECT_NEAR(d.plan.reach, ex.reach, 0.03);
    std::vector<std::vector<double>> q;
    while (!finished(d)) {
      EXPECT_EQ(synthesize_tick(t.model, d), PrimitiveStatus::ok);
      q.emplace_back(d.q, d.q + t.model.nj);
    }
    for (std::size_t s = 0; s < ex.instances.size(); ++s) {
      const Instance& in = ds.instances[ex.instances[s]];
      Eigen::MatrixXd m(t.model.nj, ds.samples);
      for (int n = 0; n < ds.samples; ++n) {
        const int tick = static_cast<int>(s) * tpa + n * tpa / ds.samples;
        for (int i = 0; i < t.model.nj; ++i) m(i, n) = q[tick][i];
      }
      x.push_back(in.q);
      xh.push_back(m);
    }
  }
  const double Q = explained_variance(x, xh);
  std::printf("[          ] synthesis Q over %zu training actions: %.4f\n", x.size(), Q);
  EXPECT_GE(Q, 0.95);
}

// Continuity and limits for goals outside the training set (1.5 m .. 4 m).
TEST(PrimitivesSynthesis, novel_goals_continuous_and_within_limits) {
  const Trained& t = trained();
  SynthesisData& d = scratch();
  planner::Plan& plan = plan_scratch();
  for (double D = 1.5; D <= 4.0 + 1e-9; D += 0.25)
    for (double depth : {0.08, 0.2, 0.32}) {
      ASSERT_EQ(planner::plan_goal(t.planner, {D, depth}, plan), planner::PlannerStatus::ok) << D;
      ASSERT_EQ(start_plan(t.model, plan, d), PrimitiveStatus::ok) << D;
      std::vector<double> prev(t.model.nj);
      bool first = true;
      while (!finished(d)) {
        EXPECT_EQ(synthesize_tick(t.model, d), PrimitiveStatus::ok);
        for (int i = 0; i < t.model.nj; ++i) {
          const int j = static_cast<int>(t.model.joint_index[i]);
          ASSERT_GE(d.q[i], t.limits[j].lower);
          ASSERT_LE(d.q[i], t.limits[j].upper);
          if (!first) ASSERT_LE(std::abs(d.q[i] - prev[i]), t.limits[j].velocity * kDt) << "joint " << j << " D " << D;
          prev[i] = d.q[i];
        }
        first = false;
        ASSERT_LE(d.v_ref, 0.5 + 1e-9);
      }
      // the safety nets never had to act: the synthesis itself is smooth and inside limits
      EXPECT_EQ(d.rate_limited_ticks, 0) << D;
      EXPECT_EQ(d.position_limited_ticks, 0) << D;
      // the pelvis ends where the plan says
      EXPECT_NEAR(d.pelvis_x, D - d.plan.standoff, 0.05) << D;
    }
}

TEST(PrimitivesPlanner, goal_jump_mid_approach_adds_a_step_smoothly) {
  const Trained& t = trained();
  SynthesisData& d = scratch();
  planner::Plan& plan = plan_scratch();
  ASSERT_EQ(planner::plan_goal(t.planner, {2.5, 0.2}, plan), planner::PlannerStatus::ok);
  ASSERT_EQ(start_plan(t.model, plan, d), PrimitiveStatus::ok);
  const int before = d.plan.normal_steps;
  std::vector<double> prev(t.model.nj);
  bool first = true, jumped = false;
  while (!finished(d)) {
    if (!jumped && d.tick * kDt >= 1.0) {
      ASSERT_EQ(planner::replan(t.planner, {3.1, 0.2}, d.tick, plan), planner::PlannerStatus::ok);
      ASSERT_EQ(update_plan(t.model, plan, d), PrimitiveStatus::ok);
      jumped = true;
    }
    EXPECT_EQ(synthesize_tick(t.model, d), PrimitiveStatus::ok);
    for (int i = 0; i < t.model.nj; ++i) {
      if (!first) ASSERT_LE(std::abs(d.q[i] - prev[i]), t.model.vmax[i] * kDt);
      prev[i] = d.q[i];
    }
    first = false;
  }
  EXPECT_GT(d.plan.normal_steps, before);
  EXPECT_EQ(d.rate_limited_ticks, 0);
  EXPECT_NEAR(d.pelvis_x, 3.1 - d.plan.standoff, 0.05);
}

TEST(PrimitivesPlanner, end_state_comfort_reach_nearly_constant) {
  const Trained& t = trained();
  planner::Plan& d = plan_scratch();  // the trained planner alone: reach and steps of each plan
  double rmin = 1e9, rmax = -1e9;
  int nmin = 99, nmax = 0;
  for (double D = 1.8; D <= 3.8 + 1e-9; D += 0.05) {
    ASSERT_EQ(planner::plan_goal(t.planner, {D, 0.2}, d), planner::PlannerStatus::ok);
    rmin = std::min(rmin, d.reach), rmax = std::max(rmax, d.reach);
    nmin = std::min(nmin, d.normal_steps), nmax = std::max(nmax, d.normal_steps);
    // geometry: the steps plus the standoff cover the distance
    double x = 0;
    for (int c = 0; c < d.count; ++c) x += d.actions[c].step_length;
    EXPECT_NEAR(x + d.standoff, D, 1e-9);
  }
  EXPECT_LT(rmax - rmin, 0.1 * 2.0);  // reach varies far less than the 2 m of distance
  EXPECT_GE(nmax - nmin, 3);          // extra normal steps for far goals
  // reach grows with object depth (weak positive correlation, Sec. 4.4 / Fig. 13)
  ASSERT_EQ(planner::plan_goal(t.planner, {2.6, 0.12}, d), planner::PlannerStatus::ok);
  const double r_near = d.reach;
  ASSERT_EQ(planner::plan_goal(t.planner, {2.6, 0.27}, d), planner::PlannerStatus::ok);
  EXPECT_GT(d.reach, r_near);
}

TEST(PrimitivesTable, mismatched_or_corrupt_tables_are_refused) {
  const Trained& t = trained();
  std::vector<std::uint8_t> img = t.result.table;
  static PrimitiveModel m;
  tables::TableView v;
  tables::TableStatus ts;
  EXPECT_EQ(load_primitive_table(img.data(), img.size(), t.hash ^ 1, v, m, &ts), PrimitiveStatus::table_invalid);
  EXPECT_EQ(ts, tables::TableStatus::model_hash_mismatch);
  EXPECT_EQ(m.nj, 0);
  img[img.size() / 2] ^= 0x40;
  EXPECT_EQ(load_primitive_table(img.data(), img.size(), t.hash, v, m, &ts), PrimitiveStatus::table_invalid);
  EXPECT_EQ(ts, tables::TableStatus::crc_mismatch);
  img = t.result.table;
  EXPECT_EQ(load_primitive_table(img.data(), img.size() - 10, t.hash, v, m, &ts), PrimitiveStatus::table_invalid);
  planner::PlannerModel pm;
  EXPECT_EQ(primitives::load_planner_model(m, pm), planner::PlannerStatus::not_ready);
  EXPECT_EQ(planner::plan_goal(pm, {2.5, 0.2}, plan_scratch()), planner::PlannerStatus::not_ready);
  EXPECT_EQ(start_plan(m, plan_scratch(), scratch()), PrimitiveStatus::not_ready);
}

TEST(PrimitivesTraining, full_body_mode_mixes_all_joints) {
  const Trained& t = trained();
  TrainOptions o;
  o.full_body = true;
  o.k1 = 3;
  o.k2 = 2;
  o.iterations = 15;
  const TrainResult r = train(t.trials, t.limits, t.hash, o);
  EXPECT_LE(r.table.size(), capacity::kMaxTableBytes);
  static PrimitiveModel m;
  tables::TableView v;
  ASSERT_EQ(load_primitive_table(r.table.data(), r.table.size(), t.hash, v, m), PrimitiveStatus::ok);
  EXPECT_EQ(m.nj, 30);
  EXPECT_TRUE(m.full_body);
  SynthesisData& d = scratch();
  planner::PlannerModel pm;
  ASSERT_EQ(primitives::load_planner_model(m, pm), planner::PlannerStatus::ok);
  ASSERT_EQ(planner::plan_goal(pm, {2.5, 0.2}, plan_scratch()), planner::PlannerStatus::ok);
  ASSERT_EQ(start_plan(m, plan_scratch(), d), PrimitiveStatus::ok);
  while (!finished(d)) ASSERT_EQ(synthesize_tick(m, d), PrimitiveStatus::ok);
}

// ---- bad demonstrations: clear errors naming the file and line -------------------------
std::string write_demo(const std::string& name, const std::string& body) {
  const std::string dir = ::testing::TempDir() + "/wr_bad_demos_" + name;
  std::string cmd = "mkdir -p " + dir;
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  std::ofstream(dir + "/trial00.csv") << body;
  return dir + "/trial00.csv";
}

std::string good_csv(int drop_column = -1, const std::string& bad_value = "") {
  const auto& names = demos::hrp2_joint_names();
  std::string s = "# walkreach-demo v1\n# start_distance_m=2.5\n# object_depth_m=0.2\n";
  s += "time_s,segment,action,event,pelvis_x_m,pelvis_y_m,pelvis_yaw_rad";
  for (int j = 12; j < 30; ++j)
    if (j != drop_column) s += "," + names[j];
  s += "\n";
  for (int k = 0; k < 30; ++k) {
    const int seg = k / 10;
    s += std::to_string(0.01 * k) + "," + std::to_string(seg) + "," + std::to_string(seg + 1) + ",,0,0,0";
    for (int j = 12; j < 30; ++j)
      if (j != drop_column) s += (k == 17 && j == 20 && !bad_value.empty()) ? "," + bad_value : ",0.1";
    s += "\n";
  }
  return s;
}

TEST(PrimitivesDemos, bad_demonstrations_name_file_and_line) {
  EXPECT_NO_THROW(demos::read_trial_csv(write_demo("ok", good_csv())));
  auto message = [](const std::string& path) {
    try {
      demos::read_trial_csv(path);
    } catch (const demos::DemoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string nan_file = write_demo("nan", good_csv(-1, "nan"));
  const std::string m1 = message(nan_file);
  EXPECT_NE(m1.find(nan_file + ":22:"), std::string::npos) << m1;  // header 4 lines + row 17 + 1
  EXPECT_NE(m1.find("RARM_JOINT4"), std::string::npos) << m1;
  const std::string m2 = message(write_demo("missing", good_csv(16)));
  EXPECT_NE(m2.find("missing column 'RARM_JOINT0'"), std::string::npos) << m2;
  std::string wrong = good_csv();
  wrong.replace(wrong.find("HEAD_JOINT1"), 11, "NECK_JOINT1");
  const std::string m3 = message(write_demo("name", wrong));
  EXPECT_NE(m3.find("'NECK_JOINT1' is not a joint of the HRP-2 model"), std::string::npos) << m3;
  EXPECT_NE(m3.find(":4:"), std::string::npos) << m3;
  // too few trials
  const std::string dir = ::testing::TempDir() + "/wr_bad_demos_ok";
  try {
    demos::read_trials(dir, 3);
    ADD_FAILURE() << "accepted a single trial";
  } catch (const demos::DemoError& e) {
    EXPECT_NE(std::string(e.what()).find("need at least 3"), std::string::npos) << e.what();
  }
}

TEST(PrimitivesDemos, model_whose_joints_do_not_match_is_refused_by_name) {
  host::RobotDescription robot = host::parse_urdf_file(urdf_path());
  for (auto& b : robot.bodies)
    if (b.joint == "HEAD_JOINT1") b.joint = "NECK_PITCH";
  try {
    read_model_table(model_table(robot), "renamed.tbl");
    ADD_FAILURE() << "accepted a model without HEAD_JOINT1";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("renamed.tbl: joint HEAD_JOINT1"), std::string::npos) << e.what();
  }
}

TEST(PrimitivesDemos, csv_round_trip_and_generator_hands_at_targets) {
  const Trained& t = trained();
  const std::string path = ::testing::TempDir() + "/wr_trial_rt.csv";
  demos::write_trial_csv(path, t.trials[3]);
  const demos::Trial back = demos::read_trial_csv(path);
  ASSERT_EQ(back.time.size(), t.trials[3].time.size());
  EXPECT_NEAR(back.joints[100][20], t.trials[3].joints[100][20], 1e-6);
  demos::GeneratorReport rep;
  demos::GeneratorOptions g;
  g.trials = 3;
  demos::generate_demonstrations(g, &rep);
  EXPECT_LT(rep.max_left_hand_error_m, 0.002);
  EXPECT_LT(rep.max_right_hand_error_m, 0.002);
  EXPECT_LE(rep.max_limit_violation_rad, 0.0);
}

}  // namespace
}  // namespace walkreach::primitives
