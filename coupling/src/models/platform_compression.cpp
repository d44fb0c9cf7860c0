#include "platform_compression.hpp"

#include <stdexcept>

namespace sinter::coupling {

ModelDescription PlatformCompression::description() {
  return {"platform",
          "Uniaxial compression by the platform's descent, mass-conserving, capped at a maximum packing.",
          {number("descent", 500e-6, "m", "platform descent onto the fresh layer (compression)").at_least(0.0),
           number("max_packing", 0.64, "", "highest packing the powder reaches; excess solid escapes laterally")
               .range(0.0, 1.0)
               .above(0.0)}};
}

PlatformCompression::PlatformCompression(const ParameterView& p, const BuildContext&)
    : descent_(p.number("descent")), max_packing_(p.number("max_packing")) {}

CompressedLayer PlatformCompression::compress(const FreshLayer& layer) {
  if (descent_ >= layer.thickness)
    throw std::invalid_argument("compression.descent (" + std::to_string(descent_) +
                                " m) must be smaller than the deposited thickness (" +
                                std::to_string(layer.thickness) + " m)");
  CompressedLayer c;
  c.thickness = layer.thickness - descent_;
  c.temperature = layer.temperature;
  const double solid = layer.packing * layer.thickness;  // solid volume per unit area
  double phi = solid / c.thickness;
  if (phi > max_packing_) {
    c.escaped_solid_fraction = (solid - max_packing_ * c.thickness) / solid;
    phi = max_packing_;
  }
  c.packing = phi;
  return c;
}

}  // namespace sinter::coupling
