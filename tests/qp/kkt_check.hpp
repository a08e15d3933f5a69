// Independent KKT check of a QP solution (test code; heap allowed). Written apart from the
// solver: it only evaluates the optimality conditions of
//     min 1/2 x'Hx + g'x  s.t.  A_i x = b_i (i < n_eq),  A_i x <= b_i (i >= n_eq)
// at (x, lambda), with the Lagrangian 1/2 x'Hx + g'x + lambda'(Ax - b).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace walkreach::qp::testing {

struct KktResiduals {
  double stationarity = 0.0;     // |Hx + g + A'lambda|_inf
  double primal = 0.0;           // max equality residual / inequality violation
  double dual = 0.0;             // max(-lambda_i) over inequalities
  double complementarity = 0.0;  // max |lambda_i (b_i - A_i x)| over inequalities
  double worst() const { return std::max(std::max(stationarity, primal), std::max(dual, complementarity)); }
};

// Dense row-major problem held in std::vectors, independent of the solver's types.
struct PlainQp {
  int n = 0, m = 0, n_eq = 0;
  std::vector<double> H, g, A, b;  // H n*n, A m*n row-major
  double h(int i, int j) const { return H[i * n + j]; }
  double a(int i, int j) const { return A[i * n + j]; }
};

inline KktResiduals kkt_residuals(const PlainQp& p, const std::vector<double>& x, const std::vector<double>& lambda) {
  KktResiduals r;
  for (int j = 0; j < p.n; ++j) {
    double s = p.g[j];
    for (int k = 0; k < p.n; ++k) s += p.h(j, k) * x[k];
    for (int i = 0; i < p.m; ++i) s += p.a(i, j) * lambda[i];
    r.stationarity = std::max(r.stationarity, std::fabs(s));
  }
  for (int i = 0; i < p.m; ++i) {
    double ax = 0.0;
    for (int k = 0; k < p.n; ++k) ax += p.a(i, k) * x[k];
    const double slack = p.b[i] - ax;
    if (i < p.n_eq) {
      r.primal = std::max(r.primal, std::fabs(slack));
    } else {
      r.primal = std::max(r.primal, -slack);
      r.dual = std::max(r.dual, -lambda[i]);
      r.complementarity = std::max(r.complementarity, std::fabs(lambda[i] * slack));
    }
  }
  return r;
}

// Farkas certificate of infeasibility: y_i >= 0 on inequalities, A'y = 0, b'y < 0.
// Returns b'y / |y|_1 (negative if the certificate proves infeasibility) and writes the
// largest |A'y|_inf / |y|_1 and the most negative inequality component.
inline double farkas_margin(const PlainQp& p, const std::vector<double>& y, double& aty_inf, double& min_y_ineq) {
  double norm1 = 0.0;
  for (int i = 0; i < p.m; ++i) norm1 += std::fabs(y[i]);
  if (norm1 == 0.0) {
    aty_inf = 0.0;
    min_y_ineq = 0.0;
    return 0.0;
  }
  aty_inf = 0.0;
  for (int j = 0; j < p.n; ++j) {
    double s = 0.0;
    for (int i = 0; i < p.m; ++i) s += p.a(i, j) * y[i];
    aty_inf = std::max(aty_inf, std::fabs(s) / norm1);
  }
  min_y_ineq = 0.0;
  for (int i = p.n_eq; i < p.m; ++i) min_y_ineq = std::min(min_y_ineq, y[i] / norm1);
  double by = 0.0;
  for (int i = 0; i < p.m; ++i) by += p.b[i] * y[i];
  return by / norm1;
}

}  // namespace walkreach::qp::testing
