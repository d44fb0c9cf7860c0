#pragma once
#include "sinter/coupling/context.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/stages.hpp"

namespace sinter::coupling {

// A fresh layer of given thickness and packing fraction, the same everywhere:
// what the printer's deposition produces when it works as designed.
class UniformDeposition final : public DepositionModel {
public:
  UniformDeposition(const ParameterView& p, const BuildContext& ctx);
  FreshLayer deposit(const BuildState& state, int layer_index) override;
  static ModelDescription description();

private:
  FreshLayer layer_;
};

}  // namespace sinter::coupling
