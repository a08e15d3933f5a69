// Host reference synthesis (tests): the anechoic mixing of Sec. 3.3.1 driven by the same
// canonical dynamics, written independently of firmware/primitives/synthesis.cpp with
// heap containers and Eigen's dense solvers. Takes the firmware's step plan (firmware/planner,
// tested on its own in tests/planner) and the table image.
#pragma once

#include <cstdint>
#include <vector>

#include "firmware/planner/plan.hpp"
#include "firmware/primitives/primitive_model.hpp"

namespace walkreach::primitives {

struct ReferenceTrajectory {
  std::vector<std::vector<double>> q;  // [tick][joint] [rad]
  std::vector<double> v_ref, omega_ref;
};

ReferenceTrajectory reference_synthesis(const PrimitiveModel& model, const planner::Plan& plan);

}  // namespace walkreach::primitives
