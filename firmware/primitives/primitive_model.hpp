// Learned movement primitives (Sec. 3.3): the constant model, bound from a primitive table
// (TableKind::primitives). docs/primitives.md documents the sections. Host writes them
// (host/primitives/train.cpp); the firmware only reads and runs them.
#pragma once

#include <cstdint>

#include "firmware/common/capacity.hpp"
#include "firmware/planner/planner.hpp"
#include "firmware/tables/table.hpp"

namespace walkreach::primitives {

inline constexpr std::uint16_t kPrimitiveTableVersion = 1;
inline constexpr int kActions = 3;  // planner::Action: normal step, shortened step, standing reach (Sec. 3.1)

// Section ids of the primitive table. Stable; never reuse a number.
enum SectionId : std::uint16_t {
  kSecHeader = 1,        // u32[16]  see HeaderField
  kSecJointIndex = 2,    // u32[nj]  model joint index of each mixed joint
  kSecJointLimits = 3,   // f64[nj x 3] lower [rad], upper [rad], velocity limit [rad/s]
  kSecTiming = 4,        // f64[4]   action period T [s], coupling gain [1/s], blend time [s], reserved
  kSecPhaseTable = 5,    // f64[J x P] baked source j at phase 2 pi k / P (J periodic sources)
  kSecDelays = 10,       // +a-1: f64[nj x J_a] phase offsets omega tau_ij [rad] of action a
  kSecLwlrParams = 20,   // +a-1: f64[n_a x P_a] task parameters of the LWLR memory of action a
  kSecLwlrWeights = 23,  // +a-1: f64[n_a x nj*(2+J_a)] per joint: m_i, w_i0 (s_0), w_i1..w_iJa
  kSecLwlrBandwidth = 26,// +a-1: f64[P_a] kernel width per parameter
  kSecPelvisSpeed = 30,  // +a-1: f64[Pp] forward speed per metre of this step [1/s]:
                         //   v(u) = L_prev prev(u) + L speed(u) (per-sample regression)
  kSecPelvisYawRate = 33,// +a-1: f64[Pp] yaw rate [rad/s]
  kSecPelvisSpeedPrev = 36,  // +a-1: f64[Pp] forward speed per metre of the previous step [1/s]
  kSecPlanner = 40,      // f64[16] see PlannerField
};

enum HeaderField : int {
  kHdrJoints = 0, kHdrSources = 1, kHdrSourcesAction1 = 2, kHdrSourcesExtra = 3, kHdrPhaseTableSize = 4,
  kHdrPelvisProfileSize = 5, kHdrFullBody = 6, kHdrLwlrCount = 7 /* +a-1 */, kHdrLwlrParams = 10 /* +a-1 */,
  kHdrFieldCount = 16
};

enum class [[nodiscard]] PrimitiveStatus : std::uint8_t {
  ok = 0,
  table_invalid = 1,       // the container was refused (see the TableStatus)
  missing_section = 2,
  section_shape = 3,
  capacity_exceeded = 4,   // more joints / sources / examples than the firmware holds
  value_out_of_range = 5,  // a limit, delay, bandwidth or index out of its range
  goal_invalid = 6,        // retired: goals are the planner's (planner::PlannerStatus)
  goal_unreachable = 7,    // retired: see planner::PlannerStatus
  not_ready = 8,           // no model bound, or synthesis before a plan
  plan_invalid = 9,        // a plan that is empty, over capacity or timed for another period
  plan_mismatch = 10,      // update_plan: the plan changes an action already started
};
const char* name(PrimitiveStatus status);

// Constant model. Small arrays are copied in (aligned, used every tick); the LWLR memory
// stays in the table image (used only when the plan changes), which must outlive the model.
struct PrimitiveModel {
  int nj = 0;           // mixed joints
  int sources = 0;      // periodic sources J = k1 + k2
  int sources_action[kActions] = {0, 0, 0};  // J_a: k1, k1 + k2, k1 + k2
  int phase_size = 0;   // P
  int pelvis_size = 0;  // Pp
  bool full_body = false;
  double period = 1.6;       // [s] normalized action duration (Sec. 3.2)
  double omega = 0;          // [rad/s] 2 pi / period
  double coupling = 2.0;     // [1/s] oscillator coupling gain
  double blend_time = 0.4;   // [s] transition blending
  std::uint32_t joint_index[capacity::kMaxJoints] = {};
  double lower[capacity::kMaxJoints] = {}, upper[capacity::kMaxJoints] = {}, vmax[capacity::kMaxJoints] = {};
  // Baked sources with a periodic guard: phase_table[j][k + 1] is sample k, entries 0,
  // P + 1 and P + 2 repeat samples P - 1, 0 and 1 (no index wrapping in the tick).
  double phase_table[capacity::kMaxSources][capacity::kMaxPhaseTableSize + 3] = {};
  double delay_phase[kActions][capacity::kMaxJoints][capacity::kMaxSources] = {};
  // The same delays in phase-table units, wrapped into [0, P): a delay is a rotation.
  double delay_units[kActions][capacity::kMaxJoints][capacity::kMaxSources] = {};
  int lwlr_count[kActions] = {0, 0, 0};
  int lwlr_params[kActions] = {0, 0, 0};
  double lwlr_x[kActions][capacity::kMaxTrainingExamples][capacity::kMaxTaskParameters] = {};
  double lwlr_bandwidth[kActions][capacity::kMaxTaskParameters] = {};
  // Range of the memory per parameter: queries are clamped into it (LWLR does not extrapolate).
  double lwlr_min[kActions][capacity::kMaxTaskParameters] = {}, lwlr_max[kActions][capacity::kMaxTaskParameters] = {};
  tables::TableSection lwlr_weights[kActions];
  double pelvis_speed[kActions][capacity::kMaxPelvisProfileSize] = {};
  double pelvis_speed_prev[kActions][capacity::kMaxPelvisProfileSize] = {};
  double pelvis_yaw_rate[kActions][capacity::kMaxPelvisProfileSize] = {};
  double planner[planner::kPlnFieldCount] = {};  // the planner section (planner::PlannerField)
  std::uint64_t model_hash = 0;
};

inline constexpr int kMaxWeightsPerJoint = 2 + capacity::kMaxSources;

// Binds a validated table view (parse it first with the expected kind and model hash).
// On failure the model is left unusable and the status says what is wrong.
PrimitiveStatus load_primitive_model(const tables::TableView& view, PrimitiveModel& model);

// Parses the image (kind primitives, version, model hash) and binds it. `table_status`
// receives the container status when the container is refused.
PrimitiveStatus load_primitive_table(const std::uint8_t* image, std::size_t size, std::uint64_t expected_model_hash,
                                     tables::TableView& view, PrimitiveModel& model,
                                     tables::TableStatus* table_status = nullptr);

// The step planner's model from a bound primitive model's planner section and action
// period (firmware/planner). not_ready when the primitive model is unusable (nj == 0).
inline planner::PlannerStatus load_planner_model(const PrimitiveModel& model, planner::PlannerModel& out) {
  if (model.nj == 0) {
    out = planner::PlannerModel{};
    return planner::PlannerStatus::not_ready;
  }
  return planner::load_planner_model(model.planner, model.period, out);
}

}  // namespace walkreach::primitives
