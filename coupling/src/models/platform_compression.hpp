#pragma once
#include "sinter/coupling/context.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/stages.hpp"

namespace sinter::coupling {

// The platform descends onto the fresh layer. Solid volume is conserved:
// phi_c h_c = phi_d h_d. Packing cannot exceed max_packing; the excess solid
// escapes laterally (into the powder around the printing region) and is
// reported as a fraction of the deposited solid. A layer with a packing
// profile (a DEM deposition) is compressed affinely, cell by cell.
class PlatformCompression final : public CompressionModel {
public:
  PlatformCompression(const ParameterView& p, const BuildContext& ctx);
  CompressedLayer compress(const FreshLayer& layer) override;
  static ModelDescription description();

private:
  CompressedLayer compress_profile(const FreshLayer& layer, CompressedLayer c) const;
  double descent_, max_packing_;
};

}  // namespace sinter::coupling
