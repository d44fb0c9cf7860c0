#include "lamp_source.hpp"

#include <cmath>
#include <cstddef>

namespace sinter::thermal::detail {

LampDeposition deposit_lamp(std::span<const ColumnCell> cells, const LampSplit& lamp) {
  LampDeposition out;
  out.profile.assign(cells.size(), 0.0);

  double window_thickness = 0.0;
  for (const auto& c : cells) {
    if (c.body == ColumnBody::Window) window_thickness += c.thickness;
  }
  // Fraction transmitted by the window into the powder.
  const double q_t = 1.0 - lamp.window_reflectance - lamp.window_absorbed_fraction;
  const double alpha = lamp.powder_absorptivity;
  out.reflected = lamp.window_reflectance + (1.0 - alpha) * q_t;

  // Fraction of alpha*q_t still travelling upward at the lower face of the current
  // powder cell: exp(-tau_in), tau accumulated along the powder cells in index order.
  double remaining = 1.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    double absorbed = 0.0;  // fraction of the incident irradiance absorbed in the cell
    if (c.body == ColumnBody::Window) {
      absorbed = lamp.window_absorbed_fraction * c.thickness / window_thickness;
      out.profile[i] = absorbed / c.thickness;
      out.absorbed_window += out.profile[i] * c.thickness;
      continue;
    }
    double leaving = 0.0;  // exp(-tau_out)
    if (c.packing < kOpaquePacking) {
      const double beta = lamp.extinction_scale * 1.5 * c.packing /
                          ((1.0 - c.packing) * lamp.particle_diameter);
      leaving = remaining * std::exp(-beta * c.thickness);
    }
    absorbed = alpha * q_t * (remaining - leaving);
    remaining = leaving;
    out.profile[i] = absorbed / c.thickness;
    out.absorbed_powder += out.profile[i] * c.thickness;
  }
  out.transmitted = alpha * q_t * remaining;
  return out;
}

}  // namespace sinter::thermal::detail
