// WPG parameter table: see wpg_table.hpp.
#include "firmware/wpg/wpg_table.hpp"

#include <cmath>

namespace walkreach::wpg {
namespace {

using Field = double WpgConfig::*;
constexpr Field kFields[kWpgParameterCount - 1] = {
    &WpgConfig::sample_period, &WpgConfig::control_period, &WpgConfig::single_support,
    &WpgConfig::double_support, &WpgConfig::start_double_support, &WpgConfig::com_height,
    &WpgConfig::gravity, &WpgConfig::alpha, &WpgConfig::beta,
    &WpgConfig::gamma, &WpgConfig::footstep_regularization, &WpgConfig::foot_length,
    &WpgConfig::foot_width, &WpgConfig::zmp_margin, &WpgConfig::feet_distance,
    &WpgConfig::step_x_min, &WpgConfig::step_x_max, &WpgConfig::step_y_min,
    &WpgConfig::step_y_max, &WpgConfig::max_interfoot_yaw, &WpgConfig::hip_yaw_limit,
    &WpgConfig::step_height, &WpgConfig::footstep_freeze_time, &WpgConfig::terminal_box,
    &WpgConfig::velocity_window, &WpgConfig::max_velocity, &WpgConfig::max_yaw_rate,
    &WpgConfig::max_reference_acceleration, &WpgConfig::max_yaw_acceleration, &WpgConfig::fallback_velocity_scale,
    &WpgConfig::velocity_scale_recovery, nullptr, nullptr, nullptr};

}  // namespace

const char* const kWpgParameterNames[kWpgParameterCount] = {
    "sample_period_s", "control_period_s", "single_support_s", "double_support_s", "start_double_support_s",
    "com_height_m", "gravity_mps2", "alpha", "beta", "gamma", "footstep_regularization", "foot_length_m",
    "foot_width_m", "zmp_margin_m", "feet_distance_m", "step_x_min_m", "step_x_max_m", "step_y_min_m",
    "step_y_max_m", "max_interfoot_yaw_rad", "hip_yaw_limit_rad", "step_height_m", "footstep_freeze_time_s",
    "terminal_box_m", "velocity_window_s", "max_velocity_mps", "max_yaw_rate_radps",
    "max_reference_acceleration_mps2", "max_yaw_acceleration_radps2", "fallback_velocity_scale",
    "velocity_scale_recovery", "reserved_0", "reserved_1", "reserved_2", "qp_max_iterations"};

void config_to_parameters(const WpgConfig& c, double* p) {
  for (int i = 0; i < kWpgParameterCount - 1; ++i) p[i] = kFields[i] ? c.*kFields[i] : 0.0;
  p[kWpgParameterCount - 1] = static_cast<double>(c.qp_max_iterations);
}

void parameters_to_config(const double* p, WpgConfig& c) {
  for (int i = 0; i < kWpgParameterCount - 1; ++i) {
    if (kFields[i]) c.*kFields[i] = p[i];
  }
  const double it = p[kWpgParameterCount - 1];
  c.qp_max_iterations = (it >= 1.0 && it <= 10000.0) ? static_cast<int>(it) : -1;
}

tables::TableStatus write_wpg_table(const WpgConfig& config, std::uint64_t model_hash, std::uint8_t* buffer,
                                    std::size_t capacity, std::size_t& size) {
  double p[kWpgParameterCount];
  config_to_parameters(config, p);
  tables::TableWriter w(buffer, capacity);
  const tables::TableStatus st = w.add_f64(kWpgSectionParameters, p, kWpgParameterCount);
  if (st != tables::TableStatus::ok) return st;
  return w.finish(tables::TableKind::wpg, kWpgTableVersion, model_hash, "wpg parameters", size);
}

tables::TableStatus load_wpg_config(const tables::TableView& view, WpgConfig& config) {
  if (!view.valid()) return tables::TableStatus::too_small;
  if (view.header().kind != tables::TableKind::wpg) return tables::TableStatus::wrong_kind;
  if (view.header().kind_version != kWpgTableVersion) return tables::TableStatus::wrong_kind_version;
  tables::TableSection s;
  const tables::TableStatus st = view.find(kWpgSectionParameters, tables::ElementType::f64, kWpgParameterCount, s);
  if (st != tables::TableStatus::ok) return st;
  double p[kWpgParameterCount];
  s.copy_f64(p, kWpgParameterCount);
  WpgConfig candidate;
  parameters_to_config(p, candidate);
  if (check_config(candidate) != Status::ok) return tables::TableStatus::value_out_of_range;
  config = candidate;
  return tables::TableStatus::ok;
}

}  // namespace walkreach::wpg
