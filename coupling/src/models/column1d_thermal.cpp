#include "column1d_thermal.hpp"

#include "sinter/coupling/column_coarsening.hpp"
#include "thermal_common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace sinter::coupling {

ModelDescription Column1DThermal::description() {
  std::vector<ParameterSpec> specs = thermal_cycle_specs();
  for (auto& v : {lamp_power_specs(),
                  std::vector<ParameterSpec>{
                      number("lamp.irradiated_area", 0.006, "m^2",
                             "area over which the radiated power is spread at the window; calibrated in the cases "
                             "(docs/calibration.md), not a measured value")
                          .above(0.0),
                      text("lamp.column_site", "disc_mean",
                           "what the column stands for: disc_mean = the printing disc under the lamp's mean "
                           "irradiance; hot_zones = the column at (lamp.site_x, lamp.site_y) under the hot-zone map "
                           "(lamp.peak_ratio, lamp.zone_*) spread over the square of lamp.irradiated_area, at the "
                           "map's mean over the site's square of lamp.site_size (lateral conduction neglected: fv3d "
                           "resolves it)")
                          .one_of({"disc_mean", "hot_zones"}),
                      number("lamp.site_x", 0.0, "m", "column_site = hot_zones: the column's centre (0: the part's, "
                                                      "under hot zone 1)"),
                      number("lamp.site_y", 0.0, "m", "column_site = hot_zones: the column's centre, y"),
                      number("lamp.site_size", 0.010, "m",
                             "column_site = hot_zones: side of the column's square footprint (the paper's XCT "
                             "sample: about 10 x 10 mm)")
                          .above(0.0)},
                  lamp_split_specs(), lamp_hot_zone_specs(), column_boundary_specs(),
                  std::vector<ParameterSpec>{
                      number("coarsen_depth", 0.005, "m",
                             "below this depth under the window, aligned blocks of cells of one body and packing are "
                             "solved as one thermal cell (docs/thermal.md: deep-part coarsening); 0 = never. The "
                             "default is about 3 diffusion lengths of one 40 s cycle in dense PS, where the cycle's "
                             "swing is below 1 %; it moves a 1,000-layer part's layers by at most 1.5e-4 in density "
                             "and 0.02 K in peak temperature")
                          .at_least(0.0),
                      number("coarsen_packing_tolerance", 1e-3, "",
                             "cells below coarsen_depth join one thermal cell while their packings span at "
                             "most this; the cell takes their mean (docs/thermal.md: deep-part coarsening)")
                          .range(0.0, 0.1),
                      number("coarsen_growth", 0.5, "",
                             "a coarse thermal cell is at most this times its distance below coarsen_depth thick")
                          .above(0.0)
                          .at_most(10.0)}})
    specs.insert(specs.end(), v.begin(), v.end());
  return {"column1d",
          "1D finite-volume conduction (window, fresh layer, part) under the lamp's mean irradiance, or its irradiance "
          "at a site of the hot-zone map; CVODE BDF.",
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
  // The column stands for the printing disc under a uniform irradiance: an area smaller than the disc would put
  // more power on it than the lamp radiates (the lamp's energy budget).
  const double d = ParameterView(ctx.scene, "").number("apparatus.printing_diameter");
  const double disc = 0.25 * std::acos(-1.0) * d * d;
  if (p.number("lamp.irradiated_area") < disc * (1.0 - 1e-12))
    throw std::invalid_argument(fmt::format(
        "{}.lamp.irradiated_area = {} m^2 is smaller than the printing disc (pi/4 x apparatus.printing_diameter^2 = "
        "{:.6g} m^2): the disc would receive {:.0f} W of the {:.0f} W the lamp radiates (lamp.power x "
        "lamp.efficiency); the area must be at least the disc's",
        p.prefix(), p.number("lamp.irradiated_area"), disc, irradiance_ * disc, power_ * p.number("lamp.efficiency")));
  if (p.text("lamp.column_site") == "hot_zones") {
    // The same power over the same area, redistributed by the zones: the column takes its site's share.
    const double side = std::sqrt(p.number("lamp.irradiated_area")), h = 0.5 * p.number("lamp.site_size");
    const double x = p.number("lamp.site_x"), y = p.number("lamp.site_y");
    if (std::abs(x) + h > 0.5 * side || std::abs(y) + h > 0.5 * side)
      throw std::invalid_argument(fmt::format(
          "{}.lamp.site_x, lamp.site_y, lamp.site_size: the site's square ({:.6g} m about ({:.6g}, {:.6g}) m) must "
          "lie inside the lamp map, the square of lamp.irradiated_area ({:.6g} m across, centred on the part)",
          p.prefix(), 2.0 * h, x, y, side));
    const auto map = hot_zone_map(p, side, side, power_ * p.number("lamp.efficiency"));
    irradiance_ = map->mean_over(x - h, x + h, y - h, y + h);
  }
  on_time_ = p.number("sintering_time");
  off_time_ = p.number("cooling_time");
  history_dt_ = p.number("history_interval");
  coarsen_depth_ = p.number("coarsen_depth");
  coarsen_growth_ = p.number("coarsen_growth");
  coarsen_tolerance_ = p.number("coarsen_packing_tolerance");
}

ThermalCycleResult Column1DThermal::run_cycle(BuildState& state, TemperatureHistory& history,
                                              const std::function<void(const ThermalSample&)>& on_sample) {
  const ColumnCells& c = state.cells;
  // The thermal cells: the column's own, or below coarsen_depth its runs of alike cells as one.
  const ColumnCoarsening groups = coarsen_column(c, coarsen_depth_, coarsen_growth_, coarsen_tolerance_);
  const bool coarse = !groups.trivial();
  std::vector<thermal::ColumnCell> cells(groups.groups());
  for (std::size_t k = 0; k < groups.groups(); ++k) {
    const std::size_t i = groups.first[k];
    double solid = 0.0;
    for (std::size_t m = i; m < groups.first[k + 1]; ++m) {
      cells[k].thickness += c.thickness[m];
      solid += c.thickness[m] * std::min(1.0, c.packing[m]);
    }
    if (c.body[i] == static_cast<std::int32_t>(CellBody::Window)) {
      cells[k].body = thermal::ColumnBody::Window;
      cells[k].packing = 1.0;
    } else {
      cells[k].body = thermal::ColumnBody::Powder;
      // A cell alone keeps its packing bit for bit; a group its members' solid over its thickness.
      cells[k].packing = groups.first[k + 1] == i + 1 ? std::min(1.0, c.packing[i]) : solid / cells[k].thickness;
    }
  }
  thermal::Column1D column(std::move(cells), materials_, bottom_, top_, split_, options_);
  std::span<double> T_cells(state.cells.temperature);
  if (coarse) {
    gather_groups(groups, c, T_cells, grouped_);
    scatter_groups(groups, grouped_, T_cells);  // every member starts at its group's temperature
  }
  std::span<double> T = coarse ? std::span<double>(grouped_) : T_cells;
  // The history keeps one temperature per thermal cell: its size and the sintering stage's work follow the
  // thermal cells, not the part's height.
  if (coarse) history.clear_grouped(T_cells.size(), groups.first);
  else history.clear(T_cells.size());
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
  if (coarse) scatter_groups(groups, T, T_cells);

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
