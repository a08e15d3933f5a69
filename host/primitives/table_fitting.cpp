// train(): after the demixing (demixing.cpp), fits what the primitive table holds: the SVR
// source maps, LWLR memories, pelvis profiles and planner regression, and writes the table.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <libsvm/svm.h>

#include "firmware/primitives/primitive_model.hpp"
#include "host/common/table_file.hpp"
#include "host/primitives/training.hpp"

namespace walkreach::primitives {
namespace {

constexpr double kPi = 3.14159265358979323846;

void quiet(const char*) {}

// Catmull-Rom periodic, as the firmware evaluates the phase table.
double table_interp(const std::vector<double>& t, double u) {
  const int P = static_cast<int>(t.size());
  u -= std::floor(u / P) * P;
  int i = static_cast<int>(u);
  const double f = u - i;
  i %= P;
  const double p0 = t[(i + P - 1) % P], p1 = t[i], p2 = t[(i + 1) % P], p3 = t[(i + 2) % P];
  return p1 + 0.5 * f * (p2 - p0 + f * (2 * p0 - 5 * p1 + 4 * p2 - p3 + f * (3 * (p1 - p2) + p3 - p0)));
}

// eps-SVR with an RBF kernel (LIBSVM) from the oscillator state (x, y) to the source value,
// trained on the limit cycle and on radii 0.9 / 1.1 so the map holds while oscillators
// relax toward the cycle (Sec. 3.3.2). Then baked into the phase table.
SourceFit fit_source_gamma(const Demixing& dm, int j, int phase_size, double gamma) {
  SourceFit fit;
  constexpr int M = 128;
  const double radii[3] = {0.9, 1.0, 1.1};
  std::vector<svm_node> nodes(3 * M * 3);
  std::vector<svm_node*> rows(3 * M);
  std::vector<double> y(3 * M);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < M; ++k) {
      const int idx = r * M + k;
      const double th = 2 * kPi * k / M;
      svm_node* n = &nodes[3 * idx];
      n[0] = {1, radii[r] * std::cos(th)};
      n[1] = {2, radii[r] * std::sin(th)};
      n[2] = {-1, 0};
      rows[idx] = n;
      y[idx] = dm.source(j, dm.period * k / M);
    }
  svm_problem prob;
  prob.l = 3 * M;
  prob.y = y.data();
  prob.x = rows.data();
  svm_parameter par{};
  par.svm_type = EPSILON_SVR;
  par.kernel_type = RBF;
  par.gamma = gamma;  // [1/state units^2]
  par.C = 100.0;
  par.p = 0.004;   // epsilon [source units; sources have unit power]
  par.eps = 1e-3;  // stopping tolerance
  par.cache_size = 50;
  par.shrinking = 1;
  svm_set_print_string_function(&quiet);
  svm_model* model = svm_train(&prob, &par);
  fit.support_vectors = model->l;
  fit.gamma = gamma;
  auto predict = [&](double x, double yy) {
    svm_node n[3] = {{1, x}, {2, yy}, {-1, 0}};
    return svm_predict(model, n);
  };
  fit.table.resize(phase_size);
  for (int k = 0; k < phase_size; ++k) {
    const double th = 2 * kPi * k / phase_size;
    fit.table[k] = predict(std::cos(th), std::sin(th));
  }
  double se = 0;
  constexpr int K = 2048;
  for (int k = 0; k < K; ++k) {
    const double th = 2 * kPi * k / K;
    const double truth = dm.source(j, dm.period * k / K);
    const double s = predict(std::cos(th), std::sin(th));
    se += (s - truth) * (s - truth);
    fit.fit_max = std::max(fit.fit_max, std::abs(s - truth));
    fit.bake_max = std::max(fit.bake_max, std::abs(table_interp(fit.table, double(k) * phase_size / K) - s));
    for (double r : {0.95, 1.05})
      fit.offcycle_max = std::max(fit.offcycle_max, std::abs(predict(r * std::cos(th), r * std::sin(th)) - truth));
  }
  fit.fit_rms = std::sqrt(se / K);
  svm_free_and_destroy_model(&model);
  return fit;
}

// The kernel width follows the source's bandwidth: a few widths, the best on-cycle fit.
SourceFit fit_source(const Demixing& dm, int j, int phase_size) {
  SourceFit best;
  best.fit_max = 1e300;
  for (double gamma : {8.0, 24.0, 64.0, 160.0}) {
    SourceFit f = fit_source_gamma(dm, j, phase_size, gamma);
    if (f.fit_max < best.fit_max) best = f;
    if (best.fit_max < 0.006) break;
  }
  return best;
}


}  // namespace

TrainResult train(const std::vector<demos::Trial>& trials, const std::vector<demos::JointLimit>& limits,
                  std::uint64_t model_hash, const TrainOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  TrainResult res;
  if (o.k1 < 1 || o.k2 < 0 || o.k1 + o.k2 + 1 > capacity::kMaxSources)
    throw std::invalid_argument("source counts exceed the firmware capacity");
  if (o.phase_size > capacity::kMaxPhaseTableSize || o.pelvis_size > capacity::kMaxPelvisProfileSize)
    throw std::invalid_argument("table sizes exceed the firmware capacity");
  if (std::lround(o.period / 0.005) * 0.005 != o.period && std::abs(std::lround(o.period / 0.005) * 0.005 - o.period) > 1e-12)
    throw std::invalid_argument("period must be a whole number of 5 ms ticks");
  if (o.progress) o.progress("preprocessing", 0);
  res.data = preprocess(trials, o);
  const Dataset& ds = res.data;
  const int nj = static_cast<int>(ds.joints.size());
  if (nj > capacity::kMaxJoints) throw std::invalid_argument("too many joints");
  res.demixing = demix(ds, o);
  const Demixing& dm = res.demixing;
  const int J = o.k1 + o.k2;
  for (int j = 0; j < J; ++j) {
    res.sources.push_back(fit_source(dm, j, o.phase_size));
    if (o.progress) o.progress("SVR source maps", double(j + 1) / J);
  }

  host::TableBuilder tb;
  const int Pp = o.pelvis_size;
  // LWLR memories: action 1 -> [step length], 2 -> [step length], 3 -> [reach, depth].
  std::vector<int> memory[3];
  for (std::size_t e = 0; e < ds.instances.size(); ++e) memory[planner::index(ds.instances[e].action)].push_back(static_cast<int>(e));
  // Bytes of the weights per action; shrink the action-1 memory (evenly) if the table would not fit.
  auto weight_bytes = [&](int a, std::size_t n) { return n * nj * (2 + (a == 0 ? o.k1 : J)) * 8; };
  std::size_t budget = capacity::kMaxTableBytes - 24 * 1024 - J * o.phase_size * 8;
  std::size_t max1 = capacity::kMaxTrainingExamples;
  while (max1 > 8 && weight_bytes(0, std::min(max1, memory[0].size())) + weight_bytes(1, memory[1].size()) +
                             weight_bytes(2, memory[2].size()) > budget)
    max1 -= 4;
  for (int a = 0; a < 3; ++a) {
    const std::size_t cap = a == 0 ? max1 : capacity::kMaxTrainingExamples;
    if (memory[a].size() > cap) {
      std::vector<int> keep;
      for (std::size_t k = 0; k < cap; ++k) keep.push_back(memory[a][k * memory[a].size() / cap]);
      memory[a] = keep;
    }
  }
  std::uint32_t header[kHdrFieldCount] = {};
  header[kHdrJoints] = nj;
  header[kHdrSources] = J;
  header[kHdrSourcesAction1] = o.k1;
  header[kHdrSourcesExtra] = o.k2;
  header[kHdrPhaseTableSize] = o.phase_size;
  header[kHdrPelvisProfileSize] = Pp;
  header[kHdrFullBody] = o.full_body;
  for (int a = 0; a < 3; ++a) {
    header[kHdrLwlrCount + a] = static_cast<std::uint32_t>(memory[a].size());
    header[kHdrLwlrParams + a] = a == 2 ? 2 : 1;
  }
  tb.add_u32(kSecHeader, std::vector<std::uint32_t>(header, header + kHdrFieldCount));
  std::vector<std::uint32_t> jidx(ds.joints.begin(), ds.joints.end());
  tb.add_u32(kSecJointIndex, jidx);
  std::vector<double> lim;
  for (int j : ds.joints) lim.insert(lim.end(), {limits[j].lower, limits[j].upper, limits[j].velocity});
  tb.add_f64(kSecJointLimits, lim, 3);
  tb.add_f64(kSecTiming, {o.period, 2.0, 0.4, 0.0});
  std::vector<double> phase;
  for (const auto& s : res.sources) phase.insert(phase.end(), s.table.begin(), s.table.end());
  tb.add_f64(kSecPhaseTable, phase, o.phase_size);
  const double w0 = 2 * kPi / o.period;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> dl;
    for (int i = 0; i < nj; ++i)
      for (int j = 0; j < dm.tau[a].cols(); ++j) dl.push_back(w0 * dm.tau[a](i, j));  // rotation angle [rad]
    tb.add_f64(static_cast<std::uint16_t>(kSecDelays + a), dl, static_cast<std::uint32_t>(dm.tau[a].cols()));
    const int P = a == 2 ? 2 : 1;
    std::vector<double> X, Y;
    for (int e : memory[a]) {
      const Instance& in = ds.instances[e];
      const Example& ex = ds.examples[in.example];
      if (a == 2) X.insert(X.end(), {ex.reach, ex.depth});
      else X.push_back(in.step_length);
      for (int i = 0; i < nj; ++i)
        for (int w = 0; w < dm.W[e].cols(); ++w) Y.push_back(dm.W[e](i, w));
    }
    tb.add_f64(static_cast<std::uint16_t>(kSecLwlrParams + a), X, P);
    tb.add_f64(static_cast<std::uint16_t>(kSecLwlrWeights + a), Y, static_cast<std::uint32_t>(nj * (2 + dm.tau[a].cols())));
    std::vector<double> bw(P);
    for (int k = 0; k < P; ++k) {
      double m = 0, s = 0;
      const int n = static_cast<int>(memory[a].size());
      for (int e = 0; e < n; ++e) m += X[e * P + k];
      m /= n;
      for (int e = 0; e < n; ++e) s += (X[e * P + k] - m) * (X[e * P + k] - m);
      bw[k] = std::max(1e-3, 0.5 * std::sqrt(s / n));
    }
    tb.add_f64(static_cast<std::uint16_t>(kSecLwlrBandwidth + a), bw);
    // Pelvis profiles: forward speed regressed per sample on the step lengths,
    // v(u) = L_prev prev(u) + L this(u) (action 1: this only; action 3: prev only), and
    // the mean yaw rate.
    std::vector<double> sp(Pp, 0.0), spp(Pp, 0.0), yr(Pp, 0.0);
    {
      std::vector<int> ids;
      for (std::size_t e = 0; e < ds.instances.size(); ++e)
        if (planner::index(ds.instances[e].action) == a) ids.push_back(static_cast<int>(e));
      const int N = ds.samples;
      const double h = o.period / N;
      Eigen::MatrixXd A(ids.size(), 2);
      Eigen::MatrixXd V(ids.size(), Pp);
      for (std::size_t r = 0; r < ids.size(); ++r) {
        const Instance& in = ds.instances[ids[r]];
        const Example& ex = ds.examples[in.example];
        const auto pos = std::find(ex.instances.begin(), ex.instances.end(), ids[r]) - ex.instances.begin();
        const double lprev = pos > 0 ? ds.instances[ex.instances[pos - 1]].step_length : in.step_length;
        A(r, 0) = a == 0 ? 0.0 : lprev;
        A(r, 1) = a == 2 ? 0.0 : in.step_length;
        for (int k = 0; k < Pp; ++k) {
          const double x = double(k) * N / (Pp - 1);
          const int i = std::min(static_cast<int>(x), N - 1);
          const double f = x - i;
          V(r, k) = in.speed(i) + f * (in.speed(i + 1) - in.speed(i));
          const int i0 = std::max(0, i - 1), i1 = std::min(N, i + 1);
          yr[k] += (in.yaw(i1) - in.yaw(i0)) / ((i1 - i0) * h) / ids.size();
        }
      }
      const Eigen::Matrix2d G = A.transpose() * A + 1e-9 * Eigen::Matrix2d::Identity();
      const Eigen::MatrixXd coef = G.ldlt().solve(A.transpose() * V);  // 2 x Pp
      for (int k = 0; k < Pp; ++k) spp[k] = coef(0, k), sp[k] = coef(1, k);
    }
    tb.add_f64(static_cast<std::uint16_t>(kSecPelvisSpeedPrev + a), spp);
    tb.add_f64(static_cast<std::uint16_t>(kSecPelvisSpeed + a), sp);
    tb.add_f64(static_cast<std::uint16_t>(kSecPelvisYawRate + a), yr);
  }
  // Step planner: reach = r0 + r_d depth + r_s L2 by least squares over the examples.
  {
    Eigen::MatrixXd A(ds.examples.size(), 3);
    Eigen::VectorXd b(ds.examples.size());
    std::vector<double> l1, l2;
    double pull = 0;
    for (std::size_t e = 0; e < ds.examples.size(); ++e) {
      const Example& ex = ds.examples[e];
      double L2 = 0;
      for (int i : ex.instances) {
        if (ds.instances[i].action == planner::Action::shortened_step) L2 = ds.instances[i].step_length;
        if (ds.instances[i].action == planner::Action::normal_step) l1.push_back(ds.instances[i].step_length);
      }
      l2.push_back(L2);
      A.row(e) << 1, ex.depth, L2;
      b(e) = ex.reach;
      pull += ex.pull;
    }
    pull /= ds.examples.size();
    const Eigen::Vector3d r = (A.transpose() * A).ldlt().solve(A.transpose() * b);
    auto stats = [](const std::vector<double>& v, double& mean, double& sd, double& lo, double& hi) {
      mean = 0;
      for (double x : v) mean += x;
      mean /= v.size();
      sd = 0;
      for (double x : v) sd += (x - mean) * (x - mean);
      sd = std::sqrt(sd / v.size());
      lo = *std::min_element(v.begin(), v.end());
      hi = *std::max_element(v.begin(), v.end());
    };
    double m1, s1, lo1, hi1, m2, s2, lo2, hi2;
    stats(l1, m1, s1, lo1, hi1);
    stats(l2, m2, s2, lo2, hi2);
    double* p = res.planner;
    p[planner::kPlnReach0] = r(0);
    p[planner::kPlnReachDepth] = r(1);
    p[planner::kPlnReachStep] = r(2);
    p[planner::kPlnDrawerPull] = pull;
    p[planner::kPlnL1Nominal] = m1;
    // Step ranges from the training data (Sec. 3.3.2), widened so that goals outside the
    // training distances remain plannable; normal steps capped by the 0.5 m/s pelvis speed.
    p[planner::kPlnL1Min] = 0.75 * lo1;
    p[planner::kPlnL1Max] = std::min(1.1 * hi1, o.max_speed * o.period * 0.9);
    p[planner::kPlnL2Nominal] = m2;
    p[planner::kPlnL2Min] = std::max(0.05, 0.6 * lo2);
    p[planner::kPlnL2Max] = std::min(1.1 * hi2, p[planner::kPlnL1Max]);
    p[planner::kPlnL1Sigma] = std::max(s1, 0.01);
    p[planner::kPlnL2Sigma] = std::max(s2, 2.0 * std::max(s1, 0.01));  // the shortened step absorbs most
    tb.add_f64(kSecPlanner, std::vector<double>(p, p + planner::kPlnFieldCount));
  }
  char label[32];
  std::snprintf(label, sizeof label, "primitives %d+%d%s", o.k1, o.k2, o.full_body ? " full" : "");
  res.table = tb.finish(tables::TableKind::primitives, kPrimitiveTableVersion, model_hash, label);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  host::Json& js = res.summary;
  auto per_action = [](const double* q) {
    return host::Json{{"action1", q[0]}, {"action2", q[1]}, {"action3", q[2]}};
  };
  js["sources"] = std::to_string(o.k1) + "+" + std::to_string(o.k2);
  js["full_body"] = o.full_body;
  js["examples"] = ds.examples.size();
  js["instances"] = ds.instances.size();
  js["joints"] = nj;
  js["Q_anechoic"] = per_action(dm.Q);
  js["Q_pca"] = per_action(dm.Q_pca);
  js["Q_pca_temporal"] = per_action(dm.Q_pca_temporal);
  js["pca_components"] = {1 + o.k1, 1 + J, 1 + J};
  double bake = 0;
  host::Json svr = host::Json::array();
  for (int j = 0; j < J; ++j) {
    const auto& s = res.sources[j];
    bake = std::max(bake, s.bake_max);
    svr.push_back({{"source", j + 1}, {"gamma", s.gamma}, {"support_vectors", s.support_vectors},
                   {"fit_rms", s.fit_rms}, {"fit_max", s.fit_max}, {"offcycle_max", s.offcycle_max},
                   {"bake_max", s.bake_max}});
  }
  js["svr"] = svr;
  js["bake_error_max"] = bake;
  js["phase_table_size"] = o.phase_size;
  js["lwlr_memory"] = {memory[0].size(), memory[1].size(), memory[2].size()};
  js["planner"] = {{"reach0_m", res.planner[0]}, {"reach_per_depth", res.planner[1]},
                   {"reach_per_step_m", res.planner[2]}, {"l1_nominal_m", res.planner[4]},
                   {"l2_nominal_m", res.planner[7]}, {"drawer_pull_m", res.planner[3]}};
  js["table_bytes"] = res.table.size();
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(model_hash));
  js["model_hash"] = hash;
  js["training_seconds"] = res.seconds;
  return res;
}

}  // namespace walkreach::primitives
