#pragma once
// Builders shared by the fv3d tests.
#include <cmath>
#include <vector>

#include "column_test_support.hpp"
#include "sinter/thermal/fv3d.hpp"

namespace fv3d_test {

using namespace sinter::thermal;

// A laterally uniform grid from a column of cells.
inline Fv3dGrid grid_from_column(const std::vector<ColumnCell>& cells, int nx, int ny, double width, double depth) {
  Fv3dGrid g;
  g.nx = nx;
  g.ny = ny;
  g.width = width;
  g.depth = depth;
  for (const auto& c : cells) {
    g.dz.push_back(c.thickness);
    g.body.push_back(c.body);
    g.packing.push_back(c.packing);
  }
  return g;
}

inline constexpr FaceExchange kAdiabatic{0.0, 0.0, 300.0};

}  // namespace fv3d_test
