#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "sinter/coupling/context.hpp"
#include "sinter/coupling/dem_layer.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/stages.hpp"

namespace sinter::coupling {

// deposition.model = "dem": the layer is a DEM deposition (a `sinter dem`
// scene) coarse-grained onto the layer's cells from the Voronoi volumes in the
// printing region, mapped by relative height (region bottom -> the cell next
// to the window). `rerun = "once"` runs the DEM when the build starts and
// reuses the layer; "every_layer" reruns it for each layer with the insertion
// seed offset by layer - 1.
class DemDeposition final : public DepositionModel {
public:
  DemDeposition(const ParameterView& p, const BuildContext& ctx);
  FreshLayer deposit(const BuildState& state, int layer_index) override;
  bool deposits_only_when_run() const override { return validate_only_; }
  static ModelDescription description();
  const DemLayer& last_dem_layer() const { return cached_; }

private:
  DemLayer run(int layer_index) const;
  // The layer kept by this run before it was stopped (a resume), else run(layer_index), then kept.
  DemLayer computed_or_stored(int layer_index) const;
  std::filesystem::path scene_;
  ParameterValues base_;          // the DEM scene as given
  bool every_layer_ = false;
  bool validate_only_ = false;    // built by `sinter check`: the DEM is not run
  std::int64_t seed0_ = 0;
  DemLayerRegion region_;
  FreshLayer proto_;              // thickness, temperature, powder kind
  int cached_layer_ = 0;          // the layer cached_ belongs to (every layer: 0 = none yet)
  DemLayer cached_;
  const DepositionInput* input_ = nullptr;   // the build's (BuildInputs::deposition)
  std::shared_ptr<DemLayerCache> layers_;    // the build's (BuildInputs::dem_layers)
};

// The build's DepositionInput; throws std::logic_error when the application gave none (`key`: the model's).
const DepositionInput& deposition_input_of(const BuildContext& ctx, const std::string& key);

// Builds the FreshLayer of a coarse-grained DEM layer (shared with the library model).
// Throws std::invalid_argument naming `what` for an empty bin or a packing >= 1.
FreshLayer fresh_layer_from_dem(const DemLayer& dem, FreshLayer proto, const std::string& what);

}  // namespace sinter::coupling
