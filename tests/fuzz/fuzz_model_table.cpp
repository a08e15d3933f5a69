// libFuzzer target: load_model() must refuse every invalid model table with a status, never
// crash or read out of bounds, and the algorithms must run on whatever it accepts. The
// input patches a valid synthetic model table (tests/model/synthetic_model.hpp: a 5-body
// tree with every joint type) byte by byte behind a resealed CRC, so the fuzzer reaches the
// content checks.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "firmware/common/checksum.hpp"
#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/model_table.hpp"
#include "firmware/model/rnea.hpp"
#include "firmware/model/zmp.hpp"
#include "firmware/tables/table.hpp"
#include "tests/model/synthetic_model.hpp"

namespace {

using namespace walkreach;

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
  static const std::size_t base_size = model::test::build_synthetic_model_table(base, sizeof base);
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
  // Any status is an answer (no_support for a fuzzed mass distribution); no_support must
  // leave the documented NaN.
  if (model::multibody_zmp(m, d, q, v, a, 0.0, zmp) == model::ModelStatus::no_support && !std::isnan(zmp.x()))
    std::abort();
  return 0;
}
