#include "sinter/coupling/column_coarsening.hpp"

#include <algorithm>
#include <cmath>

namespace sinter::coupling {
ColumnCoarsening coarsen_column(const ColumnCells& c, double depth, double growth, double packing_tolerance) {
  ColumnCoarsening g;
  const std::size_t n = c.size();
  // z_top[i]: depth of cell i's top below the window's inner face (the window's cells count as above it).
  std::vector<double> z_top(n);
  double z = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    z_top[i] = z;
    if (c.body[i] != static_cast<std::int32_t>(CellBody::Window)) z += c.thickness[i];
  }
  const auto eligible = [&](std::size_t i) {
    return depth > 0.0 && c.body[i] != static_cast<std::int32_t>(CellBody::Window) && z_top[i] >= depth;
  };
  // Groups are aligned blocks of 2^L cells counted from the column's far end (the substrate), which new layers
  // never move: as the part grows, a block only deepens, so it can only join its aligned sibling into the next
  // level. A cell is averaged with others once, when its block forms, not again every cycle as blocks slide.
  std::vector<std::size_t> starts;  // first cell (window side) of each group, collected from the far end
  starts.reserve(n);
  std::size_t j = 0;  // cells counted from the far end: cell i = n - 1 - j
  while (j < n) {
    const std::size_t i_far = n - 1 - j;
    std::size_t size = 1;
    if (eligible(i_far))
      for (std::size_t next = 2; j % next == 0 && j + next <= n; next *= 2) {
        const std::size_t i_near = n - j - next;  // the block's cell nearest the window
        bool ok = eligible(i_near);
        double thickness = 0.0, lo = c.packing[i_far], hi = c.packing[i_far];
        for (std::size_t i = i_near; ok && i <= i_far; ++i) {
          ok = c.body[i] == c.body[i_far];
          lo = std::min(lo, c.packing[i]);
          hi = std::max(hi, c.packing[i]);
          thickness += c.thickness[i];
        }
        ok = ok && hi - lo <= packing_tolerance &&
             thickness <= std::max(c.thickness[i_near], growth * (z_top[i_near] - depth));
        if (!ok) break;
        size = next;
      }
    starts.push_back(n - j - size);
    j += size;
  }
  g.first.assign(starts.rbegin(), starts.rend());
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
