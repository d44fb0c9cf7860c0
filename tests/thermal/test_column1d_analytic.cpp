// Column1D against closed-form solutions of the heat equation.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "column_test_support.hpp"

using namespace thermal_test;

// Steady state of a window (uniformly heated, adiabatic at z = 0) under a
// powder layer cooled at its top by h to T_env.
//
// Exact profile, q = lamp flux absorbed in the window, s = q/L_w [W/m^3]:
//   powder (L_w < z < L):  T = T_env + q/h + q (L - z)/k_p          (linear, flux q)
//   window (0 < z < L_w):  -k_w T'' = s, T'(0) = 0, T(L_w) = T_i
//                          => T = T_i + s (L_w^2 - z^2)/(2 k_w),
// so T(0) - T_env = q/h + q L_p/k_p + q L_w/(2 k_w): the distributed source adds
// q L_w/(2 k_w) instead of the q L_w/k_w of a flux entering at z = 0.
//
// The finite-volume solution at cell centres on a uniform grid is exact for these
// linear/quadratic profiles (central differences of a quadratic are exact, the
// half cell to a convective face is linear), except at the window/powder
// interface: its half-cell resistance (dz_w/2)/k_w assumes a linear profile where
// the true one is quadratic. Writing T_a for the last window centre,
//   T_a(exact) - T_i = s (L_w^2 - (L_w - dz_w/2)^2)/(2 k_w)
//                    = q dz_w/(2 k_w) - s dz_w^2/(8 k_w),
// while the scheme gives q dz_w/(2 k_w); every window cell is therefore shifted
// by delta = s dz_w^2 / (8 k_w). We compare against the continuous profile to
// 1e-4 of the rise (delta is ~1e-5 of it) and against the shifted (discrete
// exact) profile to 1e-7 of the rise (time-integration tolerance).
TEST(Column1DAnalytic, SteadyTwoMaterialSlab) {
  const double L_w = 4e-3, L_p = 1e-3;
  const int n_w = 40, n_p = 40;
  std::vector<ColumnCell> cells;
  append(cells, graded(L_w, n_w, 1.0), ColumnBody::Window, 1.0);
  append(cells, graded(L_p, n_p, 1.0), ColumnBody::Powder, 0.6);
  const double dz_w = L_w / n_w;

  const auto mat = constant_materials();
  const double k_w = 1.4;
  const double k_p = mat.bed_conductivity->conductivity(0.15, 0.026, 0.6);
  const double q0 = 2000.0, h = 1000.0, T_env = 300.0;

  LampSplit lamp;
  lamp.window_reflectance = 0.0;
  lamp.window_absorbed_fraction = 1.0;  // the window takes the whole lamp
  Column1DOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-10;
  Column1D col(cells, mat, FaceExchange{0.0, 0.0, T_env}, FaceExchange{h, 0.0, T_env}, lamp, opt);

  std::vector<double> T(cells.size(), T_env);
  const auto t_begin = std::chrono::steady_clock::now();
  // Slowest mode: the window's heat capacity (2200*700*4e-3 J/(m^2 K)) through
  // L_p/k_p + 1/h ~ 0.015 m^2K/W gives tau ~ 1e2 s; 1e4 s is ~1e2 tau.
  col.advance(T, 0.0, 1e4, q0, 0.0, {});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();

  const auto z = centres(cells);
  const double s = q0 / L_w;
  const double T_i = T_env + q0 / h + q0 * L_p / k_p;
  const double delta = s * dz_w * dz_w / (8.0 * k_w);
  const double rise0 = q0 / h + q0 * L_p / k_p + q0 * L_w / (2.0 * k_w);
  double worst_cont = 0.0, worst_disc = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const bool window = cells[i].body == ColumnBody::Window;
    const double exact = window ? T_i + s * (L_w * L_w - z[i] * z[i]) / (2.0 * k_w)
                                : T_env + q0 / h + q0 * (L_w + L_p - z[i]) / k_p;
    const double discrete = exact + (window ? delta : 0.0);
    worst_cont = std::max(worst_cont, std::abs(T[i] - exact) / (exact - T_env));
    worst_disc = std::max(worst_disc, std::abs(T[i] - discrete) / (exact - T_env));
  }
  // Temperature drop across the column at the first cell centre (z = dz_w/2).
  const double drop_exact = rise0 - s * z[0] * z[0] / (2.0 * k_w);
  const double drop_err = std::abs((T[0] - T_env) - drop_exact) / drop_exact;
  std::printf("[ steady ] rise %.6f K, drop err %.3e, worst continuous %.3e, worst discrete %.3e, "
              "steps %ld, %.3f s\n",
              T[0] - T_env, drop_err, worst_cont, worst_disc, col.stats().steps, seconds);
  RecordProperty("drop_error_relative", std::to_string(drop_err));
  EXPECT_LT(drop_err, 1e-4);
  EXPECT_LT(worst_cont, 1e-4);
  EXPECT_LT(worst_disc, 1e-7);
  // At steady state the whole lamp leaves through the top.
  const auto& e = col.energy();
  EXPECT_EQ(e.loss_bottom, 0.0);
  EXPECT_NEAR(e.absorbed_window, q0 * 1e4, 1e-9 * q0 * 1e4);
}

// Semi-infinite solid heated by a constant surface flux q from t = 0:
//   dT(z, t) = (2 q / k) sqrt(a t) ierfc(z / (2 sqrt(a t))),
//   ierfc(x) = exp(-x^2)/sqrt(pi) - x erfc(x),  a = k/(rho c).
// Column: powder only (no window), constant properties, the lamp absorbed in the
// first 10 um cell (extinction_scale huge), adiabatic lamp face, 12 mm deep
// (9 diffusion lengths at 20 s, so the far end never feels the heat).
TEST(Column1DAnalytic, SemiInfiniteConstantFlux) {
  std::vector<ColumnCell> cells;
  append(cells, graded(12e-3, 99, 1.04), ColumnBody::Powder, 0.6);  // 10.0 um ... 480 um
  ASSERT_NEAR(cells.front().thickness, 10e-6, 0.5e-6);

  const auto mat = constant_materials();
  const double phi = 0.6;
  const double k = mat.bed_conductivity->conductivity(0.15, 0.026, phi);
  const double rho_c = phi * 1050.0 * 1300.0 + (1.0 - phi) * 1.2 * 1005.0;
  const double a = k / rho_c;
  const double q0 = 5000.0, T0 = 300.0;

  LampSplit lamp;
  lamp.powder_absorptivity = 1.0;
  lamp.extinction_scale = 1e6;
  Column1DOptions opt;
  opt.rtol = 1e-7;
  opt.atol = 1e-7;
  const FaceExchange adiabatic{0.0, 0.0, T0};
  Column1D col(cells, mat, adiabatic, adiabatic, lamp, opt);
  ASSERT_NEAR(col.source_profile()[0] * cells[0].thickness, 1.0, 1e-12);

  const auto z = centres(cells);
  auto nearest = [&](double depth) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      if (std::abs(z[i] - depth) < std::abs(z[best] - depth)) best = i;
    }
    return best;
  };
  const std::size_t probes[] = {0, nearest(0.2e-3), nearest(0.5e-3)};
  auto exact = [&](double zz, double t) {
    const double L = std::sqrt(a * t);
    const double x = zz / (2.0 * L);
    const double ierfc = std::exp(-x * x) / std::sqrt(std::numbers::pi) - x * std::erfc(x);
    return 2.0 * q0 / k * L * ierfc;
  };

  std::vector<double> T(cells.size(), T0);
  const auto t_begin = std::chrono::steady_clock::now();
  double t = 0.0, worst = 0.0;
  for (double t_next : {5.0, 10.0, 20.0}) {
    col.advance(T, t, t_next, q0, 0.0, {});
    t = t_next;
    for (std::size_t p : probes) {
      const double want = exact(z[p], t);
      const double err = (T[p] - T0 - want) / want;
      worst = std::max(worst, std::abs(err));
      std::printf("[ erfc ] t %4.1f s  z %.4f mm  dT %.5f K  exact %.5f K  rel err %+.3e\n", t,
                  z[p] * 1e3, T[p] - T0, want, err);
      EXPECT_LT(std::abs(err), 0.01) << "t " << t << " z " << z[p];
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  std::printf("[ erfc ] worst %.3e, steps %ld, %.3f s\n", worst, col.stats().steps, seconds);
  RecordProperty("erfc_worst_relative", std::to_string(worst));
  // The far end stayed at the initial temperature.
  EXPECT_NEAR(T.back(), T0, 1e-6);
}

// Steady state of a uniformly heated window (adiabatic at the lamp side) that
// loses its heat by convection + radiation at the top face. The face
// temperature T_f solves q = h (T_f - T_env) + eps sigma (T_f^4 - T_env^4)
// (solved here by bisection); inside, T = T_f + s (L^2 - z^2)/(2 k). As in the
// two-material slab, the scheme's linear half cell at the top face shifts every
// cell by s dz^2/(8 k); with that shift the cell-centre values are exact.
TEST(Column1DAnalytic, SteadyRadiatingWindow) {
  const double L = 3e-3, k_w = 1.4, q0 = 3000.0, T_env = 293.15;
  const int n = 30;
  std::vector<ColumnCell> cells;
  append(cells, graded(L, n, 1.0), ColumnBody::Window, 1.0);
  const FaceExchange top{5.0, 0.9, T_env};
  LampSplit lamp;
  lamp.window_absorbed_fraction = 1.0;
  Column1DOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-10;
  Column1D col(cells, constant_materials(), FaceExchange{0.0, 0.0, T_env}, top, lamp, opt);
  std::vector<double> T(cells.size(), 400.0);
  const std::vector<double> T_start = T;
  col.advance(T, 0.0, 2e4, q0, 0.0, {});  // tau = rho c L / h_eff ~ 4.6e3/(5 + 4 eps sigma T^3 ~ 15) ~ 3e2 s

  const double sigma = 5.670374419e-8;
  double lo = T_env, hi = 2000.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double q = top.h * (mid - T_env) +
                     top.emissivity * sigma * (std::pow(mid, 4) - std::pow(T_env, 4));
    (q > q0 ? hi : lo) = mid;
  }
  const double T_f = 0.5 * (lo + hi);
  const double s = q0 / L, dz = L / n;
  const auto z = centres(cells);
  double worst = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const double want = T_f + s * (L * L - z[i] * z[i]) / (2.0 * k_w) + s * dz * dz / (8.0 * k_w);
    worst = std::max(worst, std::abs(T[i] - want) / (want - T_env));
  }
  std::printf("[ radiating ] T_face %.6f K, T_0 %.6f K, worst rel err %.3e\n", T_f, T[0], worst);
  EXPECT_LT(worst, 1e-8);
  // Everything absorbed either warmed the window (400 K -> steady) or left at the top.
  const double stored = col.stored_heat(T) - col.stored_heat(T_start);
  EXPECT_NEAR(col.energy().loss_top, q0 * 2e4 - stored, 1e-7 * q0 * 2e4);
}
