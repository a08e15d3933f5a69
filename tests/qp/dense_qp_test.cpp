// Dense QP solver (firmware/qp/dense_qp.hpp) checked against the KKT conditions by
// independent code (tests/qp/kkt_check.hpp) on random strictly convex QPs: generic,
// degenerate (duplicated, parallel, weakly active, zero rows, dependent equalities),
// warm-started sequences, and infeasible problems (verified by their Farkas certificate).
#include "firmware/qp/dense_qp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "firmware/common/capacity.hpp"
#include "tests/qp/kkt_check.hpp"

namespace walkreach::qp {
namespace {

using Solver = DenseQpSolver<capacity::kQpMaxVariables, capacity::kQpMaxConstraints>;
using Problem = Solver::Problem;
using testing::PlainQp;

constexpr double kKktTolerance = 1e-8;

struct Rng {
  std::mt19937_64 engine;
  explicit Rng(unsigned seed) : engine(seed) {}
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(engine); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine); }
};

// Random strictly convex QP with a known feasible point x_f: b = A x_f + s, s >= 0, with
// a share of s exactly zero (rows active at x_f) when `degenerate`.
PlainQp random_qp(Rng& rng, int n, int m, int n_eq, bool degenerate) {
  PlainQp p;
  p.n = n;
  p.m = m;
  p.n_eq = n_eq;
  p.H.assign(n * n, 0.0);
  std::vector<double> R(n * n);
  for (double& r : R) r = rng.normal();
  const double shift = std::pow(10.0, rng.uniform(-3.0, 0.5));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double s = 0.0;
      for (int k = 0; k < n; ++k) s += R[i * n + k] * R[j * n + k];
      p.H[i * n + j] = s / n + (i == j ? shift : 0.0);
    }
  }
  p.g.resize(n);
  for (double& v : p.g) v = 3.0 * rng.normal();
  std::vector<double> xf(n);
  for (double& v : xf) v = rng.normal();
  p.A.assign(m * n, 0.0);
  p.b.assign(m, 0.0);
  for (int i = 0; i < m; ++i) {
    double ax = 0.0;
    for (int j = 0; j < n; ++j) {
      p.A[i * n + j] = rng.normal();
      ax += p.A[i * n + j] * xf[j];
    }
    const bool tight = i < n_eq || (degenerate && rng.uniform(0.0, 1.0) < 0.3);
    p.b[i] = ax + (tight ? 0.0 : rng.uniform(0.0, 2.0));
  }
  if (degenerate && m > n_eq + 2) {
    // Duplicated rows, positively scaled copies, convex combinations (weakly active), a zero row.
    const int extra = rng.integer(1, 4);
    for (int e = 0; e < extra; ++e) {
      const int i = rng.integer(n_eq, m - 1), j = rng.integer(n_eq, m - 1), k = rng.integer(n_eq, m - 1);
      const int kind = rng.integer(0, 3);
      for (int c = 0; c < n; ++c) {
        if (kind == 0) p.A[k * n + c] = p.A[i * n + c];
        if (kind == 1) p.A[k * n + c] = 2.5 * p.A[i * n + c];
        if (kind == 2) p.A[k * n + c] = 0.5 * (p.A[i * n + c] + p.A[j * n + c]);
        if (kind == 3) p.A[k * n + c] = 0.0;
      }
      if (kind == 0) p.b[k] = p.b[i];
      if (kind == 1) p.b[k] = 2.5 * p.b[i];
      if (kind == 2) p.b[k] = 0.5 * (p.b[i] + p.b[j]);
      if (kind == 3) p.b[k] = rng.uniform(0.0, 1.0);
    }
  }
  if (degenerate && n_eq >= 2) {
    // A consistent, linearly dependent equality: copy of equality 0.
    for (int c = 0; c < n; ++c) p.A[1 * n + c] = p.A[0 * n + c];
    p.b[1] = p.b[0];
  }
  return p;
}

void load(const PlainQp& p, Problem& out) {
  out.n = p.n;
  out.m = p.m;
  out.n_eq = p.n_eq;
  for (int i = 0; i < p.n; ++i) {
    out.g(i) = p.g[i];
    for (int j = 0; j < p.n; ++j) out.H(i, j) = p.h(i, j);
  }
  for (int i = 0; i < p.m; ++i) {
    out.b(i) = p.b[i];
    for (int j = 0; j < p.n; ++j) out.A(i, j) = p.a(i, j);
  }
}

testing::KktResiduals residuals(const PlainQp& p, const Solver& s) {
  std::vector<double> x(p.n), lambda(p.m);
  for (int i = 0; i < p.n; ++i) x[i] = s.x()(i);
  for (int i = 0; i < p.m; ++i) lambda[i] = s.lambda()(i);
  return testing::kkt_residuals(p, x, lambda);
}

struct Worst {
  testing::KktResiduals r;
  void add(const testing::KktResiduals& k) {
    r.stationarity = std::max(r.stationarity, k.stationarity);
    r.primal = std::max(r.primal, k.primal);
    r.dual = std::max(r.dual, k.dual);
    r.complementarity = std::max(r.complementarity, k.complementarity);
  }
  void print(const char* what, int count) const {
    std::printf("%s: %d QPs, worst KKT residuals: stationarity %.2e primal %.2e dual %.2e complementarity %.2e\n",
                what, count, r.stationarity, r.primal, r.dual, r.complementarity);
  }
};

TEST(DenseQp, status_names_are_stable) {
  EXPECT_STREQ(name(QpStatus::ok), "ok");
  EXPECT_STREQ(name(QpStatus::infeasible), "infeasible");
  EXPECT_STREQ(name(QpStatus::iteration_limit), "iteration_limit");
  EXPECT_STREQ(name(QpStatus::not_convex), "not_convex");
  EXPECT_STREQ(name(QpStatus::ill_conditioned), "ill_conditioned");
  EXPECT_STREQ(name(QpStatus::invalid_input), "invalid_input");
}

TEST(DenseQp, unconstrained_minimum_solves_hx_equals_minus_g) {
  auto solver = std::make_unique<Solver>();
  auto p = std::make_unique<Problem>();
  p->n = 2;
  p->m = 0;
  p->H.topLeftCorner(2, 2) << 2.0, 0.5, 0.5, 1.0;
  p->g.head(2) << -1.0, 1.0;
  ASSERT_EQ(solver->solve(*p, false), QpStatus::ok);
  // Analytic: x = -H^-1 g, det = 1.75.
  EXPECT_NEAR(solver->x()(0), (1.0 * 1.0 + 0.5 * 1.0) / 1.75, 1e-14);
  EXPECT_NEAR(solver->x()(1), (-0.5 * 1.0 - 2.0 * 1.0) / 1.75, 1e-14);
}

TEST(DenseQp, random_strictly_convex_qps_satisfy_kkt) {
  auto solver = std::make_unique<Solver>();
  auto problem = std::make_unique<Problem>();
  Rng rng(20261212);
  Worst worst;
  int solved = 0;
  for (int t = 0; t < 1200; ++t) {
    const int n = rng.integer(1, 40);
    const int m = rng.integer(0, 100);
    const int n_eq = std::min(m, rng.integer(0, std::min(5, n)));
    const bool degenerate = t % 3 == 0;
    const PlainQp p = random_qp(rng, n, m, n_eq, degenerate);
    load(p, *problem);
    const QpStatus st = solver->solve(*problem, false);
    ASSERT_EQ(st, QpStatus::ok) << "QP " << t << " n=" << n << " m=" << m << " n_eq=" << n_eq;
    const auto r = residuals(p, *solver);
    worst.add(r);
    EXPECT_LE(r.worst(), kKktTolerance) << "QP " << t << " n=" << n << " m=" << m << " stat " << r.stationarity
                                        << " primal " << r.primal << " dual " << r.dual << " compl "
                                        << r.complementarity;
    ++solved;
  }
  worst.print("random QPs (cold)", solved);
}

TEST(DenseQp, warm_start_from_previous_active_set_gives_the_same_kkt_point) {
  // Sequences of slowly drifting problems (like receding-horizon MPC), solved warm;
  // every solution is KKT-checked and compared with a cold solve of the same problem.
  auto warm = std::make_unique<Solver>();
  auto cold = std::make_unique<Solver>();
  auto problem = std::make_unique<Problem>();
  Rng rng(77);
  Worst worst;
  int count = 0, warm_iterations = 0, cold_iterations = 0;
  for (int seq = 0; seq < 30; ++seq) {
    const int n = rng.integer(5, 36), m = rng.integer(n, 90);
    PlainQp p = random_qp(rng, n, m, std::min(2, n - 1), seq % 2 == 0);
    std::vector<double> dg(n), db(m);
    for (double& v : dg) v = 0.05 * rng.normal();
    for (double& v : db) v = 0.02 * rng.normal();
    for (int k = 0; k < 25; ++k) {
      for (int i = 0; i < n; ++i) p.g[i] += dg[i];
      for (int i = p.n_eq; i < m; ++i) p.b[i] += std::fabs(db[i]);  // stays feasible
      load(p, *problem);
      ASSERT_EQ(warm->solve(*problem, true), QpStatus::ok);
      ASSERT_EQ(cold->solve(*problem, false), QpStatus::ok);
      const auto r = residuals(p, *warm);
      worst.add(r);
      EXPECT_LE(r.worst(), kKktTolerance);
      for (int i = 0; i < n; ++i) EXPECT_NEAR(warm->x()(i), cold->x()(i), 1e-7);
      warm_iterations += warm->iterations();
      cold_iterations += cold->iterations();
      ++count;
    }
  }
  worst.print("warm-started sequences", count);
  std::printf("iterations: warm %.2f per solve, cold %.2f per solve\n", double(warm_iterations) / count,
              double(cold_iterations) / count);
  EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(DenseQp, a_wrong_warm_start_guess_does_not_change_the_answer) {
  auto solver = std::make_unique<Solver>();
  auto problem = std::make_unique<Problem>();
  Rng rng(5);
  for (int t = 0; t < 200; ++t) {
    const int n = rng.integer(2, 30), m = rng.integer(1, 80);
    const PlainQp p = random_qp(rng, n, m, 0, t % 2 == 0);
    load(p, *problem);
    std::vector<int> guess;
    for (int i = 0; i < m && int(guess.size()) < n; ++i) {
      if (rng.uniform(0.0, 1.0) < 0.4) guess.push_back(i);
    }
    guess.push_back(m + 5);  // out of range: ignored
    solver->set_active_set(guess.data(), static_cast<int>(guess.size()));
    ASSERT_EQ(solver->solve(*problem, true), QpStatus::ok);
    EXPECT_LE(residuals(p, *solver).worst(), kKktTolerance) << t;
  }
}

TEST(DenseQp, infeasible_qps_are_reported_with_a_valid_farkas_certificate) {
  auto solver = std::make_unique<Solver>();
  auto problem = std::make_unique<Problem>();
  Rng rng(99);
  int count = 0;
  for (int t = 0; t < 300; ++t) {
    const int n = rng.integer(1, 30), m = rng.integer(2, 60);
    PlainQp p = random_qp(rng, n, m, 0, t % 2 == 0);
    // Append a row that contradicts a positive combination of k existing rows:
    // a = -sum y_i A_i, b = -sum y_i b_i - delta. Then y' = (y, 1) >= 0, A'y' = 0, b'y' < 0.
    const int k = rng.integer(1, std::min(m, 6));
    std::vector<double> row(n, 0.0);
    double rhs = -rng.uniform(0.1, 1.0);
    for (int c = 0; c < k; ++c) {
      const int i = rng.integer(0, m - 1);
      const double y = rng.uniform(0.2, 2.0);
      for (int j = 0; j < n; ++j) row[j] -= y * p.a(i, j);
      rhs -= y * p.b[i];
    }
    p.A.insert(p.A.end(), row.begin(), row.end());
    p.b.push_back(rhs);
    ++p.m;
    load(p, *problem);
    ASSERT_EQ(solver->solve(*problem, t % 3 == 0), QpStatus::infeasible) << t;
    std::vector<double> y(p.m);
    for (int i = 0; i < p.m; ++i) y[i] = solver->certificate()(i);
    double aty = 0.0, min_y = 0.0;
    const double margin = testing::farkas_margin(p, y, aty, min_y);
    EXPECT_LT(margin, -1e-6) << t;
    EXPECT_LE(aty, 1e-8) << t;
    EXPECT_GE(min_y, -1e-12) << t;
    EXPECT_TRUE(solver->x().head(n).allFinite());
    ++count;
  }
  std::printf("infeasible QPs: %d detected with verified Farkas certificates\n", count);
}

TEST(DenseQp, contradicting_bounds_and_zero_rows_are_infeasible) {
  auto solver = std::make_unique<Solver>();
  auto p = std::make_unique<Problem>();
  p->n = 2;
  p->m = 2;
  p->H.setIdentity();
  p->g.setZero();
  p->A.row(0).head(2) << 1.0, 0.0;  // x <= -1
  p->A.row(1).head(2) << -1.0, 0.0; // x >= 1
  p->b.head(2) << -1.0, -1.0;
  EXPECT_EQ(solver->solve(*p, false), QpStatus::infeasible);
  p->m = 1;
  p->A.row(0).head(2) << 0.0, 0.0;  // 0 <= -1
  EXPECT_EQ(solver->solve(*p, false), QpStatus::infeasible);
  EXPECT_DOUBLE_EQ(solver->certificate()(0), 1.0);
}

TEST(DenseQp, non_convex_nan_and_oversized_inputs_return_named_status) {
  auto solver = std::make_unique<Solver>();
  auto p = std::make_unique<Problem>();
  p->n = 2;
  p->m = 0;
  p->H.topLeftCorner(2, 2) << 1.0, 0.0, 0.0, -1.0;
  p->g.setZero();
  EXPECT_EQ(solver->solve(*p, false), QpStatus::not_convex);
  p->H.topLeftCorner(2, 2) << 1.0, 0.0, 0.0, 1e-20;
  EXPECT_EQ(solver->solve(*p, false), QpStatus::ill_conditioned);
  p->H.setIdentity();
  p->g(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver->solve(*p, false), QpStatus::invalid_input);
  p->g.setZero();
  p->n = capacity::kQpMaxVariables + 1;
  EXPECT_EQ(solver->solve(*p, false), QpStatus::invalid_input);
}

TEST(DenseQp, iteration_bound_is_respected) {
  auto solver = std::make_unique<Solver>();
  auto problem = std::make_unique<Problem>();
  Rng rng(3);
  const PlainQp p = random_qp(rng, 30, 90, 0, false);
  load(p, *problem);
  solver->settings().max_iterations = 3;
  const QpStatus st = solver->solve(*problem, false);
  EXPECT_TRUE(st == QpStatus::iteration_limit || st == QpStatus::ok);
  EXPECT_LE(solver->iterations(), 3);
  EXPECT_TRUE(solver->x().head(30).allFinite());
}

TEST(DenseQp, small_fixed_instantiation_matches_the_large_one) {
  // The solver is generic over its capacities: the same QP in a <12, 24> instance.
  using Small = DenseQpSolver<12, 24>;
  auto small = std::make_unique<Small>();
  auto sp = std::make_unique<Small::Problem>();
  auto large = std::make_unique<Solver>();
  auto lp = std::make_unique<Problem>();
  Rng rng(11);
  for (int t = 0; t < 50; ++t) {
    const PlainQp p = random_qp(rng, 12, 24, 2, t % 2 == 1);
    load(p, *lp);
    sp->n = p.n;
    sp->m = p.m;
    sp->n_eq = p.n_eq;
    sp->H = lp->H.topLeftCorner(12, 12);
    sp->g = lp->g.head(12);
    sp->A = lp->A.topLeftCorner(24, 12);
    sp->b = lp->b.head(24);
    ASSERT_EQ(small->solve(*sp, false), QpStatus::ok);
    ASSERT_EQ(large->solve(*lp, false), QpStatus::ok);
    for (int i = 0; i < 12; ++i) EXPECT_NEAR(small->x()(i), large->x()(i), 1e-9);
  }
}

}  // namespace
}  // namespace walkreach::qp
