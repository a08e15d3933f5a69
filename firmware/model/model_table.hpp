// The model table (kind model, layout version kModelTableVersion) and its loader. The host
// writes it (`walkreach model build`, host/model/urdf_model.hpp); the firmware and host
// tools load it into a Model. docs/model.md documents the layout.
//
// Sections (row-major matrices; nb = bodies = joints + 1, nj = joints, nf = frames):
//   1 dims            u32 [4]        n_joints, n_bodies, n_frames, 0
//   2 body_parent     i32 [nb]       -1 for the base, else < own index
//   3 joint_type      u8  [nb]       JointType numbers; 0 (free_flyer) for the base only
//   4 joint_axis      f64 [nb x 3]   unit axis in the joint frame
//   5 joint_placement f64 [nb x 12]  rotation (row-major 3x3) then translation [m], parent frame
//   6 body_inertia    f64 [nb x 10]  mass [kg], CoM xyz [m], Ixx Ixy Ixz Iyy Iyz Izz about the CoM
//   7 joint_limits    f64 [nj x 4]   lower, upper [rad|m], velocity [rad/s|m/s], effort [Nm|N]
//   8 frame_body      i32 [nf]
//   9 frame_placement f64 [nf x 12]  rotation then translation in the body frame
//  10 body_names      u8  [nb x 32]  NUL-terminated
//  11 joint_names     u8  [nb x 32]
//  12 frame_names     u8  [nf x 32]
//  13 half_sitting    f64 [7 + nj]   base position, quaternion (x, y, z, w), joints
//  14 gravity         f64 [3]        [m/s^2] world
// The table's model hash (= content hash for kind model) identifies the model; primitive
// tables carry it.
#pragma once

#include <cstdint>

#include "firmware/model/model.hpp"
#include "firmware/tables/table.hpp"

namespace walkreach::model {

inline constexpr std::uint16_t kModelTableVersion = 1;

enum class ModelSection : std::uint16_t {
  dims = 1,
  body_parent = 2,
  joint_type = 3,
  joint_axis = 4,
  joint_placement = 5,
  body_inertia = 6,
  joint_limits = 7,
  frame_body = 8,
  frame_placement = 9,
  body_names = 10,
  joint_names = 11,
  frame_names = 12,
  half_sitting = 13,
  gravity = 14,
};
inline constexpr int kModelSectionCount = 14;
const char* name(ModelSection section);

// What load_model() found wrong: the status, and where (section, element index or -1).
struct ModelLoadError {
  ModelStatus status = ModelStatus::ok;
  ModelSection section = ModelSection::dims;
  int index = -1;
};

// Fills `model` from a parsed, valid table (TableView::parse() done) and validates every
// field: capacities, topology, joint types, unit axes, orthonormal rotations, positive
// mass and positive-definite inertias, limits, names, half-sitting within the limits.
// On failure `model` is partially written: load into an inactive Model and switch only on
// ok (the active model stays active). Precomputes the algorithm caches (first moments,
// inertias about the body origins, subtree masses, support masks, total mass).
ModelStatus load_model(const tables::TableView& table, Model& model, ModelLoadError* error = nullptr);

}  // namespace walkreach::model
