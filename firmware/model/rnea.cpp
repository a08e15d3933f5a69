#include "firmware/model/rnea.hpp"

#include "firmware/model/axis_rotation.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/scalar3.hpp"

namespace walkreach::model {

namespace {

using detail::V3;

// f = I a + v x* I v for the body spatial inertia at the body origin (RBDA Eq. 2.63, h = m c):
// I (w, v) = (I_o w + h x v, m v - h x w), v x* (n, f) = (w x n + v x f, w x f). With the
// classical acceleration of the body origin a_c = a + w x v, the Jacobi identity reduces
// this to n = I_o alpha + w x (I_o w) + h x a_c, f = m a_c + alpha x h + w x (w x h)
// (six cross products instead of seven, no momentum temporaries).
[[gnu::always_inline]] inline void body_force(const Model& model, Data& data, int i, const V3& w, const V3& v,
                                              const V3& alpha, const V3& a) {
  using detail::cross;
  const V3 h = detail::load(model.first_moment[i]);
  const Matrix3& Io = model.inertia_origin[i];
  const V3 ac = a + cross(w, v);
  const V3 Iw = detail::mul(Io, w);
  detail::store(data.f[i], model.mass[i] * ac + cross(alpha, h) + cross(w, cross(w, h)));
  detail::store(data.n[i], detail::mul(Io, alpha) + cross(w, Iw) + cross(h, ac));
}

// RBDA Table 5.1 forward pass for body i: v_i = iXp v_p + S qd, a_i = iXp a_p + S qdd +
// v_i x S qd. K = 0, 1, 2: revolute about that axis, identity placement rotation.
template <int K>
[[gnu::always_inline]] inline void forward_step(const Model& model, Data& data, int i, double qd, double qdd) {
  using detail::cross;
  using detail::load;
  const int p = model.parent[i];
  const V3 wp = load(data.w[p]), vp = load(data.v[p]), alp = load(data.alpha[p]), ap = load(data.a[p]);
  V3 w, v, al, a;
  if constexpr (K < 3) {
    const double c = data.cos_q[i], s = data.sin_q[i];
    w = detail::to_child<K>(c, s, wp);
    al = detail::to_child<K>(c, s, alp);
    if (model.placement_translation_zero[i]) {  // joint at the parent's origin (hip, wrist, ...)
      v = detail::to_child<K>(c, s, vp);
      a = detail::to_child<K>(c, s, ap);
    } else {
      const V3 r = load(model.placement_translation[i]);
      v = detail::to_child<K>(c, s, vp + cross(wp, r));
      a = detail::to_child<K>(c, s, ap + cross(alp, r));
    }
    detail::add_to_component<K>(w, qd);
    al = al + detail::cross_axis<K>(w, qd);
    detail::add_to_component<K>(al, qdd);
    a = a + detail::cross_axis<K>(v, qd);
  } else {
    const Matrix3& E = data.liR[i];   // parent <- body
    const V3 r = load(data.lip[i]);   // body origin in the parent frame [m]
    w = detail::mul_transpose(E, wp);
    v = detail::mul_transpose(E, vp + cross(wp, r));
    al = detail::mul_transpose(E, alp);
    a = detail::mul_transpose(E, ap + cross(alp, r));
    const V3 e = load(model.joint_axis[i]);
    const V3 u = qd * e;
    if (model.joint_type[i] == JointType::prismatic) {
      v = v + u;
      a = a + qdd * e + cross(w, u);
    } else {
      w = w + u;
      al = al + qdd * e + cross(w, u);
      a = a + cross(v, u);
    }
  }
  detail::store(data.w[i], w);
  detail::store(data.v[i], v);
  detail::store(data.alpha[i], al);
  detail::store(data.a[i], a);
  body_force(model, data, i, w, v, al, a);
}

// Backward pass for body i: tau_i = S^T f_i, f_p += pXi^* f_i.
template <int K>
[[gnu::always_inline]] inline void backward_step(const Model& model, Data& data, int i, TangentVector& tau) {
  using detail::cross;
  using detail::load;
  const int p = model.parent[i];
  const V3 f = load(data.f[i]), n = load(data.n[i]);
  V3 fp, np;
  if constexpr (K < 3) {
    const double c = data.cos_q[i], s = data.sin_q[i];
    tau[5 + i] = detail::component(n, K);
    fp = detail::to_parent<K>(c, s, f);
    np = detail::to_parent<K>(c, s, n);
    if (!model.placement_translation_zero[i]) np = np + cross(load(model.placement_translation[i]), fp);
  } else {
    const V3 e = load(model.joint_axis[i]);
    const V3 t = model.joint_type[i] == JointType::prismatic ? f : n;
    tau[5 + i] = e.x * t.x + e.y * t.y + e.z * t.z;
    fp = detail::mul(data.liR[i], f);
    np = detail::mul(data.liR[i], n) + cross(load(data.lip[i]), fp);
  }
  detail::store(data.f[p], load(data.f[p]) + fp);
  detail::store(data.n[p], load(data.n[p]) + np);
}

// RNEA backward pass (shared by rnea and gravity_torques): accumulates the body wrenches
// f_i, n_i towards the root and projects them on the joint axes; the base wrench is the
// floating base's generalized force.
const TangentVector& backward_pass(const Model& model, Data& data) {
  TangentVector& tau = data.tau;
  for (int i = model.n_bodies - 1; i > 0; --i) {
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
  body_force(model, data, 0, detail::load(data.w[0]), detail::load(data.v[0]), detail::load(data.alpha[0]),
             detail::load(data.a[0]));
  for (int i = 1; i < nb; ++i) {
    const double qd = v[5 + i], qdd = a[5 + i];
    switch (model.elementary_axis[i]) {
      case 0: forward_step<0>(model, data, i, qd, qdd); break;
      case 1: forward_step<1>(model, data, i, qd, qdd); break;
      case 2: forward_step<2>(model, data, i, qd, qdd); break;
      default: forward_step<3>(model, data, i, qd, qdd); break;
    }
  }
  return backward_pass(model, data);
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
        case 0: data.a[i] = detail::to_child<0>(c, s, ap); break;
        case 1: data.a[i] = detail::to_child<1>(c, s, ap); break;
        case 2: data.a[i] = detail::to_child<2>(c, s, ap); break;
        default: data.a[i].noalias() = data.liR[i].transpose() * ap; break;
      }
    }
    data.f[i] = model.mass[i] * data.a[i];
    data.n[i] = model.first_moment[i].cross(data.a[i]);
  }
  return backward_pass(model, data);
}

}  // namespace walkreach::model
