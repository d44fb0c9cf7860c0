#include "fv3d_thermal.hpp"

#include <fmt/format.h>

#include "thermal_common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sinter/thermal/petsc_session.hpp"

namespace sinter::coupling {

ModelDescription Fv3dThermal::description() {
  std::vector<ParameterSpec> own = {
          integer("grid.nx", 8, "cells along x (1 allowed)").range(1, 100000),
          integer("grid.ny", 8, "cells along y (1 allowed)").range(1, 100000),
          number("grid.width", 0.0, "m",
                 "extent along x, centred on the lamp; 0 = the square circumscribing apparatus.printing_diameter")
              .at_least(0.0),
          number("grid.depth", 0.0, "m", "extent along y; 0 = as grid.width").at_least(0.0),
          text("ksp_type", "cg", "PETSc Krylov method (PETSC_OPTIONS=\"-ksp_type ...\" overrides)"),
          text("pc_type", "bjacobi", "PETSc preconditioner (e.g. bjacobi, hypre, gamg; -pc_type overrides)"),
          number("ksp_rtol", 1e-8, "", "relative tolerance of each Newton linear solve").range(1e-14, 1e-1),
          integer("jacobian_max_age", 20, "CVODE steps between Jacobian (and preconditioner) evaluations")
              .range(1, 100000),
          text("lamp.map", "hot_zones", "irradiance map: uniform, hot_zones (background + two zones) or csv")
              .one_of({"uniform", "hot_zones", "csv"}),
          number("lamp.map_width", 0.0775, "m",
                 "x extent of the irradiance map, which carries power x efficiency; with lamp.map_height the default "
                 "area 0.0775^2 = 0.006 m^2 matches column1d's lamp.irradiated_area")
              .above(0.0),
          number("lamp.map_height", 0.0775, "m", "y extent of the irradiance map").above(0.0),
          text("lamp.csv", "", "relative-irradiance raster (lamp.map = csv): row 0 at -map_height/2, path relative "
                               "to the scene file (hashed with the scene: a resume refuses an edited raster)"),
          number("lateral.h", 0.0, "W/(m^2 K)",
                 "side faces: 0 = adiabatic; a contact conductance to the aluminium container or a convection "
                 "coefficient")
              .at_least(0.0),
          number("lateral.emissivity", 0.0, "", "side faces' long-wave emissivity (0 = no radiation)").range(0.0, 1.0),
          number("lateral.temperature", 298.15, "K", "container / surroundings temperature at the sides").above(0.0),
  };
  std::vector<ParameterSpec> specs = thermal_cycle_specs();
  for (auto& v : {lamp_power_specs(), lamp_split_specs(), lamp_hot_zone_specs(), column_boundary_specs(), own})
    specs.insert(specs.end(), v.begin(), v.end());
  return {"fv3d",
          "3D finite-volume conduction (PETSc DMDA, CVODE BDF + KSP) over the printing area under the lamp's "
          "irradiance map; z rows = the stack's cells; hands the lateral mean of each row to sintering.",
          specs};
}

Fv3dThermal::Fv3dThermal(const ParameterView& p, const BuildContext& ctx) {
  const ParameterView scene(ctx.scene, "");
  materials_ = column_materials(p, ctx);
  boundaries_.bottom = {p.number("bottom.h"), p.number("bottom.emissivity"), p.number("bottom.temperature")};
  boundaries_.top = {p.number("top.h"), 0.0, p.number("top.temperature")};
  boundaries_.lateral = {p.number("lateral.h"), p.number("lateral.emissivity"), p.number("lateral.temperature")};
  split_ = lamp_split(p, ctx);
  options_.rtol = p.number("rtol");
  options_.atol = p.number("atol");
  options_.max_step = p.number("max_step");
  options_.max_steps = static_cast<long>(p.integer("max_steps"));
  options_.ksp_type = p.text("ksp_type");
  options_.pc_type = p.text("pc_type");
  try {
    thermal::check_linear_solver_types(options_.ksp_type, options_.pc_type);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(p.prefix() + "." + e.what());
  }
  options_.ksp_rtol = p.number("ksp_rtol");
  options_.jacobian_max_age = static_cast<long>(p.integer("jacobian_max_age"));
  nx_ = static_cast<int>(p.integer("grid.nx"));
  ny_ = static_cast<int>(p.integer("grid.ny"));
  width_ = p.number("grid.width");
  if (width_ == 0.0) width_ = scene.number("apparatus.printing_diameter");
  depth_ = p.number("grid.depth");
  if (depth_ == 0.0) depth_ = width_;
  power_ = p.number("lamp.power");
  on_time_ = p.number("sintering_time");
  off_time_ = p.number("cooling_time");
  history_dt_ = p.number("history_interval");

  const double radiated = power_ * p.number("lamp.efficiency");
  const double mw = p.number("lamp.map_width"), mh = p.number("lamp.map_height");
  const std::string& kind = p.text("lamp.map");
  if (kind == "uniform") {
    map_ = std::make_shared<thermal::LampIrradianceMap>(thermal::LampIrradianceMap::uniform(mw, mh, radiated));
  } else if (kind == "hot_zones") {
    map_ = hot_zone_map(p, mw, mh, radiated);
  } else {
    if (p.text("lamp.csv").empty()) throw std::invalid_argument("thermal.lamp.csv: required when thermal.lamp.map = \"csv\"");
    try {
      map_ = std::make_shared<thermal::LampIrradianceMap>(
          thermal::LampIrradianceMap::from_csv(p.text("lamp.csv"), mw, mh, radiated));
    } catch (const std::exception& e) {  // an unreadable, malformed or unnormalisable raster is input
      throw std::invalid_argument(p.prefix() + ".lamp.csv: " + e.what());
    }
  }
  // The map's integral is its normalisation target, power x efficiency.
  if (std::abs(map_->integral() - radiated) > 1e-9 * std::max(radiated, 1e-300))
    throw std::logic_error("Fv3dThermal: the irradiance map does not integrate to power x efficiency");
  thermal::PetscSession::ensure();
}

bool Fv3dThermal::set_probe(double x, double y) {
  // The grid is centred on the printing area's centre; cell i spans [-W/2 + i W/nx, -W/2 + (i+1) W/nx).
  const double u = (x + 0.5 * width_) / width_ * nx_, v = (y + 0.5 * depth_) / depth_ * ny_;
  if (!(u >= 0.0 && u < nx_ && v >= 0.0 && v < ny_))
    throw std::invalid_argument(fmt::format(
        "column.position_x, column.position_y: ({:.6g}, {:.6g}) m lies outside the fv3d grid ({:.6g} x {:.6g} m "
        "about the printing area's centre)", x, y, width_, depth_));
  probe_ = true;
  probe_i_ = static_cast<int>(u);
  probe_j_ = static_cast<int>(v);
  return true;
}

ThermalCycleResult Fv3dThermal::run_cycle(BuildState& state, TemperatureHistory& history,
                                          const std::function<void(const ThermalSample&)>& on_sample) {
  const ColumnCells& c = state.cells;
  thermal::Fv3dGrid g;
  std::vector<char> powder_row(c.size());
  g.nx = nx_;
  g.ny = ny_;
  g.width = width_;
  g.depth = depth_;
  for (std::size_t i = 0; i < c.size(); ++i) {
    g.dz.push_back(c.thickness[i]);
    const bool window = c.body[i] == static_cast<std::int32_t>(CellBody::Window);
    g.body.push_back(window ? thermal::ColumnBody::Window : thermal::ColumnBody::Powder);
    powder_row[i] = !window;
    g.packing.push_back(window ? 1.0 : std::min(1.0, c.packing[i]));
  }
  thermal::Fv3dSolver solver(std::move(g), materials_, boundaries_, split_, options_);
  solver.set_lamp(*map_);
  solver.set_temperature_rows(state.cells.temperature);
  budget_ = solver.lamp_budget();
  const double H0 = solver.stored_heat();
  history.clear(c.size());
  history.append(state.time, state.cells.temperature);
  if (probe_) {
    probe_history_.clear(c.size());
    probe_history_.append(state.time, state.cells.temperature);  // laterally uniform at the start
  }

  bool lamp_on = true;
  std::vector<double> means;
  double peak_cell = 0.0;  // the hottest powder cell over the samples (the rows hand on their means only)
  auto observer = [&](double t) {
    means = solver.row_means();
    peak_cell = std::max(peak_cell, solver.max_temperature(powder_row));
    history.append(t, means);
    if (probe_) probe_history_.append(t, solver.column_profile(probe_i_, probe_j_));
    if (on_sample) on_sample(ThermalSample{t, lamp_on, means});
  };
  const double t0 = state.time, t1 = t0 + on_time_, t2 = t1 + off_time_;
  if (on_time_ > 0.0) solver.advance(t0, t1, 1.0, history_dt_, observer);
  lamp_on = false;
  if (off_time_ > 0.0) solver.advance(t1, t2, 0.0, history_dt_, observer);
  const auto final_means = solver.row_means();
  std::copy(final_means.begin(), final_means.end(), state.cells.temperature.begin());

  // Energies per m^2 of the footprint (column1d's convention: per unit area of the column).
  const double A = solver.footprint_area();
  const auto& e = solver.energy();
  ThermalCycleResult r;
  r.absorbed_powder = e.absorbed_powder / A;
  r.absorbed_window = e.absorbed_window / A;
  r.boundary_losses = e.losses() / A;
  r.stored_heat_change = (solver.stored_heat() - H0) / A;
  stats_ = solver.stats();
  r.steps = stats_.steps;
  r.rhs_evals = stats_.rhs_evals;
  r.newton_iters = stats_.newton_iters;
  r.linear_iters = stats_.linear_iters;
  r.jacobian_evals = stats_.jacobian_evals;
  r.linear_setups = stats_.preconditioner_setups;
  r.lamp_incident = budget_.incident * on_time_ / A;
  r.lamp_reflected = budget_.reflected * on_time_ / A;
  r.lamp_transmitted = budget_.transmitted * on_time_ / A;
  r.max_powder_cell_temperature = peak_cell;
  r.failures = stats_.newton_failures + stats_.error_test_failures + stats_.linear_failures;
  r.linear_solver = solver.linear_solver();
  return r;
}

}  // namespace sinter::coupling
