// Multibody ZMP on a horizontal ground plane from the base wrench of the floating-base
// inverse dynamics (what the dynamic filter needs; paper Sec. 3.4, Kajita et al. 2003).
// The RNEA base wrench is the total contact wrench the ground must supply for the motion
// (q, v, a): moved to the world, the point of the plane z = ground_height about which its
// horizontal moment vanishes is the ZMP (Sardain & Bessonnet 2004):
//   x = (z_g F_x - N_y) / F_z,  y = (N_x + z_g F_y) / F_z,  (F, N) at the world origin.
#pragma once

#include "firmware/model/model.hpp"

namespace walkreach::model {

struct ContactWrench {
  Vector3 force = Vector3::Zero();   // [N] world
  Vector3 moment = Vector3::Zero();  // [Nm] about the world origin, world
};

// Runs rnea() and writes the ZMP [m] (world; z = ground_height). Returns no_support when
// the vertical ground reaction is not positive (free fall / no contact): zmp then holds NaN.
ModelStatus multibody_zmp(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v,
                          const TangentVector& a, double ground_height, Vector3& zmp, ContactWrench* wrench = nullptr);

// The same from data.tau of an rnea() already run on q.
ModelStatus zmp_from_base_wrench(const Model& model, const Data& data, const ConfigVector& q, double ground_height,
                                 Vector3& zmp, ContactWrench* wrench = nullptr);

}  // namespace walkreach::model
