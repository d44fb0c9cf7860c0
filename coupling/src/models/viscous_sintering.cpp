#include "viscous_sintering.hpp"

namespace sinter::coupling {

ModelDescription frenkel_sintering_description() {
  return {"frenkel",
          "Frenkel-Eshelby viscous neck growth (x/a)^2 = 3/2 tau, isotropic centre approach to density.",
          {}};
}

ViscousSintering::ViscousSintering(std::unique_ptr<sintering::NeckGrowthModel> neck, const BuildContext& ctx)
    : neck_(std::move(neck)) {
  if (ctx.powder_sintering)
    clock_ = std::make_unique<sintering::SinteringClock>(ctx.powder_sintering->viscosity,
                                                         ctx.powder_sintering->surface_tension,
                                                         0.5 * ctx.powder.diameter);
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
    if (dtau == 0.0) continue;
    c.tau[i] += dtau;
    const sintering::NeckState s = neck_->state(c.tau[i], c.initial_packing[i]);
    // Densification never reverses: tau only grows, and the models are monotone in tau.
    const double packing = std::max(c.packing[i], s.density);
    c.thickness[i] *= c.packing[i] / packing;
    c.packing[i] = packing;
    c.neck_ratio[i] = s.neck_ratio;
  }
}

}  // namespace sinter::coupling
