// Voronoi local packing fractions (issue 5) against exact lattice values and volume conservation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "sinter/granular/packing_analysis.hpp"
#include "lattices.hpp"
#include "sinter/granular/voronoi_packing.hpp"

using namespace sinter::granular;

namespace {
// Simple cubic lattice of n^3 spheres of radius r, spacing a, first centre at a/2.
ParticleStore cubic(int n, double a, double r) { return sinter::test::cubic_lattice(n, a, r); }
VoronoiContainer box(double L) {
  VoronoiContainer c;
  for (int a = 0; a < 3; ++a) { c.lo[a] = 0.0; c.hi[a] = L; }
  return c;
}
}  // namespace

TEST(Voronoi, SimpleCubicCellsAreCubesAndOnlyTheOuterShellTouchesTheBox) {
  // Touching spheres (r = a/2): interior phi = (4/3 pi (a/2)^3) / a^3 = pi/6 exactly; every cell is a^3.
  const int n = 6;
  const double a = 1e-3;
  const ParticleStore p = cubic(n, a, a / 2);
  const LocalPacking lp = local_packing_fractions(p, box(n * a));
  std::size_t interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(lp.cell_volume[i] / (a * a * a), 1.0, 1e-9);
    if (!lp.on_wall[i]) {
      ++interior;
      EXPECT_NEAR(lp.phi[i], std::numbers::pi / 6.0, 1e-9);
    } else {
      EXPECT_TRUE(std::isnan(lp.phi[i]));
    }
  }
  EXPECT_EQ(interior, static_cast<std::size_t>((n - 2) * (n - 2) * (n - 2)));
  EXPECT_EQ(lp.discarded, p.size() - interior);
  EXPECT_EQ(lp.not_computed, 0u);
  EXPECT_NEAR(lp.total_cell_volume / std::pow(n * a, 3), 1.0, 1e-12);
}

TEST(Voronoi, FaceCentredCubicInteriorIsTheKeplerFraction) {
  // FCC, cube side a, touching spheres r = a/(2 sqrt 2): each cell is a rhombic dodecahedron of a^3/4 and
  // phi = pi/(3 sqrt 2) = 0.74048 in the interior.
  const int n = 5;
  const double a = 1e-3, r = a / (2.0 * std::numbers::sqrt2);
  const ParticleStore p = sinter::test::fcc_lattice(n, a);
  VoronoiContainer c = box(n * a);
  const LocalPacking lp = local_packing_fractions(p, c);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!lp.on_wall[i]) {
      ++checked;
      EXPECT_NEAR(lp.phi[i], std::numbers::pi / (3.0 * std::numbers::sqrt2), 1e-9);
    }
  EXPECT_GT(checked, 200u);
  EXPECT_NEAR(lp.total_cell_volume / std::pow(n * a, 3), 1.0, 1e-12);
}

TEST(Voronoi, RandomPolydisperseCellsTileTheContainer) {
  // Radical cells of any set of centres inside the box tile it exactly: volume is conserved.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleStore p;
  for (int i = 0; i < 3000; ++i) p.push_back(0.02 * u(rng), 0.02 * u(rng), 0.01 * u(rng), 2e-4 * (0.8 + 0.4 * u(rng)), 1);
  VoronoiContainer c;
  c.hi[0] = c.hi[1] = 0.02;
  c.hi[2] = 0.01;
  const LocalPacking lp = local_packing_fractions(p, c);
  EXPECT_EQ(lp.not_computed, 0u);
  EXPECT_NEAR(lp.total_cell_volume / (0.02 * 0.02 * 0.01), 1.0, 1e-10);
  // With a cylinder wall the outermost cells are cut by it and flagged; the rest is unchanged in kind.
  c.cylinder = VoronoiContainer::Cylinder{0.01, 0.01, 0.009};
  ParticleStore inside;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.x[i] - 0.01, p.y[i] - 0.01) < 0.009) inside.push_back(p.x[i], p.y[i], p.z[i], p.radius[i], 1);
  const LocalPacking lc = local_packing_fractions(inside, c);
  EXPECT_EQ(lc.not_computed, 0u);
  // Each cell is cut by the tangent plane of the cylinder at its particle, so the union is a polygonal
  // cylinder slightly larger than the true one.
  const double v_cyl = std::numbers::pi * 0.009 * 0.009 * 0.01;
  EXPECT_GT(lc.total_cell_volume, v_cyl);
  EXPECT_LT(lc.total_cell_volume, 1.02 * v_cyl);
  std::size_t on_cylinder = 0;
  for (std::size_t i = 0; i < inside.size(); ++i)
    if (lc.on_wall[i] && inside.z[i] > 1e-3 && inside.z[i] < 9e-3) ++on_cylinder;
  EXPECT_GT(on_cylinder, 50u);
}

TEST(Voronoi, RegionAndRingsCountCentresAndAverageKeptCells) {
  const int n = 10;
  const double a = 1e-3;
  const ParticleStore p = cubic(n, a, a / 2);
  const LocalPacking lp = local_packing_fractions(p, box(n * a));
  const PrintingRegion region{5e-3, 5e-3, 0.0, 3.2e-3, 3.2e-3};
  std::size_t expected = 0, expected_used = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.x[i] - 5e-3, p.y[i] - 5e-3) <= 3.2e-3 && p.z[i] <= 3.2e-3) {
      ++expected;
      if (!lp.on_wall[i]) ++expected_used;
    }
  const PackingStats s = region_stats(p, lp, region);
  EXPECT_EQ(s.particles, expected);
  EXPECT_EQ(s.used, expected_used);
  EXPECT_NEAR(s.mean, std::numbers::pi / 6.0, 1e-9);
  EXPECT_NEAR(s.std, 0.0, 1e-7);
  const auto rings = ring_stats(p, lp, region, 2e-3, 5e-3);
  ASSERT_EQ(rings.size(), 3u);
  std::size_t total = 0;
  for (const auto& r : rings) total += r.particles;
  std::size_t in_slab = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.z[i] <= 3.2e-3 && std::hypot(p.x[i] - 5e-3, p.y[i] - 5e-3) < 5e-3) ++in_slab;
  EXPECT_EQ(total, in_slab);
}

TEST(Voronoi, MaxReachDiscardsExactlyTheCellsReachingFarther) {
  // Interior cells of touching spheres on a cubic lattice are cubes of side 2r: their corners lie
  // sqrt(3) r from the centre. A reach just above keeps them all, just below opens them all.
  const int n = 5;
  const double a = 1e-3, r = a / 2;
  const ParticleStore p = cubic(n, a, r);
  VoronoiContainer c = box(n * a);
  c.max_reach = std::sqrt(3.0) * (1.0 + 1e-6);
  LocalPacking lp = local_packing_fractions(p, c);
  EXPECT_EQ(lp.open, 0u);
  EXPECT_EQ(lp.discarded, p.size() - 27u);
  c.max_reach = std::sqrt(3.0) * (1.0 - 1e-6);
  lp = local_packing_fractions(p, c);
  EXPECT_EQ(lp.open, 27u);
  EXPECT_EQ(lp.discarded, p.size());
}

TEST(Voronoi, PlatformWallClosesTheLayerAndLayerBoundaryCellsAreKept) {
  // Three layers of a cubic lattice (6 x 6 columns) in a box ten spacings tall, under a platform at
  // the top of the third layer. With the platform as a voro++ wall every cell is the cube a^3; without
  // it the top layer's cells reach up to the box's lid. With keep_layer_boundary_cells the cells on
  // the bottom and under the platform count (phi = pi/6), those on the side faces do not.
  const double a = 1e-3;
  ParticleStore p;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 3; ++k) p.push_back((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a, a / 2, 1);
  VoronoiContainer c;
  c.hi[0] = c.hi[1] = 6 * a;
  c.hi[2] = 10 * a;
  LocalPacking open = local_packing_fractions(p, c);
  double top_cell = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.z[i] > 2 * a) top_cell = std::max(top_cell, open.cell_volume[i]);
  EXPECT_NEAR(top_cell / (a * a * a), 8.0, 1e-9);  // from z = 2a up to the lid at 10a

  c.platform = VoronoiContainer::Platform{3 * a, 3 * a, 100 * a, 3 * a};
  c.keep_layer_boundary_cells = true;
  const LocalPacking lp = local_packing_fractions(p, c);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(lp.cell_volume[i] / (a * a * a), 1.0, 1e-9);
    if (!std::isnan(lp.phi[i])) {
      ++kept;
      EXPECT_NEAR(lp.phi[i], std::numbers::pi / 6.0, 1e-9);
    }
  }
  EXPECT_EQ(kept, 16u * 3u);  // the 4 x 4 inner columns, all three layers
  c.keep_layer_boundary_cells = false;
  EXPECT_EQ(p.size() - local_packing_fractions(p, c).discarded, 16u);  // the middle layer only
}

TEST(Voronoi, RegionSolidFractionIsTheSolidVolumeOfTheCentresInside) {
  // A 1 mm cubic lattice, region r <= 2.2 mm about (4, 4) mm, 3 mm high: 13 columns of 3 centres.
  const double a = 1e-3, r = 0.4e-3;
  const ParticleStore p = cubic(8, a, r);
  PackingAnalysisSpec s;
  s.container = box(8 * a);
  s.region = {4e-3, 4e-3, 0.0, 2.2e-3, 3e-3};
  s.ring_width = 1e-3;
  s.ring_max = 3e-3;
  const PackingReport rep = analyse_packing(p, s);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    inside += std::hypot(p.x[i] - 4e-3, p.y[i] - 4e-3) <= 2.2e-3 && p.z[i] <= 3e-3;
  EXPECT_EQ(rep.region.particles, inside);
  const double vp = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(rep.solid_fraction, inside * vp / (std::numbers::pi * 2.2e-3 * 2.2e-3 * 3e-3), 1e-12);
  double ring_solid = 0.0;
  for (const auto& q : rep.rings) ring_solid += q.stats.solid_volume;
  std::size_t slab = 0;
  for (std::size_t i = 0; i < p.size(); ++i) slab += std::hypot(p.x[i] - 4e-3, p.y[i] - 4e-3) < 3e-3 && p.z[i] <= 3e-3;
  EXPECT_NEAR(ring_solid, slab * vp, 1e-18);
  // An empty region has no cells to average: <phi> 0 over 0 used, solid fraction 0.
  s.region.z_bottom = 20e-3;
  const PackingReport empty = analyse_packing(p, s);
  EXPECT_EQ(empty.region.particles, 0u);
  EXPECT_EQ(empty.solid_fraction, 0.0);
}
