#include "firmware/model/rnea.hpp"

#include "firmware/model/axis_rotation.hpp"
#include "firmware/model/kinematics.hpp"

namespace walkreach::model {

namespace {

using detail::cross_axis;
using detail::to_child;
using detail::to_parent;

// f = I a + v x* I v for the body spatial inertia at the body origin (RBDA Eq. 2.63 with
// h = m c): I (w, v) = (I_o w + h x v, m v - h x w); v x* (n, f) = (w x n + v x f, w x f).
[[gnu::always_inline]] inline void body_force(const Model& model, Data& data, int i) {
  const double m = model.mass[i];
  const Vector3& h = model.first_moment[i];
  const Matrix3& Io = model.inertia_origin[i];
  const Vector3& w = data.w[i];
  const Vector3& vl = data.v[i];
  const Vector3 mom_f = m * vl - h.cross(w);
  const Vector3 mom_n = Io * w + h.cross(vl);
  data.f[i].noalias() = m * data.a[i] - h.cross(data.alpha[i]) + w.cross(mom_f);
  data.n[i].noalias() = Io * data.alpha[i] + h.cross(data.a[i]) + w.cross(mom_n) + vl.cross(mom_f);
}

// RBDA Table 5.1 forward pass for body i: v_i = iXp v_p + S qd, a_i = iXp a_p + S qdd +
// v_i x S qd. K = 0, 1, 2: revolute about that axis, identity placement rotation.
template <int K>
[[gnu::always_inline]] inline void forward_step(const Model& model, Data& data, int i, double qd, double qdd) {
  const int p = model.parent[i];
  if constexpr (K < 3) {
    const double c = data.cos_q[i], s = data.sin_q[i];
    const Vector3& r = model.placement_translation[i];
    data.w[i] = to_child<K>(c, s, data.w[p]);
    data.alpha[i] = to_child<K>(c, s, data.alpha[p]);
    if (model.placement_translation_zero[i]) {  // joint at the parent's origin (hip, wrist, ...)
      data.v[i] = to_child<K>(c, s, data.v[p]);
      data.a[i] = to_child<K>(c, s, data.a[p]);
    } else {
      data.v[i] = to_child<K>(c, s, data.v[p] + data.w[p].cross(r));
      data.a[i] = to_child<K>(c, s, data.a[p] + data.alpha[p].cross(r));
    }
    data.w[i][K] += qd;
    data.alpha[i] += cross_axis<K>(data.w[i], qd);
    data.alpha[i][K] += qdd;
    data.a[i] += cross_axis<K>(data.v[i], qd);
  } else {
    const Matrix3& E = data.liR[i];  // parent <- body
    const Vector3& r = data.lip[i];  // body origin in the parent frame [m]
    data.w[i].noalias() = E.transpose() * data.w[p];
    data.v[i].noalias() = E.transpose() * (data.v[p] + data.w[p].cross(r));
    data.alpha[i].noalias() = E.transpose() * data.alpha[p];
    data.a[i].noalias() = E.transpose() * (data.a[p] + data.alpha[p].cross(r));
    const Vector3& e = model.joint_axis[i];
    const Vector3 u = e * qd;
    if (model.joint_type[i] == JointType::prismatic) {
      data.v[i] += u;
      data.a[i] += e * qdd + data.w[i].cross(u);
    } else {
      data.w[i] += u;
      data.alpha[i] += e * qdd + data.w[i].cross(u);
      data.a[i] += data.v[i].cross(u);
    }
  }
  body_force(model, data, i);
}

// Backward pass for body i: tau_i = S^T f_i, f_p += pXi^* f_i.
template <int K>
[[gnu::always_inline]] inline void backward_step(const Model& model, Data& data, int i, TangentVector& tau) {
  const int p = model.parent[i];
  if constexpr (K < 3) {
    const double c = data.cos_q[i], s = data.sin_q[i];
    tau[5 + i] = data.n[i][K];
    const Vector3 fp = to_parent<K>(c, s, data.f[i]);
    data.n[p] += to_parent<K>(c, s, data.n[i]);
    if (!model.placement_translation_zero[i]) data.n[p] += model.placement_translation[i].cross(fp);
    data.f[p] += fp;
  } else {
    const Vector3& e = model.joint_axis[i];
    tau[5 + i] = model.joint_type[i] == JointType::prismatic ? e.dot(data.f[i]) : e.dot(data.n[i]);
    const Vector3 fp = data.liR[i] * data.f[i];
    data.n[p].noalias() += data.liR[i] * data.n[i] + data.lip[i].cross(fp);
    data.f[p] += fp;
  }
}

}  // namespace

const TangentVector& rnea(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v,
                          const TangentVector& a) {
  compute_joint_placements(model, data, q);
  return rnea_from_placements(model, data, q, v, a);
}

const TangentVector& rnea_from_placements(const Model& model, Data& data, const ConfigVector& q,
                                          const TangentVector& v, const TangentVector& a) {
  const int nb = model.n_bodies;
  // Base (body 0): its local twist and acceleration; gravity as a base acceleration -g.
  data.v[0] = v.segment<3>(0);
  data.w[0] = v.segment<3>(3);
  data.a[0].noalias() = a.segment<3>(0) - base_rotation(q).transpose() * model.gravity;
  data.alpha[0] = a.segment<3>(3);
  body_force(model, data, 0);
  for (int i = 1; i < nb; ++i) {
    const double qd = v[5 + i], qdd = a[5 + i];
    switch (model.elementary_axis[i]) {
      case 0: forward_step<0>(model, data, i, qd, qdd); break;
      case 1: forward_step<1>(model, data, i, qd, qdd); break;
      case 2: forward_step<2>(model, data, i, qd, qdd); break;
      default: forward_step<3>(model, data, i, qd, qdd); break;
    }
  }
  TangentVector& tau = data.tau;
  for (int i = nb - 1; i > 0; --i) {
    switch (model.elementary_axis[i]) {
      case 0: backward_step<0>(model, data, i, tau); break;
      case 1: backward_step<1>(model, data, i, tau); break;
      case 2: backward_step<2>(model, data, i, tau); break;
      default: backward_step<3>(model, data, i, tau); break;
    }
  }
  tau.segment<3>(0) = data.f[0];
  tau.segment<3>(3) = data.n[0];
  return tau;
}

const TangentVector& gravity_torques(const Model& model, Data& data, const ConfigVector& q) {
  compute_joint_placements(model, data, q);
  return gravity_torques_from_placements(model, data, q);
}

const TangentVector& gravity_torques_from_placements(const Model& model, Data& data, const ConfigVector& q) {
  // RNEA with v = a = 0: every angular acceleration vanishes and a_i = iXp a_p, so
  // f_i = m_i a_i and n_i = h_i x a_i.
  const int nb = model.n_bodies;
  data.a[0].noalias() = -(base_rotation(q).transpose() * model.gravity);
  for (int i = 0; i < nb; ++i) {
    if (i > 0) {
      const Vector3& ap = data.a[model.parent[i]];
      const double c = data.cos_q[i], s = data.sin_q[i];
      switch (model.elementary_axis[i]) {
        case 0: data.a[i] = to_child<0>(c, s, ap); break;
        case 1: data.a[i] = to_child<1>(c, s, ap); break;
        case 2: data.a[i] = to_child<2>(c, s, ap); break;
        default: data.a[i].noalias() = data.liR[i].transpose() * ap; break;
      }
    }
    data.f[i] = model.mass[i] * data.a[i];
    data.n[i] = model.first_moment[i].cross(data.a[i]);
  }
  TangentVector& tau = data.tau;
  for (int i = nb - 1; i > 0; --i) {
    switch (model.elementary_axis[i]) {
      case 0: backward_step<0>(model, data, i, tau); break;
      case 1: backward_step<1>(model, data, i, tau); break;
      case 2: backward_step<2>(model, data, i, tau); break;
      default: backward_step<3>(model, data, i, tau); break;
    }
  }
  tau.segment<3>(0) = data.f[0];
  tau.segment<3>(3) = data.n[0];
  return tau;
}

}  // namespace walkreach::model
