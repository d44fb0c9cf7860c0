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
  if (!layer.packing_profile.empty()) return compress_profile(layer, c);
  const double solid = layer.packing * layer.thickness;  // solid volume per unit area
  double phi = solid / c.thickness;
  if (phi > max_packing_) {
    c.escaped_solid_fraction = (solid - max_packing_ * c.thickness) / solid;
    phi = max_packing_;
  }
  c.packing = phi;
  return c;
}

// Affine compression of a packing profile: every cell shrinks by the same
// ratio h_c/h_d (cells of equal thickness stay equal), phi_i -> phi_i h_d/h_c,
// capped cell by cell at max_packing; the solid above the cap escapes.
CompressedLayer PlatformCompression::compress_profile(const FreshLayer& layer, CompressedLayer c) const {
  const std::size_t n = layer.packing_profile.size();
  const double ratio = layer.thickness / c.thickness;
  double solid = 0.0, escaped = 0.0, kept = 0.0;  // per unit area, over cells of thickness h/n
  c.packing_profile.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double phi_d = layer.packing_profile[i];
    double phi = phi_d * ratio;
    solid += phi_d;
    if (phi > max_packing_) {
      escaped += (phi - max_packing_) / ratio;
      phi = max_packing_;
    }
    c.packing_profile[i] = phi;
    kept += phi;
  }
  c.packing = kept / static_cast<double>(n);
  c.escaped_solid_fraction = solid > 0.0 ? escaped / solid : 0.0;
  return c;
}

}  // namespace sinter::coupling
