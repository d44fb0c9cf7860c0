#pragma once
// The column's cells as the 1-D heat solver sees them in a tall part: below a depth where one exposure's heat
// no longer shapes the temperature profile, aligned blocks of 2^L consecutive cells of one body and of packings
// within a tolerance are solved as one thermal cell, at most `growth` times its distance below that depth thick.
// The blocks are counted from the column's far end (the substrate), which new layers never move: as the part
// grows, a block only deepens and joins its aligned sibling, so a cell is averaged into its group once, when the
// group forms, and groups never slide along the column from one cycle to the next. The thermal cells' count
// grows with the logarithm of the part's height, and a layer's cost stops growing with the layers below it. A
// group starts from its members' thickness-weighted mean temperature and gives its temperature back to every
// member (docs/thermal.md "Deep-part coarsening": its effect on the answers is measured there).
#include <cstddef>
#include <span>
#include <vector>

#include "sinter/coupling/build_state.hpp"

namespace sinter::coupling {

struct ColumnCoarsening {
  std::vector<std::size_t> first;  // group k holds the cells [first[k], first[k + 1]); first.back() = cells
  std::size_t groups() const { return first.size() - 1; }
  bool trivial() const { return groups() == first.back(); }  // every cell its own group
};

// depth: m below the window's inner face where coarsening begins (0: none, every cell its own group). A block
// forms only while its members' packings span at most packing_tolerance; the solver gives the group
// its members' thickness-weighted mean packing, so its solid (heat capacity) is exact and its conductance is
// off by the second order of the spread only.
ColumnCoarsening coarsen_column(const ColumnCells& cells, double depth, double growth, double packing_tolerance);

// Thickness-weighted mean of `values` over each group, and its inverse (every member gets its group's value).
void gather_groups(const ColumnCoarsening& g, const ColumnCells& cells, std::span<const double> values,
                   std::vector<double>& grouped);
void scatter_groups(const ColumnCoarsening& g, std::span<const double> grouped, std::span<double> values);

}  // namespace sinter::coupling
