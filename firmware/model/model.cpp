#include "firmware/model/model.hpp"

#include <cmath>
#include <cstring>

namespace walkreach::model {

const char* name(JointType type) {
  switch (type) {
    case JointType::free_flyer: return "free_flyer";
    case JointType::revolute_x: return "revolute_x";
    case JointType::revolute_y: return "revolute_y";
    case JointType::revolute_z: return "revolute_z";
    case JointType::revolute: return "revolute";
    case JointType::prismatic: return "prismatic";
  }
  return "unknown";
}

const char* name(ModelStatus status) {
  switch (status) {
    case ModelStatus::ok: return "ok";
    case ModelStatus::wrong_kind: return "wrong_kind";
    case ModelStatus::missing_section: return "missing_section";
    case ModelStatus::section_shape: return "section_shape";
    case ModelStatus::too_many_joints: return "too_many_joints";
    case ModelStatus::too_many_frames: return "too_many_frames";
    case ModelStatus::bad_topology: return "bad_topology";
    case ModelStatus::bad_joint_type: return "bad_joint_type";
    case ModelStatus::bad_axis: return "bad_axis";
    case ModelStatus::bad_rotation: return "bad_rotation";
    case ModelStatus::bad_inertia: return "bad_inertia";
    case ModelStatus::bad_limits: return "bad_limits";
    case ModelStatus::bad_name: return "bad_name";
    case ModelStatus::bad_configuration: return "bad_configuration";
    case ModelStatus::unknown_frame: return "unknown_frame";
    case ModelStatus::no_support: return "no_support";
    case ModelStatus::non_finite: return "non_finite";
  }
  return "unknown";
}

namespace {
bool same(const char* a, const char* b) { return std::strncmp(a, b, kNameBytes) == 0; }
}  // namespace

int find_frame(const Model& model, const char* frame) {
  for (int k = 0; k < model.n_frames; ++k)
    if (same(model.frame_name[k], frame)) return k;
  return -1;
}
int find_body(const Model& model, const char* body) {
  for (int i = 0; i < model.n_bodies; ++i)
    if (same(model.body_name[i], body)) return i;
  return -1;
}
int find_joint(const Model& model, const char* joint) {
  for (int i = 1; i < model.n_bodies; ++i)
    if (same(model.joint_name[i], joint)) return i - 1;
  return -1;
}

ModelStatus check_configuration(const Model& model, const ConfigVector& q) {
  for (int k = 0; k < model.nq; ++k)
    if (!std::isfinite(q[k])) return ModelStatus::non_finite;
  if (std::fabs(q.segment<4>(3).norm() - 1.0) > 1e-6) return ModelStatus::bad_configuration;
  return ModelStatus::ok;
}

ModelStatus check_tangent(const Model& model, const TangentVector& v) {
  for (int k = 0; k < model.nv; ++k)
    if (!std::isfinite(v[k])) return ModelStatus::non_finite;
  return ModelStatus::ok;
}

}  // namespace walkreach::model
