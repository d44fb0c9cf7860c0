#pragma once
#include <memory>

#include "sinter/coupling/context.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/stages.hpp"
#include "sinter/sintering/neck_growth.hpp"
#include "sinter/sintering/sintering_clock.hpp"

namespace sinter::coupling {

// Viscous sintering of every printed cell over its temperature history: the
// cell's clock tau accumulates gamma/(eta a) dt (all layers, as long as they
// are hot), the neck-growth model maps tau to density, and the cell's
// thickness shrinks so that its solid volume per unit area is conserved.
class ViscousSintering final : public SinteringModel {
public:
  ViscousSintering(std::unique_ptr<sintering::NeckGrowthModel> neck, const BuildContext& ctx);
  void sinter(BuildState& state, const TemperatureHistory& history) override;

private:
  std::unique_ptr<sintering::NeckGrowthModel> neck_;
  std::unique_ptr<sintering::SinteringClock> clock_;  // null: powder does not sinter
};

ModelDescription frenkel_sintering_description();

}  // namespace sinter::coupling
