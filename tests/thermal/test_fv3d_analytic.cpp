// Fv3dSolver against closed-form solutions of the heat equation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "fv3d_test_support.hpp"

using namespace fv3d_test;
using thermal_test::append;
using thermal_test::centres;
using thermal_test::constant_materials;
using thermal_test::graded;

// Semi-infinite solid heated by a constant surface flux q from t = 0 (as the
// Column1D test): dT(z, t) = (2 q / k) sqrt(a t) ierfc(z / (2 sqrt(a t))). A 3 x 2
// grid laterally (adiabatic sides, uniform lamp) must reproduce it in every column.
TEST(Fv3dAnalytic, SemiInfiniteConstantFlux) {
  std::vector<ColumnCell> cells;
  append(cells, graded(12e-3, 99, 1.04), ColumnBody::Powder, 0.6);
  const auto mat = constant_materials();
  const double phi = 0.6;
  const double k = mat.bed_conductivity->conductivity(0.15, 0.026, phi);
  const double rho_c = phi * 1050.0 * 1300.0 + (1.0 - phi) * 1.2 * 1005.0;
  const double a = k / rho_c;
  const double q0 = 5000.0, T0 = 300.0;

  LampSplit lamp;
  lamp.powder_absorptivity = 1.0;
  lamp.extinction_scale = 1e6;
  Fv3dOptions opt;
  opt.rtol = 1e-7;
  opt.atol = 1e-7;
  Fv3dSolver s(grid_from_column(cells, 3, 2, 0.03, 0.02), mat, {kAdiabatic, kAdiabatic, kAdiabatic}, lamp, opt);
  s.set_lamp(LampIrradianceMap::uniform(0.03, 0.02, q0 * 0.03 * 0.02));
  s.set_temperature_rows(std::vector<double>(cells.size(), T0));

  const auto z = centres(cells);
  auto nearest = [&](double depth) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < z.size(); ++i)
      if (std::abs(z[i] - depth) < std::abs(z[best] - depth)) best = i;
    return best;
  };
  const std::size_t probes[] = {0, nearest(0.2e-3), nearest(0.5e-3)};
  auto exact = [&](double zz, double t) {
    const double L = std::sqrt(a * t);
    const double x = zz / (2.0 * L);
    return 2.0 * q0 / k * L * (std::exp(-x * x) / std::sqrt(std::numbers::pi) - x * std::erfc(x));
  };
  double t = 0.0, worst = 0.0, spread = 0.0;
  for (double t_next : {5.0, 10.0, 20.0}) {
    s.advance(t, t_next, 1.0, 0.0, {});
    t = t_next;
    const auto all = s.gather();
    for (std::size_t p : probes) {
      const double want = exact(z[p], t);
      for (std::size_t c = 0; c < 6; ++c) {
        const double err = (all[c + 6 * p] - T0 - want) / want;
        worst = std::max(worst, std::abs(err));
        spread = std::max(spread, std::abs(all[c + 6 * p] - all[6 * p]));
      }
    }
  }
  std::printf("[ fv3d erfc ] worst rel err %.3e, lateral spread %.3e K, steps %ld, newton %ld, linear %ld\n", worst,
              spread, s.stats().steps, s.stats().newton_iters, s.stats().linear_iters);
  RecordProperty("erfc_worst_relative", std::to_string(worst));
  EXPECT_LT(worst, 0.01);
  // A uniform lamp over adiabatic sides leaves no lateral gradient (to the solver tolerance).
  EXPECT_LT(spread, 1e-6 * exact(0.0, 20.0));
  EXPECT_NEAR(s.gather().back(), T0, 1e-6);
}
