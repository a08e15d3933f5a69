// Host reference synthesis (tests): the anechoic mixing of Sec. 3.3.1 driven by the same
// canonical dynamics, written independently of firmware/primitives/synthesis.cpp with
// heap containers and Eigen's dense solvers. Takes the firmware's step plan (the planner
// is tested on its own) and the table image.
#pragma once

#include <cstdint>
#include <vector>

#include "firmware/primitives/synthesis.hpp"

namespace walkreach::primitives {

struct ReferenceTrajectory {
  std::vector<std::vector<double>> q;  // [tick][joint] [rad]
  std::vector<double> v_ref, omega_ref;
};

ReferenceTrajectory reference_synthesis(const PrimitiveModel& model, const Plan& plan);

}  // namespace walkreach::primitives
