// Plain scalar 3-vectors for the hot loops of the model algorithms. Eigen's Vector3d mixes
// packed and scalar instructions (two lanes + one) with shuffles between them; three
// scalar lanes the compiler keeps in registers are faster for 3-vector algebra. Internal
// to firmware/model; the public types stay Eigen's.
#pragma once

#include "firmware/model/model.hpp"

namespace walkreach::model::detail {

struct V3 {
  double x, y, z;
};

inline V3 load(const Vector3& e) { return {e[0], e[1], e[2]}; }
inline void store(Vector3& e, const V3& v) {
  e[0] = v.x;
  e[1] = v.y;
  e[2] = v.z;
}
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double component(const V3& a, int k) { return k == 0 ? a.x : (k == 1 ? a.y : a.z); }
// M x and M^T x (M column-major, as Eigen stores it).
inline V3 mul(const Matrix3& M, const V3& v) {
  const double* m = M.data();
  return {m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z,
          m[2] * v.x + m[5] * v.y + m[8] * v.z};
}
inline V3 mul_transpose(const Matrix3& M, const V3& v) {
  const double* m = M.data();
  return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
          m[6] * v.x + m[7] * v.y + m[8] * v.z};
}
// E^T x and E x for E = R_K(q) (c = cos q, s = sin q): 4 multiplications.
template <int K>
inline V3 to_child(double c, double s, const V3& x) {
  if constexpr (K == 0) return {x.x, c * x.y + s * x.z, c * x.z - s * x.y};
  if constexpr (K == 1) return {c * x.x - s * x.z, x.y, s * x.x + c * x.z};
  if constexpr (K == 2) return {c * x.x + s * x.y, c * x.y - s * x.x, x.z};
}
template <int K>
inline V3 to_parent(double c, double s, const V3& x) {
  if constexpr (K == 0) return {x.x, c * x.y - s * x.z, s * x.y + c * x.z};
  if constexpr (K == 1) return {c * x.x + s * x.z, x.y, c * x.z - s * x.x};
  if constexpr (K == 2) return {c * x.x - s * x.y, s * x.x + c * x.y, x.z};
}
// a x (t e_K).
template <int K>
inline V3 cross_axis(const V3& a, double t) {
  if constexpr (K == 0) return {0.0, a.z * t, -a.y * t};
  if constexpr (K == 1) return {-a.z * t, 0.0, a.x * t};
  if constexpr (K == 2) return {a.y * t, -a.x * t, 0.0};
}
template <int K>
inline void add_to_component(V3& a, double t) {
  if constexpr (K == 0) a.x += t;
  if constexpr (K == 1) a.y += t;
  if constexpr (K == 2) a.z += t;
}

}  // namespace walkreach::model::detail
