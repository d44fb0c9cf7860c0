#pragma once
#include "sinter/coupling/context.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/stages.hpp"
#include "sinter/granular/compaction_law.hpp"

namespace sinter::coupling {

// The fresh layer pressed by the powder's compaction law (granular/compaction_law.hpp): the platform
// descends by `descent` and the bed takes the pressure its rearrangement needs, up to the escape pressure,
// past which powder flows out from under the platform (mode = "descent"); or a weight presses a confined bed
// (mode = "load": the oven reference's 3 kg). The law's compressibility and half pressure are the powder's
// ([powders.*] in the materials file), fitted to DEM compactions (docs/calibration.md).
class KawakitaCompression final : public CompressionModel {
public:
  KawakitaCompression(const ParameterView& p, const BuildContext& ctx);
  CompressedLayer compress(const FreshLayer& layer) override;
  static ModelDescription description();

private:
  granular::CompactionLaw law_;
  bool load_ = false;
  double descent_ = 0.0, escape_pressure_ = 0.0, pressure_ = 0.0;
};

}  // namespace sinter::coupling
