// The particle-scale build (coupling/particle_column.hpp) on a small column (10 d wide): the programme of the
// platform, the solid each layer holds, where gravity settles the fill, and an isothermal hold.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "sinter/coupling/particle_column.hpp"
#include "sinter/sintering/neck_growth.hpp"

using namespace sinter;
using namespace sinter::coupling;

namespace {
std::shared_ptr<const sintering::ViscosityModel> ps_wlf() {
  return std::make_shared<sintering::WLFViscosity>(sintering::WLFParameters{});
}

ParticleColumnSettings small_column(double g_level = 1.0) {
  ParticleColumnSettings s;
  s.width = 0.8e-3;  // 10 d
  s.threads = 2;
  s.fill_packing = 0.29;
  s.gravity = -9.81 * g_level;
  return s;
}

ParticleColumn make(const ParticleColumnSettings& s) {
  return ParticleColumn(s, std::make_shared<sintering::PokludaNeckContact>(), ps_wlf(), sintering::SurfaceTension{});
}

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }
}  // namespace

// The first layer: the fill holds fill_packing of the 1000 um gap, and the compression leaves all of it in the
// 500 um between the window and the platform: its band's density is N V / (A 500 um) but for the caps the
// DEM's overlaps with the two planes cut off (below 1 % of the radius here, so < 0.5 % of the volume).
// The platform ends exactly where its programme puts it.
TEST(ParticleColumn, TheFirstLayerHoldsItsFillBetweenWindowAndPlatform) {
  const ParticleColumnSettings s = small_column();
  ParticleColumn col = make(s);
  const ParticleColumnLayer L = col.place_layer();
  EXPECT_NEAR(L.fill_packing, s.fill_packing, 0.01);
  const double layer = s.rise - s.descent;
  EXPECT_NEAR(col.platform_height(), layer, 1e-12);
  const double expected = L.particles * sphere_volume(s.radius) / (s.width * s.width * layer);
  EXPECT_NEAR(col.solid_fraction_in_slab(0.0, layer), expected, 5e-3 * expected);
  EXPECT_GT(L.compaction_pressure, 0.0);
}

// Gravity toward the window (+1 g) settles the loose fill onto it (a settled bed of >= 0.45 holds the 0.29 fill
// in <= 0.65 of the gap); without gravity it stays spread over the gap (its top near the part, 1000 um); at
// -1 g it settles onto the part, leaving the window side empty.
TEST(ParticleColumn, GravityLevelSetsWhereTheFillSettles) {
  const double gap = 1000e-6;
  ParticleColumn down = make(small_column(1.0)), none = make(small_column(0.0)), up = make(small_column(-1.0));
  const ParticleColumnLayer a = down.place_layer(), b = none.place_layer(), c = up.place_layer();
  EXPECT_LT(a.settled_height, 0.65 * gap);
  EXPECT_LT(a.settled_low, 1e-6);
  EXPECT_GT(b.settled_height, 0.9 * gap);
  EXPECT_LT(b.settled_low, 0.1 * gap);
  EXPECT_GT(c.settled_low, 0.35 * gap);
  EXPECT_GT(c.settled_height, 0.99 * gap);
}

// An isothermal hold at 483 K after the first layer: every neck of the layer grows, none faster than an
// unloaded pair at the same clock would (the constrained layer resists, nothing loads it but 1 g), and the
// layer, bonded to the platform's face and free at the window, densifies by lifting off the window.
TEST(ParticleColumn, AnIsothermalHoldGrowsTheNecksAndLiftsTheLayerOffTheWindow) {
  const ParticleColumnSettings s = small_column();
  ParticleColumn col = make(s);
  col.place_layer();
  const double T = 483.15, hold = 4.0;
  std::vector<double> times;
  for (int k = 0; k <= 8; ++k) times.push_back(0.5 * k);
  col.sinter([&](double, double) { return T; }, times);
  const ParticleColumnLayer& L = col.layers().back();
  const double tau = sintering::SurfaceTension{}(T) / (ps_wlf()->viscosity(T) * s.radius) * hold;
  const double free_neck = sintering::PokludaNeckGrowth().state(tau, 0.58).neck_ratio;
  RecordProperty("mean_neck_over_free_pair", std::to_string(L.mean_neck_ratio / free_neck));
  RecordProperty("densification", std::to_string(L.density_sintered - L.density_compressed));
  RecordProperty("lift_off_um", std::to_string(L.lift_off * 1e6));
  EXPECT_GT(L.mean_neck_ratio, 0.3 * free_neck);
  EXPECT_LT(L.mean_neck_ratio, 1.02 * free_neck);
  EXPECT_GT(L.density_sintered, L.density_compressed);
  EXPECT_GT(L.lift_off, 0.0);
}

// Thermal degradation at a constant temperature, with a rate constant k = A (E = 0: 1/s) and a melt too stiff to
// sinter in the hold: every sphere loses w = 1 - exp(-k t) of its solid (the law's exact solution, which the
// midpoint rule integrates exactly at constant T) and shrinks in place to r (1 - w)^(1/3), so the column's solid
// falls by (1 - w) and the layer reports w. A loss past column.max_degraded_fraction stops with the lamp's key.
TEST(ParticleColumn, ThermalDegradationShrinksEverySphereByTheLawsLoss) {
  ParticleColumnSettings s = small_column();
  s.degradation = {.pre_exponential = 1.0, .activation_energy = 0.0, .order = 1.0};
  s.max_degraded_fraction = 0.05;
  s.settle_time = 0.002;  // the packing does not matter here
  s.relax_time = 0.0;
  auto stiff = std::make_shared<sintering::ArrheniusViscosity>(sintering::ArrheniusParameters{.eta_ref = 1e14});
  ParticleColumn col(s, std::make_shared<sintering::PokludaNeckContact>(), stiff, sintering::SurfaceTension{});
  col.place_layer();
  const double before = col.solid_fraction_in_slab(-1e-3, 2e-3);
  const std::vector<double> times{0.0, 0.01, 0.02};
  col.sinter([](double, double) { return 483.15; }, times);
  const double w = 1.0 - std::exp(-0.02);
  for (std::size_t i = 0; i < col.radius().size(); ++i) {
    ASSERT_NEAR(col.degraded()[i], w, 1e-14);
    ASSERT_NEAR(col.radius()[i], s.radius * std::cbrt(1.0 - w), 1e-18);
  }
  EXPECT_NEAR(col.layers().back().degraded_mass_fraction, w, 1e-14);
  EXPECT_NEAR(col.solid_fraction_in_slab(-1e-3, 2e-3) / before, 1.0 - w, 1e-5);  // necks move centres by < 1e-6 r
  for (const auto& c : col.contacts()) ASSERT_LE(c.neck_radius, col.radius()[c.i]);
  // A second layer's cycle takes the first layer's spheres past 5 %: 1 - exp(-0.06) = 5.8 %.
  col.place_layer();
  const std::vector<double> longer{0.0, 0.02, 0.04};
  try {
    col.sinter([](double, double) { return 483.15; }, longer);
    FAIL() << "a 5.8 % loss did not stop the build";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thermal.lamp.power"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column.max_degraded_fraction"), std::string::npos) << e.what();
  }
}
