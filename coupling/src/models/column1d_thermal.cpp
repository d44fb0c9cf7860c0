#include "column1d_thermal.hpp"

#include "thermal_common.hpp"

#include <algorithm>

namespace sinter::coupling {

ModelDescription Column1DThermal::description() {
  std::vector<ParameterSpec> specs = thermal_cycle_specs();
  for (auto& v : {lamp_power_specs(),
                  std::vector<ParameterSpec>{
                      number("lamp.irradiated_area", 0.006, "m^2",
                             "area over which the radiated power is spread at the window; calibrated in the cases "
                             "(docs/calibration.md), not a measured value")
                          .above(0.0)},
                  lamp_split_specs(), column_boundary_specs()})
    specs.insert(specs.end(), v.begin(), v.end());
  return {"column1d",
          "1D finite-volume conduction (window, fresh layer, part) under the lamp's mean irradiance; CVODE BDF.",
          specs};
}

Column1DThermal::Column1DThermal(const ParameterView& p, const BuildContext& ctx) {
  materials_ = column_materials(p, ctx);
  bottom_ = {p.number("bottom.h"), p.number("bottom.emissivity"), p.number("bottom.temperature")};
  top_ = {p.number("top.h"), 0.0, p.number("top.temperature")};
  split_ = lamp_split(p, ctx);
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
  r.jacobian_evals = s.jacobian_evals;
  r.linear_setups = s.linear_setups;
  // The split of the incident radiation (the absorbed parts are integrated by the column itself).
  r.lamp_incident = irradiance_ * on_time_;
  // Reflected: at the window's faces, and by the powder (what reaches it and it does not absorb).
  r.lamp_reflected = r.lamp_incident * (split_.window_reflectance + (1.0 - split_.window_reflectance -
                                                                     split_.window_absorbed_fraction) *
                                                                        (1.0 - split_.powder_absorptivity));
  r.lamp_transmitted = std::max(0.0, r.lamp_incident - r.lamp_reflected - r.absorbed_window - r.absorbed_powder);
  r.failures = s.newton_failures + s.error_test_failures;
  r.linear_solver = "SUNDIALS band (direct)";
  return r;
}

}  // namespace sinter::coupling
