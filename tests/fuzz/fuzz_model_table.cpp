// libFuzzer target: load_model() must refuse every invalid model table with a status, never
// crash or read out of bounds, and the algorithms must run on whatever it accepts. The
// input patches a valid synthetic model table (a 5-body tree with every joint type) byte by
// byte behind a resealed CRC, so the fuzzer reaches the content checks.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/common/checksum.hpp"
#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/model_table.hpp"
#include "firmware/model/rnea.hpp"
#include "firmware/model/zmp.hpp"
#include "firmware/tables/table.hpp"

namespace {

using namespace walkreach;
using model::ModelSection;

std::uint16_t id(ModelSection s) { return static_cast<std::uint16_t>(s); }

// Base table: base + 4 joints (revolute_y, revolute about a tilted axis, prismatic,
// revolute_z under a rotated placement), 6 frames.
std::size_t build_base(std::uint8_t* buffer, std::size_t capacity) {
  constexpr int nb = 5, nj = 4, nf = 6;
  tables::TableWriter w(buffer, capacity);
  const std::uint32_t dims[4] = {nj, nb, nf, 0};
  w.add(id(ModelSection::dims), tables::ElementType::u32, dims, 4);
  const std::int32_t parent[nb] = {-1, 0, 1, 0, 3};
  w.add(id(ModelSection::body_parent), tables::ElementType::i32, parent, nb);
  const std::uint8_t type[nb] = {0, 2, 4, 5, 3};
  w.add(id(ModelSection::joint_type), tables::ElementType::u8, type, nb);
  const double s = 0.6, c = 0.8;
  const double axis[nb * 3] = {1, 0, 0, 0, 1, 0, 0, s, c, c, 0, s, 0, 0, 1};
  w.add_f64(id(ModelSection::joint_axis), axis, nb * 3, 3);
  double placement[nb * 12] = {};
  for (int i = 0; i < nb; ++i) {
    placement[12 * i + 0] = placement[12 * i + 4] = placement[12 * i + 8] = 1.0;
    placement[12 * i + 11] = -0.2 * i;
  }
  placement[12 * 4 + 0] = c, placement[12 * 4 + 1] = -s, placement[12 * 4 + 3] = s, placement[12 * 4 + 4] = c;
  w.add_f64(id(ModelSection::joint_placement), placement, nb * 12, 12);
  double inertia[nb * 10] = {};
  for (int i = 0; i < nb; ++i) {
    const double row[10] = {1.0 + i, 0.01 * i, 0.0, -0.05, 0.02, 0.001, 0.0, 0.03, 0.0, 0.04};
    std::memcpy(inertia + 10 * i, row, sizeof row);
  }
  w.add_f64(id(ModelSection::body_inertia), inertia, nb * 10, 10);
  const double limits[nj * 4] = {-1, 1, 3, 50, -2, 2, 3, 50, -0.2, 0.2, 1, 100, -3, 3, 4, 20};
  w.add_f64(id(ModelSection::joint_limits), limits, nj * 4, 4);
  const std::int32_t frame_body[nf] = {0, 1, 2, 3, 4, 4};
  w.add(id(ModelSection::frame_body), tables::ElementType::i32, frame_body, nf);
  double frames[nf * 12] = {};
  for (int k = 0; k < nf; ++k) frames[12 * k + 0] = frames[12 * k + 4] = frames[12 * k + 8] = 1.0;
  frames[12 * 5 + 11] = -0.1;
  w.add_f64(id(ModelSection::frame_placement), frames, nf * 12, 12);
  std::uint8_t names[nf * model::kNameBytes] = {};
  for (int k = 0; k < nf; ++k) names[k * model::kNameBytes] = static_cast<std::uint8_t>('A' + k);
  w.add(id(ModelSection::body_names), tables::ElementType::u8, names, nb * model::kNameBytes, model::kNameBytes);
  w.add(id(ModelSection::joint_names), tables::ElementType::u8, names, nb * model::kNameBytes, model::kNameBytes);
  w.add(id(ModelSection::frame_names), tables::ElementType::u8, names, nf * model::kNameBytes, model::kNameBytes);
  const double half[7 + nj] = {0, 0, 1, 0, 0, 0, 1, 0.1, 0.2, 0.05, -0.3};
  w.add_f64(id(ModelSection::half_sitting), half, 7 + nj);
  const double gravity[3] = {0, 0, -9.81};
  w.add_f64(id(ModelSection::gravity), gravity, 3);
  std::size_t size = 0;
  w.finish(tables::TableKind::model, model::kModelTableVersion, 0, "fuzz", size);
  return size;
}

// Recomputes the content hash and CRC trailer (table.hpp layout) after patching.
void reseal(std::uint8_t* t, std::size_t n) {
  std::uint16_t sections;
  std::memcpy(&sections, t + 14, 2);
  const std::size_t begin = (tables::kHeaderBytes + tables::kSectionEntryBytes * sections + 7) & ~std::size_t{7};
  if (begin > n - tables::kCrcBytes) return;
  const std::uint64_t content = fnv1a64(t + begin, n - tables::kCrcBytes - begin);
  std::memcpy(t + 32, &content, 8);
  std::memcpy(t + 24, &content, 8);  // kind model: model hash = content hash
  const std::uint32_t crc = crc32(t, n - tables::kCrcBytes);
  std::memcpy(t + n - tables::kCrcBytes, &crc, 4);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::uint8_t base[16384];
  static const std::size_t base_size = build_base(base, sizeof base);
  static std::uint8_t image[16384];
  static tables::TableView view;
  static model::Model m;
  static model::Data d;
  if (base_size == 0) return 0;
  std::memcpy(image, base, base_size);
  // Patches: (offset lo, offset hi, value) triples, anywhere after the magic and version.
  for (std::size_t k = 0; k + 3 <= size; k += 3) {
    const std::size_t offset = 10 + (static_cast<std::size_t>(data[k]) | static_cast<std::size_t>(data[k + 1]) << 8) %
                                        (base_size - 14);
    image[offset] = data[k + 2];
  }
  reseal(image, base_size);
  if (view.parse(image, base_size, {tables::TableKind::model, 0, false, 0}) != tables::TableStatus::ok) return 0;
  model::ModelLoadError where;
  if (model::load_model(view, m, &where) != model::ModelStatus::ok) return 0;
  // Accepted: every algorithm runs on the half-sitting configuration.
  const model::ConfigVector& q = m.half_sitting;
  if (model::check_configuration(m, q) != model::ModelStatus::ok) return 0;
  model::TangentVector v = model::TangentVector::Constant(0.5), a = model::TangentVector::Constant(-1.0);
  model::rnea(m, d, q, v, a);
  model::gravity_torques(m, d, q);
  model::jacobian_center_of_mass(m, d, q);
  model::centroidal_momentum(m, d, q, v);
  model::forward_kinematics(m, d, q);
  model::update_frame_placements(m, d);
  model::Matrix6x J;
  for (int f = 0; f < m.n_frames; ++f) model::frame_jacobian(m, d, f, J);
  model::Vector3 zmp;
  model::multibody_zmp(m, d, q, v, a, 0.0, zmp);
  return 0;
}
