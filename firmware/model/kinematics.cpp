#include "firmware/model/kinematics.hpp"

#include "firmware/model/axis_rotation.hpp"
#include "firmware/model/fast_trig.hpp"
#include "firmware/model/scalar3.hpp"

namespace walkreach::model {

Matrix3 base_rotation(const ConfigVector& q) {
  const double x = q[3], y = q[4], z = q[5], w = q[6];
  Matrix3 R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),  //
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),   //
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return R;
}

void compute_joint_placements(const Model& model, Data& data, const ConfigVector& q) {
  const int nb = model.n_bodies;
  // One sin/cos per joint (body i <-> q[6 + i]).
  sincos_array(q.data() + 7, data.sin_q + 1, data.cos_q + 1, nb - 1);
  for (int i = 1; i < nb; ++i) {
    if (model.elementary_axis[i] >= 0) continue;  // the algorithms use sin_q / cos_q directly
    const double s = data.sin_q[i], c = data.cos_q[i];
    Matrix3& R = data.liR[i];
    data.lip[i] = model.placement_translation[i];
    switch (model.joint_type[i]) {
      case JointType::revolute_x:  // RBDA Table 2.2 rotations, joint frame -> parent
        R << 1, 0, 0, 0, c, -s, 0, s, c;
        break;
      case JointType::revolute_y:
        R << c, 0, s, 0, 1, 0, -s, 0, c;
        break;
      case JointType::revolute_z:
        R << c, -s, 0, s, c, 0, 0, 0, 1;
        break;
      case JointType::revolute: {  // Rodrigues: c I + s [e]x + (1 - c) e e^T
        const Vector3& e = model.joint_axis[i];
        const double t = 1.0 - c;
        R << t * e.x() * e.x() + c, t * e.x() * e.y() - s * e.z(), t * e.x() * e.z() + s * e.y(),
            t * e.x() * e.y() + s * e.z(), t * e.y() * e.y() + c, t * e.y() * e.z() - s * e.x(),
            t * e.x() * e.z() - s * e.y(), t * e.y() * e.z() + s * e.x(), t * e.z() * e.z() + c;
        break;
      }
      case JointType::prismatic:
      case JointType::free_flyer:
        R.setIdentity();
        data.lip[i].noalias() += model.placement_rotation[i] * (model.joint_axis[i] * q[6 + i]);
        break;
    }
    if (!model.placement_rotation_identity[i]) {
      const Matrix3 joint = R;
      R.noalias() = model.placement_rotation[i] * joint;
    }
  }
}

void forward_kinematics_from_placements(const Model& model, Data& data, const ConfigVector& q) {
  data.oR[0] = base_rotation(q);
  data.op[0] = q.head<3>();
  for (int i = 1; i < model.n_bodies; ++i) {
    const int p = model.parent[i];
    const double c = data.cos_q[i], s = data.sin_q[i];
    const int axis = model.elementary_axis[i];
    const detail::V3 r = detail::load(axis >= 0 ? model.placement_translation[i] : data.lip[i]);
    detail::store(data.op[i], detail::load(data.op[p]) + detail::mul(data.oR[p], r));
    switch (axis) {
      case 0: detail::compose<0>(data.oR[p], c, s, data.oR[i]); break;
      case 1: detail::compose<1>(data.oR[p], c, s, data.oR[i]); break;
      case 2: detail::compose<2>(data.oR[p], c, s, data.oR[i]); break;
      default: data.oR[i].noalias() = data.oR[p] * data.liR[i]; break;
    }
  }
}

void update_frame_placements(const Model& model, Data& data) {
  for (int k = 0; k < model.n_frames; ++k) {
    const int b = model.frame_body[k];
    data.opf[k].noalias() = data.op[b] + data.oR[b] * model.frame_translation[k];
    data.oRf[k].noalias() = data.oR[b] * model.frame_rotation[k];
  }
}

void frame_jacobian(const Model& model, const Data& data, int frame, Matrix6x& J) {
  const int b = model.frame_body[frame];
  const Vector3 p = data.op[b] + data.oR[b] * model.frame_translation[frame];  // [m] world
  J.leftCols(model.nv).setZero();
  // Base columns: the frame origin moves with R v_lin + (R w) x (p - p_base).
  const Matrix3& R0 = data.oR[0];
  const Vector3 r = p - data.op[0];
  J.block<3, 3>(0, 0) = R0;
  for (int k = 0; k < 3; ++k) J.block<3, 1>(0, 3 + k) = R0.col(k).cross(r);
  J.block<3, 3>(3, 3) = R0;
  // Joint columns on the support path: revolute a, a x (p - p_j); prismatic a, 0.
  for (int i = b; i > 0; i = model.parent[i]) {
    const Vector3 axis = data.oR[i] * model.joint_axis[i];
    if (model.joint_type[i] == JointType::prismatic) {
      J.block<3, 1>(0, 5 + i) = axis;
    } else {
      J.block<3, 1>(0, 5 + i) = axis.cross(p - data.op[i]);
      J.block<3, 1>(3, 5 + i) = axis;
    }
  }
}

}  // namespace walkreach::model
