// Benchmarks of the walking pattern generator (budgets: README "Performance"):
//   QpSolve/walkreach      warm-started solve of the WPG QPs of a closed-loop walking
//                          sequence (the previous tick's active set): median, max
//   QpSolveCold/walkreach  the same QPs from an empty active set
//   WpgTick/walkreach      whole tick (QP build + solve + state/swing update)
// Each solve / tick is timed on its own (manual time). Every QP (tick) of the sequence is
// run several times; per QP the fastest run is kept, which removes preemption by other
// processes on this shared 2-core machine, and the counters give the median and the
// maximum of those over the sequence in microseconds (max_raw_us: the slowest single run,
// preemption included). The QPs are recorded once by running the
// WPG with jrl-walkgen weights (alpha 1, beta 1e-6, gamma 1e-5).
//
// Peer in the same run: Debian 12 packages no C/C++ QP solver (no eiquadprog, qpOASES,
// OSQP); it packages r-cran-quadprog, whose shared object holds the original Fortran
// Goldfarb-Idnani code of Turlach & Weingessel (qpgen2, the ancestor of eiquadprog). It is
// loaded with dlopen when installed (toolchain/install-deps.sh) and solves the same QPs
// in general form:
//   QpSolveGeneral/walkreach   our solve() on (H, g, A, b): Cholesky + D = A L^-T + solve
//   QpSolveCold/quadprog       qpgen2 from scratch (factorizes H)
//   QpSolveFactored/quadprog   qpgen2 with R^-1 of H precomputed (ierr = 1)
#include <benchmark/benchmark.h>

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Cholesky>

#include "firmware/wpg/wpg.hpp"
#include "tests/wpg/walk_reference.hpp"

namespace {

using namespace walkreach;
using namespace walkreach::wpg;
using Clock = std::chrono::steady_clock;

struct Recorded {
  WpgQpSolver::LeastDistance problem;
  std::vector<int> warm;
};

const WpgModel& model() {
  static WpgModel m;
  static bool done = false;
  if (!done) {
    if (init_model(WpgConfig{}, m) != Status::ok) std::abort();  // the default configuration
    done = true;
  }
  return m;
}

// A closed-loop walking sequence of 2200 ticks (11 s); every 4th QP recorded (550).
const std::vector<std::unique_ptr<Recorded>>& recorded() {
  static std::vector<std::unique_ptr<Recorded>> qps;
  if (!qps.empty()) return qps;
  static WpgData d;
  if (init(model(), d) != Status::ok) std::abort();
  request_start(d);
  WpgOutput o;
  for (int k = 0; k < 2200; ++k) {
    // a fallback tick is no error here: o.qp_status below picks the QPs to record
    static_cast<void>(tick(model(), d, testing::benchmark_walk_reference(k * 0.005), o));
    if (k % 4 == 0 && o.qp_status == qp::QpStatus::ok) {
      auto r = std::make_unique<Recorded>();
      r->problem = d.solver.least_distance();
      r->warm.assign(d.warm_rows, d.warm_rows + d.warm_count);
      qps.push_back(std::move(r));
    }
  }
  return qps;
}

// ---- general-form QPs for the peer comparison --------------------------------------------
using GeneralQp = qp::DenseQpProblem<kQpVariables, kQpConstraints>;
struct RecordedGeneral {
  GeneralQp qp;
  Eigen::Matrix<double, kQpVariables, 1> x;  // the WPG's solution
};

const std::vector<std::unique_ptr<RecordedGeneral>>& recorded_general() {
  static std::vector<std::unique_ptr<RecordedGeneral>> qps;
  if (!qps.empty()) return qps;
  static WpgData d;
  if (init(model(), d) != Status::ok) std::abort();
  request_start(d);
  WpgOutput o;
  for (int k = 0; k < 2200; ++k) {
    // a fallback tick is no error here: o.qp_status below picks the QPs to record
    static_cast<void>(tick(model(), d, testing::benchmark_walk_reference(k * 0.005), o));
    if (k % 8 == 0 && o.qp_status == qp::QpStatus::ok) {
      auto r = std::make_unique<RecordedGeneral>();
      assemble_qp(d, r->qp);
      r->x = d.solution;
      qps.push_back(std::move(r));
    }
  }
  return qps;
}

// qpgen2(dmat, dvec, fddmat, n, sol, lagr, crval, amat, bvec, fdamat, q, meq, iact, nact,
//        iter, work, ierr): min -d'x + 1/2 x'Dx s.t. A'x >= b0 (first meq equalities).
using Qpgen2 = void (*)(double*, double*, int*, int*, double*, double*, double*, double*, double*, int*, int*,
                        int*, int*, int*, int*, double*, int*);
Qpgen2 quadprog() {
  static Qpgen2 fn = [] {
    void* h = dlopen("/usr/lib/R/site-library/quadprog/libs/quadprog.so", RTLD_NOW | RTLD_LOCAL);
    return h ? reinterpret_cast<Qpgen2>(dlsym(h, "qpgen2_")) : nullptr;
  }();
  return fn;
}

struct QuadprogInput {
  std::vector<double> D, Rinv, d, A, b;
  int n = 0, q = 0, meq = 0;
};
QuadprogInput to_quadprog(const GeneralQp& p) {
  QuadprogInput in;
  in.n = p.n;
  in.q = p.m;
  in.meq = p.n_eq;
  in.D.resize(p.n * p.n);
  in.d.resize(p.n);
  in.A.resize(p.n * p.m);
  in.b.resize(p.m);
  for (int j = 0; j < p.n; ++j) {
    in.d[j] = -p.g(j);
    for (int i = 0; i < p.n; ++i) in.D[i + j * p.n] = p.H(i, j);  // column-major
  }
  for (int c = 0; c < p.m; ++c) {  // A x <= b  <=>  (-A) x >= -b, one column per row
    in.b[c] = -p.b(c);
    for (int i = 0; i < p.n; ++i) in.A[i + c * p.n] = -p.A(c, i);
  }
  // R^-1 with H = R'R (R upper triangular), column-major, for ierr = 1.
  const Eigen::MatrixXd H = p.H.topLeftCorner(p.n, p.n);
  const Eigen::MatrixXd R = H.llt().matrixU();
  const Eigen::MatrixXd Rinv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p.n, p.n));
  in.Rinv.assign(Rinv.data(), Rinv.data() + p.n * p.n);
  return in;
}

void report(benchmark::State& state, std::vector<double> best, double raw_max) {
  std::sort(best.begin(), best.end());
  state.counters["median_us"] = best[best.size() / 2];
  state.counters["p99_us"] = best[static_cast<size_t>(0.99 * (best.size() - 1))];
  state.counters["max_us"] = best.back();
  state.counters["max_raw_us"] = raw_max;
}

void solve_sequence(benchmark::State& state, bool warm) {
  const auto& qps = recorded();
  static WpgQpSolver solver;
  std::vector<double> best(qps.size(), 1e30);
  double raw_max = 0.0;
  int iterations_max = 0;
  size_t i = 0;
  for (auto _ : state) {
    const Recorded& r = *qps[i % qps.size()];
    solver.least_distance() = r.problem;
    if (warm) solver.set_active_set(r.warm.data(), static_cast<int>(r.warm.size()));
    const auto t0 = Clock::now();
    const qp::QpStatus st = solver.solve_least_distance(warm);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(st);
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    best[i % qps.size()] = std::min(best[i % qps.size()], 1e6 * s);
    raw_max = std::max(raw_max, 1e6 * s);
    iterations_max = std::max(iterations_max, solver.iterations());
    ++i;
  }
  report(state, best, raw_max);
  state.counters["qp_iterations_max"] = iterations_max;
  state.counters["qps"] = static_cast<double>(qps.size());
}

void QpSolveGeneral(benchmark::State& state) {
  const auto& qps = recorded_general();
  static qp::DenseQpSolver<kQpVariables, kQpConstraints> solver;
  std::vector<double> best(qps.size(), 1e30);
  double raw_max = 0.0, max_dx = 0.0;
  size_t i = 0;
  for (auto _ : state) {
    const RecordedGeneral& r = *qps[i % qps.size()];
    const auto t0 = Clock::now();
    const qp::QpStatus st = solver.solve(r.qp, false);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(st);
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    best[i % qps.size()] = std::min(best[i % qps.size()], 1e6 * s);
    raw_max = std::max(raw_max, 1e6 * s);
    max_dx = std::max(max_dx, (solver.x().head(r.qp.n) - r.x.head(r.qp.n)).lpNorm<Eigen::Infinity>());
    ++i;
  }
  report(state, best, raw_max);
  state.counters["max_dx_vs_wpg"] = max_dx;
}

void quadprog_sequence(benchmark::State& state, bool factored) {
  Qpgen2 qpgen2 = quadprog();
  if (!qpgen2) {
    state.SkipWithError("r-cran-quadprog not installed (toolchain/install-deps.sh)");
    return;
  }
  const auto& qps = recorded_general();
  std::vector<QuadprogInput> inputs;
  for (const auto& r : qps) inputs.push_back(to_quadprog(r->qp));
  std::vector<double> best(qps.size(), 1e30);
  double raw_max = 0.0, max_dx = 0.0;
  int failures = 0;
  size_t i = 0;
  std::vector<double> D, d, A, b, sol, lagr, work;
  std::vector<int> iact;
  for (auto _ : state) {
    const QuadprogInput& in = inputs[i % inputs.size()];
    D = factored ? in.Rinv : in.D;  // both are overwritten by qpgen2
    d = in.d;
    A = in.A;
    b = in.b;
    int n = in.n, q = in.q, meq = in.meq, fdd = in.n, fda = in.n;
    const int r = std::min(n, q);
    sol.assign(n, 0.0);
    lagr.assign(q, 0.0);
    work.assign(2 * n + r * (r + 5) / 2 + 2 * q + 1, 0.0);
    iact.assign(q, 0);
    int nact = 0, iter[2] = {0, 0}, ierr = factored ? 1 : 0;
    double crval = 0.0;
    const auto t0 = Clock::now();
    qpgen2(D.data(), d.data(), &fdd, &n, sol.data(), lagr.data(), &crval, A.data(), b.data(), &fda, &q, &meq,
           iact.data(), &nact, iter, work.data(), &ierr);
    const auto t1 = Clock::now();
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    best[i % inputs.size()] = std::min(best[i % inputs.size()], 1e6 * s);
    raw_max = std::max(raw_max, 1e6 * s);
    if (ierr != 0) ++failures;
    const auto& ref = qps[i % qps.size()]->x;
    for (int k = 0; k < n; ++k) max_dx = std::max(max_dx, std::fabs(sol[k] - ref(k)));
    ++i;
  }
  report(state, best, raw_max);
  state.counters["max_dx_vs_wpg"] = max_dx;
  state.counters["failures"] = failures;
}
void QuadprogCold(benchmark::State& state) { quadprog_sequence(state, false); }
void QuadprogFactored(benchmark::State& state) { quadprog_sequence(state, true); }

void QpSolve(benchmark::State& state) { solve_sequence(state, true); }
void QpSolveCold(benchmark::State& state) { solve_sequence(state, false); }

void WpgTick(benchmark::State& state) {
  static WpgData d;
  constexpr int kTicks = 2200;
  std::vector<double> best(kTicks, 1e30);
  double raw_max = 0.0;
  int k = 0;
  double hessian_hits = 0.0, hessian_misses = 0.0;  // of the walks, the Hessian cache's
  if (init(model(), d) != Status::ok) std::abort();
  request_start(d);
  WpgOutput o;
  for (auto _ : state) {
    if (k == kTicks) {
      hessian_hits += static_cast<double>(d.hessian_cache.hits);
      hessian_misses += static_cast<double>(d.hessian_cache.misses);
      if (init(model(), d) != Status::ok) std::abort();
      request_start(d);
      k = 0;
    }
    const WpgInput in = testing::benchmark_walk_reference(k * 0.005);
    const auto t0 = Clock::now();
    const WpgStatus st = tick(model(), d, in, o);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(st);
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    best[k] = std::min(best[k], 1e6 * s);
    raw_max = std::max(raw_max, 1e6 * s);
    ++k;
  }
  report(state, best, raw_max);
  hessian_hits += static_cast<double>(d.hessian_cache.hits);
  hessian_misses += static_cast<double>(d.hessian_cache.misses);
  state.counters["hessian_hit_rate"] = hessian_hits / (hessian_hits + hessian_misses);
}

}  // namespace

BENCHMARK(QpSolve)->Name("QpSolve/walkreach")->UseManualTime()->Iterations(5 * 550);
BENCHMARK(QpSolveCold)->Name("QpSolveCold/walkreach")->UseManualTime()->Iterations(5 * 550);
BENCHMARK(QpSolveGeneral)->Name("QpSolveGeneral/walkreach")->UseManualTime()->Iterations(5 * 275);
BENCHMARK(QuadprogCold)->Name("QpSolveCold/quadprog")->UseManualTime()->Iterations(5 * 275);
BENCHMARK(QuadprogFactored)->Name("QpSolveFactored/quadprog")->UseManualTime()->Iterations(5 * 275);
BENCHMARK(WpgTick)->Name("WpgTick/walkreach")->UseManualTime()->Iterations(5 * 2200);

BENCHMARK_MAIN();
