#include "firmware/primitives/primitive_model.hpp"

#include <cmath>

namespace walkreach::primitives {

const char* name(PrimitiveStatus status) {
  switch (status) {
    case PrimitiveStatus::ok: return "ok";
    case PrimitiveStatus::table_invalid: return "table_invalid";
    case PrimitiveStatus::missing_section: return "missing_section";
    case PrimitiveStatus::section_shape: return "section_shape";
    case PrimitiveStatus::capacity_exceeded: return "capacity_exceeded";
    case PrimitiveStatus::value_out_of_range: return "value_out_of_range";
    case PrimitiveStatus::goal_invalid: return "goal_invalid";
    case PrimitiveStatus::goal_unreachable: return "goal_unreachable";
    case PrimitiveStatus::not_ready: return "not_ready";
    case PrimitiveStatus::plan_invalid: return "plan_invalid";
    case PrimitiveStatus::plan_mismatch: return "plan_mismatch";
  }
  return "unknown";
}

namespace {

using tables::ElementType;
using tables::TableSection;
using tables::TableStatus;

PrimitiveStatus section(const tables::TableView& view, std::uint16_t id, ElementType type, std::uint32_t count,
                        std::uint32_t columns, TableSection& out) {
  const TableStatus s = view.find(id, type, count, out);
  if (s == TableStatus::missing_section) return PrimitiveStatus::missing_section;
  if (s != TableStatus::ok) return PrimitiveStatus::section_shape;
  if (columns != 0 && out.columns != columns) return PrimitiveStatus::section_shape;
  return PrimitiveStatus::ok;
}

#define WR_TRY(expr)                                     \
  do {                                                   \
    const PrimitiveStatus wr_status_ = (expr);           \
    if (wr_status_ != PrimitiveStatus::ok) return wr_status_; \
  } while (0)

PrimitiveStatus bind(const tables::TableView& view, PrimitiveModel& m) {
  TableSection s;
  WR_TRY(section(view, kSecHeader, ElementType::u32, kHdrFieldCount, 1, s));
  m.nj = static_cast<int>(s.u32(kHdrJoints));
  const int k1 = static_cast<int>(s.u32(kHdrSourcesAction1));
  const int k2 = static_cast<int>(s.u32(kHdrSourcesExtra));
  m.sources = static_cast<int>(s.u32(kHdrSources));
  m.phase_size = static_cast<int>(s.u32(kHdrPhaseTableSize));
  m.pelvis_size = static_cast<int>(s.u32(kHdrPelvisProfileSize));
  m.full_body = s.u32(kHdrFullBody) != 0;
  if (m.nj < 1 || m.nj > capacity::kMaxJoints) return PrimitiveStatus::capacity_exceeded;
  if (k1 < 1 || k2 < 0 || m.sources != k1 + k2 || m.sources + 1 > capacity::kMaxSources)
    return PrimitiveStatus::capacity_exceeded;
  if (m.phase_size < 8 || m.phase_size > capacity::kMaxPhaseTableSize) return PrimitiveStatus::capacity_exceeded;
  if (m.pelvis_size < 2 || m.pelvis_size > capacity::kMaxPelvisProfileSize) return PrimitiveStatus::capacity_exceeded;
  m.sources_action[0] = k1;
  m.sources_action[1] = k1 + k2;
  m.sources_action[2] = k1 + k2;
  for (int a = 0; a < kActions; ++a) {
    m.lwlr_count[a] = static_cast<int>(s.u32(kHdrLwlrCount + a));
    m.lwlr_params[a] = static_cast<int>(s.u32(kHdrLwlrParams + a));
    if (m.lwlr_count[a] < 1 || m.lwlr_count[a] > capacity::kMaxTrainingExamples) return PrimitiveStatus::capacity_exceeded;
    if (m.lwlr_params[a] < 1 || m.lwlr_params[a] > capacity::kMaxTaskParameters) return PrimitiveStatus::capacity_exceeded;
  }
  const auto nj = static_cast<std::uint32_t>(m.nj);

  WR_TRY(section(view, kSecJointIndex, ElementType::u32, nj, 1, s));
  for (int i = 0; i < m.nj; ++i) {
    m.joint_index[i] = s.u32(static_cast<std::uint32_t>(i));
    if (m.joint_index[i] >= static_cast<std::uint32_t>(capacity::kMaxJoints)) return PrimitiveStatus::value_out_of_range;
    for (int k = 0; k < i; ++k)  // each joint driven once
      if (m.joint_index[k] == m.joint_index[i]) return PrimitiveStatus::value_out_of_range;
  }
  WR_TRY(section(view, kSecJointLimits, ElementType::f64, nj * 3, 3, s));
  for (int i = 0; i < m.nj; ++i) {
    m.lower[i] = s.f64(static_cast<std::uint32_t>(3 * i));
    m.upper[i] = s.f64(static_cast<std::uint32_t>(3 * i + 1));
    m.vmax[i] = s.f64(static_cast<std::uint32_t>(3 * i + 2));
    if (!(m.lower[i] < m.upper[i]) || !(m.vmax[i] > 0)) return PrimitiveStatus::value_out_of_range;
  }
  WR_TRY(section(view, kSecTiming, ElementType::f64, 4, 1, s));
  m.period = s.f64(0);
  m.coupling = s.f64(1);
  m.blend_time = s.f64(2);
  // The period must be a whole number of 5 ms ticks (actions switch on tick boundaries).
  const double ticks = m.period * 1e6 / capacity::kControlPeriodUs;
  if (!(m.period > 0.1 && m.period < 10) || std::fabs(ticks - std::round(ticks)) > 1e-6 || !(m.coupling >= 0) ||
      !(m.blend_time > 0 && m.blend_time < m.period))
    return PrimitiveStatus::value_out_of_range;
  m.omega = 2.0 * 3.14159265358979323846 / m.period;

  WR_TRY(section(view, kSecPhaseTable, ElementType::f64, static_cast<std::uint32_t>(m.sources * m.phase_size),
                 static_cast<std::uint32_t>(m.phase_size), s));
  for (int j = 0; j < m.sources; ++j) {
    double* t = m.phase_table[j];
    s.copy_f64(t + 1, static_cast<std::uint32_t>(m.phase_size), static_cast<std::uint32_t>(j * m.phase_size));
    t[0] = t[m.phase_size];
    t[m.phase_size + 1] = t[1];
    t[m.phase_size + 2] = t[2];
  }

  for (int a = 0; a < kActions; ++a) {
    const auto ja = static_cast<std::uint32_t>(m.sources_action[a]);
    WR_TRY(section(view, static_cast<std::uint16_t>(kSecDelays + a), ElementType::f64, nj * ja, ja, s));
    for (int i = 0; i < m.nj; ++i)
      for (int j = 0; j < m.sources_action[a]; ++j) {
        const double v = s.f64(static_cast<std::uint32_t>(i) * ja + static_cast<std::uint32_t>(j));
        if (std::fabs(v) > 64.0) return PrimitiveStatus::value_out_of_range;
        m.delay_phase[a][i][j] = v;
        double u = v / (2.0 * 3.14159265358979323846) * m.phase_size;
        u -= std::floor(u / m.phase_size) * m.phase_size;
        if (u >= m.phase_size) u -= m.phase_size;
        m.delay_units[a][i][j] = u;
      }
    const auto n = static_cast<std::uint32_t>(m.lwlr_count[a]);
    const auto p = static_cast<std::uint32_t>(m.lwlr_params[a]);
    WR_TRY(section(view, static_cast<std::uint16_t>(kSecLwlrParams + a), ElementType::f64, n * p, p, s));
    for (std::uint32_t k = 0; k < p; ++k) m.lwlr_min[a][k] = 1e300, m.lwlr_max[a][k] = -1e300;
    for (std::uint32_t e = 0; e < n; ++e)
      for (std::uint32_t k = 0; k < p; ++k) {
        const double v = s.f64(e * p + k);
        m.lwlr_x[a][e][k] = v;
        m.lwlr_min[a][k] = v < m.lwlr_min[a][k] ? v : m.lwlr_min[a][k];
        m.lwlr_max[a][k] = v > m.lwlr_max[a][k] ? v : m.lwlr_max[a][k];
      }
    const std::uint32_t per_example = nj * (2 + ja);
    WR_TRY(section(view, static_cast<std::uint16_t>(kSecLwlrWeights + a), ElementType::f64, n * per_example,
                   per_example, m.lwlr_weights[a]));
    WR_TRY(section(view, static_cast<std::uint16_t>(kSecLwlrBandwidth + a), ElementType::f64, p, 1, s));
    for (std::uint32_t k = 0; k < p; ++k) {
      m.lwlr_bandwidth[a][k] = s.f64(k);
      if (!(m.lwlr_bandwidth[a][k] > 0)) return PrimitiveStatus::value_out_of_range;
    }
    const auto pp = static_cast<std::uint32_t>(m.pelvis_size);
    WR_TRY(section(view, static_cast<std::uint16_t>(kSecPelvisSpeed + a), ElementType::f64, pp, 1, s));
    s.copy_f64(m.pelvis_speed[a], pp);
    WR_TRY(section(view, static_cast<std::uint16_t>(kSecPelvisSpeedPrev + a), ElementType::f64, pp, 1, s));
    s.copy_f64(m.pelvis_speed_prev[a], pp);
    WR_TRY(section(view, static_cast<std::uint16_t>(kSecPelvisYawRate + a), ElementType::f64, pp, 1, s));
    s.copy_f64(m.pelvis_yaw_rate[a], pp);
  }
  WR_TRY(section(view, kSecPlanner, ElementType::f64, planner::kPlnFieldCount, 1, s));
  s.copy_f64(m.planner, planner::kPlnFieldCount);
  const double* pl = m.planner;
  if (!(pl[planner::kPlnL1Min] > 0 && pl[planner::kPlnL1Min] <= pl[planner::kPlnL1Max] && pl[planner::kPlnL2Min] > 0 && pl[planner::kPlnL2Min] <= pl[planner::kPlnL2Max] &&
        pl[planner::kPlnL1Sigma] > 0 && pl[planner::kPlnL2Sigma] > 0 && pl[planner::kPlnReachStep] > -0.9))
    return PrimitiveStatus::value_out_of_range;
  m.model_hash = view.header().model_hash;
  return PrimitiveStatus::ok;
}

}  // namespace

PrimitiveStatus load_primitive_model(const tables::TableView& view, PrimitiveModel& model) {
  if (!view.valid() || view.header().kind != tables::TableKind::primitives ||
      view.header().kind_version != kPrimitiveTableVersion)
    return PrimitiveStatus::table_invalid;
  const PrimitiveStatus s = bind(view, model);
  if (s != PrimitiveStatus::ok) model.nj = 0;
  return s;
}

PrimitiveStatus load_primitive_table(const std::uint8_t* image, std::size_t size, std::uint64_t expected_model_hash,
                                     tables::TableView& view, PrimitiveModel& model,
                                     tables::TableStatus* table_status) {
  tables::TableExpectation expect;
  expect.kind = tables::TableKind::primitives;
  expect.kind_version = kPrimitiveTableVersion;
  expect.check_model_hash = true;
  expect.model_hash = expected_model_hash;
  const tables::TableStatus ts = view.parse(image, size, expect);
  if (table_status) *table_status = ts;
  if (ts != tables::TableStatus::ok) {
    model.nj = 0;
    return PrimitiveStatus::table_invalid;
  }
  return load_primitive_model(view, model);
}

}  // namespace walkreach::primitives
