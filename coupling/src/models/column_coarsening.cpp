#include "column_coarsening.hpp"

#include <algorithm>
#include <cmath>

namespace sinter::coupling {
ColumnCoarsening coarsen_column(const ColumnCells& c, double depth, double growth, double packing_tolerance) {
  ColumnCoarsening g;
  const std::size_t n = c.size();
  g.first.reserve(n + 1);
  double z = 0.0;  // depth of the current cell's top below the window's inner face
  std::size_t start = 0;
  double start_z = 0.0, group_thickness = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool window = c.body[i] == static_cast<std::int32_t>(CellBody::Window);
    const bool joins = i > 0 && depth > 0.0 && !window && start_z >= depth && c.body[i] == c.body[start] &&
                       std::abs(c.packing[i] - c.packing[start]) <= packing_tolerance &&
                       group_thickness + c.thickness[i] <= std::max(c.thickness[start], growth * (start_z - depth));
    if (!joins) {
      g.first.push_back(i);
      start = i;
      start_z = z;
      group_thickness = 0.0;
    }
    group_thickness += c.thickness[i];
    if (!window) z += c.thickness[i];
  }
  g.first.push_back(n);
  return g;
}

void gather_groups(const ColumnCoarsening& g, const ColumnCells& c, std::span<const double> v,
                   std::vector<double>& out) {
  out.resize(g.groups());
  for (std::size_t k = 0; k < g.groups(); ++k) {
    if (g.first[k + 1] == g.first[k] + 1) {  // a cell alone: its own value, bit for bit
      out[k] = v[g.first[k]];
      continue;
    }
    double w = 0.0, s = 0.0;
    for (std::size_t i = g.first[k]; i < g.first[k + 1]; ++i) {
      w += c.thickness[i];
      s += c.thickness[i] * v[i];
    }
    out[k] = s / w;
  }
}

void scatter_groups(const ColumnCoarsening& g, std::span<const double> grouped, std::span<double> v) {
  for (std::size_t k = 0; k < g.groups(); ++k)
    std::fill(v.begin() + static_cast<std::ptrdiff_t>(g.first[k]), v.begin() + static_cast<std::ptrdiff_t>(g.first[k + 1]),
              grouped[k]);
}

}  // namespace sinter::coupling
