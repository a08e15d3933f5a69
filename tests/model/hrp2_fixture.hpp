// The HRP-2 model as the tests see it: sim/robot/hrp2.urdf -> host URDF reader -> model
// table -> firmware load_model(). Built once per test binary.
#pragma once

#include <algorithm>
#include <memory>
#include <random>
#include <string>

#include "firmware/model/model.hpp"
#include "host/model/urdf_model.hpp"
#include "tests/model/model_test_util.hpp"

namespace walkreach::model::test {

inline const std::string& hrp2_urdf_path() {
  static const std::string path = WALKREACH_HRP2_URDF;
  return path;
}

inline const Model& hrp2_model() {
  static const std::unique_ptr<Model> model = [] {
    const host::RobotDescription robot = host::parse_urdf_file(hrp2_urdf_path());
    return host::load_model_image(host::build_model_table(robot), hrp2_urdf_path());
  }();
  return *model;
}

}  // namespace walkreach::model::test
