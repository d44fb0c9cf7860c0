#pragma once
// How the lamp's irradiance is deposited along the column (per unit incident
// irradiance): reflected at the window, absorbed uniformly in the window,
// absorbed in the powder by Beer-Lambert, reflected by the powder, and
// transmitted through the whole column.
#include <span>
#include <vector>

#include "sinter/thermal/column1d.hpp"

namespace sinter::thermal::detail {

struct LampDeposition {
  std::vector<double> profile;  // absorbed W/m^3 per W/m^2 incident, per cell (1/m)
  // Fractions of the incident irradiance. absorbed_* are sum(profile_i dz_i)
  // over the window / powder cells, i.e. exactly what the heat equation receives.
  double reflected = 0.0;
  double absorbed_window = 0.0;
  double absorbed_powder = 0.0;
  double transmitted = 0.0;
};

// Packing at or above which a powder cell is treated as opaque (absorbs all
// that reaches it): beta = 1.5 phi/((1 - phi) d) diverges at phi = 1.
inline constexpr double kOpaquePacking = 0.999;

// Assumes validated input: window cells (if any) precede the powder cells and
// lamp fractions are within [0, 1].
LampDeposition deposit_lamp(std::span<const ColumnCell> cells, const LampSplit& lamp);

}  // namespace sinter::thermal::detail
