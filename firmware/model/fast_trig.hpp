// sin and cos of an array of angles in one pass, branch-free so that the compiler can
// vectorize it: Cody-Waite reduction by pi/2 (three-part constant, as in fdlibm's
// __ieee754_rem_pio2), then Taylor polynomials on |r| <= pi/4 (truncation below 1e-16).
// Accurate to a few ulp for |x| < 1e5 rad; joint angles are within a few rad. This is the
// "one sin/cos per joint per tick" of the model algorithms (docs/model.md).
#pragma once


namespace walkreach::model {

inline void sincos_array(const double* x, double* s, double* c, int n) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double kPio2_3 = 2.02226624871116645580e-21;   // next 33 bits
  constexpr double kRound = 6755399441055744.0;            // 1.5 * 2^52: round to nearest
  for (int i = 0; i < n; ++i) {
    const double kd = (x[i] * kTwoOverPi + kRound) - kRound;  // k = round(2 x / pi)
    // m = k mod 4 in {-2, -1, 0, 1, 2}, in floating point so that the loop vectorizes.
    const double m = kd - 4.0 * ((kd * 0.25 + kRound) - kRound);
    const double r = ((x[i] - kd * kPio2_1) - kd * kPio2_2) - kd * kPio2_3;
    const double r2 = r * r;
    // sin r = r - r^3/3! + ... - r^15/15!;  cos r = 1 - r^2/2! + ... + r^16/16!
    const double sp =
        r + r * r2 *
                (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 +
                 r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800.0 + r2 * (-1.0 / 1307674368000.0)))))));
    const double cp =
        1.0 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 +
                    r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200.0 + r2 * (1.0 / 20922789888000.0))))))));
    // x = r + m pi/2: m = +-1 swaps sin and cos (sin x = m cos r, cos x = -m sin r), m = +-2
    // flips both signs. With o = m^2: odd = o (4 - o) / 3 is 1 for m = +-1, else 0; every
    // factor is exactly 0, +-1 or +-0.5 * 2, so the result is exact.
    const double o = m * m;
    const double odd = o * (4.0 - o) * (1.0 / 3.0);
    const double even = (1.0 - odd) * (1.0 - 0.5 * o);
    s[i] = odd * m * cp + even * sp;
    c[i] = even * cp - odd * m * sp;
  }
}

}  // namespace walkreach::model
