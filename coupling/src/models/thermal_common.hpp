#pragma once
// What the heat-solver scene models (column1d, fv3d) share: the exposure cycle
// and tolerances, the lamp's spectral split, the window-side and platform-side
// boundaries, and how they are read. One definition, so both models name and
// document these keys the same way.
#include <memory>
#include <vector>

#include "sinter/coupling/context.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/thermal/column1d.hpp"
#include "sinter/thermal/lamp_irradiance_map.hpp"

namespace sinter::coupling {

// sintering_time, cooling_time, history_interval, bed_conductivity, gas, rtol, atol, max_step, max_steps.
std::vector<ParameterSpec> thermal_cycle_specs();
// lamp.power, lamp.efficiency.
std::vector<ParameterSpec> lamp_power_specs();
// lamp.window_reflectance, lamp.window_absorbed_fraction, lamp.powder_absorptivity, lamp.extinction_scale.
std::vector<ParameterSpec> lamp_split_specs();
// lamp.peak_ratio, lamp.zone_width, lamp.zone_length, lamp.zone{1,2}_{x,y}: the two hot zones of the paper's lamp.
std::vector<ParameterSpec> lamp_hot_zone_specs();
// bottom.h, bottom.emissivity, bottom.temperature, top.h, top.temperature.
std::vector<ParameterSpec> column_boundary_specs();

// The materials of the column (window, powder solid, gas, bed conductivity model).
thermal::ColumnMaterials column_materials(const ParameterView& p, const BuildContext& ctx);
// The hot-zone irradiance map (uniform background + the two zones) of width x height carrying `radiated` W.
std::shared_ptr<thermal::LampIrradianceMap> hot_zone_map(const ParameterView& p, double width, double height,
                                                         double radiated);
// The lamp's split; throws std::invalid_argument if reflectance + window absorption exceed 1.
thermal::LampSplit lamp_split(const ParameterView& p, const BuildContext& ctx);

}  // namespace sinter::coupling
