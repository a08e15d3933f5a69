// Rotations about a coordinate axis, specialized (Featherstone RBDA Sec. 4.2, "joints
// specialized to their axis"): a joint about x, y or z with an identity placement rotation
// moves its body by E = R_k(q), so E x and E^T x cost 4 multiplications instead of 9, and
// a cross product with the joint axis has one non-zero column. Internal to firmware/model.
#pragma once

#include "firmware/model/model.hpp"

namespace walkreach::model::detail {

// E^T x: a parent-frame vector in the child frame. E = R_K(q), c = cos q, s = sin q.
template <int K>
inline Vector3 to_child(double c, double s, const Vector3& x) {
  if constexpr (K == 0) return Vector3(x[0], c * x[1] + s * x[2], c * x[2] - s * x[1]);
  if constexpr (K == 1) return Vector3(c * x[0] - s * x[2], x[1], s * x[0] + c * x[2]);
  if constexpr (K == 2) return Vector3(c * x[0] + s * x[1], c * x[1] - s * x[0], x[2]);
}

// E x: a child-frame vector in the parent frame.
template <int K>
inline Vector3 to_parent(double c, double s, const Vector3& x) {
  if constexpr (K == 0) return Vector3(x[0], c * x[1] - s * x[2], s * x[1] + c * x[2]);
  if constexpr (K == 1) return Vector3(c * x[0] + s * x[2], x[1], c * x[2] - s * x[0]);
  if constexpr (K == 2) return Vector3(c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]);
}

// a x (t e_K).
template <int K>
inline Vector3 cross_axis(const Vector3& a, double t) {
  if constexpr (K == 0) return Vector3(0.0, a[2] * t, -a[1] * t);
  if constexpr (K == 1) return Vector3(-a[2] * t, 0.0, a[0] * t);
  if constexpr (K == 2) return Vector3(a[1] * t, -a[0] * t, 0.0);
}

// P R_K(q): the world rotation of a child from its parent's, two columns change.
template <int K>
inline void compose(const Matrix3& P, double c, double s, Matrix3& out) {
  constexpr int a = (K + 1) % 3, b = (K + 2) % 3;  // R_K mixes columns a and b
  out.col(K) = P.col(K);
  out.col(a) = c * P.col(a) + s * P.col(b);
  out.col(b) = c * P.col(b) - s * P.col(a);
}

}  // namespace walkreach::model::detail
