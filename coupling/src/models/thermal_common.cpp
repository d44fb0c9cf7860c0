#include "thermal_common.hpp"

#include <stdexcept>

namespace sinter::coupling {

std::vector<ParameterSpec> thermal_cycle_specs() {
  return {number("sintering_time", 20.0, "s", "lamp-on time per layer").at_least(0.0),
          number("cooling_time", 20.0, "s", "lamp-off time until the next layer (the next deposition)").at_least(0.0),
          number("history_interval", 0.05, "s", "temperature sampling interval handed to the sintering stage").above(0.0),
          text("bed_conductivity", "zehner_schlunder", "effective conductivity model of the powder bed")
              .one_of(thermal::effective_conductivity_models()),
          text("gas", "air", "gas filling the pores (name in the materials file, [gases.*])").refers_to("gases"),
          number("rtol", 1e-6, "", "CVODE relative tolerance").range(1e-12, 1e-2),
          number("atol", 1e-6, "K", "CVODE absolute tolerance").range(1e-14, 1.0),
          number("max_step", 0.0, "s", "largest CVODE step, 0 = unlimited").at_least(0.0),
          integer("max_steps", 100000, "most CVODE steps per lamp-on or lamp-off segment").range(1, 100000000)};
}

std::vector<ParameterSpec> lamp_power_specs() {
  return {number("lamp.power", 500.0, "W", "electrical lamp power").at_least(0.0),
          number("lamp.efficiency", 0.85, "", "fraction of the lamp power radiated towards the window").range(0.0, 1.0)};
}

std::vector<ParameterSpec> lamp_split_specs() {
  return {
      number("lamp.window_reflectance", 0.07, "", "fraction reflected at the window's faces (Fresnel, 4 faces)").range(0.0, 1.0),
      number("lamp.window_absorbed_fraction", 0.12, "",
             "fraction absorbed in the fused silica (the lamp's tail beyond ~3.5-4 um)").range(0.0, 1.0),
      number("lamp.powder_absorptivity", 0.2, "", "fraction of the irradiance reaching the powder that it absorbs").range(0.0, 1.0),
      number("lamp.extinction_scale", 1.0, "", "multiplies the bed extinction coefficient 1.5 phi/((1-phi) d)").above(0.0)};
}

std::vector<ParameterSpec> lamp_hot_zone_specs() {
  return {number("lamp.peak_ratio", 1.06, "",
                 "hot-zone irradiance / background. The paper reports \"slightly stronger\" zones, no ratio; 1.06 is "
                 "where its two first-layer observations hold with the shipped coupling (layer 3 sinters under the "
                 "zone only, the zone's sample undegraded); from 1.08 the zone degrades (bench/first_layers, "
                 "docs/calibration.md)")
              .at_least(1.0),
          number("lamp.zone_width", 0.010, "m", "hot-zone size along x (paper: about 10 x 30 mm)").above(0.0),
          number("lamp.zone_length", 0.030, "m", "hot-zone size along y").above(0.0),
          number("lamp.zone1_x", 0.0, "m", "centre of hot zone 1 (the part centre sits under it)"),
          number("lamp.zone1_y", 0.0, "m", "centre of hot zone 1, y"),
          number("lamp.zone2_x", 0.020, "m", "centre of hot zone 2, x"),
          number("lamp.zone2_y", 0.0, "m", "centre of hot zone 2, y")};
}

std::shared_ptr<thermal::LampIrradianceMap> hot_zone_map(const ParameterView& p, double width, double height,
                                                         double radiated) {
  const double w = p.number("lamp.zone_width"), l = p.number("lamp.zone_length");
  return std::make_shared<thermal::LampIrradianceMap>(thermal::LampIrradianceMap::analytic(
      width, height,
      {{p.number("lamp.zone1_x"), p.number("lamp.zone1_y"), w, l},
       {p.number("lamp.zone2_x"), p.number("lamp.zone2_y"), w, l}},
      p.number("lamp.peak_ratio"), radiated));
}

std::vector<ParameterSpec> column_boundary_specs() {
  return {number("bottom.h", 60.0, "W/(m^2 K)",
                 "heat transfer from the window's outer face to the (fan-cooled) lamp chamber, lumping the "
                 "lateral losses to the aluminium disc a 1D column cannot represent")
              .at_least(0.0),
          number("bottom.emissivity", 0.9, "", "long-wave emissivity of the window's outer face").range(0.0, 1.0),
          number("bottom.temperature", 298.15, "K", "lamp chamber temperature").above(0.0),
          number("top.h", 200.0, "W/(m^2 K)", "contact conductance from the substrate to the aluminium platform").at_least(0.0),
          number("top.temperature", 298.15, "K", "platform temperature").above(0.0)};
}

thermal::ColumnMaterials column_materials(const ParameterView& p, const BuildContext& ctx) {
  const ParameterView scene(ctx.scene, "");
  thermal::ColumnMaterials m;
  m.window = ctx.materials.solids.at(scene.text("apparatus.window.material"));
  m.powder_solid = *ctx.powder_solid;
  m.gas = ctx.materials.gases.at(p.text("gas"));
  m.bed_conductivity = thermal::make_effective_conductivity(p.text("bed_conductivity"));
  return m;
}

thermal::LampSplit lamp_split(const ParameterView& p, const BuildContext& ctx) {
  thermal::LampSplit s;
  s.window_reflectance = p.number("lamp.window_reflectance");
  s.window_absorbed_fraction = p.number("lamp.window_absorbed_fraction");
  s.powder_absorptivity = p.number("lamp.powder_absorptivity");
  s.extinction_scale = p.number("lamp.extinction_scale");
  s.particle_diameter = ctx.powder.diameter;
  if (s.window_reflectance + s.window_absorbed_fraction > 1.0)
    throw std::invalid_argument(
        "thermal.lamp.window_reflectance + thermal.lamp.window_absorbed_fraction must not exceed 1");
  return s;
}

}  // namespace sinter::coupling
