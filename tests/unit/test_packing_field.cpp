// Coarse-grained packing fraction on z-bins from the Voronoi volumes (granular/packing_field.hpp) against
// lattices whose packing per bin is known analytically.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "lattices.hpp"
#include "sinter/granular/packing_field.hpp"

using namespace sinter::granular;

namespace {
constexpr double kPi = std::numbers::pi;
double sphere(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

VoronoiContainer box(double L, double H) {
  VoronoiContainer c;
  c.hi[0] = c.hi[1] = L;
  c.hi[2] = H;
  return c;
}
}  // namespace

TEST(PackingField, UniformSimpleCubicGivesItsPackingInEveryBinWhateverTheBinsAndDisc) {
  // Every cell is a cube a^3 holding V = 4/3 pi r^3: phi = V / a^3 everywhere, so every bin of any slab of
  // any disc (not aligned with the lattice) has exactly that phi, and its tessellated volume is the bin's.
  const int n = 12;
  const double a = 1e-3, r = 0.45e-3;
  ParticleStore p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.push_back((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a, r, 1);
  const double phi = sphere(r) / (a * a * a);
  PackingFieldRegion reg;
  reg.cx = 6.13 * a;
  reg.cy = 5.71 * a;
  reg.z_bottom = 1.37 * a;
  reg.radius = 4.3 * a;
  reg.height = 7.9 * a;
  reg.bins = 7;
  const PackingField f = packing_field(p, box(n * a, n * a), reg);
  ASSERT_EQ(f.bins.size(), 7u);
  for (const auto& b : f.bins) {
    EXPECT_NEAR(b.phi, phi, 1e-12);
    EXPECT_NEAR(b.tessellated_volume / b.volume, 1.0, 1e-12);
    EXPECT_NEAR(b.local_mean, phi, 1e-12);
    EXPECT_NEAR(b.local_std, 0.0, 1e-9);
  }
  EXPECT_NEAR(f.mean(), phi, 1e-12);
  EXPECT_NEAR(f.solid_volume, phi * kPi * reg.radius * reg.radius * reg.height, 1e-12 * f.solid_volume);
  EXPECT_EQ(f.not_computed, 0u);
}

TEST(PackingField, FaceCentredCubicGivesTheKeplerFraction) {
  // FCC, touching spheres: rhombic dodecahedral cells of a^3/4, phi = pi/(3 sqrt 2) in every bin.
  const int n = 8;
  const double a = 1e-3, r = a / (2.0 * std::numbers::sqrt2);
  const ParticleStore p = sinter::test::fcc_lattice(n, a);
  PackingFieldRegion reg;
  reg.cx = reg.cy = 4.0 * a;
  reg.z_bottom = 1.1 * a;
  reg.radius = 2.9 * a;
  reg.height = 5.3 * a;
  reg.bins = 5;
  const PackingField f = packing_field(p, box(n * a, n * a), reg);
  for (const auto& b : f.bins) EXPECT_NEAR(b.phi, kPi / (3.0 * std::numbers::sqrt2), 1e-12);
}

TEST(PackingField, TwoLatticeLayersGiveTheAnalyticProfileAcrossTheRadicalPlane) {
  // A simple cubic lattice whose spheres have radius r1 below layer m and r2 from it up. The radical
  // (Laguerre) plane between the layers sits at z* = m a + (r1^2 - r2^2) / (2 a), so the packing is piecewise
  // constant in z: V1/a^3 below (m-1) a, V1/(a^2 (z* - (m-1) a)) up to z*, V2/(a^2 ((m+1) a - z*)) up to
  // (m+1) a, V2/a^3 above. A bin's phi is the mean of that function over the bin, whatever the disc.
  const int n = 10, m = 5;
  const double a = 1e-3, r1 = 0.30e-3, r2 = 0.48e-3;
  ParticleStore p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.push_back((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a, k < m ? r1 : r2, 1);
  const double zs = m * a + (r1 * r1 - r2 * r2) / (2.0 * a);
  const double V1 = sphere(r1), V2 = sphere(r2);
  struct Piece { double lo, hi, phi; };
  const Piece pieces[] = {{0.0, (m - 1) * a, V1 / (a * a * a)},
                          {(m - 1) * a, zs, V1 / (a * a * (zs - (m - 1) * a))},
                          {zs, (m + 1) * a, V2 / (a * a * ((m + 1) * a - zs))},
                          {(m + 1) * a, n * a, V2 / (a * a * a)}};
  auto exact = [&](double lo, double hi) {
    double s = 0.0;
    for (const auto& q : pieces) s += q.phi * std::max(0.0, std::min(hi, q.hi) - std::max(lo, q.lo));
    return s / (hi - lo);
  };
  PackingFieldRegion reg;
  reg.cx = 5.2 * a;
  reg.cy = 4.9 * a;
  reg.z_bottom = 2.15 * a;
  reg.radius = 3.7 * a;
  reg.height = 5.4 * a;
  reg.bins = 9;  // 0.6 a each: several bins straddle z* and the lattice planes
  const PackingField f = packing_field(p, box(n * a, n * a), reg);
  for (const auto& b : f.bins) EXPECT_NEAR(b.phi, exact(b.z_lo, b.z_hi), 1e-12) << "bin " << b.z_lo << " .. " << b.z_hi;
  // The profile really changes: the low layer and the high layer differ by (r2/r1)^3 = 4.1.
  EXPECT_GT(f.bins.back().phi, 3.0 * f.bins.front().phi);
}

TEST(PackingField, SolidVolumeIsConservedForARandomPolydisperseBed) {
  // When the region holds the whole container, the cells tile it: the bins' solid volume is every
  // particle's volume, to round-off; the counts add up to the particles.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleStore p;
  double total = 0.0;
  const double L = 0.01;
  for (int i = 0; i < 2000; ++i) {
    const double r = 1.5e-4 * (0.8 + 0.4 * u(rng));
    const double x = L / 2 + (L / 2 - 1e-6) * (2 * u(rng) - 1), y = L / 2 + (L / 2 - 1e-6) * (2 * u(rng) - 1);
    if ((x - L / 2) * (x - L / 2) + (y - L / 2) * (y - L / 2) > 0.0048 * 0.0048) continue;  // inside a cylinder
    p.push_back(x, y, 0.008 * u(rng), r, 1);
    total += sphere(r);
  }
  VoronoiContainer c = box(L, 0.008);
  c.cylinder = VoronoiContainer::Cylinder{L / 2, L / 2, 0.0049};
  PackingFieldRegion reg;
  reg.cx = reg.cy = L / 2;
  reg.radius = 0.0049;
  reg.height = 0.008;
  reg.bins = 13;
  const PackingField f = packing_field(p, c, reg);
  EXPECT_EQ(f.not_computed, 0u);
  EXPECT_EQ(f.particles, p.size());
  // voro++ bounds a cell at the cylinder by one tangent plane, so wall cells reach beyond it (here by 0.5 % of
  // the volume); the field clips every cell to the container's polygon first, so a region as wide as the
  // container holds all the solid, to round-off (without that clip 0.44 % was lost).
  EXPECT_NEAR(f.solid_volume / total, 1.0, 1e-12);
  EXPECT_NEAR(f.tessellated_volume / f.region_volume, 1.0, 1e-5);  // the tangent planes inside the polygon's corners
  // Without the radial cut (region beyond the box) the solid volume is every particle's to round-off.
  reg.radius = 0.02;
  const PackingField g = packing_field(p, c, reg);
  EXPECT_NEAR(g.solid_volume / total, 1.0, 1e-12);
}

TEST(PackingField, RefusesAnEmptyRegion) {
  ParticleStore p;
  p.push_back(0.5e-3, 0.5e-3, 0.5e-3, 0.4e-3, 1);
  PackingFieldRegion reg;
  reg.radius = 0.0;
  reg.height = 1e-3;
  EXPECT_THROW(packing_field(p, box(1e-3, 1e-3), reg), std::invalid_argument);
}
