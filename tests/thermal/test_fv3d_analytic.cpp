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

// Steady two-material slab (the Column1D test's case on a 2 x 2 lateral grid):
// window heated uniformly (all of the lamp absorbed in the glass), adiabatic at
// the lamp side and at the sides, powder cooled at the top by h. Series
// resistance: T(0) - T_env = q/h + q L_p/k_p + q L_w/(2 k_w). The scheme is exact
// for the linear/quadratic profiles except for the half cell at the window/powder
// interface, which shifts every window cell by s dz_w^2/(8 k_w) (see the Column1D
// test): continuous profile to 1e-4 of the rise, discrete one to 1e-7.
TEST(Fv3dAnalytic, SteadyTwoMaterialSlab) {
  const double L_w = 4e-3, L_p = 1e-3;
  const int n_w = 40, n_p = 40;
  std::vector<ColumnCell> cells;
  append(cells, graded(L_w, n_w, 1.0), ColumnBody::Window, 1.0);
  append(cells, graded(L_p, n_p, 1.0), ColumnBody::Powder, 0.6);
  const double dz_w = L_w / n_w;
  const auto mat = constant_materials();
  const double k_w = 1.4, k_p = mat.bed_conductivity->conductivity(0.15, 0.026, 0.6);
  const double q0 = 2000.0, h = 1000.0, T_env = 300.0;
  LampSplit lamp;
  lamp.window_absorbed_fraction = 1.0;
  Fv3dOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-10;
  opt.ksp_rtol = 1e-12;
  Fv3dSolver s(grid_from_column(cells, 2, 2, 0.01, 0.01), mat,
               {FaceExchange{0.0, 0.0, T_env}, FaceExchange{h, 0.0, T_env}, kAdiabatic}, lamp, opt);
  s.set_lamp(LampIrradianceMap::uniform(0.01, 0.01, q0 * 1e-4));
  s.set_temperature_rows(std::vector<double>(cells.size(), T_env));
  const double H0 = s.stored_heat();
  s.advance(0.0, 1e4, 1.0, 0.0, {});
  const auto T = s.row_means();
  const auto z = centres(cells);
  const double src = q0 / L_w, T_i = T_env + q0 / h + q0 * L_p / k_p, delta = src * dz_w * dz_w / (8.0 * k_w);
  double worst_cont = 0.0, worst_disc = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const bool window = cells[i].body == ColumnBody::Window;
    const double exact = window ? T_i + src * (L_w * L_w - z[i] * z[i]) / (2.0 * k_w)
                                : T_env + q0 / h + q0 * (L_w + L_p - z[i]) / k_p;
    worst_cont = std::max(worst_cont, std::abs(T[i] - exact) / (exact - T_env));
    worst_disc = std::max(worst_disc, std::abs(T[i] - exact - (window ? delta : 0.0)) / (exact - T_env));
  }
  std::printf("[ fv3d slab ] rise %.6f K, worst continuous %.3e, worst discrete %.3e, steps %ld\n", T[0] - T_env,
              worst_cont, worst_disc, s.stats().steps);
  RecordProperty("slab_worst_discrete", std::to_string(worst_disc));
  EXPECT_LT(worst_cont, 1e-4);
  EXPECT_LT(worst_disc, 1e-7);
  // At steady state the lamp leaves through the top: losses = absorbed - the heat stored while warming up.
  const double warm = s.stored_heat() - H0;
  EXPECT_NEAR(s.energy().loss_top, s.energy().absorbed() - warm, 1e-6 * s.energy().absorbed());
  EXPECT_EQ(s.energy().loss_bottom, 0.0);
}

// A laterally uniform lamp over adiabatic sides: every column of fv3d is the
// Column1D problem with the same cells, the same face conductances and the same
// lamp deposition, so the two agree to the integration tolerance (the issue asks
// for 1 K; rtol = 1e-8 on ~100 K rises gives ~1e-5 K, asserted at 1e-3 K).
TEST(Fv3dAnalytic, AgreesWithColumn1DUnderUniformLamp) {
  std::vector<ColumnCell> cells;
  append(cells, graded(10e-3, 12, 0.8), ColumnBody::Window, 1.0);
  append(cells, graded(1.0e-3, 10, 1.0), ColumnBody::Powder, 0.64);
  append(cells, graded(4.0e-3, 12, 1.15), ColumnBody::Powder, 0.9);
  const auto mat = thermal_test::temperature_dependent_materials();
  const FaceExchange bottom{60.0, 0.9, 298.15}, top{200.0, 0.0, 298.15};
  LampSplit lamp;
  lamp.window_reflectance = 0.07;
  lamp.window_absorbed_fraction = 0.12;
  lamp.powder_absorptivity = 0.2;
  lamp.particle_diameter = 80e-6;
  const double q0 = 70.8e3;
  Column1DOptions o1;
  o1.rtol = o1.atol = 1e-9;
  Column1D col(cells, mat, bottom, top, lamp, o1);
  std::vector<double> T1(cells.size(), 298.15);
  col.advance(T1, 0.0, 20.0, q0, 0.0, {});
  col.advance(T1, 20.0, 40.0, 0.0, 0.0, {});

  Fv3dOptions o3;
  o3.rtol = o3.atol = 1e-9;
  o3.ksp_rtol = 1e-12;
  Fv3dSolver s(grid_from_column(cells, 3, 3, 0.065, 0.065), mat, {bottom, top, kAdiabatic}, lamp, o3);
  s.set_lamp(LampIrradianceMap::uniform(0.065, 0.065, q0 * 0.065 * 0.065));
  s.set_temperature_rows(std::vector<double>(cells.size(), 298.15));
  double peak3 = 0.0;
  s.advance(0.0, 20.0, 1.0, 0.0, [&](double) { peak3 = s.max_temperature(); });
  s.advance(20.0, 40.0, 0.0, 0.0, {});
  const auto T3 = s.row_means();
  double worst = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) worst = std::max(worst, std::abs(T3[i] - T1[i]));
  std::printf("[ fv3d vs column1d ] worst |dT| %.3e K (peak at lamp-off %.2f K)\n", worst, peak3);
  RecordProperty("column1d_worst_K", std::to_string(worst));
  EXPECT_LT(worst, 1e-3);
  EXPECT_NEAR(s.energy().absorbed_powder / s.footprint_area(), col.energy().absorbed_powder,
              1e-9 * col.energy().absorbed_powder);
}
