#pragma once
#include "sinter/coupling/context.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/stages.hpp"

namespace sinter::coupling {

// The platform, carrying the part, rises by the compressed layer's thickness
// so the next layer deposits below it.
class PlatformRise final : public RiseModel {
public:
  PlatformRise(const ParameterView& p, const BuildContext& ctx);
  void rise(BuildState& state, const CompressedLayer& layer) override;
  static ModelDescription description();
};

}  // namespace sinter::coupling
