// Fixed-size dense convex QP solver: a dual active-set method in the range space
// (Goldfarb & Idnani 1983, "A numerically stable dual method for solving strictly convex
// quadratic programs", Math. Prog. 27; the range-space / least-distance form follows
// Arnstrom, Bemporad & Axehill 2022, "A dual active-set solver for embedded quadratic
// programming using recursive LDL^T updates", IEEE TAC).
//
// Problem (rows 0..n_eq-1 are equalities, the others inequalities):
//     min_x  1/2 x'Hx + g'x   s.t.   A_i x  = b_i  (i <  n_eq)
//                                     A_i x <= b_i  (i >= n_eq)
// H = L L' (Cholesky); with u = L'x, D = A L^-T, u0 = -L^-1 g it is the least-distance
// problem   min_u 1/2 |u - u0|^2  s.t.  D u (=, <=) b,   u = u0 - D'lambda at the optimum.
// Callers that know the structure of their problem (the WPG: block-diagonal H, rows that
// repeat per axis) build D and u0 themselves and call solve_least_distance(); others call
// solve() with (H, g, A, b).
//
// The method works on the dual  min_{lambda_I >= 0} 1/2 lambda'M lambda + lambda'd,
// M = D D', d = b - D u0, keeping a Cholesky factor of M restricted to the working set W
// (appended row by row, deleted by Givens rotations: O(q^2) per change, q = |W|):
//   1. lambda* = argmin on W without sign constraints (M_WW lambda* = -d_W);
//   2. if an inequality multiplier of lambda* is negative: partial step from lambda
//      toward lambda*, drop the blocking constraint (Goldfarb-Idnani "partial step");
//   3. else lambda = lambda*, u = u0 - D_W' lambda; add the most violated constraint
//      (normalized slack); if none is violated the point is optimal;
//   4. a violated constraint linearly dependent on W: move lambda along the null
//      direction of M until an inequality multiplier reaches zero and drop it; if none
//      blocks, the dual is unbounded: the primal is infeasible and (dir_W, 1) is a Farkas
//      certificate y (A'y = 0, y_I >= 0, b'y < 0), returned by certificate().
// Warm start: W is initialized with the previous active set and lambda = 0, which is
// dual feasible for any W (linearly dependent rows of the guess are skipped), so a warm
// start never changes the answer, only the work. Every loop is bounded.
//
// No heap: every buffer is a fixed-size Eigen matrix sized by the template arguments.
// Triangular solves and the Cholesky factorization are written out here, so no Eigen
// code path that may use a blocking workspace is reached.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace walkreach::qp {

// Named outcomes. Numbers are stable; append new values at the end.
enum class [[nodiscard]] QpStatus : std::uint8_t {
  ok = 0,
  infeasible = 1,       // constraints inconsistent; certificate() holds a Farkas vector
  iteration_limit = 2,  // Settings::max_iterations reached; x is the last dual-feasible point
  not_convex = 3,       // H not numerically positive definite (Cholesky pivot <= 0)
  ill_conditioned = 4,  // H Cholesky pivots span more than Settings::max_condition
  invalid_input = 5,    // sizes beyond capacity, n_eq > m, a NaN or infinity in the data
  not_solved = 6,       // no solve yet
};

constexpr const char* name(QpStatus s) {
  switch (s) {
    case QpStatus::ok: return "ok";
    case QpStatus::infeasible: return "infeasible";
    case QpStatus::iteration_limit: return "iteration_limit";
    case QpStatus::not_convex: return "not_convex";
    case QpStatus::ill_conditioned: return "ill_conditioned";
    case QpStatus::invalid_input: return "invalid_input";
    case QpStatus::not_solved: return "not_solved";
  }
  return "unknown";
}

// A QP in the general form above. Only the leading n x n / m x n blocks are read.
template <int MaxVars, int MaxCons>
struct DenseQpProblem {
  int n = 0;     // variables
  int m = 0;     // constraint rows (equalities first)
  int n_eq = 0;  // equality rows
  Eigen::Matrix<double, MaxVars, MaxVars> H;
  Eigen::Matrix<double, MaxVars, 1> g;
  Eigen::Matrix<double, MaxCons, MaxVars, Eigen::RowMajor> A;
  Eigen::Matrix<double, MaxCons, 1> b;
};

struct QpSettings {
  int max_iterations = 400;        // hard bound on active-set changes per solve
  double primal_tolerance = 1e-10; // a row is violated if b_i - A_i x < -tol
  double dependency_tolerance = 1e-11;  // squared sine below which a row is dependent on W
  double max_condition = 1e14;     // bound on (max/min Cholesky pivot of H)^2
};

// Cholesky H = L L' of the leading n x n block of H into L (lower triangle; the strict
// upper triangle is zeroed). not_convex if a pivot is <= 0, ill_conditioned if the
// squared pivots span more than max_condition. Any fixed-size Eigen matrices.
template <typename MatIn, typename MatOut>
QpStatus cholesky(const MatIn& H, int n, MatOut& L, double max_condition = 1e14) {
  double pmin = 0.0, pmax = 0.0;
  for (int j = 0; j < n; ++j) {
    const double djj = H(j, j) - L.row(j).head(j).squaredNorm();
    if (!(djj > 0.0)) return QpStatus::not_convex;
    const double ljj = std::sqrt(djj);
    L(j, j) = ljj;
    pmin = j == 0 ? djj : (djj < pmin ? djj : pmin);
    pmax = j == 0 ? djj : (djj > pmax ? djj : pmax);
    for (int i = j + 1; i < n; ++i) L(i, j) = (H(i, j) - L.row(i).head(j).dot(L.row(j).head(j))) / ljj;
    for (int i = 0; i < j; ++i) L(i, j) = 0.0;
  }
  if (pmax > max_condition * pmin) return QpStatus::ill_conditioned;
  return QpStatus::ok;
}
// Solves L y = v in place (first n entries), L lower triangular.
template <typename Mat, typename Vec>
void forward_substitute(const Mat& L, int n, Vec& v) {
  for (int r = 0; r < n; ++r) v(r) = (v(r) - L.row(r).head(r).dot(v.head(r))) / L(r, r);
}
// Solves L' y = v in place (first n entries), L lower triangular.
template <typename Mat, typename Vec>
void back_substitute_transposed(const Mat& L, int n, Vec& v) {
  for (int r = n - 1; r >= 0; --r) {
    v(r) = (v(r) - L.col(r).segment(r + 1, n - r - 1).dot(v.segment(r + 1, n - r - 1))) / L(r, r);
  }
}

template <int MaxVars, int MaxCons>
class DenseQpSolver {
 public:
  static_assert(MaxVars > 0 && MaxCons > 0, "capacities must be positive");
  static constexpr int kMaxVars = MaxVars;
  static constexpr int kMaxCons = MaxCons;
  using VecN = Eigen::Matrix<double, MaxVars, 1>;
  using VecM = Eigen::Matrix<double, MaxCons, 1>;
  using MatNN = Eigen::Matrix<double, MaxVars, MaxVars>;
  using MatMN = Eigen::Matrix<double, MaxCons, MaxVars, Eigen::RowMajor>;
  using Problem = DenseQpProblem<MaxVars, MaxCons>;

  // The least-distance form that solve_least_distance() reads; callers fill it in place.
  struct LeastDistance {
    int n = 0, m = 0, n_eq = 0;
    MatMN D;  // m x n, D = A L^-T
    VecN u0;  // n, u0 = -L^-1 g
    VecM b;   // m
  };

  QpSettings& settings() { return settings_; }
  const QpSettings& settings() const { return settings_; }
  LeastDistance& least_distance() { return ld_; }
  const LeastDistance& least_distance() const { return ld_; }

  // Solves the general problem. warm_start: start from the active set of the previous
  // solve (or the one given by set_active_set()).
  QpStatus solve(const Problem& p, bool warm_start) {
    const int n = p.n;
    if (n <= 0 || n > MaxVars || p.m < 0 || p.m > MaxCons || p.n_eq < 0 || p.n_eq > p.m) {
      return finish(QpStatus::invalid_input);
    }
    if (!p.H.topLeftCorner(n, n).allFinite() || !p.g.head(n).allFinite() ||
        !p.A.topLeftCorner(p.m, n).allFinite() || !p.b.head(p.m).allFinite()) {
      return finish(QpStatus::invalid_input);
    }
    const QpStatus factor = cholesky(p.H, n, L_, settings_.max_condition);
    if (factor != QpStatus::ok) return finish(factor);
    ld_.n = n;
    ld_.m = p.m;
    ld_.n_eq = p.n_eq;
    // u0 = -L^-1 g; rows of D: D_i' = L^-1 A_i' (forward substitution per row).
    ld_.u0.head(n) = -p.g.head(n);
    forward_substitute(L_, n, ld_.u0);
    for (int i = 0; i < p.m; ++i) {
      ld_.D.row(i).head(n) = p.A.row(i).head(n);
      for (int r = 0; r < n; ++r) {
        const double s = ld_.D(i, r) - L_.row(r).head(r).dot(ld_.D.row(i).head(r));
        ld_.D(i, r) = s / L_(r, r);
      }
    }
    ld_.b.head(p.m) = p.b.head(p.m);
    const QpStatus st = solve_least_distance(warm_start);
    // x = L^-T u (back substitution), also for a non-optimal status (last dual iterate).
    x_.head(n) = u_.head(n);
    back_substitute_transposed(L_, n, x_);
    return st;
  }

  // Solves the least-distance problem held in least_distance().
  QpStatus solve_least_distance(bool warm_start) {
    const int n = ld_.n, m = ld_.m, n_eq = ld_.n_eq;
    iterations_ = 0;
    if (n <= 0 || n > MaxVars || m < 0 || m > MaxCons || n_eq < 0 || n_eq > m) {
      return finish(QpStatus::invalid_input);
    }
    if (!ld_.u0.head(n).allFinite() || !ld_.D.topLeftCorner(m, n).allFinite() || !ld_.b.head(m).allFinite()) {
      return finish(QpStatus::invalid_input);
    }
    last_added_ = -1;
    for (int i = 0; i < m; ++i) {
      in_w_[i] = false;
      skip_[i] = false;
      row_norm2_(i) = ld_.D.row(i).head(n).squaredNorm();
      lambda_(i) = 0.0;
    }
    q_ = 0;
    // Equalities first (never dropped), then the warm-start guess; dependent rows skipped.
    for (int i = 0; i < n_eq; ++i) {
      if (q_ < n && row_norm2_(i) > 0.0) append_if_independent(i, 0.0);
    }
    if (warm_start) {
      for (int k = 0; k < warm_count_; ++k) {
        const int i = warm_[k];
        if (i < n_eq || i >= m || in_w_[i] || q_ >= n || row_norm2_(i) <= 0.0) continue;
        append_if_independent(i, 0.0);
      }
    }

    QpStatus status = QpStatus::iteration_limit;
    const int max_iter = settings_.max_iterations;
    while (iterations_ < max_iter) {
      ++iterations_;
      // 1. lambda* on W.
      solve_working_set(lstar_);
      // 2. partial step if an inequality multiplier of lambda* is negative.
      double t = 2.0;
      int block = -1;
      for (int k = 0; k < q_; ++k) {
        if (w_[k] < n_eq || lstar_(k) >= 0.0) continue;
        const double tk = lam_(k) / (lam_(k) - lstar_(k));
        if (tk < t) {
          t = tk;
          block = k;
        }
      }
      if (block >= 0) {
        for (int k = 0; k < q_; ++k) lam_(k) += t * (lstar_(k) - lam_(k));
        // Anti-cycling: a row that was just added after a full step has lambda*_j =
        // -s_j / pivot^2 > 0 in exact arithmetic; if rounding says otherwise (a violation at
        // the noise level of an ill-conditioned M), it would be added and dropped forever.
        // Such a row is left out for the rest of this solve.
        if (w_[block] == last_added_ && t <= 0.0) skip_[last_added_] = true;
        remove(block);
        continue;
      }
      for (int k = 0; k < q_; ++k) lam_(k) = lstar_(k);
      // 3. primal point and the most violated constraint.
      primal_from_lambda();
      int j = most_violated();
      if (j < 0) {
        refine();
        status = equalities_satisfied() ? QpStatus::ok : QpStatus::infeasible;
        if (status == QpStatus::infeasible) certificate_for_equalities();
        break;
      }
      if (q_ < n && append_if_independent(j, 0.0)) {
        last_added_ = j;
        continue;
      }
      last_added_ = -1;
      // 4. j is linearly dependent on W: null direction (dir_W, 1) of M.
      //    dir_W = -M_WW^-1 M_Wj = -Lm^-T l, l = Lm^-1 M_Wj.
      project_on_working_set(j);
      back_substitute_lm(tmp_, dir_);
      for (int k = 0; k < q_; ++k) dir_(k) = -dir_(k);
      t = 0.0;
      block = -1;
      // Components below a relative noise level are zero (rounding in the dependency).
      double dir_max = 1.0;
      for (int k = 0; k < q_; ++k) dir_max = std::fabs(dir_(k)) > dir_max ? std::fabs(dir_(k)) : dir_max;
      const double dir_floor = -1e-9 * dir_max;
      for (int k = 0; k < q_; ++k) {
        if (w_[k] < n_eq || dir_(k) >= dir_floor) continue;
        const double tk = lam_(k) / -dir_(k);
        if (block < 0 || tk < t) {
          t = tk;
          block = k;
        }
      }
      if (block < 0) {
        // Dual unbounded: Farkas certificate y = (dir_W, 1).
        certificate_.head(m).setZero();
        for (int k = 0; k < q_; ++k) {
          certificate_(w_[k]) = (w_[k] >= n_eq && dir_(k) < 0.0) ? 0.0 : dir_(k);
        }
        certificate_(j) = 1.0;
        status = QpStatus::infeasible;
        break;
      }
      for (int k = 0; k < q_; ++k) lam_(k) += t * dir_(k);
      remove(block);
      if (!append_if_independent(j, t)) {
        status = QpStatus::ill_conditioned;  // should be independent now: numerical trouble
        break;
      }
    }
    if (status == QpStatus::iteration_limit || status == QpStatus::ill_conditioned) primal_from_lambda();
    // Multipliers per row, and the active set kept for the next warm start.
    warm_count_ = 0;
    for (int k = 0; k < q_; ++k) {
      lambda_(w_[k]) = lam_(k);
      if (w_[k] >= n_eq && warm_count_ < MaxVars) warm_[warm_count_++] = w_[k];
    }
    if (!u_.head(n).allFinite()) {
      u_.head(n) = ld_.u0.head(n);
      return finish(QpStatus::ill_conditioned);
    }
    return finish(status);
  }

  // Replaces the warm-start guess (row indices into the next problem).
  void set_active_set(const int* rows, int count) {
    warm_count_ = 0;
    for (int k = 0; k < count && warm_count_ < MaxVars; ++k) warm_[warm_count_++] = rows[k];
  }
  void clear_active_set() { warm_count_ = 0; }

  // ---- results of the last solve -------------------------------------------------------
  QpStatus status() const { return status_; }
  int iterations() const { return iterations_; }
  const VecN& x() const { return x_; }  // solve() only
  const VecN& u() const { return u_; }  // least-distance solution
  const VecM& lambda() const { return lambda_; }  // per row; 0 for inactive rows
  // Active inequality rows (also the next warm start), in working-set order.
  int active_count() const { return warm_count_; }
  const int* active_set() const { return warm_; }
  const VecM& certificate() const { return certificate_; }  // valid when infeasible
  const MatNN& hessian_factor() const { return L_; }        // solve() only

 private:
  using VecW = Eigen::Matrix<double, MaxVars, 1>;  // working-set sized vectors (q <= n)

  QpStatus finish(QpStatus s) {
    status_ = s;
    return s;
  }

  double row_dot(int i, int j) const { return ld_.D.row(i).head(ld_.n).dot(ld_.D.row(j).head(ld_.n)); }

  // Tries to append row j to W with multiplier lambda_j: computes l = Lm^-1 M_Wj (left
  // in tmp_) and the new pivot; appends if the row is independent of W.
  // tmp_ = l = Lm^-1 M_Wj; returns the squared pivot M_jj - |l|^2.
  double project_on_working_set(int j) {
    for (int k = 0; k < q_; ++k) tmp_(k) = row_dot(w_[k], j);
    for (int r = 0; r < q_; ++r) tmp_(r) = (tmp_(r) - Lm_.row(r).head(r).dot(tmp_.head(r))) / Lm_(r, r);
    return row_norm2_(j) - tmp_.head(q_).squaredNorm();
  }
  bool append_if_independent(int j, double lambda_j) {
    const double mjj = row_norm2_(j);
    const double piv2 = project_on_working_set(j);
    if (!(piv2 > settings_.dependency_tolerance * mjj)) return false;
    Lm_.row(q_).head(q_) = tmp_.head(q_).transpose();
    Lm_(q_, q_) = std::sqrt(piv2);
    w_[q_] = j;
    lam_(q_) = lambda_j;
    dw_(q_) = ld_.b(j) - ld_.D.row(j).head(ld_.n).dot(ld_.u0.head(ld_.n));
    in_w_[j] = true;
    ++q_;
    return true;
  }

  // Deletes position p from W; restores the lower-triangular factor by Givens rotations
  // on column pairs (k, k+1), k = p..q-2.
  void remove(int p) {
    in_w_[w_[p]] = false;
    lambda_(w_[p]) = 0.0;
    for (int k = p; k < q_ - 1; ++k) {
      w_[k] = w_[k + 1];
      lam_(k) = lam_(k + 1);
      dw_(k) = dw_(k + 1);
      Lm_.row(k).head(k + 2) = Lm_.row(k + 1).head(k + 2);
    }
    --q_;
    for (int k = p; k < q_; ++k) {
      const double a = Lm_(k, k), b = Lm_(k, k + 1);
      const double r = std::hypot(a, b);
      if (r == 0.0) continue;
      const double c = a / r, s = b / r;
      for (int i = k; i < q_; ++i) {
        const double x = Lm_(i, k), y = Lm_(i, k + 1);
        Lm_(i, k) = c * x + s * y;
        Lm_(i, k + 1) = -s * x + c * y;
      }
    }
    // Keep pivots positive (a rotation may flip a sign).
    for (int k = p; k < q_; ++k) {
      if (Lm_(k, k) < 0.0) {
        for (int i = k; i < q_; ++i) Lm_(i, k) = -Lm_(i, k);
      }
    }
  }

  // out = Lm^-T in (first q_ entries).
  void back_substitute_lm(const VecW& in, VecW& out) const {
    for (int r = q_ - 1; r >= 0; --r) {
      const double s = in(r) - Lm_.col(r).segment(r + 1, q_ - r - 1).dot(out.segment(r + 1, q_ - r - 1));
      out(r) = s / Lm_(r, r);
    }
  }
  // lstar = -M_WW^-1 d_W.
  void solve_working_set(VecW& lstar) {
    for (int r = 0; r < q_; ++r) tmp_(r) = (-dw_(r) - Lm_.row(r).head(r).dot(tmp_.head(r))) / Lm_(r, r);
    back_substitute_lm(tmp_, lstar);
  }
  void primal_from_lambda() {
    const int n = ld_.n;
    u_.head(n) = ld_.u0.head(n);
    for (int k = 0; k < q_; ++k) u_.head(n) -= lam_(k) * ld_.D.row(w_[k]).head(n).transpose();
  }
  // Most violated inequality not in W, by slack normalized with |D_i|; -1 if none.
  int most_violated() {
    const int n = ld_.n;
    int best = -1;
    double best_v = 0.0;
    for (int i = ld_.n_eq; i < ld_.m; ++i) {
      const double s = ld_.b(i) - ld_.D.row(i).head(n).dot(u_.head(n));
      slack_(i) = s;
      if (in_w_[i] || skip_[i] || s >= -settings_.primal_tolerance || row_norm2_(i) <= 0.0) continue;
      const double v = s * s / row_norm2_(i);
      if (v > best_v) {
        best_v = v;
        best = i;
      }
    }
    // A zero row with a negative right-hand side can never be satisfied.
    if (best < 0) {
      for (int i = ld_.n_eq; i < ld_.m; ++i) {
        if (row_norm2_(i) <= 0.0 && ld_.b(i) < -settings_.primal_tolerance) return i;
      }
    }
    return best;
  }
  // One step of iterative refinement of M_WW lambda = -d_W against the actual slacks.
  void refine() {
    const int n = ld_.n;
    for (int k = 0; k < q_; ++k) {
      const int i = w_[k];
      rhs_(k) = -(ld_.b(i) - ld_.D.row(i).head(n).dot(u_.head(n)));
    }
    for (int r = 0; r < q_; ++r) tmp_(r) = (rhs_(r) - Lm_.row(r).head(r).dot(tmp_.head(r))) / Lm_(r, r);
    back_substitute_lm(tmp_, dir_);
    for (int k = 0; k < q_; ++k) {
      lam_(k) += dir_(k);
      if (w_[k] >= ld_.n_eq && lam_(k) < 0.0) lam_(k) = 0.0;
    }
    primal_from_lambda();
  }
  bool equalities_satisfied() const {
    const int n = ld_.n;
    for (int i = 0; i < ld_.n_eq; ++i) {
      if (in_w_[i]) continue;
      const double r = ld_.b(i) - ld_.D.row(i).head(n).dot(u_.head(n));
      if (std::fabs(r) > 1e-8 * (1.0 + std::fabs(ld_.b(i)))) return false;
    }
    return true;
  }
  // A skipped (dependent) equality that is not satisfied: D_j = sum c_k D_wk, so
  // y = (-c, 1) or its negative is a certificate (equality components are sign-free).
  void certificate_for_equalities() {
    const int n = ld_.n;
    certificate_.head(ld_.m).setZero();
    for (int j = 0; j < ld_.n_eq; ++j) {
      if (in_w_[j]) continue;
      const double r = ld_.b(j) - ld_.D.row(j).head(n).dot(u_.head(n));
      if (std::fabs(r) <= 1e-8 * (1.0 + std::fabs(ld_.b(j)))) continue;
      project_on_working_set(j);
      back_substitute_lm(tmp_, dir_);  // c = M_WW^-1 M_Wj
      const double sign = r < 0.0 ? 1.0 : -1.0;  // b'y = sign * r  < 0
      for (int k = 0; k < q_; ++k) certificate_(w_[k]) = -sign * dir_(k);
      certificate_(j) = sign;
      return;
    }
  }

  QpSettings settings_;
  LeastDistance ld_;
  MatNN L_;    // Cholesky factor of H (solve() only)
  MatNN Lm_;   // Cholesky factor of M_WW, q x q lower
  VecN u_ = VecN::Zero();
  VecN x_ = VecN::Zero();
  VecM lambda_ = VecM::Zero();
  VecM slack_ = VecM::Zero();
  VecM row_norm2_ = VecM::Zero();
  VecM certificate_ = VecM::Zero();
  VecW lam_, lstar_, dir_, tmp_, rhs_, dw_;
  int w_[MaxVars] = {};      // working set (row indices), equalities included
  bool in_w_[MaxCons] = {};
  bool skip_[MaxCons] = {};  // left out by the anti-cycling rule in this solve
  int last_added_ = -1;
  int q_ = 0;
  int warm_[MaxVars] = {};   // active inequality rows of the last solve
  int warm_count_ = 0;
  int iterations_ = 0;
  QpStatus status_ = QpStatus::not_solved;
};

}  // namespace walkreach::qp
