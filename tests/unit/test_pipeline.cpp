// The layer pipeline asserted against conservation laws and the physics'
// monotonicity: energy balance, mass through compression and sintering,
// zero power, lamp power and sintering time, layer counts, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "build_runs.hpp"
#include "scene_loader.hpp"
#include "sinter/coupling/build.hpp"
#include "sinter/coupling/context.hpp"
#include "sinter/coupling/registry.hpp"
#include "sinter/granular/compaction_law.hpp"

using namespace sinter;

namespace {
const std::string kScene = std::string(SINTER_SOURCE_DIR) + "/cases/paper_ss_ground.toml";

// A small, fast variant of the paper's case.
std::vector<std::string> fast(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"build.layers=1", "build.cells_per_layer=6", "apparatus.window.cells=12",
                                "apparatus.substrate.cells=4", "thermal.history_interval=0.1",
                                // apparatus preheated to 400 K, as after a few layers: the first layer sinters
                                "build.initial_temperature=400"};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

// degrade = false: the PS of the materials file without its mass-loss law.
coupling::BuildState run(const std::vector<std::string>& overrides, bool degrade = true) {
  return test_support::run_build(kScene, overrides, degrade);
}

double part_density(const coupling::BuildState& s) { return coupling::density_stats(s.cells, 1, s.layers_done).mean; }
}  // namespace

TEST(Compression, ConservesSolidVolumeAndCapsAtMaxPacking) {
  coupling::ParameterValues v;
  v.set("c.descent", 500e-6);
  v.set("c.max_packing", 0.64);
  const coupling::BuildContext ctx;
  auto model = coupling::compression_registry().get("platform").make(coupling::ParameterView(v, "c"), ctx);
  // Below the cap: phi_c h_c = phi_d h_d exactly, nothing escapes.
  auto c = model->compress({1000e-6, 0.30, 300.0, "SS"});
  EXPECT_NEAR(c.packing * c.thickness, 0.30 * 1000e-6, 1e-18);
  EXPECT_EQ(c.escaped_solid_fraction, 0.0);
  EXPECT_NEAR(c.thickness, 500e-6, 1e-18);
  // Above the cap: solid in the layer + escaped solid = deposited solid.
  c = model->compress({1000e-6, 0.55, 300.0, "SS"});
  EXPECT_EQ(c.packing, 0.64);
  const double deposited = 0.55 * 1000e-6;
  EXPECT_NEAR(c.packing * c.thickness + c.escaped_solid_fraction * deposited, deposited, 1e-18);
  EXPECT_NEAR(c.escaped_solid_fraction, 1.0 - 0.64 * 0.5 / 0.55, 1e-14);
}

TEST(Pipeline, EnergyBalanceClosesOverEveryLayerCycle) {
  const auto s = run(fast({"build.layers=3", "thermal.rtol=1e-9", "thermal.atol=1e-9"}));
  ASSERT_EQ(s.layers.size(), 3u);
  for (const auto& l : s.layers) {
    EXPECT_GT(l.absorbed_powder, 0.0);
    // absorbed lamp energy = change of stored heat + boundary losses, to solver tolerance
    EXPECT_LT(std::abs(l.energy_residual), 1e-6) << "layer " << l.index;
  }
}

TEST(Pipeline, ZeroLampPowerLeavesDensityAtItsDepositedValue) {
  // A cold apparatus at ambient temperature with the lamp off: nothing may change.
  const auto s = run(fast({"build.layers=2", "thermal.lamp.power=0", "build.initial_temperature=298.15"}));
  for (const auto& l : s.layers) {
    EXPECT_NEAR(l.density_mean, l.packing_compressed, 1e-15);  // the cells' mean, to round-off
    EXPECT_LT(l.density_std, 1e-15);
    EXPECT_EQ(l.absorbed_powder, 0.0);
  }
}

TEST(Pipeline, DensityRisesMonotonicallyWithLampPower) {
  double last = 0.0;
  for (double P : {300.0, 400.0, 500.0, 600.0, 700.0}) {
    const double rho = part_density(run(fast({"thermal.lamp.power=" + std::to_string(P)})));
    EXPECT_GT(rho, last) << "at " << P << " W";
    last = rho;
  }
  EXPECT_GT(last, 0.64);
}

TEST(Pipeline, TheDepositedPackingReachesThePrintedDensity) {
  // The shipped case (crosslinked network): a looser deposit compresses looser by the compaction law, and a layer
  // hot enough to reach the arrest keeps that difference, rho = phi_c / (1 - e_max)^3 (no mass-loss law here).
  // Under the former packing cap both deposits printed alike.
  const granular::CompactionLaw law{0.0284, 437.0, 0.50};  // materials.toml [powders.SS]
  double last = 0.0;
  for (double phi_d : {0.52, 0.55}) {
    const auto s = run(fast({"deposition.packing_fraction=" + std::to_string(phi_d), "thermal.lamp.power=50000"}), false);
    const auto& l = s.layers[0];
    EXPECT_NEAR(l.packing_compressed, law.packing(phi_d, 8870.0), 1e-12) << phi_d;
    EXPECT_NEAR(l.density_mean, l.packing_compressed / std::pow(1.0 - 0.0743, 3), 1e-6) << phi_d;
    EXPECT_GT(l.density_mean, last + 0.03) << phi_d;  // 0.03 of deposit, times 1/(1 - a s) and the arrest
    last = l.density_mean;
  }
}

TEST(Pipeline, DensityRisesMonotonicallyWithSinteringTimeAtFixedPower) {
  double last = 0.0;
  for (double t : {10.0, 15.0, 20.0, 25.0}) {
    const double rho = part_density(run(fast({"thermal.sintering_time=" + std::to_string(t)})));
    EXPECT_GT(rho, last) << "at " << t << " s";
    last = rho;
  }
}

TEST(Pipeline, SinteringConservesSolidVolumeOfEveryLayer) {
  const auto s = run(fast({"build.layers=3"}));
  for (int k = 1; k <= 3; ++k) {
    double solid = 0.0;
    for (std::size_t i = 0; i < s.cells.size(); ++i)
      if (s.cells.layer[i] == k)  // the solid kept, and what thermal degradation took (left as gas)
        solid += s.cells.packing[i] * s.cells.thickness[i] / (1.0 - s.cells.degraded[i]);
    const auto& l = s.layers[static_cast<std::size_t>(k - 1)];
    EXPECT_NEAR(solid / (l.packing_compressed * 500e-6), 1.0, 1e-12) << "layer " << k;
    EXPECT_GT(l.density_mean, l.packing_compressed);
  }
}

TEST(Pipeline, BuildWithNLayersReportsNLayers) {
  for (int n : {1, 4}) {
    const auto s = run(fast({"build.layers=" + std::to_string(n)}));
    EXPECT_EQ(s.layers_done, n);
    EXPECT_EQ(static_cast<int>(s.layers.size()), n);
    EXPECT_NEAR(s.time, n * 40.0, 1e-9);
  }
}

TEST(Pipeline, EarlierLayersKeepSinteringWhileTheNextIsHeated) {
  const auto one = run(fast({"build.layers=1"}));
  const auto two = run(fast({"build.layers=2"}));
  EXPECT_GT(two.layers[0].density_mean, one.layers[0].density_mean);
}

TEST(Pipeline, SameSceneSameResultBitwise) {
  const auto a = run(fast({"build.layers=2"}));
  const auto b = run(fast({"build.layers=2"}));
  EXPECT_EQ(a.cells.packing, b.cells.packing);
  EXPECT_EQ(a.cells.temperature, b.cells.temperature);
}

TEST(Pipeline, LampPowerFarTooHighStaysStableAndFlagsOverHeating) {
  // 100x the paper's lamp power: the solver must either finish with finite
  // temperatures or stop with a diagnosis; here it finishes, and the cells
  // whose peak exceeded the degradation limit (573.15 K) are reported.
  // The linear melt (no network arrest), so that density can run up to 1, and without the mass-loss law
  // (with it the layer is lost: below).
  const auto s = run(fast({"thermal.lamp.power=50000", "sintering.network_strain_limit=0"}), false);
  double flagged = 0.0;
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    ASSERT_TRUE(std::isfinite(s.cells.temperature[i]));
    if (s.cells.body[i] == 2 && s.cells.peak_temperature[i] > 573.15) flagged += s.cells.thickness[i];
  }
  EXPECT_GT(flagged, 0.0);
  EXPECT_DOUBLE_EQ(s.layers[0].overheated_thickness, flagged);
  // Far above Tg densification is fast but bounded at 1.
  EXPECT_GT(s.layers[0].density_mean, 0.9);
  for (double p : s.cells.packing) EXPECT_LE(p, 1.0);
  // The shipped (crosslinked) powder stays at its arrest, rho0/(1 - e_max)^3, however hot.
  const auto arrested = run(fast({"thermal.lamp.power=50000"}), false);
  EXPECT_NEAR(arrested.layers[0].density_mean, arrested.layers[0].packing_compressed / std::pow(1.0 - 0.0743, 3), 1e-6);
  // With the mass-loss law the layer decomposes: (almost) all of its solid leaves as gas, stably.
  const auto burnt = run(fast({"thermal.lamp.power=50000"}));
  EXPECT_GT(burnt.layers[0].degraded_mass_fraction, 0.99);
  EXPECT_LT(burnt.layers[0].density_mean, 0.01);
  for (std::size_t i = 0; i < burnt.cells.size(); ++i) {
    ASSERT_TRUE(std::isfinite(burnt.cells.temperature[i]));
    EXPECT_GE(burnt.cells.packing[i], 0.0);
  }
  // At the paper's setting nothing is over-heated.
  EXPECT_EQ(run(fast()).layers[0].overheated_thickness, 0.0);
}

// Deep-part coarsening (thermal.coarsen_depth) converges to the full column as the depth where it starts grows:
// a 60-layer part (about 20 mm) whose layers' densities, peak temperatures and degraded mass differ from the full
// solve less the deeper it starts; at the default 5 mm they are within the gold files' density and temperature
// tolerances. Energy closes as tightly as without it.
TEST(Pipeline, DeepPartCoarseningConvergesToTheFullColumn) {
  const auto build = [](const std::string& depth) {
    return run(fast({"build.layers=60", "thermal.coarsen_depth=" + depth}));
  };
  const auto full = build("0");
  double previous = 1.0, degraded_full = 0.0;
  for (const auto& l : full.layers) degraded_full = std::max(degraded_full, l.degraded_mass_fraction);
  for (const char* depth : {"0.0025", "0.005", "0.02"}) {
    const auto s = build(depth);
    ASSERT_EQ(s.layers.size(), full.layers.size());
    double d_density = 0.0, d_temperature = 0.0, d_degraded = 0.0, residual = 0.0;
    for (std::size_t l = 0; l < s.layers.size(); ++l) {
      d_density = std::max(d_density, std::abs(s.layers[l].density_mean - full.layers[l].density_mean));
      d_temperature = std::max(d_temperature, std::abs(s.layers[l].max_temperature - full.layers[l].max_temperature));
      d_degraded = std::max(d_degraded, std::abs(s.layers[l].degraded_mass_fraction - full.layers[l].degraded_mass_fraction));
      residual = std::max(residual, std::abs(s.layers[l].energy_residual));
    }
    SCOPED_TRACE(std::string("coarsen_depth ") + depth);
    std::printf("coarsen_depth %s: density %.2e, peak T %.3f K, degraded %.2e of %.2e\n", depth, d_density,
                d_temperature, d_degraded, degraded_full);
    EXPECT_LE(d_density, previous);  // converges
    previous = d_density;
    EXPECT_LT(residual, 1e-4);       // the gold files' bound on the energy closure
    if (std::string(depth) == "0.005") {
      EXPECT_LT(d_density, 5e-4);      // within the gold files' density tolerance
      EXPECT_LT(d_temperature, 0.05);  // and their peak-temperature tolerance (K)
      EXPECT_LT(d_degraded, 0.01 * degraded_full);  // 1 % of the most degraded layer's loss
    }
  }
}
