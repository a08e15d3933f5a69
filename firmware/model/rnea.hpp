// Floating-base inverse dynamics: the recursive Newton-Euler algorithm in body coordinates
// (Featherstone, RBDA 2008, Sec. 5.3, Table 5.1; the floating base as in Sec. 9.3 with the
// base treated as a 6-DoF joint, as Pinocchio does). Gravity enters as a fictitious upward
// acceleration of the base (RBDA Sec. 5.3, "a_0 = -a_g").
//
//   rnea(model, data, q, v, a) -> data.tau = M(q) a + C(q, v) v + g(q)   (nv entries)
//     tau[0..5]: the wrench the base "joint" must receive, force then torque, base frame,
//     base origin. For a robot in contact only with the ground this is the total contact
//     wrench (what multibody_zmp() turns into the ZMP); tau[6..]: joint torques.
//   gravity_torques(model, data, q) -> data.tau = g(q), the same with v = a = 0 (cheaper).
//
// The *_from_placements variants reuse data.liR / lip / sin_q / cos_q from
// compute_joint_placements() on the same q (one sin/cos per joint shared by algorithms).
// Preconditions: check_configuration(q), check_tangent(v), check_tangent(a) (caller, once).
#pragma once

#include "firmware/model/model.hpp"

namespace walkreach::model {

const TangentVector& rnea(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v,
                          const TangentVector& a);
const TangentVector& rnea_from_placements(const Model& model, Data& data, const ConfigVector& q,
                                          const TangentVector& v, const TangentVector& a);

const TangentVector& gravity_torques(const Model& model, Data& data, const ConfigVector& q);
const TangentVector& gravity_torques_from_placements(const Model& model, Data& data, const ConfigVector& q);

}  // namespace walkreach::model
