// Swing-foot trajectory: smooth polynomials with zero velocity at lift-off and touch-down.
// Horizontal position and yaw: a quintic re-planned every tick from the current
// (position, velocity, acceleration) to the landing target at rest (zero velocity and
// acceleration), so a moving target is followed smoothly and the touch-down is always at
// rest. Height: the sextic z(s) = 64 H s^3 (1 - s)^3, s in [0, 1] the swing phase, with
// z(1/2) = H and zero velocity and acceleration at both ends.
#pragma once

namespace walkreach::wpg {

struct SwingAxis {
  double p = 0.0, v = 0.0, a = 0.0;  // [m, m/s, m/s^2] or [rad, rad/s, rad/s^2]

  // Advances by dt toward `target` reached at rest after `remaining` seconds.
  void advance(double target, double remaining, double dt) {
    if (remaining <= dt * (1.0 + 1e-9)) {
      p = target;
      v = 0.0;
      a = 0.0;
      return;
    }
    const double T = remaining;
    const double h = target - p - v * T - 0.5 * a * T * T;
    const double hv = -v - a * T;
    const double ha = -a;
    const double T2 = T * T, T3 = T2 * T;
    const double c3 = (10.0 * h - 4.0 * hv * T + 0.5 * ha * T2) / T3;
    const double c4 = (-15.0 * h + 7.0 * hv * T - ha * T2) / (T3 * T);
    const double c5 = (6.0 * h - 3.0 * hv * T + 0.5 * ha * T2) / (T3 * T2);
    const double t = dt, t2 = t * t, t3 = t2 * t;
    const double np = p + v * t + 0.5 * a * t2 + c3 * t3 + c4 * t3 * t + c5 * t3 * t2;
    const double nv = v + a * t + 3.0 * c3 * t2 + 4.0 * c4 * t3 + 5.0 * c5 * t3 * t;
    const double na = a + 6.0 * c3 * t + 12.0 * c4 * t2 + 20.0 * c5 * t3;
    p = np;
    v = nv;
    a = na;
  }
};

// Swing height profile [m] and its time derivative [m/s] for phase s in [0, 1] of a swing
// lasting `duration` seconds.
inline double swing_height(double s, double height) {
  if (s <= 0.0 || s >= 1.0) return 0.0;
  const double q = s * (1.0 - s);
  return 64.0 * height * q * q * q;
}
inline double swing_height_rate(double s, double height, double duration) {
  if (s <= 0.0 || s >= 1.0) return 0.0;
  const double q = s * (1.0 - s);
  return 64.0 * height * 3.0 * q * q * (1.0 - 2.0 * s) / duration;
}

}  // namespace walkreach::wpg
