// Kajita preview control of the ZMP (Kajita et al. 2003, "Biped walking pattern generation
// by using preview control of zero-moment point", ICRA; the optimal preview servo of
// Katayama et al. 1985). Cart-table model per horizontal axis, sampling dt:
//   x_{k+1} = A x_k + B u_k,  p_k = C x_k,   x = [pos, vel, acc], u = jerk,
//   A = [[1, dt, dt^2/2], [0, 1, dt], [0, 0, 1]],  B = [dt^3/6, dt^2/2, dt]',
//   C = [1, 0, -z_c/g].
// Augmented (integral) system, state [e_k; dx_k] (Katayama 1985):
//   A~ = [[1, C A], [0, A]],  B~ = [C B; B],  Q~ = diag(Q_e, 0, 0, 0),  R.
// P solves the discrete algebraic Riccati equation
//   P = A~'P A~ - A~'P B~ (R + B~'P B~)^-1 B~'P A~ + Q~,
// K~ = (R + B~'P B~)^-1 B~'P A~ = [G_i, G_x],  Ac = A~ - B~ K~,
// G_p(1) = -G_i,  X(1) = -Ac' P I,  G_p(j) = (R + B~'P B~)^-1 B~' X(j-1),  X(j) = Ac' X(j-1),
// and the control law (Kajita 2003, eq. 14):
//   u_k = -G_i sum_{i<=k} (p_i - p_ref_i) - G_x x_k - sum_{j=1}^{N_L} G_p(j) p_ref_{k+j}.
//
// Gains depend only on dt, z_c, g, Q_e, R and N_L: computed once without heap (on the
// host into a table of kind preview_gains, or at init) by Riccati value iteration.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "firmware/common/capacity.hpp"
#include "firmware/tables/table.hpp"

namespace walkreach::filter {

inline constexpr int kMaxPreviewSamples = capacity::kPreviewControlSamples;  // N_L capacity

enum class [[nodiscard]] PreviewStatus : std::uint8_t {
  ok = 0,
  invalid_config = 1,        // non-finite or out-of-range parameter, N_L beyond capacity
  riccati_not_converged = 2, // value iteration did not reach the tolerance
  invalid_table = 3,         // table of kind preview_gains refused (see table status)
};
constexpr const char* name(PreviewStatus s) {
  switch (s) {
    case PreviewStatus::ok: return "ok";
    case PreviewStatus::invalid_config: return "invalid_config";
    case PreviewStatus::riccati_not_converged: return "riccati_not_converged";
    case PreviewStatus::invalid_table: return "invalid_table";
  }
  return "unknown";
}

struct PreviewConfig {
  double dt = 0.005;          // [s]
  double com_height = 0.814;  // z_c [m]
  double gravity = 9.81;      // [m/s^2]
  double qe = 1.0;            // weight of the ZMP error (defaults Q_e = 1, R = 1e-6: docs/wpg.md)
  double r = 1e-6;            // weight of the jerk
  int preview_samples = kMaxPreviewSamples;  // N_L (320 = 1.6 s at 5 ms)
  int max_iterations = 200000;
  double tolerance = 1e-13;   // relative change of P per iteration
};

struct PreviewGains {
  PreviewConfig config;
  double gi = 0.0;                        // integral gain G_i
  double gx[3] = {};                      // state gains G_x
  double gp[kMaxPreviewSamples] = {};     // preview gains G_p(1..N_L)
  Eigen::Matrix<double, 4, 4> P = Eigen::Matrix<double, 4, 4>::Zero();  // Riccati solution
  int iterations = 0;
  bool valid = false;
};

// Riccati value iteration (no heap; about 1e4 iterations of 4x4 algebra at dt = 5 ms).
PreviewStatus compute_preview_gains(const PreviewConfig& config, PreviewGains& gains);

// One axis of the preview servo.
struct PreviewAxis {
  double x[3] = {};         // [m, m/s, m/s^2]
  double error_sum = 0.0;   // [m] sum of p - p_ref
};
// Cart-table ZMP of the axis state, p = C x.  [m]
double preview_zmp(const PreviewGains& gains, const PreviewAxis& axis);
// Advances one sample: `p_ref_now` is p_ref(k), `p_ref_future[j-1]` = p_ref(k + j) for
// j = 1..N_L. Returns the jerk applied [m/s^3].
double preview_step(const PreviewGains& gains, PreviewAxis& axis, double p_ref_now, const double* p_ref_future);

// ---- table of kind preview_gains (firmware/tables) ---------------------------------------
// Layout version 1:
//   section 1: f64[8]  dt, com_height, gravity, qe, r, preview_samples, iterations, 0
//   section 2: f64[4]  G_i, G_x(0..2)
//   section 3: f64[N_L] G_p(1..N_L)
inline constexpr std::uint16_t kPreviewTableVersion = 1;
inline constexpr std::uint16_t kPreviewSectionParameters = 1;
inline constexpr std::uint16_t kPreviewSectionStateGains = 2;
inline constexpr std::uint16_t kPreviewSectionPreviewGains = 3;

// Writes the gains into a caller buffer (TableWriter; no allocation).
tables::TableStatus write_preview_table(const PreviewGains& gains, std::uint64_t model_hash, std::uint8_t* buffer,
                                        std::size_t capacity, std::size_t& size);
// Loads gains from a parsed table; checks kind, version, shapes, ranges. On failure the
// gains are left invalid and `table_status` says why.
PreviewStatus load_preview_table(const tables::TableView& view, PreviewGains& gains, tables::TableStatus& table_status);

}  // namespace walkreach::filter
