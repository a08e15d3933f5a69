// The robot model a primitive table is trained for: its hash (carried in the table header)
// and its joint limits, with a check that every HRP-2 joint the primitives use is a joint
// of the model at the controller's index (docs/primitives.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/demos/generator.hpp"

namespace walkreach::primitives {

struct ModelInfo {
  std::uint64_t hash = 0;
  std::vector<demos::JointLimit> limits;  // hrp2_joint_names order
};

// Throws host::TableFileError naming the file and the offending joint.
ModelInfo read_model_table(const std::vector<std::uint8_t>& image, const std::string& source);
ModelInfo read_model_table_file(const std::string& path);

}  // namespace walkreach::primitives
