#pragma once
// Thermophysical properties the heat solvers need. Values come from the
// scene's material data file (cases/materials.toml), never from code.
#include <string>

#include "sinter/thermal/piecewise_linear.hpp"

namespace sinter::thermal {

struct SolidProperties {
  std::string name;
  double density = 0.0;            // kg/m^3 (dense material)
  PiecewiseLinear conductivity;    // W/(m K) as a function of T [K]
  PiecewiseLinear specific_heat;   // J/(kg K) as a function of T [K]
  double emissivity = 0.9;         // thermal (long-wave) emissivity of its surface
};

struct GasProperties {
  std::string name;
  double density = 0.0;            // kg/m^3
  PiecewiseLinear conductivity;    // W/(m K) as a function of T [K]
  double specific_heat = 0.0;      // J/(kg K)
};

}  // namespace sinter::thermal
