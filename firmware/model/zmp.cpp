#include "firmware/model/zmp.hpp"

#include <limits>

#include "firmware/model/kinematics.hpp"
#include "firmware/model/rnea.hpp"

namespace walkreach::model {

ModelStatus multibody_zmp(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v,
                          const TangentVector& a, double ground_height, Vector3& zmp, ContactWrench* wrench) {
  rnea(model, data, q, v, a);
  return zmp_from_base_wrench(model, data, q, ground_height, zmp, wrench);
}

ModelStatus zmp_from_base_wrench(const Model& model, const Data& data, const ConfigVector& q, double ground_height,
                                 Vector3& zmp, ContactWrench* wrench) {
  const Matrix3 R0 = base_rotation(q);
  const Vector3 force = R0 * data.tau.segment<3>(0);                                    // [N] world
  const Vector3 moment = q.head<3>().cross(force) + R0 * data.tau.segment<3>(3);        // [Nm] about O
  if (wrench) {
    wrench->force = force;
    wrench->moment = moment;
  }
  // A vertical reaction below 1e-9 of the weight is no support.
  if (!(force.z() > 1e-9 * model.total_mass * model.gravity.norm())) {
    zmp.setConstant(std::numeric_limits<double>::quiet_NaN());
    return ModelStatus::no_support;
  }
  zmp.x() = (ground_height * force.x() - moment.y()) / force.z();
  zmp.y() = (moment.x() + ground_height * force.y()) / force.z();
  zmp.z() = ground_height;
  return ModelStatus::ok;
}

}  // namespace walkreach::model
