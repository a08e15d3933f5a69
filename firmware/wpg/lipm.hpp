// Linear inverted pendulum with jerk input, one horizontal axis (Kajita et al. 2003,
// cart-table model; Wieber 2006; Herdt et al. 2010, Sec. II):
//   c = [position, velocity, acceleration]  [m, m/s, m/s^2]
//   c_{k+1} = A(T) c_k + B(T) jerk_k,  zmp = [1, 0, -h/g] c
// and the condensed predictions (Herdt et al. 2010, eqs. 4-6):
//   P_k = Pps c + Ppu J,  V_k = Pvs c + Pvu J,  Z_k = Pzs c + Pzu J.
#pragma once

#include <Eigen/Core>

namespace walkreach::wpg {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;

// Transition over dt with constant jerk (exact integration of the triple integrator).
inline Mat3 lipm_a(double dt) {
  Mat3 a;
  a << 1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0;
  return a;
}
inline Vec3 lipm_b(double dt) { return Vec3(dt * dt * dt / 6.0, 0.5 * dt * dt, dt); }

// ZMP of the cart-table model: z = p - (h/g) a.  [m]
inline double lipm_zmp(const Vec3& c, double com_height, double gravity) { return c(0) - com_height / gravity * c(2); }

// Condensed predictions over S intervals of durations dt_0..dt_{S-1} with one constant
// jerk each; row k predicts the state at the end of interval k.
template <int S>
struct CondensedLipm {
  Eigen::Matrix<double, S, 3> Pps, Pvs, Pas, Pzs;
  Eigen::Matrix<double, S, S> Ppu, Pvu, Pau, Pzu;

  // Exact propagation of the state basis and of unit jerks (no series truncation).
  void build(const double* durations, double com_height, double gravity) {
    Mat3 Ak = Mat3::Identity();
    Eigen::Matrix<double, 3, S> impulse = Eigen::Matrix<double, 3, S>::Zero();  // effect of jerk i
    for (int k = 0; k < S; ++k) {
      const Mat3 A = lipm_a(durations[k]);
      Ak = A * Ak;
      for (int i = 0; i < k; ++i) impulse.col(i) = A * impulse.col(i);
      impulse.col(k) = lipm_b(durations[k]);
      Pps.row(k) = Ak.row(0);
      Pvs.row(k) = Ak.row(1);
      Pas.row(k) = Ak.row(2);
      for (int i = 0; i < S; ++i) {
        Ppu(k, i) = i <= k ? impulse(0, i) : 0.0;
        Pvu(k, i) = i <= k ? impulse(1, i) : 0.0;
        Pau(k, i) = i <= k ? impulse(2, i) : 0.0;
      }
    }
    const double hg = com_height / gravity;
    Pzs = Pps - hg * Pas;
    Pzu = Ppu - hg * Pau;
  }
};

}  // namespace walkreach::wpg
