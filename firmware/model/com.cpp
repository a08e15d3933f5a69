#include "firmware/model/com.hpp"

#include "firmware/model/kinematics.hpp"
#include "firmware/model/scalar3.hpp"

namespace walkreach::model {

const Vector3& center_of_mass(const Model& model, Data& data, const ConfigVector& q) {
  forward_kinematics(model, data, q);
  return center_of_mass_from_kinematics(model, data);
}

const Vector3& center_of_mass_from_kinematics(const Model& model, Data& data) {
  Vector3 sum = Vector3::Zero();  // [kg m]
  for (int i = 0; i < model.n_bodies; ++i)
    sum.noalias() += model.mass[i] * data.op[i] + data.oR[i] * model.first_moment[i];
  data.com = sum / model.total_mass;
  return data.com;
}

const Matrix3x& jacobian_center_of_mass(const Model& model, Data& data, const ConfigVector& q) {
  forward_kinematics(model, data, q);
  return jacobian_center_of_mass_from_kinematics(model, data);
}

const Matrix3x& jacobian_center_of_mass_from_kinematics(const Model& model, Data& data) {
  using detail::V3;
  const int nb = model.n_bodies;
  // Subtree first moments s_i = sum_{k in subtree(i)} m_k c_k (world) [kg m].
  for (int i = 0; i < nb; ++i)
    detail::store(data.subtree_moment[i], model.mass[i] * detail::load(data.op[i]) +
                                              detail::mul(data.oR[i], detail::load(model.first_moment[i])));
  for (int i = nb - 1; i > 0; --i) {
    Vector3& sp = data.subtree_moment[model.parent[i]];
    detail::store(sp, detail::load(sp) + detail::load(data.subtree_moment[i]));
  }
  const double inv_mass = 1.0 / model.total_mass;
  data.com = data.subtree_moment[0] * inv_mass;
  // Joint column i: d com / d q_i = a_i x (s_i - M_i p_i) / M (revolute), a_i M_i / M
  // (prismatic), with a_i the joint axis in the world and M_i the subtree mass.
  double* J = data.Jcom.data();  // column-major 3 x kMaxNv
  for (int i = 1; i < nb; ++i) {
    const int k = model.elementary_axis[i];
    V3 axis;
    if (k >= 0) {
      const double* col = data.oR[i].data() + 3 * k;
      axis = {col[0], col[1], col[2]};
    } else {
      axis = detail::mul(data.oR[i], detail::load(model.joint_axis[i]));
    }
    V3 column;
    if (model.joint_type[i] == JointType::prismatic) {
      column = (model.subtree_mass[i] * inv_mass) * axis;
    } else {
      const V3 arm = detail::load(data.subtree_moment[i]) - model.subtree_mass[i] * detail::load(data.op[i]);
      column = inv_mass * detail::cross(axis, arm);
    }
    double* out = J + 3 * (5 + i);
    out[0] = column.x;
    out[1] = column.y;
    out[2] = column.z;
  }
  // Base columns: d com = R v_lin + (R w) x (com - p_base).
  const Matrix3& R0 = data.oR[0];
  const Vector3 r = data.com - data.op[0];
  data.Jcom.block<3, 3>(0, 0) = R0;
  for (int k = 0; k < 3; ++k) data.Jcom.col(3 + k) = R0.col(k).cross(r);
  return data.Jcom;
}

const Vector6& centroidal_momentum(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v) {
  forward_kinematics(model, data, q);
  const int nb = model.n_bodies;
  data.v[0] = v.segment<3>(0);
  data.w[0] = v.segment<3>(3);
  Vector3 linear = Vector3::Zero();     // [kg m/s] world
  Vector3 angular_o = Vector3::Zero();  // [kg m^2/s] about the world origin
  Vector3 moment = Vector3::Zero();     // sum m_i c_i [kg m]
  for (int i = 0; i < nb; ++i) {
    if (i > 0) {  // RBDA Table 5.1 velocity recursion, body coordinates
      const int p = model.parent[i];
      const Matrix3 E = data.oR[p].transpose() * data.oR[i];  // parent <- body
      const Vector3 r = data.oR[p].transpose() * (data.op[i] - data.op[p]);
      data.w[i].noalias() = E.transpose() * data.w[p];
      data.v[i].noalias() = E.transpose() * (data.v[p] + data.w[p].cross(r));
      const Vector3 u = model.joint_axis[i] * v[5 + i];
      if (model.joint_type[i] == JointType::prismatic) data.v[i] += u; else data.w[i] += u;
    }
    // Body momentum at its origin (body frame): l = m v - h x w, k = I_o w + h x v.
    const Vector3& h = model.first_moment[i];
    const Vector3 l = model.mass[i] * data.v[i] - h.cross(data.w[i]);
    const Vector3 k = model.inertia_origin[i] * data.w[i] + h.cross(data.v[i]);
    const Vector3 lw = data.oR[i] * l;
    linear += lw;
    angular_o.noalias() += data.op[i].cross(lw) + data.oR[i] * k;
    moment.noalias() += model.mass[i] * data.op[i] + data.oR[i] * h;
  }
  data.com = moment / model.total_mass;
  data.hg.head<3>() = linear;
  data.hg.tail<3>() = angular_o - data.com.cross(linear);  // shift to the CoM
  return data.hg;
}

}  // namespace walkreach::model
