// Deep-part coarsening's grouping (sinter/coupling/column_coarsening.hpp): which cells column1d solves as one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sinter/coupling/column_coarsening.hpp"

namespace {
using sinter::coupling::CellBody;
using sinter::coupling::coarsen_column;
using sinter::coupling::ColumnCells;
using sinter::coupling::ColumnCoarsening;

constexpr std::size_t kWindow = 12, kSubstrate = 4, kPerLayer = 6;
constexpr double kLayer = 330e-6;  // a compressed layer, m

void append(ColumnCells& c, std::size_t at, std::size_t n, CellBody body, double thickness, double packing) {
  c.insert_cells(at, n);
  for (std::size_t i = at; i < at + n; ++i) {
    c.body[i] = static_cast<std::int32_t>(body);
    c.thickness[i] = thickness;
    c.packing[i] = packing;
  }
}

// The printer's column: window, `layers` layers (the newest next to the window), substrate. The layers' packing
// alternates by `spread` from layer to layer.
ColumnCells column(int layers, double spread = 0.0) {
  ColumnCells c;
  append(c, 0, kWindow, CellBody::Window, 10e-3 / kWindow, 1.0);
  append(c, kWindow, kSubstrate, CellBody::Substrate, 2e-3 / kSubstrate, 0.6);
  for (int l = 0; l < layers; ++l)
    append(c, kWindow, kPerLayer, CellBody::Layer, kLayer / kPerLayer, 0.95 + (l % 2 ? spread : 0.0));
  return c;
}

// The far-end index (counted from the substrate) of each group's first and last cell.
std::vector<std::pair<std::size_t, std::size_t>> far_end_blocks(const ColumnCoarsening& g) {
  std::vector<std::pair<std::size_t, std::size_t>> b;
  const std::size_t n = g.first.back();
  for (std::size_t k = 0; k < g.groups(); ++k) b.emplace_back(n - g.first[k + 1], n - 1 - g.first[k]);
  return b;
}

TEST(ColumnCoarsening, NoDepthKeepsEveryCellAlone) {
  const ColumnCells c = column(400);
  const ColumnCoarsening g = coarsen_column(c, 0.0, 0.5, 1e-3);
  EXPECT_TRUE(g.trivial());
  EXPECT_EQ(g.groups(), c.size());
}

// Every group is an aligned block of 2^L cells of one body, its packings within the tolerance, no thicker than
// growth x its distance below the depth; the window and everything above the depth stay cell by cell.
TEST(ColumnCoarsening, GroupsAreAlignedBlocksOfAlikeCellsBelowTheDepth) {
  const double depth = 5e-3, growth = 0.5, tol = 1e-3;
  for (double spread : {0.0, 5e-4, 2e-3}) {
    SCOPED_TRACE(spread);
    const ColumnCells c = column(600, spread);
    const ColumnCoarsening g = coarsen_column(c, depth, growth, tol);
    ASSERT_EQ(g.first.front(), 0u);
    ASSERT_EQ(g.first.back(), c.size());
    double z = 0.0;  // depth of each cell's top below the window
    std::vector<double> z_top(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      z_top[i] = z;
      if (c.body[i] != static_cast<std::int32_t>(CellBody::Window)) z += c.thickness[i];
    }
    std::size_t largest = 1;
    for (const auto& [far0, far1] : far_end_blocks(g)) {
      const std::size_t size = far1 - far0 + 1, i0 = c.size() - 1 - far1, i1 = c.size() - 1 - far0;
      ASSERT_EQ(size & (size - 1), 0u) << "a group of " << size << " cells";
      EXPECT_EQ(far0 % size, 0u) << "a block of " << size << " not aligned from the far end";
      largest = std::max(largest, size);
      if (size == 1) continue;
      EXPECT_GE(z_top[i0], depth);
      double lo = 1.0, hi = 0.0, thickness = 0.0;
      for (std::size_t i = i0; i <= i1; ++i) {
        EXPECT_EQ(c.body[i], c.body[i0]);
        lo = std::min(lo, c.packing[i]);
        hi = std::max(hi, c.packing[i]);
        thickness += c.thickness[i];
      }
      EXPECT_LE(hi - lo, tol);
      EXPECT_LE(thickness, std::max(c.thickness[i0], growth * (z_top[i0] - depth)) * (1.0 + 1e-12));
    }
    if (spread > tol) EXPECT_LE(largest, kPerLayer) << "layers of packings beyond the tolerance never join";
    else {
      // Below half the part (z - depth >= H/2 - depth) any aligned block of 2^L cells with 2^L t <= growth (H/2 -
      // depth) fits, and the lower half holds aligned blocks of every such size but the largest: so the largest
      // block is at least half the largest power of two that fits there.
      const double t = kLayer / kPerLayer, H = 600 * kLayer;
      const auto fits = static_cast<std::size_t>(std::exp2(std::floor(std::log2(growth * (0.5 * H - depth) / t))));
      EXPECT_GE(largest, fits / 2);
    }
  }
}

// A new layer at the window moves every block deeper, never sideways: each group of the part before the layer
// lies inside one group after it (the cells it averaged stay averaged; nothing is re-split and re-averaged).
TEST(ColumnCoarsening, ANewLayerOnlyJoinsBlocksNeverSplitsThem) {
  ColumnCells c = column(100);
  ColumnCoarsening before = coarsen_column(c, 5e-3, 0.5, 1e-3);
  std::size_t joins = 0;
  for (int l = 100; l < 700; ++l) {
    append(c, kWindow, kPerLayer, CellBody::Layer, kLayer / kPerLayer, 0.95);
    const ColumnCoarsening after = coarsen_column(c, 5e-3, 0.5, 1e-3);
    const auto old_blocks = far_end_blocks(before), new_blocks = far_end_blocks(after);
    for (const auto& [a0, a1] : old_blocks) {
      const auto inside = std::find_if(new_blocks.begin(), new_blocks.end(),
                                       [&](const auto& b) { return b.first <= a0 && a1 <= b.second; });
      ASSERT_NE(inside, new_blocks.end()) << "layer " << l + 1 << ": the group of far-end cells " << a0 << ".." << a1
                                          << " was split";
    }
    joins += old_blocks.size() + kPerLayer - new_blocks.size();
    before = after;
  }
  EXPECT_GT(joins, 0u);
  // The thermal cells grow with the logarithm of the part's height. Blocks of 2^L cells sit where growth (z -
  // depth) lies between 2^L t and 2^(L+1) t, a depth range of 2^L t / growth: 1/growth blocks, and at most 2 more
  // cut by alignment, per level. 700 layers against 100 add ceil(log2 7) = 3 levels: at most 3 (1/0.5 + 2) = 12
  // thermal cells, where the full column adds 3,600.
  const std::size_t at100 = coarsen_column(column(100), 5e-3, 0.5, 1e-3).groups();
  std::printf("thermal cells: %zu at 100 layers, %zu at 700 (%zu cells)\n", at100, before.groups(), c.size());
  EXPECT_LE(before.groups(), at100 + 12);
}
}  // namespace
