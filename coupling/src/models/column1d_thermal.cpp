#include "column1d_thermal.hpp"

#include <algorithm>

namespace sinter::coupling {

ModelDescription Column1DThermal::description() {
  return {
      "column1d",
      "1D finite-volume conduction (window, fresh layer, part) under the lamp's mean irradiance; CVODE BDF.",
      {
          number("sintering_time", 20.0, "s", "lamp-on time per layer").at_least(0.0),
          number("cooling_time", 20.0, "s", "lamp-off time until the next layer (the next deposition)").at_least(0.0),
          number("history_interval", 0.05, "s", "temperature sampling interval handed to the sintering stage").above(0.0),
          text("bed_conductivity", "zehner_schlunder", "effective conductivity model of the powder bed")
              .one_of(thermal::effective_conductivity_models()),
          text("gas", "air", "gas filling the pores (name in the materials file, [gases.*])").refers_to("gases"),
          number("rtol", 1e-6, "", "CVODE relative tolerance").range(1e-12, 1e-2),
          number("atol", 1e-6, "K", "CVODE absolute tolerance").range(1e-14, 1.0),
          number("max_step", 0.0, "s", "largest CVODE step, 0 = unlimited").at_least(0.0),
          integer("max_steps", 100000, "most CVODE steps per lamp-on or lamp-off segment").range(1, 100000000),
          number("lamp.power", 500.0, "W", "electrical lamp power").at_least(0.0),
          number("lamp.efficiency", 0.85, "", "fraction of the lamp power radiated towards the window").range(0.0, 1.0),
          number("lamp.irradiated_area", 0.006, "m^2",
                 "area over which the radiated power is spread at the window; default chosen so the paper's SS case "
                 "(500 W, 20 s) prints near 0.70 with the default materials (not a measured value)")
              .above(0.0),
          number("lamp.window_reflectance", 0.07, "", "fraction reflected at the window's faces (Fresnel, 4 faces)").range(0.0, 1.0),
          number("lamp.window_absorbed_fraction", 0.12, "",
                 "fraction absorbed in the fused silica (the lamp's tail beyond ~3.5-4 um)").range(0.0, 1.0),
          number("lamp.powder_absorptivity", 0.2, "", "fraction of the irradiance reaching the powder that it absorbs").range(0.0, 1.0),
          number("lamp.extinction_scale", 1.0, "", "multiplies the bed extinction coefficient 1.5 phi/((1-phi) d)").above(0.0),
          number("bottom.h", 60.0, "W/(m^2 K)",
                 "heat transfer from the window's outer face to the (fan-cooled) lamp chamber, lumping the "
                 "lateral losses to the aluminium disc a 1D column cannot represent")
              .at_least(0.0),
          number("bottom.emissivity", 0.9, "", "long-wave emissivity of the window's outer face").range(0.0, 1.0),
          number("bottom.temperature", 298.15, "K", "lamp chamber temperature").above(0.0),
          number("top.h", 200.0, "W/(m^2 K)", "contact conductance from the substrate to the aluminium platform").at_least(0.0),
          number("top.temperature", 298.15, "K", "platform temperature").above(0.0),
      }};
}

Column1DThermal::Column1DThermal(const ParameterView& p, const BuildContext& ctx) {
  const ParameterView scene(ctx.scene, "");
  materials_.window = ctx.materials.solids.at(scene.text("apparatus.window.material"));
  materials_.powder_solid = *ctx.powder_solid;
  materials_.gas = ctx.materials.gases.at(p.text("gas"));
  materials_.bed_conductivity = thermal::make_effective_conductivity(p.text("bed_conductivity"));
  bottom_ = {p.number("bottom.h"), p.number("bottom.emissivity"), p.number("bottom.temperature")};
  top_ = {p.number("top.h"), 0.0, p.number("top.temperature")};
  split_.window_reflectance = p.number("lamp.window_reflectance");
  split_.window_absorbed_fraction = p.number("lamp.window_absorbed_fraction");
  split_.powder_absorptivity = p.number("lamp.powder_absorptivity");
  split_.extinction_scale = p.number("lamp.extinction_scale");
  split_.particle_diameter = ctx.powder.diameter;
  if (split_.window_reflectance + split_.window_absorbed_fraction > 1.0)
    throw std::invalid_argument(
        "thermal.lamp.window_reflectance + thermal.lamp.window_absorbed_fraction must not exceed 1");
  options_.rtol = p.number("rtol");
  options_.atol = p.number("atol");
  options_.max_step = p.number("max_step");
  options_.max_steps = static_cast<long>(p.integer("max_steps"));
  power_ = p.number("lamp.power");
  irradiance_ = power_ * p.number("lamp.efficiency") / p.number("lamp.irradiated_area");
  on_time_ = p.number("sintering_time");
  off_time_ = p.number("cooling_time");
  history_dt_ = p.number("history_interval");
}

ThermalCycleResult Column1DThermal::run_cycle(BuildState& state, TemperatureHistory& history,
                                              const std::function<void(const ThermalSample&)>& on_sample) {
  const ColumnCells& c = state.cells;
  std::vector<thermal::ColumnCell> cells(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    cells[i].thickness = c.thickness[i];
    if (c.body[i] == static_cast<std::int32_t>(CellBody::Window)) {
      cells[i].body = thermal::ColumnBody::Window;
      cells[i].packing = 1.0;
    } else {
      cells[i].body = thermal::ColumnBody::Powder;
      cells[i].packing = std::min(1.0, c.packing[i]);
    }
  }
  thermal::Column1D column(std::move(cells), materials_, bottom_, top_, split_, options_);
  std::span<double> T(state.cells.temperature);
  history.clear(T.size());
  history.append(state.time, T);
  const double H0 = column.stored_heat(T);

  bool lamp_on = true;
  auto observer = [&](double t, std::span<const double> Ts) {
    history.append(t, Ts);
    if (on_sample) on_sample(ThermalSample{t, lamp_on, Ts});
  };
  const double t0 = state.time, t1 = t0 + on_time_, t2 = t1 + off_time_;
  if (on_time_ > 0.0) column.advance(T, t0, t1, irradiance_, history_dt_, observer);
  lamp_on = false;
  if (off_time_ > 0.0) column.advance(T, t1, t2, 0.0, history_dt_, observer);

  ThermalCycleResult r;
  const auto& e = column.energy();
  r.absorbed_powder = e.absorbed_powder;
  r.absorbed_window = e.absorbed_window;
  r.boundary_losses = e.loss_bottom + e.loss_top;
  r.stored_heat_change = column.stored_heat(T) - H0;
  const auto& s = column.stats();
  r.steps = s.steps;
  r.rhs_evals = s.rhs_evals;
  r.newton_iters = s.newton_iters;
  // The split of the incident radiation (the absorbed parts are integrated by the column itself).
  r.lamp_incident = irradiance_ * on_time_;
  // Reflected: at the window's faces, and by the powder (what reaches it and it does not absorb).
  r.lamp_reflected = r.lamp_incident * (split_.window_reflectance + (1.0 - split_.window_reflectance -
                                                                     split_.window_absorbed_fraction) *
                                                                        (1.0 - split_.powder_absorptivity));
  r.lamp_transmitted = std::max(0.0, r.lamp_incident - r.lamp_reflected - r.absorbed_window - r.absorbed_powder);
  r.failures = s.newton_failures + s.error_test_failures;
  return r;
}

}  // namespace sinter::coupling
