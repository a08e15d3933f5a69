// Explicit instantiation of the dense QP solver at the firmware's generic capacity, so
// that every firmware build (including the bare-metal check) compiles the template.
#include "firmware/qp/dense_qp.hpp"

#include "firmware/common/capacity.hpp"

namespace walkreach::qp {

template class DenseQpSolver<capacity::kQpMaxVariables, capacity::kQpMaxConstraints>;

}  // namespace walkreach::qp
