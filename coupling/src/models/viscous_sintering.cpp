#include "viscous_sintering.hpp"

#include <algorithm>
#include <stdexcept>

namespace sinter::coupling {

ModelDescription frenkel_sintering_description() {
  return {"frenkel",
          "Frenkel-Eshelby viscous neck growth (x/a)^2 = 3/2 tau, isotropic centre approach to density.",
          {}};
}

ModelDescription hopper_sintering_description() {
  return {"hopper",
          "Hopper (1990) exact neck growth of two coalescing viscous cylinders, used as a 3-D proxy: early necks "
          "grow as tau |ln tau| (faster than Frenkel's sqrt(tau) at first, slower later); isotropic centre approach "
          "to density (docs/models.md).",
          {}};
}

ModelDescription pokluda_sintering_description() {
  const sintering::DensificationParameters d;
  return {"pokluda",
          "Pokluda-Bellehumeur-Vlachopoulos (1997) modified-Frenkel neck growth over the whole coalescence of two "
          "spheres, isotropic centre approach to density, blended into Mackenzie-Shuttleworth closed-pore "
          "densification at switch_density; an applied pressure adds to the sintering stress in both stages "
          "(docs/models.md).",
          {number("switch_density", d.switch_density, "",
                  "relative density above which the closed-pore (Mackenzie-Shuttleworth) stage acts alone")
               .above(0.0)
               .below(1.0),
           number("switch_width", d.switch_width, "",
                  "density window below switch_density over which the stage rates are blended (smoothstep: "
                  "d rho/dt continuous); 0 = hard switch")
               .range(0.0, 0.5),
           number("pores_per_particle", d.pores_per_particle, "",
                  "closed pores per particle, n = N / (4/3 pi a^3) pores per unit solid volume")
               .above(0.0),
           number("network_strain_limit", 0.0, "",
                  "crosslinked powder: largest linear shrinkage the polymer network allows; the densification "
                  "rate is multiplied by (1 - e/e_max). 0 = linear melt, no limit")
               .range(0.0, 1.0),
           number("network_modulus", 0.0, "Pa",
                  "rubbery network (Kelvin-Voigt): the arrest strain follows the driving stress, e_max = (sigma_s + "
                  "L P)/G with sigma_s = 3 gamma rho^2/a0, so a held pressure strains it further; 0 = none. "
                  "Exclusive with network_strain_limit")
               .range(0.0, 1e12),
           text("pressure.mode", "fixed_height",
                "fixed_height: the platform stays where compression left it and the layer sinters unloaded (the "
                "paper's procedure); load: the platform presses the layer with pressure.value and follows its "
                "shrinkage (the paper's outlook)")
               .one_of({"fixed_height", "load"}),
           curve("pressure.value", Table2{{0.0, 0.0}}, "Pa",
                 "with mode = load: the platform's pressure, a number (held constant) or [[t, P], ...] with t in s "
                 "from the start of the exposure (lamp on)"),
           text("pressure.loading", "die",
                "how the platform's uniaxial pressure loads the layer: die (laterally confined, hydrostatic "
                "equivalent rho P), free_sides (P/3) or hydrostatic (P)")
               .one_of({"die", "free_sides", "hydrostatic"})}};
}

sintering::DensificationParameters densification_parameters(const ParameterView& p) {
  sintering::DensificationParameters d;
  d.switch_density = p.number("switch_density");
  d.switch_width = p.number("switch_width");
  d.pores_per_particle = p.number("pores_per_particle");
  d.network_strain_limit = p.number("network_strain_limit");
  d.network_modulus = p.number("network_modulus");
  if (d.network_modulus > 0.0 && d.network_strain_limit > 0.0)
    throw std::invalid_argument(p.prefix() + ".network_modulus: a network has a strain limit or a modulus, not both "
                                             "(set " + p.prefix() + ".network_strain_limit = 0)");
  const std::string& loading = p.text("pressure.loading");
  d.loading = loading == "die"          ? sintering::Loading::Die
              : loading == "free_sides" ? sintering::Loading::FreeSides
                                        : sintering::Loading::Hydrostatic;
  return d;
}

PressureProgram pressure_program(const ParameterView& p) {
  PressureProgram program;
  program.loaded = p.text("pressure.mode") == "load";
  const Table2& t = p.curve("pressure.value");
  const std::string key = p.prefix() + ".pressure.value";
  for (const auto& [time, P] : t)
    if (!(P >= 0.0)) throw std::invalid_argument(key + ": pressures must be >= 0 Pa (the platform only pushes)");
  const bool any_load = std::any_of(t.begin(), t.end(), [](const auto& r) { return r.second > 0.0; });
  if (!program.loaded && any_load)
    throw std::invalid_argument(key + ": a pressure is given but " + p.prefix() +
                                ".pressure.mode is \"fixed_height\"; set mode = \"load\" to press the layer");
  try {
    program.pressure = t.size() == 1 ? thermal::PiecewiseLinear(t.front().second) : thermal::PiecewiseLinear(t);
  } catch (const std::exception& e) {
    throw std::invalid_argument(key + ": " + e.what());
  }
  return program;
}

ViscousSintering::ViscousSintering(std::unique_ptr<sintering::NeckGrowthModel> neck, const BuildContext& ctx)
    : neck_(std::move(neck)) {
  if (ctx.powder_sintering)
    clock_ = std::make_unique<sintering::SinteringClock>(ctx.powder_sintering->viscosity,
                                                         ctx.powder_sintering->surface_tension,
                                                         0.5 * ctx.powder.diameter);
}

ViscousSintering::ViscousSintering(std::unique_ptr<sintering::NeckGrowthModel> neck,
                                   const sintering::DensificationParameters& dp, PressureProgram pressure,
                                   const BuildContext& ctx)
    : ViscousSintering(std::move(neck), ctx) {
  pressure_ = std::move(pressure);
  if (ctx.powder_sintering)
    densification_ = std::make_unique<sintering::DensificationModel>(
        neck_, ctx.powder_sintering->viscosity, ctx.powder_sintering->surface_tension, 0.5 * ctx.powder.diameter,
        dp);
}

SinteringResult ViscousSintering::sinter(BuildState& state, const TemperatureHistory& history) {
  SinteringResult result;
  result.loaded = pressure_.loaded;
  if (!clock_ || history.times.size() < 2) return result;
  if (densification_) {
    cell_P_.resize(history.times.size());
    for (std::size_t k = 0; k < history.times.size(); ++k) {
      cell_P_[k] = pressure_.loaded ? pressure_.pressure(history.times[k] - history.times.front()) : 0.0;
      result.max_pressure = std::max(result.max_pressure, cell_P_[k]);
    }
  }
  ColumnCells& c = state.cells;
  // Sintering acts on the skeleton: its density is packing / (1 - degraded), the packing the cell would have had
  // without the solid thermal degradation took (which leaves as gas, the thickness unchanged: Build::run_layer).
  // The models advance the skeleton; the cell's packing is the skeleton's times (1 - degraded), so densification
  // never restores lost solid. Without degradation the factor is exactly 1 and nothing changes bit for bit.
  const auto skeleton = [&](std::size_t i) { return c.packing[i] / (1.0 - c.degraded[i]); };
  // The cells that can still densify: a cell within kFinished of its terminal density (dense, or at its
  // network's strain limit) is finished, and its clock stops. Deep in a tall part most cells are, so the work
  // per layer follows the cells still sintering, not the part's height.
  active_.clear();
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.body[i] != static_cast<std::int32_t>(CellBody::Layer)) continue;
    const double terminal = densification_ ? std::min(1.0, densification_->network_density_limit(c.initial_packing[i]))
                                           : 1.0;
    if (skeleton(i) < terminal - kFinished) active_.push_back(i);
  }
  // The clock's increments, sample by sample over the cells (the history is stored by sample: this walks it
  // in memory order), each cell's sum in the order of its samples.
  dtau_.assign(active_.size(), 0.0);
  for (std::size_t k = 0; k + 1 < history.times.size(); ++k) {
    const auto a = history.row(k), b = history.row(k + 1);
    const double dt = history.times[k + 1] - history.times[k];
    for (std::size_t m = 0; m < active_.size(); ++m) {
      const std::size_t col = history.column(active_[m]);
      dtau_[m] += clock_->increment(a[col], b[col], dt);
    }
  }
  for (std::size_t m = 0; m < active_.size(); ++m) {
    const std::size_t i = active_[m];
    const double dtau = dtau_[m];
    if (dtau == 0.0) continue;  // no flow anywhere in the history
    c.tau[i] += dtau;
    double density = 0.0, neck = 0.0;
    if (!densification_) {
      const sintering::NeckState s = neck_->state(c.tau[i], c.initial_packing[i]);
      density = s.density;
      neck = s.neck_ratio;
    } else {
      // tau is then the free clock, a diagnostic: the density is the state advanced.
      cell_T_.resize(history.times.size());
      for (std::size_t k = 0; k < history.times.size(); ++k) cell_T_[k] = history.row(k)[history.column(i)];
      sintering::DensificationState s{skeleton(i), c.initial_packing[i]};
      densification_->advance(s, history.times, cell_T_, cell_P_);
      density = s.density;
      neck = densification_->neck_ratio(s);
    }
    // Densification never reverses: tau only grows, and the models are monotone in tau. The skeleton's solid
    // per area is conserved (h rho_skeleton = const).
    const double before = skeleton(i);
    const double after = std::max(before, density);
    c.thickness[i] *= before / after;
    c.packing[i] = after * (1.0 - c.degraded[i]);
    c.neck_ratio[i] = neck;
  }
  return result;
}

}  // namespace sinter::coupling
