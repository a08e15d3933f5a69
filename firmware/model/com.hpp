// Centre of mass, its Jacobian, and the centroidal momentum (Orin & Goswami, "Centroidal
// momentum matrix of a humanoid robot", Autonomous Robots 35, 2013; Orin, Goswami & Lee,
// 2013, Eq. 1: h_G = sum_i iX_G^T I_i v_i).
//
//   center_of_mass(model, data, q)          -> data.com [m] world (runs forward kinematics)
//   jacobian_center_of_mass(model, data, q) -> data.com and data.Jcom (3 x nv), d com = Jcom v
//   centroidal_momentum(model, data, q, v)  -> data.hg = (linear [kg m/s], angular about the
//                                              CoM [kg m^2/s]), world coordinates
// The *_from_kinematics variants use data.oR / op of forward_kinematics() on the same q.
#pragma once

#include "firmware/model/model.hpp"

namespace walkreach::model {

const Vector3& center_of_mass(const Model& model, Data& data, const ConfigVector& q);
const Vector3& center_of_mass_from_kinematics(const Model& model, Data& data);

const Matrix3x& jacobian_center_of_mass(const Model& model, Data& data, const ConfigVector& q);
const Matrix3x& jacobian_center_of_mass_from_kinematics(const Model& model, Data& data);

const Vector6& centroidal_momentum(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v);

}  // namespace walkreach::model
