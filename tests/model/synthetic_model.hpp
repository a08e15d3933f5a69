// A small synthetic model table built with the firmware writer only (no URDF, no host
// tools): base + 4 joints covering the general paths (revolute_y, revolute about a tilted
// axis, prismatic, revolute_z under a rotated placement), 6 frames. Used by the firmware-
// only tests (which also run on aarch64 under qemu) and the model-table fuzz target.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/model/model_table.hpp"
#include "firmware/tables/table.hpp"

namespace walkreach::model::test {

inline std::uint16_t section_id(ModelSection s) { return static_cast<std::uint16_t>(s); }

inline std::size_t build_synthetic_model_table(std::uint8_t* buffer, std::size_t capacity) {
  constexpr int nb = 5, nj = 4, nf = 6;
  tables::TableWriter w(buffer, capacity);
  // The writer keeps its first refusal and finish() returns it (checked at the end), so
  // the adds need no check of their own.
  const std::uint32_t dims[4] = {nj, nb, nf, 0};
  static_cast<void>(w.add(section_id(ModelSection::dims), tables::ElementType::u32, dims, 4));
  const std::int32_t parent[nb] = {-1, 0, 1, 0, 3};
  static_cast<void>(w.add(section_id(ModelSection::body_parent), tables::ElementType::i32, parent, nb));
  const std::uint8_t type[nb] = {0, 2, 4, 5, 3};
  static_cast<void>(w.add(section_id(ModelSection::joint_type), tables::ElementType::u8, type, nb));
  const double s = 0.6, c = 0.8;
  const double axis[nb * 3] = {1, 0, 0, 0, 1, 0, 0, s, c, c, 0, s, 0, 0, 1};
  static_cast<void>(w.add_f64(section_id(ModelSection::joint_axis), axis, nb * 3, 3));
  double placement[nb * 12] = {};
  for (int i = 0; i < nb; ++i) {
    placement[12 * i + 0] = placement[12 * i + 4] = placement[12 * i + 8] = 1.0;
    placement[12 * i + 11] = -0.2 * i;
  }
  placement[12 * 4 + 0] = c, placement[12 * 4 + 1] = -s, placement[12 * 4 + 3] = s, placement[12 * 4 + 4] = c;
  static_cast<void>(w.add_f64(section_id(ModelSection::joint_placement), placement, nb * 12, 12));
  double inertia[nb * 10] = {};
  for (int i = 0; i < nb; ++i) {
    const double row[10] = {1.0 + i, 0.01 * i, 0.0, -0.05, 0.02, 0.001, 0.0, 0.03, 0.0, 0.04};
    std::memcpy(inertia + 10 * i, row, sizeof row);
  }
  static_cast<void>(w.add_f64(section_id(ModelSection::body_inertia), inertia, nb * 10, 10));
  const double limits[nj * 4] = {-1, 1, 3, 50, -2, 2, 3, 50, -0.2, 0.2, 1, 100, -3, 3, 4, 20};
  static_cast<void>(w.add_f64(section_id(ModelSection::joint_limits), limits, nj * 4, 4));
  const std::int32_t frame_body[nf] = {0, 1, 2, 3, 4, 4};
  static_cast<void>(w.add(section_id(ModelSection::frame_body), tables::ElementType::i32, frame_body, nf));
  double frames[nf * 12] = {};
  for (int k = 0; k < nf; ++k) frames[12 * k + 0] = frames[12 * k + 4] = frames[12 * k + 8] = 1.0;
  frames[12 * 5 + 11] = -0.1;
  static_cast<void>(w.add_f64(section_id(ModelSection::frame_placement), frames, nf * 12, 12));
  std::uint8_t names[nf * kNameBytes] = {};
  for (int k = 0; k < nf; ++k) names[k * kNameBytes] = static_cast<std::uint8_t>('A' + k);
  static_cast<void>(w.add(section_id(ModelSection::body_names), tables::ElementType::u8, names, nb * kNameBytes, kNameBytes));
  static_cast<void>(w.add(section_id(ModelSection::joint_names), tables::ElementType::u8, names, nb * kNameBytes, kNameBytes));
  static_cast<void>(w.add(section_id(ModelSection::frame_names), tables::ElementType::u8, names, nf * kNameBytes, kNameBytes));
  const double half[7 + nj] = {0, 0, 1, 0, 0, 0, 1, 0.1, 0.2, 0.05, -0.3};
  static_cast<void>(w.add_f64(section_id(ModelSection::half_sitting), half, 7 + nj));
  const double gravity[3] = {0, 0, -9.81};
  static_cast<void>(w.add_f64(section_id(ModelSection::gravity), gravity, 3));
  std::size_t size = 0;
  if (w.finish(tables::TableKind::model, kModelTableVersion, 0, "fuzz", size) != tables::TableStatus::ok) return 0;
  return size;
}

}  // namespace walkreach::model::test
