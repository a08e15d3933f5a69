// WPG parameters as a table of kind wpg (firmware/tables), so that a flashed table can
// configure the walking pattern generator (CoM height from the model, gait timing,
// weights, foot geometry). Everything derived from them (condensed LIPM matrices,
// Hessian blocks) is computed by init_model() from the loaded configuration.
//
// Layout version 1:
//   section 1: f64[kWpgParameterCount], WpgConfig fields in the order of kWpgParameterNames
//              (qp_max_iterations stored as a double holding an integer).
// Numbers and order never change within a layout version; a new field means version 2.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/tables/table.hpp"
#include "firmware/wpg/wpg.hpp"

namespace walkreach::wpg {

inline constexpr std::uint16_t kWpgTableVersion = 1;
inline constexpr std::uint16_t kWpgSectionParameters = 1;
inline constexpr int kWpgParameterCount = 35;
extern const char* const kWpgParameterNames[kWpgParameterCount];

void config_to_parameters(const WpgConfig& config, double* parameters);
void parameters_to_config(const double* parameters, WpgConfig& config);

tables::TableStatus write_wpg_table(const WpgConfig& config, std::uint64_t model_hash, std::uint8_t* buffer,
                                    std::size_t capacity, std::size_t& size);
// Loads and validates (init_model's checks): value_out_of_range if the parameters do not
// make a valid model; on failure `config` is left unchanged.
tables::TableStatus load_wpg_config(const tables::TableView& view, WpgConfig& config);

}  // namespace walkreach::wpg
