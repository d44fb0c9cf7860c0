// The particle-scale build (coupling/particle_column.hpp) on a small column.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "sinter/coupling/particle_column.hpp"

using namespace sinter;
using namespace sinter::coupling;

namespace {
std::shared_ptr<const sintering::ViscosityModel> ps_wlf() {
  return std::make_shared<sintering::WLFViscosity>(sintering::WLFParameters{});
}

ParticleColumnSettings small_column() {
  ParticleColumnSettings s;
  s.width = 0.8e-3;  // 10 d
  s.threads = 2;
  s.fill_packing = 0.29;
  return s;
}

// A lamp-like history: the window side heats to T_peak over 20 s, the heat decays over 400 um, then cools.
double lamp_like(double z, double t, double T_peak) {
  const double ramp = t < 20.0 ? t / 20.0 : std::exp(-(t - 20.0) / 5.0);
  return 298.15 + (T_peak - 298.15) * ramp * std::exp(-z / 400e-6);
}
}  // namespace

TEST(ParticleColumn, TwoLayersFillCompressAndSinter) {
  ParticleColumn col(small_column(), std::make_shared<sintering::PokludaNeckContact>(), ps_wlf(),
                     sintering::SurfaceTension{});
  std::vector<double> times;
  for (int k = 0; k <= 80; ++k) times.push_back(0.5 * k);
  for (int layer = 1; layer <= 2; ++layer) {
    const ParticleColumnLayer& L = col.place_layer();
    std::printf("layer %d: %zu spheres, fill %.3f, settled top %.0f um, max stress %.0f Pa, final %.0f Pa, "
                "compressed %.4f, DEM %ld steps %.1f s\n",
                L.index, L.particles, L.fill_packing, L.settled_height * 1e6, L.compaction_pressure,
                L.final_pressure, L.density_compressed, L.dem_steps, L.dem_seconds);
    col.sinter([](double z, double t) { return lamp_like(z, t, 483.15); }, times);
    const ParticleColumnLayer& S = col.layers().back();
    std::printf("  sintered %.4f, band %.0f-%.0f um, neck %.3f, Z %.2f, Tmax %.1f K, lift-off %.1f um, %ld steps, "
                "CG %ld, %.1f s\n",
                S.density_sintered, S.band_low * 1e6, S.band_high * 1e6, S.mean_neck_ratio, S.coordination,
                S.max_temperature, S.lift_off * 1e6, S.sinter_steps, S.solver_iterations, S.sinter_seconds);
  }
}
