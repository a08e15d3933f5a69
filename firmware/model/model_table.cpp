#include "firmware/model/model_table.hpp"

#include <cmath>
#include <cstring>

namespace walkreach::model {

const char* name(ModelSection section) {
  switch (section) {
    case ModelSection::dims: return "dims";
    case ModelSection::body_parent: return "body_parent";
    case ModelSection::joint_type: return "joint_type";
    case ModelSection::joint_axis: return "joint_axis";
    case ModelSection::joint_placement: return "joint_placement";
    case ModelSection::body_inertia: return "body_inertia";
    case ModelSection::joint_limits: return "joint_limits";
    case ModelSection::frame_body: return "frame_body";
    case ModelSection::frame_placement: return "frame_placement";
    case ModelSection::body_names: return "body_names";
    case ModelSection::joint_names: return "joint_names";
    case ModelSection::frame_names: return "frame_names";
    case ModelSection::half_sitting: return "half_sitting";
    case ModelSection::gravity: return "gravity";
  }
  return "unknown";
}

namespace {

using tables::ElementType;
using tables::TableSection;
using tables::TableStatus;

struct Loader {
  const tables::TableView& table;
  ModelLoadError* error;

  ModelStatus fail(ModelStatus status, ModelSection section, int index = -1) const {
    if (error) *error = {status, section, index};
    return status;
  }
  // Finds a section with exact type, element count and columns.
  ModelStatus get(ModelSection id, ElementType type, std::uint32_t count, std::uint32_t columns,
                  TableSection& out) const {
    const TableStatus s = table.find(static_cast<std::uint16_t>(id), type, 0, out);
    if (s == TableStatus::missing_section) return fail(ModelStatus::missing_section, id);
    if (s != TableStatus::ok || out.count != count || out.columns != columns)
      return fail(ModelStatus::section_shape, id);
    return ModelStatus::ok;
  }
};

void read_placement(const TableSection& s, int row, Matrix3& R, Vector3& t) {
  double x[12];
  s.copy_f64(x, 12, static_cast<std::uint32_t>(row) * 12);
  R << x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8];
  t << x[9], x[10], x[11];
}

bool orthonormal(const Matrix3& R) {
  return (R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff() <= 1e-9 && R.determinant() > 0.0;
}

bool read_name(const TableSection& s, int row, char (&out)[kNameBytes]) {
  for (int k = 0; k < kNameBytes; ++k) out[k] = static_cast<char>(s.u8(static_cast<std::uint32_t>(row * kNameBytes + k)));
  return out[0] != '\0' && std::memchr(out, '\0', kNameBytes) != nullptr;
}

// Sylvester's criterion on the symmetric 3x3 inertia.
bool positive_definite(const Matrix3& I) {
  const double d1 = I(0, 0);
  const double d2 = I(0, 0) * I(1, 1) - I(0, 1) * I(1, 0);
  return d1 > 0.0 && d2 > 0.0 && I.determinant() > 0.0;
}

}  // namespace

ModelStatus load_model(const tables::TableView& table, Model& model, ModelLoadError* error) {
  const Loader L{table, error};
  if (!table.valid() || table.header().kind != tables::TableKind::model ||
      table.header().kind_version != kModelTableVersion)
    return L.fail(ModelStatus::wrong_kind, ModelSection::dims);

  TableSection s;
  ModelStatus st = L.get(ModelSection::dims, ElementType::u32, 4, 1, s);
  if (st != ModelStatus::ok) return st;
  const std::uint32_t nj_u = s.u32(0), nb_u = s.u32(1), nf_u = s.u32(2);
  if (nj_u > static_cast<std::uint32_t>(kMaxJoints)) return L.fail(ModelStatus::too_many_joints, ModelSection::dims, 0);
  if (nb_u != nj_u + 1) return L.fail(ModelStatus::bad_topology, ModelSection::dims, 1);
  if (nf_u > static_cast<std::uint32_t>(kMaxFrames)) return L.fail(ModelStatus::too_many_frames, ModelSection::dims, 2);
  const int nj = static_cast<int>(nj_u), nb = static_cast<int>(nb_u), nf = static_cast<int>(nf_u);
  model.n_joints = nj;
  model.n_bodies = nb;
  model.n_frames = nf;
  model.nq = 7 + nj;
  model.nv = 6 + nj;

  // Topology: parents before children, only the base without a parent.
  if ((st = L.get(ModelSection::body_parent, ElementType::i32, nb_u, 1, s)) != ModelStatus::ok) return st;
  for (int i = 0; i < nb; ++i) {
    const std::int32_t p = s.i32(static_cast<std::uint32_t>(i));
    if ((i == 0 && p != -1) || (i > 0 && (p < 0 || p >= i)))
      return L.fail(ModelStatus::bad_topology, ModelSection::body_parent, i);
    model.parent[i] = static_cast<std::int16_t>(p);
  }
  if ((st = L.get(ModelSection::joint_type, ElementType::u8, nb_u, 1, s)) != ModelStatus::ok) return st;
  for (int i = 0; i < nb; ++i) {
    const std::uint8_t t = s.u8(static_cast<std::uint32_t>(i));
    const bool base_ok = i == 0 && t == static_cast<std::uint8_t>(JointType::free_flyer);
    const bool joint_ok = i > 0 && t >= static_cast<std::uint8_t>(JointType::revolute_x) &&
                          t <= static_cast<std::uint8_t>(JointType::prismatic);
    if (!base_ok && !joint_ok) return L.fail(ModelStatus::bad_joint_type, ModelSection::joint_type, i);
    model.joint_type[i] = static_cast<JointType>(t);
  }
  if ((st = L.get(ModelSection::joint_axis, ElementType::f64, nb_u * 3, 3, s)) != ModelStatus::ok) return st;
  for (int i = 0; i < nb; ++i) {
    double x[3];
    s.copy_f64(x, 3, static_cast<std::uint32_t>(i) * 3);
    model.joint_axis[i] = Vector3(x[0], x[1], x[2]);
    if (i > 0 && std::fabs(model.joint_axis[i].norm() - 1.0) > 1e-9)
      return L.fail(ModelStatus::bad_axis, ModelSection::joint_axis, i);
    // An axis-specialized type must have exactly its axis.
    const JointType t = model.joint_type[i];
    if (t == JointType::revolute_x || t == JointType::revolute_y || t == JointType::revolute_z) {
      Vector3 e = Vector3::Zero();
      e[static_cast<int>(t) - static_cast<int>(JointType::revolute_x)] = 1.0;
      if (model.joint_axis[i] != e) return L.fail(ModelStatus::bad_axis, ModelSection::joint_axis, i);
    }
  }
  if ((st = L.get(ModelSection::joint_placement, ElementType::f64, nb_u * 12, 12, s)) != ModelStatus::ok) return st;
  for (int i = 0; i < nb; ++i) {
    read_placement(s, i, model.placement_rotation[i], model.placement_translation[i]);
    if (!orthonormal(model.placement_rotation[i]))
      return L.fail(ModelStatus::bad_rotation, ModelSection::joint_placement, i);
    model.placement_rotation_identity[i] = model.placement_rotation[i] == Matrix3::Identity();
    model.placement_translation_zero[i] = model.placement_translation[i] == Vector3::Zero();
    const JointType t = model.joint_type[i];
    const bool axis_joint = t == JointType::revolute_x || t == JointType::revolute_y || t == JointType::revolute_z;
    model.elementary_axis[i] = static_cast<std::int8_t>(
        i > 0 && axis_joint && model.placement_rotation_identity[i]
            ? static_cast<int>(t) - static_cast<int>(JointType::revolute_x) : -1);
  }
  if ((st = L.get(ModelSection::body_inertia, ElementType::f64, nb_u * 10, 10, s)) != ModelStatus::ok) return st;
  model.total_mass = 0.0;
  for (int i = 0; i < nb; ++i) {
    double x[10];
    s.copy_f64(x, 10, static_cast<std::uint32_t>(i) * 10);
    const double m = x[0];
    model.mass[i] = m;
    model.com[i] = Vector3(x[1], x[2], x[3]);
    model.inertia_com[i] << x[4], x[5], x[6], x[5], x[7], x[8], x[6], x[8], x[9];
    if (!(m > 0.0) || !positive_definite(model.inertia_com[i]))
      return L.fail(ModelStatus::bad_inertia, ModelSection::body_inertia, i);
    model.first_moment[i] = m * model.com[i];
    const Vector3& c = model.com[i];
    // Parallel-axis theorem (RBDA Eq. 2.63): I_o = I_c + m ([c]x [c]x^T) = I_c + m (c.c I - c c^T).
    model.inertia_origin[i] = model.inertia_com[i] + m * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
    model.total_mass += m;
  }
  // Subtree masses and support masks (parents precede children).
  for (int i = 0; i < nb; ++i) {
    model.subtree_mass[i] = model.mass[i];
    model.support[i] = (i > 0 ? model.support[model.parent[i]] : 0u) | (std::uint64_t{1} << i);
  }
  for (int i = nb - 1; i > 0; --i) model.subtree_mass[model.parent[i]] += model.subtree_mass[i];

  if ((st = L.get(ModelSection::joint_limits, ElementType::f64, nj_u * 4, 4, s)) != ModelStatus::ok) return st;
  for (int j = 0; j < nj; ++j) {
    double x[4];
    s.copy_f64(x, 4, static_cast<std::uint32_t>(j) * 4);
    if (!(x[0] <= x[1]) || !(x[2] > 0.0) || !(x[3] > 0.0))
      return L.fail(ModelStatus::bad_limits, ModelSection::joint_limits, j);
    model.lower_limit[j] = x[0];
    model.upper_limit[j] = x[1];
    model.velocity_limit[j] = x[2];
    model.effort_limit[j] = x[3];
  }

  if ((st = L.get(ModelSection::frame_body, ElementType::i32, nf_u, 1, s)) != ModelStatus::ok) return st;
  for (int k = 0; k < nf; ++k) {
    const std::int32_t b = s.i32(static_cast<std::uint32_t>(k));
    if (b < 0 || b >= nb) return L.fail(ModelStatus::bad_topology, ModelSection::frame_body, k);
    model.frame_body[k] = static_cast<std::int16_t>(b);
  }
  if ((st = L.get(ModelSection::frame_placement, ElementType::f64, nf_u * 12, 12, s)) != ModelStatus::ok) return st;
  for (int k = 0; k < nf; ++k) {
    read_placement(s, k, model.frame_rotation[k], model.frame_translation[k]);
    if (!orthonormal(model.frame_rotation[k]))
      return L.fail(ModelStatus::bad_rotation, ModelSection::frame_placement, k);
  }

  const std::uint32_t name_bytes = static_cast<std::uint32_t>(kNameBytes);
  if ((st = L.get(ModelSection::body_names, ElementType::u8, nb_u * name_bytes, name_bytes, s)) != ModelStatus::ok)
    return st;
  for (int i = 0; i < nb; ++i)
    if (!read_name(s, i, model.body_name[i])) return L.fail(ModelStatus::bad_name, ModelSection::body_names, i);
  if ((st = L.get(ModelSection::joint_names, ElementType::u8, nb_u * name_bytes, name_bytes, s)) != ModelStatus::ok)
    return st;
  for (int i = 0; i < nb; ++i)
    if (!read_name(s, i, model.joint_name[i])) return L.fail(ModelStatus::bad_name, ModelSection::joint_names, i);
  if ((st = L.get(ModelSection::frame_names, ElementType::u8, nf_u * name_bytes, name_bytes, s)) != ModelStatus::ok)
    return st;
  for (int k = 0; k < nf; ++k)
    if (!read_name(s, k, model.frame_name[k])) return L.fail(ModelStatus::bad_name, ModelSection::frame_names, k);

  if ((st = L.get(ModelSection::half_sitting, ElementType::f64, 7 + nj_u, 1, s)) != ModelStatus::ok) return st;
  model.half_sitting.setZero();
  s.copy_f64(model.half_sitting.data(), 7 + nj_u);
  if (std::fabs(model.half_sitting.segment<4>(3).norm() - 1.0) > 1e-9)
    return L.fail(ModelStatus::bad_configuration, ModelSection::half_sitting, 3);
  for (int j = 0; j < nj; ++j) {
    const double x = model.half_sitting[7 + j];
    if (x < model.lower_limit[j] - 1e-9 || x > model.upper_limit[j] + 1e-9)
      return L.fail(ModelStatus::bad_configuration, ModelSection::half_sitting, 7 + j);
  }
  if ((st = L.get(ModelSection::gravity, ElementType::f64, 3, 1, s)) != ModelStatus::ok) return st;
  double g[3];
  s.copy_f64(g, 3);
  model.gravity = Vector3(g[0], g[1], g[2]);
  if (error) *error = {};
  return ModelStatus::ok;
}

}  // namespace walkreach::model
