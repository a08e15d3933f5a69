// Host training of the primitives (docs/primitives.md): preprocessing (Sec. 3.2), anechoic
// demixing with shared delays and step-wise regression (Sec. 3.3.1; Omlor & Giese 2011, in
// the Fourier domain where a delay is a phase factor), PCA for comparison (Fig. 4), SVR
// maps from oscillator state to source value (LIBSVM), LWLR memories, step-planner
// regression, and the primitive table (firmware/primitives/primitive_model.hpp).
#pragma once

#include <complex>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "firmware/planner/plan.hpp"
#include "host/common/json_file.hpp"
#include "host/demos/demo_format.hpp"
#include "host/demos/generator.hpp"

namespace walkreach::primitives {

struct TrainOptions {
  int k1 = 4, k2 = 3;          // "4+3": periodic sources of action 1, extra for actions 2-3
  bool full_body = false;      // mix all 30 joints (naive baseline, Sec. 4.5)
  int samples = 160;           // per action after resampling to `period`
  double period = 1.6;         // [s] normalized action duration (Sec. 3.2)
  int harmonics = 24;          // Fourier harmonics of a periodic source
  int iterations = 40;         // alternating least squares sweeps per stage
  int phase_size = 512;        // baked SVR table samples
  int pelvis_size = 64;
  double max_speed = 0.5;      // [m/s] HRP-2 pelvis speed cap
  double yaw_keep = 0.5;       // pelvis yaw scale; the rest goes to the chest yaw
  std::vector<double> speed_scales{0.8, 0.92, 1.2};
  int min_trials = 3;
  std::function<void(const std::string& stage, double fraction)> progress;  // may be empty
};

// One action instance, resampled to `samples` points over [0, period).
struct Instance {
  int example = 0;
  planner::Action action = planner::Action::normal_step;
  double step_length = 0;   // [m] pelvis advance
  Eigen::MatrixXd q;        // joints x samples [rad]
  Eigen::VectorXd q_end;    // [rad] posture at t = period (first sample of the next action)
  Eigen::VectorXd speed;    // [m/s] forward pelvis speed, samples + 1 points (end included)
  Eigen::VectorXd yaw;      // [rad] pelvis yaw after compensation, samples + 1 points
};

struct Example {
  int trial = 0;
  double scale = 1;        // forward-speed scaling
  double depth = 0, distance = 0, reach = 0, pull = 0;  // [m]
  std::vector<int> instances;
};

struct Dataset {
  std::vector<int> joints;            // model joint indices mixed
  std::vector<std::string> names;
  std::vector<Example> examples;
  std::vector<Instance> instances;
  int samples = 0;
  double period = 1.6;
};

// Throws demos::DemoError naming the file for bad content.
Dataset preprocess(const std::vector<demos::Trial>& trials, const TrainOptions& options);

struct Demixing {
  int k1 = 0, k2 = 0, harmonics = 0;
  double period = 1.6;
  Eigen::MatrixXcd C;           // sources x harmonics: s_j(t) = 2 Re sum_k C_jk exp(i k w t)
  Eigen::MatrixXd tau[3];       // joints x J_a delays [s], shared by all instances of action a
  std::vector<Eigen::MatrixXd> W;  // per instance: joints x (2 + J_a): m, w_0, w_1..
  double Q[3] = {0, 0, 0};      // explained variance per action (anechoic, shared delays)
  double Q_pca[3] = {0, 0, 0};  // PCA with the same number of components (1 + J_a)
  double Q_pca_temporal[3] = {0, 0, 0};  // temporal PCA, per-signal weights (see pca_temporal_q)
  double source(int j, double t) const;  // [s]
  mutable std::vector<Eigen::MatrixXd> shifted[3];  // cache: per joint, samples x J_a
};

Demixing demix(const Dataset& data, const TrainOptions& options);
// Explained variance Q = 1 - SSE / SST, SST about the per-joint mean of the action.
double explained_variance(const std::vector<Eigen::MatrixXd>& x, const std::vector<Eigen::MatrixXd>& xhat);
// PCA in joint space (instantaneous mixing, Safonova et al. 2004): the Fig. 4 comparison.
double pca_q(const Dataset& data, planner::Action action, int components);
// PCA of the time courses with per-signal weights and means (a stronger baseline).
double pca_temporal_q(const Dataset& data, planner::Action action, int components);
// Model reconstruction of an instance (joints x samples).
Eigen::MatrixXd reconstruct(const Demixing& dm, const Dataset& data, int instance);

struct SourceFit {
  int support_vectors = 0;
  double gamma = 0;                   // RBF kernel parameter chosen
  double fit_rms = 0, fit_max = 0;    // SVR vs learned source, on the unit circle
  double bake_max = 0;                // phase table vs SVR (the bake error)
  double offcycle_max = 0;            // SVR at radius 0.95 / 1.05 vs source
  std::vector<double> table;          // baked samples
};

struct TrainResult {
  Dataset data;
  Demixing demixing;
  std::vector<SourceFit> sources;
  std::vector<std::uint8_t> table;
  double planner[16] = {};
  double seconds = 0;
  host::Json summary;  // the --summary file (docs/primitives.md)
};

TrainResult train(const std::vector<demos::Trial>& trials, const std::vector<demos::JointLimit>& limits,
                  std::uint64_t model_hash, const TrainOptions& options);

// "3+2" -> (3, 2); throws std::invalid_argument.
void parse_sources(const std::string& text, int& k1, int& k2);

}  // namespace walkreach::primitives
