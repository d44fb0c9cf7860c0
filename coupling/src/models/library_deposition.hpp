#pragma once
#include <vector>

#include "sinter/coupling/context.hpp"
#include "sinter/coupling/dem_layer.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/stages.hpp"

namespace sinter::coupling {

// deposition.model = "library": DEM layers stored by `sinter deposition-library`
// (HDF5), picked by the build's powder kind, kappa and g-level. Layer k takes
// the key's stored layer ((k - 1) mod L) + 1, so lamp sweeps and long builds
// do not rerun the DEM.
class LibraryDeposition final : public DepositionModel {
public:
  LibraryDeposition(const ParameterView& p, const BuildContext& ctx);
  FreshLayer deposit(const BuildState& state, int layer_index) override;
  static ModelDescription description();

private:
  std::vector<FreshLayer> layers_;  // the key's stored layers, in layer order
};

}  // namespace sinter::coupling
