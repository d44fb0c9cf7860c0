#include "viscous_sintering.hpp"

#include <algorithm>

namespace sinter::coupling {

ModelDescription frenkel_sintering_description() {
  return {"frenkel",
          "Frenkel-Eshelby viscous neck growth (x/a)^2 = 3/2 tau, isotropic centre approach to density.",
          {}};
}

ModelDescription pokluda_sintering_description() {
  const sintering::DensificationParameters d;
  return {"pokluda",
          "Pokluda-Bellehumeur-Vlachopoulos (1997) modified-Frenkel neck growth over the whole coalescence of two "
          "spheres, isotropic centre approach to density, blended into Mackenzie-Shuttleworth closed-pore "
          "densification at switch_density; an external pressure adds to the sintering stress in both stages "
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
           number("pressure", 0.0, "Pa",
                  "external pressure held during all sintering (hydrostatic part of the applied stress)")
               .at_least(0.0)}};
}

sintering::DensificationParameters densification_parameters(const ParameterView& p) {
  sintering::DensificationParameters d;
  d.switch_density = p.number("switch_density");
  d.switch_width = p.number("switch_width");
  d.pores_per_particle = p.number("pores_per_particle");
  return d;
}

ViscousSintering::ViscousSintering(std::unique_ptr<sintering::NeckGrowthModel> neck, const BuildContext& ctx)
    : neck_(std::move(neck)) {
  if (ctx.powder_sintering)
    clock_ = std::make_unique<sintering::SinteringClock>(ctx.powder_sintering->viscosity,
                                                         ctx.powder_sintering->surface_tension,
                                                         0.5 * ctx.powder.diameter);
}

ViscousSintering::ViscousSintering(std::unique_ptr<sintering::NeckGrowthModel> neck,
                                   const sintering::DensificationParameters& dp, double pressure,
                                   const BuildContext& ctx)
    : ViscousSintering(std::move(neck), ctx) {
  pressure_ = pressure;
  if (ctx.powder_sintering)
    densification_ = std::make_unique<sintering::DensificationModel>(
        neck_, ctx.powder_sintering->viscosity, ctx.powder_sintering->surface_tension, 0.5 * ctx.powder.diameter,
        dp);
}

void ViscousSintering::sinter(BuildState& state, const TemperatureHistory& history) {
  if (!clock_ || history.times.size() < 2) return;
  ColumnCells& c = state.cells;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.body[i] != static_cast<std::int32_t>(CellBody::Layer)) continue;
    double dtau = 0.0;
    for (std::size_t k = 0; k + 1 < history.times.size(); ++k)
      dtau += clock_->increment(history.row(k)[i], history.row(k + 1)[i],
                                history.times[k + 1] - history.times[k]);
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
      cell_P_.assign(history.times.size(), pressure_);
      for (std::size_t k = 0; k < history.times.size(); ++k) cell_T_[k] = history.row(k)[i];
      sintering::DensificationState s{c.packing[i], c.initial_packing[i]};
      densification_->advance(s, history.times, cell_T_, cell_P_);
      density = s.density;
      neck = densification_->neck_ratio(s);
    }
    // Densification never reverses: tau only grows, and the models are monotone in tau.
    const double packing = std::max(c.packing[i], density);
    c.thickness[i] *= c.packing[i] / packing;
    c.packing[i] = packing;
    c.neck_ratio[i] = neck;
  }
}

}  // namespace sinter::coupling
