// Preprocessing (paper Sec. 3.2) and anechoic demixing with shared delays (Sec. 3.3.1), and
// PCA for the comparison of Fig. 4; table_fitting.cpp fits the rest of the table.
#include "host/primitives/training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <libsvm/svm.h>

#include "firmware/primitives/primitive_model.hpp"
#include "host/common/table_file.hpp"

namespace walkreach::primitives {
namespace {

constexpr double kPi = 3.14159265358979323846;
using cd = std::complex<double>;

void progress(const TrainOptions& o, const std::string& stage, double f) {
  if (o.progress) o.progress(stage, f);
}

double interp(const std::vector<double>& t, const std::vector<double>& v, double x) {
  if (x <= t.front()) return v.front();
  if (x >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - t.begin()) - 1;
  const double f = (x - t[i]) / (t[i + 1] - t[i]);
  return v[i] + f * (v[i + 1] - v[i]);
}

}  // namespace

void parse_sources(const std::string& text, int& k1, int& k2) {
  const auto plus = text.find('+');
  if (plus == std::string::npos) throw std::invalid_argument("--sources must look like 4+3");
  k1 = std::stoi(text.substr(0, plus));
  k2 = std::stoi(text.substr(plus + 1));
  if (k1 < 1 || k2 < 0 || k1 + k2 + 1 > capacity::kMaxSources)
    throw std::invalid_argument("--sources " + text + ": need 1 <= k1, 0 <= k2, k1 + k2 + 1 <= " +
                                std::to_string(capacity::kMaxSources));
}

// ---- preprocessing (Sec. 3.2) -----------------------------------------------------------
Dataset preprocess(const std::vector<demos::Trial>& trials, const TrainOptions& o) {
  if (static_cast<int>(trials.size()) < o.min_trials)
    throw demos::DemoError("too few trials: " + std::to_string(trials.size()) + ", need at least " +
                           std::to_string(o.min_trials));
  Dataset ds;
  ds.samples = o.samples;
  ds.period = o.period;
  const auto& names = demos::hrp2_joint_names();
  if (o.full_body)
    for (int j = 0; j < 30; ++j) ds.joints.push_back(j);
  else
    ds.joints = demos::upper_body_joints();
  for (int j : ds.joints) ds.names.push_back(names[j]);
  const int nj = static_cast<int>(ds.joints.size());
  const int N = o.samples;
  const int chest_yaw = static_cast<int>(std::find(ds.joints.begin(), ds.joints.end(), 12) - ds.joints.begin());

  for (std::size_t tr = 0; tr < trials.size(); ++tr) {
    const demos::Trial& t = trials[tr];
    const std::string file = t.meta.count("file") ? t.meta.at("file") : "trial " + std::to_string(tr);
    std::vector<int> col(nj);
    for (int i = 0; i < nj; ++i) {
      col[i] = t.column(ds.names[i]);
      if (col[i] < 0) throw demos::DemoError(file + ": missing column '" + ds.names[i] + "' (needed by this mode)");
    }
    const double depth = t.meta_number("object_depth_m");
    const double distance = t.meta_number("start_distance_m");
    const double pull = t.meta.count("drawer_pull_m") ? t.meta_number("drawer_pull_m") : 0.2;
    // Segment boundaries [first sample, end time).
    std::vector<std::size_t> starts;
    for (std::size_t s = 0; s < t.time.size(); ++s)
      if (s == 0 || t.segment[s] != t.segment[s - 1]) starts.push_back(s);
    const double final_x = t.pelvis_x.back();
    const double standoff = distance - final_x;
    const double reach = t.meta.count("reach_distance_m") ? t.meta_number("reach_distance_m") : standoff + depth - pull;
    std::vector<double> tx(t.time.size());
    for (std::size_t s = 0; s < tx.size(); ++s) tx[s] = t.time[s];
    for (double scale : o.speed_scales) {
      Example ex;
      ex.trial = static_cast<int>(tr);
      ex.scale = scale;
      ex.depth = depth;
      ex.reach = reach;
      ex.pull = pull;
      const int e = static_cast<int>(ds.examples.size());
      std::vector<Instance> inst;
      double vmax = 0;
      for (std::size_t g = 0; g < starts.size(); ++g) {
        const double t0 = t.time[starts[g]];
        const double t1 = g + 1 < starts.size() ? t.time[starts[g + 1]] : t.time.back();
        if (t1 - t0 < 0.2) throw demos::DemoError(file + ": segment " + std::to_string(g) + " shorter than 0.2 s");
        Instance in;
        in.example = e;
        in.action = planner::action_at(t.action[starts[g]] - 1);  // demonstrations number them 1..3
        in.q.resize(nj, N);
        in.q_end.resize(nj);
        in.speed.resize(N + 1);
        in.yaw.resize(N + 1);
        std::vector<double> xs(N + 1);
        for (int n = 0; n <= N; ++n) {
          const double tt = t0 + (t1 - t0) * n / N;  // resample to the normalized duration
          auto it = std::upper_bound(tx.begin(), tx.end(), tt);
          std::size_t i = it == tx.begin() ? 0 : static_cast<std::size_t>(it - tx.begin()) - 1;
          if (i + 1 >= tx.size()) i = tx.size() - 2;
          const double f = std::clamp((tt - tx[i]) / (tx[i + 1] - tx[i]), 0.0, 1.0);
          auto at = [&](const std::vector<double>& v) { return v[i] + f * (v[i + 1] - v[i]); };
          xs[n] = scale * at(t.pelvis_x);
          const double yaw = at(t.pelvis_yaw);
          in.yaw(n) = o.yaw_keep * yaw;
          for (int j = 0; j < nj; ++j) {
            const double a = t.joints[i][col[j]], b = t.joints[i + 1][col[j]];
            const double v = a + f * (b - a) + (j == chest_yaw ? (1 - o.yaw_keep) * yaw : 0.0);
            if (n < N) in.q(j, n) = v;
            else in.q_end(j) = v;
          }
        }
        const double h = o.period / N;
        for (int n = 0; n <= N; ++n) {  // central differences over +-40 ms (mocap noise)
          const int a = std::max(0, n - 4), b = std::min(N, n + 4);
          in.speed(n) = (xs[b] - xs[a]) / ((b - a) * h);
          vmax = std::max(vmax, in.speed(n));
        }
        in.step_length = xs[N] - xs[0];
        inst.push_back(std::move(in));
      }
      // Pelvis speed cap: rescale the pelvis trajectory of the whole example (Sec. 3.2).
      const double cap = vmax > o.max_speed ? o.max_speed / vmax : 1.0;
      double travel = 0;
      for (auto& in : inst) {
        in.speed *= cap;
        in.step_length *= cap;
        travel += in.step_length;
      }
      ex.distance = travel + standoff;
      for (auto& in : inst) {
        ex.instances.push_back(static_cast<int>(ds.instances.size()));
        ds.instances.push_back(std::move(in));
      }
      ds.examples.push_back(ex);
    }
  }
  return ds;
}

// ---- anechoic demixing --------------------------------------------------------------------
double Demixing::source(int j, double t) const {
  const double w = 2 * kPi / period;
  double v = 0;
  for (int k = 0; k < harmonics; ++k) v += 2.0 * std::real(C(j, k) * std::exp(cd(0, w * (k + 1) * t)));
  return v;
}

namespace {

struct Group {  // instances of one action, sharing delays
  planner::Action action;
  std::vector<int> inst;
  std::vector<Eigen::MatrixXcd> X;  // per instance: joints x H
  Eigen::MatrixXd tau;              // joints x J
  std::vector<Eigen::MatrixXd> w;   // per instance: joints x J
};

Eigen::MatrixXcd phase(double w, int H, double tau) {
  Eigen::MatrixXcd p(1, H);
  for (int k = 0; k < H; ++k) p(0, k) = std::exp(cd(0, -w * (k + 1) * tau));
  return p;
}

void weight_step(Group& g, const Eigen::MatrixXcd& C, int J, double w0) {
  const int H = static_cast<int>(C.cols());
  const int nj = static_cast<int>(g.tau.rows());
  for (int i = 0; i < nj; ++i) {
    Eigen::MatrixXcd A(H, J);
    for (int j = 0; j < J; ++j)
      for (int k = 0; k < H; ++k) A(k, j) = std::exp(cd(0, -w0 * (k + 1) * g.tau(i, j))) * C(j, k);
    const Eigen::MatrixXd G = (A.adjoint() * A).real() + 1e-9 * Eigen::MatrixXd::Identity(J, J);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(G);
    for (std::size_t e = 0; e < g.inst.size(); ++e) {
      const Eigen::VectorXcd x = g.X[e].row(i).transpose();
      g.w[e].row(i).head(J) = ldlt.solve((A.adjoint() * x).real()).transpose();  // the first J sources (stage 2 starts with k1 of k1 + k2)
    }
  }
}

void delay_step(Group& g, const Eigen::MatrixXcd& C, int J, double w0, double period) {
  const int H = static_cast<int>(C.cols());
  const int nj = static_cast<int>(g.tau.rows());
  constexpr int kGrid = 256;
  // exp(-i k w tau_s) on the delay grid, computed once
  static thread_local Eigen::MatrixXcd grid;
  static thread_local double grid_key = 0;
  if (grid.rows() != kGrid || grid.cols() != H || grid_key != w0 * period) {
    grid.resize(kGrid, H);
    for (int s = 0; s < kGrid; ++s)
      for (int k = 0; k < H; ++k) grid(s, k) = std::exp(cd(0, -w0 * (k + 1) * period * s / kGrid));
    grid_key = w0 * period;
  }
  for (int i = 0; i < nj; ++i) {
    // full model spectrum per instance for this joint
    Eigen::MatrixXcd E(J, H);  // exp(-i k w tau_ij) C_jk
    for (int j = 0; j < J; ++j)
      for (int k = 0; k < H; ++k) E(j, k) = std::exp(cd(0, -w0 * (k + 1) * g.tau(i, j))) * C(j, k);
    std::vector<Eigen::RowVectorXcd> R(g.inst.size());
    for (std::size_t e = 0; e < g.inst.size(); ++e) R[e] = g.X[e].row(i) - g.w[e].row(i).head(J).cast<cd>() * E;
    for (int j = 0; j < J; ++j) {
      Eigen::VectorXcd B = Eigen::VectorXcd::Zero(H);
      for (std::size_t e = 0; e < g.inst.size(); ++e) {
        const double w = g.w[e](i, j);
        for (int k = 0; k < H; ++k) B(k) += C(j, k) * w * std::conj(R[e](k) + w * E(j, k));
      }
      // maximize f(tau) = Re sum_k B_k exp(-i k w tau): grid, then parabolic refinement
      auto f = [&](double tau) {
        double v = 0;
        for (int k = 0; k < H; ++k) v += std::real(B(k) * std::exp(cd(0, -w0 * (k + 1) * tau)));
        return v;
      };
      const Eigen::VectorXd fg = (grid * B).real();
      int best = 0;
      const double fb = fg.maxCoeff(&best);
      const double h = period / kGrid;
      const double tb = period * best / kGrid;
      const double fm = f(tb - h), fp = f(tb + h);
      const double den = fm - 2 * fb + fp;
      double t = tb;
      if (den < 0) t = tb + 0.5 * h * (fm - fp) / den;
      t = std::fmod(t + period, period);
      // update residuals for the new delay of source j
      const double old = g.tau(i, j);
      g.tau(i, j) = t;
      if (t != old) {
        Eigen::RowVectorXcd En(H);
        for (int k = 0; k < H; ++k) En(k) = std::exp(cd(0, -w0 * (k + 1) * t)) * C(j, k);
        for (std::size_t e = 0; e < g.inst.size(); ++e) R[e] -= g.w[e](i, j) * (En - E.row(j));
        E.row(j) = En;
      }
    }
  }
}

void source_step(std::vector<Group>& groups, Eigen::MatrixXcd& C, int first_learn, int J, double w0) {
  const int H = static_cast<int>(C.cols());
  const int L = J - first_learn;
  if (L <= 0) return;
  for (int k = 0; k < H; ++k) {
    Eigen::MatrixXcd G = Eigen::MatrixXcd::Zero(L, L);
    Eigen::VectorXcd b = Eigen::VectorXcd::Zero(L);
    for (auto& g : groups) {
      const int nj = static_cast<int>(g.tau.rows());
      for (std::size_t e = 0; e < g.inst.size(); ++e)
        for (int i = 0; i < nj; ++i) {
          cd y = g.X[e](i, k);
          for (int j = 0; j < first_learn; ++j)
            y -= g.w[e](i, j) * std::exp(cd(0, -w0 * (k + 1) * g.tau(i, j))) * C(j, k);
          Eigen::VectorXcd a(L);
          for (int j = 0; j < L; ++j)
            a(j) = g.w[e](i, first_learn + j) * std::exp(cd(0, -w0 * (k + 1) * g.tau(i, first_learn + j)));
          G += a.conjugate() * a.transpose();
          b += a.conjugate() * y;
        }
    }
    G += 1e-9 * Eigen::MatrixXcd::Identity(L, L);
    const Eigen::VectorXcd c = G.ldlt().solve(b);
    for (int j = 0; j < L; ++j) C(first_learn + j, k) = c(j);
  }
  // unit power: mean of s_j^2 over a period = 2 sum_k |C_jk|^2
  for (int j = first_learn; j < J; ++j) {
    const double p = std::sqrt(2.0 * C.row(j).squaredNorm());
    if (p > 1e-12) C.row(j) /= p;
  }
}

// Initial sources: leading right singular vectors of the stacked residual spectra.
void init_sources(std::vector<Group>& groups, Eigen::MatrixXcd& C, int first, int J) {
  if (J <= first) return;
  const int H = static_cast<int>(C.cols());
  int rows = 0;
  for (auto& g : groups) rows += static_cast<int>(g.inst.size() * g.tau.rows());
  Eigen::MatrixXcd M(rows, H);
  int r = 0;
  const double w0 = 1;  // only used for phase of fixed sources: not needed (weights already fit)
  (void)w0;
  for (auto& g : groups)
    for (std::size_t e = 0; e < g.inst.size(); ++e) M.middleRows(r, g.tau.rows()) = g.X[e], r += g.tau.rows();
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M, Eigen::ComputeThinV);
  for (int j = first; j < J; ++j) C.row(j) = svd.matrixV().col(j - first).conjugate().transpose() / std::sqrt(2.0);
}

}  // namespace

// Sources shifted by the delays of action a, joint i, sampled at t_n = n T / N: N x J_a.
// Delays are shared by all instances of an action, so this is computed once per joint.
static Eigen::MatrixXd shifted_sources(const Demixing& dm, int a, int i, int N) {
  const int J = static_cast<int>(dm.tau[a].cols());
  Eigen::MatrixXd S(N, J);
  const double w = 2 * kPi / dm.period;
  for (int j = 0; j < J; ++j) {
    Eigen::VectorXcd c(dm.harmonics);
    for (int k = 0; k < dm.harmonics; ++k) c(k) = dm.C(j, k) * std::exp(cd(0, -w * (k + 1) * dm.tau[a](i, j)));
    for (int n = 0; n < N; ++n) {
      double v = 0;
      const double t = dm.period * n / N;
      for (int k = 0; k < dm.harmonics; ++k) v += 2.0 * std::real(c(k) * std::exp(cd(0, w * (k + 1) * t)));
      S(n, j) = v;
    }
  }
  return S;
}

Eigen::MatrixXd reconstruct(const Demixing& dm, const Dataset& ds, int instance) {
  const Instance& in = ds.instances[instance];
  const Eigen::MatrixXd& W = dm.W[instance];
  const int a = planner::index(in.action);
  const int nj = static_cast<int>(in.q.rows()), N = static_cast<int>(in.q.cols());
  if (static_cast<int>(dm.shifted[a].size()) != nj) {
    dm.shifted[a].clear();
    for (int i = 0; i < nj; ++i) dm.shifted[a].push_back(shifted_sources(dm, a, i, N));
  }
  Eigen::MatrixXd out(nj, N);
  for (int i = 0; i < nj; ++i) {
    const Eigen::MatrixXd& S = dm.shifted[a][i];
    for (int n = 0; n < N; ++n)
      out(i, n) = W(i, 0) + W(i, 1) * std::cos(kPi * n / N) + S.row(n).dot(W.row(i).tail(S.cols()));
  }
  return out;
}

double explained_variance(const std::vector<Eigen::MatrixXd>& x, const std::vector<Eigen::MatrixXd>& xhat) {
  if (x.empty()) return 0;
  const int nj = static_cast<int>(x[0].rows());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(nj);
  double count = 0;
  for (const auto& m : x) mean += m.rowwise().sum(), count += m.cols();
  mean /= count;
  double sse = 0, sst = 0;
  for (std::size_t e = 0; e < x.size(); ++e) {
    sse += (x[e] - xhat[e]).squaredNorm();
    sst += (x[e].colwise() - mean).squaredNorm();
  }
  return sst > 0 ? 1.0 - sse / sst : 1.0;
}

// PCA as used for trajectory representation (Safonova et al. 2004, cited in Sec. 3.3.1):
// instantaneous mixing x(t) = m + U a(t), the components U joint-space directions shared
// by all instances, the time courses a(t) free per instance.
double pca_q(const Dataset& ds, planner::Action action, int components) {
  std::vector<Eigen::MatrixXd> x, xh;
  for (const auto& in : ds.instances)
    if (in.action == action) x.push_back(in.q);
  if (x.empty()) return 0;
  const int nj = static_cast<int>(x[0].rows()), N = static_cast<int>(x[0].cols());
  Eigen::MatrixXd M(nj, static_cast<int>(x.size()) * N);
  for (std::size_t e = 0; e < x.size(); ++e) M.middleCols(e * N, N) = x[e];
  const Eigen::VectorXd mean = M.rowwise().mean();
  const Eigen::MatrixXd Z = M.colwise() - mean;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Z * Z.transpose());
  const int c = std::min(components, nj);
  const Eigen::MatrixXd U = eig.eigenvectors().rightCols(c);
  const Eigen::MatrixXd Mh = (U * (U.transpose() * Z)).colwise() + mean;
  for (std::size_t e = 0; e < x.size(); ++e) xh.push_back(Mh.middleCols(e * N, N));
  return explained_variance(x, xh);
}

// PCA of the time courses instead (temporal components shared, weights and means free per
// instance and joint): the anechoic model without delays but with per-instance freedom.
double pca_temporal_q(const Dataset& ds, planner::Action action, int components) {
  std::vector<Eigen::MatrixXd> x, xh;
  for (const auto& in : ds.instances)
    if (in.action == action) x.push_back(in.q);
  if (x.empty()) return 0;
  const int nj = static_cast<int>(x[0].rows()), N = static_cast<int>(x[0].cols());
  Eigen::MatrixXd M(static_cast<int>(x.size()) * nj, N);
  for (std::size_t e = 0; e < x.size(); ++e) M.middleRows(e * nj, nj) = x[e];
  const Eigen::VectorXd rowmean = M.rowwise().mean();
  const Eigen::MatrixXd Z = M.colwise() - rowmean;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Z.transpose() * Z);
  const int c = std::min(components, N);
  const Eigen::MatrixXd V = eig.eigenvectors().rightCols(c);
  const Eigen::MatrixXd Mh = ((Z * V) * V.transpose()).colwise() + rowmean;
  for (std::size_t e = 0; e < x.size(); ++e) xh.push_back(Mh.middleRows(e * nj, nj));
  return explained_variance(x, xh);
}

Demixing demix(const Dataset& ds, const TrainOptions& o) {
  Demixing dm;
  dm.k1 = o.k1;
  dm.k2 = o.k2;
  dm.harmonics = o.harmonics;
  dm.period = ds.period;
  const int H = o.harmonics, N = ds.samples, J = o.k1 + o.k2;
  const int nj = static_cast<int>(ds.joints.size());
  const double w0 = 2 * kPi / ds.period;
  dm.C = Eigen::MatrixXcd::Zero(J, H);
  // Stage 0: the fixed non-periodic source s_0 = cos(pi t / T) carries the change of
  // posture over the action: w_0 = (q(0) - q(T)) / 2 makes the residual periodic (no Gibbs
  // ramps at the action ends, continuity across actions); then the mean.
  std::vector<Eigen::MatrixXd> resid(ds.instances.size());
  std::vector<Eigen::VectorXd> w_s0(ds.instances.size());
  Eigen::RowVectorXd s0(N);
  for (int n = 0; n < N; ++n) s0(n) = std::cos(kPi * n / N);
  for (std::size_t e = 0; e < ds.instances.size(); ++e) {
    const Eigen::MatrixXd& q = ds.instances[e].q;
    w_s0[e] = 0.5 * (q.col(0) - ds.instances[e].q_end);
    Eigen::MatrixXd r = q - w_s0[e] * s0;
    r = r.colwise() - r.rowwise().mean();
    resid[e] = r;
  }
  // Spectra of the residuals: X_k = (1/N) sum_n r(t_n) exp(-i k w t_n), k = 1..H.
  Eigen::MatrixXcd F(N, H);
  for (int n = 0; n < N; ++n)
    for (int k = 0; k < H; ++k) F(n, k) = std::exp(cd(0, -2 * kPi * (k + 1) * n / N)) / double(N);
  std::vector<Group> groups(3);
  for (int a = 0; a < 3; ++a) {
    groups[a].action = planner::action_at(a);
    groups[a].tau = Eigen::MatrixXd::Zero(nj, a == 0 ? o.k1 : J);
  }
  for (std::size_t e = 0; e < ds.instances.size(); ++e) {
    Group& g = groups[planner::index(ds.instances[e].action)];
    g.inst.push_back(static_cast<int>(e));
    g.X.push_back(resid[e].cast<cd>() * F);
    g.w.push_back(Eigen::MatrixXd::Zero(nj, g.tau.cols()));
  }
  for (auto& g : groups)
    if (g.inst.empty()) throw demos::DemoError(std::string("no instance of action ") + planner::name(g.action) + " in the demonstrations");
  // Stage 1: action 1, k1 sources, delays shared across instances.
  {
    std::vector<Group> g1{std::move(groups[0])};
    init_sources(g1, dm.C, 0, o.k1);
    for (int it = 0; it < o.iterations; ++it) {
      weight_step(g1[0], dm.C, o.k1, w0);
      delay_step(g1[0], dm.C, o.k1, w0, ds.period);
      weight_step(g1[0], dm.C, o.k1, w0);
      source_step(g1, dm.C, 0, o.k1, w0);
      progress(o, "demixing action 1", double(it + 1) / o.iterations);
    }
    weight_step(g1[0], dm.C, o.k1, w0);
    groups[0] = std::move(g1[0]);
  }
  // Stage 2: actions 2 and 3 with the action-1 sources fixed plus k2 extra sources.
  {
    std::vector<Group> g23{std::move(groups[1]), std::move(groups[2])};
    for (auto& g : g23) {
      for (int i = 0; i < nj; ++i)
        for (int j = 0; j < o.k1; ++j) g.tau(i, j) = groups[0].tau(i, j);
      for (int it = 0; it < 5; ++it) {
        weight_step(g, dm.C, o.k1, w0);
        delay_step(g, dm.C, o.k1, w0, ds.period);
      }
      weight_step(g, dm.C, o.k1, w0);
    }
    if (o.k2 > 0) {
      // residual spectra after the old sources seed the extra ones
      std::vector<Group> rg = g23;
      for (auto& g : rg)
        for (std::size_t e = 0; e < g.inst.size(); ++e)
          for (int i = 0; i < nj; ++i)
            for (int k = 0; k < H; ++k)
              for (int j = 0; j < o.k1; ++j)
                g.X[e](i, k) -= g.w[e](i, j) * std::exp(cd(0, -w0 * (k + 1) * g.tau(i, j))) * dm.C(j, k);
      init_sources(rg, dm.C, o.k1, J);
    }
    for (int it = 0; it < o.iterations; ++it) {
      for (auto& g : g23) {
        weight_step(g, dm.C, J, w0);
        delay_step(g, dm.C, J, w0, ds.period);
        weight_step(g, dm.C, J, w0);
      }
      source_step(g23, dm.C, o.k1, J, w0);
      progress(o, "demixing actions 2-3", double(it + 1) / o.iterations);
    }
    groups[1] = std::move(g23[0]);
    groups[2] = std::move(g23[1]);
  }
  for (int a = 0; a < 3; ++a) dm.tau[a] = groups[a].tau;
  // Final per-instance weights in the time domain: [1, s_0, s_j(t - tau_ij)].
  dm.W.resize(ds.instances.size());
  for (std::size_t e = 0; e < ds.instances.size(); ++e) {
    const Instance& in = ds.instances[e];
    const int a = planner::index(in.action);
    const int Ja = a == 0 ? o.k1 : J;
    dm.W[e].resize(nj, 2 + Ja);
    if (static_cast<int>(dm.shifted[a].size()) != nj) {
      dm.shifted[a].clear();
      for (int i = 0; i < nj; ++i) dm.shifted[a].push_back(shifted_sources(dm, a, i, N));
    }
    for (int i = 0; i < nj; ++i) {
      // w_0 stays the endpoint value; mean and source weights by least squares
      Eigen::MatrixXd A(N, 1 + Ja);
      A.col(0).setOnes();
      A.rightCols(Ja) = dm.shifted[a][i];
      const Eigen::VectorXd y = in.q.row(i).transpose() - w_s0[e](i) * s0.transpose();
      const Eigen::MatrixXd G = A.transpose() * A + 1e-10 * Eigen::MatrixXd::Identity(1 + Ja, 1 + Ja);
      const Eigen::VectorXd sol = G.ldlt().solve(A.transpose() * y);
      dm.W[e](i, 0) = sol(0);
      dm.W[e](i, 1) = w_s0[e](i);
      dm.W[e].row(i).tail(Ja) = sol.tail(Ja).transpose();
    }
  }
  for (int a = 0; a < 3; ++a) {
    std::vector<Eigen::MatrixXd> x, xh;
    for (std::size_t e = 0; e < ds.instances.size(); ++e)
      if (planner::index(ds.instances[e].action) == a) x.push_back(ds.instances[e].q), xh.push_back(reconstruct(dm, ds, static_cast<int>(e)));
    dm.Q[a] = explained_variance(x, xh);
    dm.Q_pca[a] = pca_q(ds, planner::action_at(a), 1 + (a == 0 ? o.k1 : J));
    dm.Q_pca_temporal[a] = pca_temporal_q(ds, planner::action_at(a), 1 + (a == 0 ? o.k1 : J));
  }
  return dm;
}

}  // namespace walkreach::primitives
