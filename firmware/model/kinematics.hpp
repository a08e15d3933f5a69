// Forward kinematics and frame Jacobians of the floating-base tree (Featherstone, "Rigid
// Body Dynamics Algorithms" (RBDA), 2008, Ch. 4; conventions in firmware/model/model.hpp).
//
// Two stages, so that one sin/cos per joint serves every algorithm on the same q:
//   compute_joint_placements(model, data, q)  -> data.sin_q, cos_q, liR, lip
//   forward_kinematics(model, data, q)        -> data.oR, op (calls the first stage)
//   forward_kinematics_from_placements(model, data, q) -> data.oR, op (stage 1 done)
//   update_frame_placements(model, data)      -> data.oRf, opf (after forward kinematics)
//   frame_jacobian(model, data, frame, J)     -> 6 x nv (after forward kinematics)
// Preconditions (checked once at the API boundary by the caller, check_configuration()):
// q finite with a unit base quaternion; frame index in range.
#pragma once

#include "firmware/model/model.hpp"

namespace walkreach::model {

void compute_joint_placements(const Model& model, Data& data, const ConfigVector& q);
void forward_kinematics_from_placements(const Model& model, Data& data, const ConfigVector& q);
inline void forward_kinematics(const Model& model, Data& data, const ConfigVector& q) {
  compute_joint_placements(model, data, q);
  forward_kinematics_from_placements(model, data, q);
}
void update_frame_placements(const Model& model, Data& data);

// Jacobian of frame `frame`: rows 0-2 the linear velocity of the frame origin, rows 3-5
// the angular velocity, both in world coordinates (Pinocchio's LOCAL_WORLD_ALIGNED), with
// respect to v (base columns: the base's local twist). Uses data.oR/op (forward
// kinematics done); writes the first nv columns of J.
void frame_jacobian(const Model& model, const Data& data, int frame, Matrix6x& J);

// Base rotation (world <- base) from the unit quaternion q[3..6] = (x, y, z, w).
Matrix3 base_rotation(const ConfigVector& q);

}  // namespace walkreach::model
