#include "firmware/model/rnea.hpp"

#include "firmware/model/kinematics.hpp"

namespace walkreach::model {

const TangentVector& rnea(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v,
                          const TangentVector& a) {
  compute_joint_placements(model, data, q);
  return rnea_from_placements(model, data, q, v, a);
}

const TangentVector& rnea_from_placements(const Model& model, Data& data, const ConfigVector& q,
                                          const TangentVector& v, const TangentVector& a) {
  const int nb = model.n_bodies;
  const Matrix3 R0 = base_rotation(q);
  // Base (body 0): its local twist and acceleration; gravity as base acceleration -g.
  data.v[0] = v.segment<3>(0);
  data.w[0] = v.segment<3>(3);
  data.a[0].noalias() = a.segment<3>(0) - R0.transpose() * model.gravity;
  data.alpha[0] = a.segment<3>(3);
  // Forward pass, RBDA Table 5.1: v_i = iXp v_p + S qd; a_i = iXp a_p + S qdd + v_i x S qd;
  // f_i = I_i a_i + v_i x* I_i v_i.
  for (int i = 0; i < nb; ++i) {
    if (i > 0) {
      const int p = model.parent[i];
      const Matrix3& E = data.liR[i];  // parent <- body
      const Vector3& r = data.lip[i];  // body origin in the parent frame [m]
      data.w[i].noalias() = E.transpose() * data.w[p];
      data.v[i].noalias() = E.transpose() * (data.v[p] + data.w[p].cross(r));
      data.alpha[i].noalias() = E.transpose() * data.alpha[p];
      data.a[i].noalias() = E.transpose() * (data.a[p] + data.alpha[p].cross(r));
      const Vector3& e = model.joint_axis[i];
      const double qd = v[5 + i], qdd = a[5 + i];
      if (model.joint_type[i] == JointType::prismatic) {
        data.v[i] += e * qd;
        data.a[i] += e * qdd + data.w[i].cross(e * qd);
      } else {
        const Vector3 u = e * qd;
        data.w[i] += u;
        data.alpha[i] += e * qdd + data.w[i].cross(u);
        data.a[i] += data.v[i].cross(u);
      }
    }
    // Spatial inertia at the body origin: f = m v - h x w, n = I_o w + h x v (h = m c).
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
  // Backward pass: tau_i = S^T f_i; f_p += pXi^* f_i.
  TangentVector& tau = data.tau;
  for (int i = nb - 1; i > 0; --i) {
    const int p = model.parent[i];
    const Vector3& e = model.joint_axis[i];
    tau[5 + i] = model.joint_type[i] == JointType::prismatic ? e.dot(data.f[i]) : e.dot(data.n[i]);
    const Vector3 fp = data.liR[i] * data.f[i];
    data.n[p].noalias() += data.liR[i] * data.n[i] + data.lip[i].cross(fp);
    data.f[p] += fp;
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
    if (i > 0) data.a[i].noalias() = data.liR[i].transpose() * data.a[model.parent[i]];
    data.f[i] = model.mass[i] * data.a[i];
    data.n[i] = model.first_moment[i].cross(data.a[i]);
  }
  TangentVector& tau = data.tau;
  for (int i = nb - 1; i > 0; --i) {
    const int p = model.parent[i];
    const Vector3& e = model.joint_axis[i];
    tau[5 + i] = model.joint_type[i] == JointType::prismatic ? e.dot(data.f[i]) : e.dot(data.n[i]);
    const Vector3 fp = data.liR[i] * data.f[i];
    data.n[p].noalias() += data.liR[i] * data.n[i] + data.lip[i].cross(fp);
    data.f[p] += fp;
  }
  tau.segment<3>(0) = data.f[0];
  tau.segment<3>(3) = data.n[0];
  return tau;
}

}  // namespace walkreach::model
