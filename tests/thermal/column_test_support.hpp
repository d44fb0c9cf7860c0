#pragma once
// Shared builders for the Column1D tests.
#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

#include "sinter/thermal/column1d.hpp"
#include "sinter/thermal/effective_conductivity.hpp"

namespace thermal_test {

using namespace sinter::thermal;

// m cells over length L whose thickness is multiplied by r from one cell to the next.
inline std::vector<double> graded(double L, int m, double r) {
  const double h0 = (r == 1.0) ? L / m : L * (1.0 - r) / (1.0 - std::pow(r, m));
  std::vector<double> h(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) h[static_cast<std::size_t>(i)] = h0 * std::pow(r, i);
  return h;
}

inline void append(std::vector<ColumnCell>& cells, const std::vector<double>& dz, ColumnBody body,
                   double packing) {
  for (double h : dz) cells.push_back(ColumnCell{h, body, packing});
}

// Cell-centre coordinates, z = 0 at the lamp-side face.
inline std::vector<double> centres(const std::vector<ColumnCell>& cells) {
  std::vector<double> z;
  double face = 0.0;
  for (const auto& c : cells) {
    z.push_back(face + 0.5 * c.thickness);
    face += c.thickness;
  }
  return z;
}

// Constant-property materials: silica-like window, PS powder in air, ZS bed.
inline ColumnMaterials constant_materials() {
  ColumnMaterials m;
  m.window.name = "silica";
  m.window.density = 2200.0;
  m.window.conductivity = PiecewiseLinear(1.4);
  m.window.specific_heat = PiecewiseLinear(700.0);
  m.powder_solid.name = "PS";
  m.powder_solid.density = 1050.0;
  m.powder_solid.conductivity = PiecewiseLinear(0.15);
  m.powder_solid.specific_heat = PiecewiseLinear(1300.0);
  m.gas.name = "air";
  m.gas.density = 1.2;
  m.gas.conductivity = PiecewiseLinear(0.026);
  m.gas.specific_heat = 1005.0;
  m.bed_conductivity = make_effective_conductivity("zehner_schlunder");
  return m;
}

// Temperature-dependent materials, PS c_p with a glass-transition step 1600 -> 1900
// J/(kg K) between 370.15 and 374.15 K.
inline ColumnMaterials temperature_dependent_materials() {
  ColumnMaterials m;
  m.window.name = "silica";
  m.window.density = 2203.0;
  m.window.conductivity = PiecewiseLinear({{273.15, 1.30}, {373.15, 1.45}, {573.15, 1.70}});
  m.window.specific_heat = PiecewiseLinear({{273.15, 700.0}, {373.15, 820.0}, {573.15, 1000.0}});
  m.powder_solid.name = "PS";
  m.powder_solid.density = 1050.0;
  m.powder_solid.conductivity = PiecewiseLinear({{273.15, 0.14}, {373.15, 0.16}, {473.15, 0.17}});
  m.powder_solid.specific_heat = PiecewiseLinear(
      {{298.15, 1200.0}, {370.15, 1600.0}, {374.15, 1900.0}, {473.15, 2100.0}});
  m.gas.name = "air";
  m.gas.density = 1.1;
  m.gas.conductivity = PiecewiseLinear({{273.15, 0.024}, {473.15, 0.038}});
  m.gas.specific_heat = 1007.0;
  m.bed_conductivity = make_effective_conductivity("zehner_schlunder");
  return m;
}

}  // namespace thermal_test
