// Energy conservation of Column1D over a heat + cool cycle with T-dependent
// properties, radiation and convection at both ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "column_test_support.hpp"

using namespace thermal_test;

TEST(Column1DEnergy, BalanceClosesOverHeatAndCoolCycle) {
  // 10 mm of silica graded from 1.25 mm at the lamp side down to 0.06 mm at the
  // powder, then 1.5 mm of phi = 0.6 PS powder in 25 um cells.
  std::vector<ColumnCell> cells;
  append(cells, graded(10e-3, 25, 0.88), ColumnBody::Window, 1.0);
  append(cells, graded(1.5e-3, 60, 1.0), ColumnBody::Powder, 0.6);

  const FaceExchange bottom{10.0, 0.9, 293.15};
  const FaceExchange top{5.0, 0.9, 293.15};
  LampSplit lamp;
  lamp.window_reflectance = 0.07;
  lamp.window_absorbed_fraction = 0.12;
  lamp.powder_absorptivity = 0.25;
  lamp.particle_diameter = 80e-6;
  lamp.extinction_scale = 1.0;
  Column1DOptions opt;
  opt.rtol = 1e-8;
  opt.atol = 1e-8;

  Column1D col(cells, temperature_dependent_materials(), bottom, top, lamp, opt);
  // Preheated column (previous layers), so the powder next to the window
  // crosses the c_p step at 370-374 K during the exposure.
  std::vector<double> T(cells.size(), 353.15);
  const std::vector<double> T_start = T;
  double T_max = 0.0;
  const auto observe = [&](double, std::span<const double> Ts) {
    T_max = std::max(T_max, *std::max_element(Ts.begin(), Ts.end()));
  };

  const auto t_begin = std::chrono::steady_clock::now();
  col.advance(T, 0.0, 20.0, 40e3, 0.5, observe);   // lamp on
  col.advance(T, 20.0, 40.0, 0.0, 0.5, observe);   // lamp off
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();

  const auto& e = col.energy();
  // The split of the lamp is algebraic: closes to rounding.
  const double split = e.reflected + e.absorbed_window + e.absorbed_powder + e.transmitted;
  EXPECT_NEAR(split, e.incident, 1e-12 * e.incident);
  EXPECT_NEAR(e.incident, 40e3 * 20.0, 1e-9);
  EXPECT_NEAR(e.absorbed_window, 0.12 * e.incident, 1e-12 * e.incident);

  // Tolerance reasoning: the semi-discrete system conserves
  // sum_i dz_i H_i(T_i) exactly (H integrated exactly from the same c_p tables the
  // RHS uses, the losses integrated as ODE components), so the residual is the
  // time-integration error only. CVODE keeps local errors below
  // rtol*|T| + atol ~ 4e-6 K per step in temperature (weighted RMS norm) and the
  // matching share of the loss integrals; against a temperature rise of tens of K
  // over ~1e2 steps this gives a relative error of order 1e-7..1e-6 of the
  // absorbed energy, so 1e-5 leaves an order of magnitude of margin.
  const double absorbed = e.absorbed_window + e.absorbed_powder;
  const double stored = col.stored_heat(T) - col.stored_heat(T_start);
  const double residual = absorbed - stored - e.loss_bottom - e.loss_top;
  const double rel = std::abs(residual) / absorbed;
  RecordProperty("energy_residual_relative", std::to_string(rel));
  RecordProperty("runtime_s", std::to_string(seconds));
  std::printf("[ energy ] absorbed %.6e stored %.6e loss_b %.6e loss_t %.6e residual %.3e (rel %.3e)"
              " T_max %.2f K steps %ld, %.3f s\n",
              absorbed, stored, e.loss_bottom, e.loss_top, residual, rel, T_max, col.stats().steps,
              seconds);
  EXPECT_LT(rel, 1e-5);

  // The test exercised what it claims to: the c_p step was crossed, heat was
  // lost through both faces, and almost nothing left through the 1.5 mm bed.
  EXPECT_GT(T_max, 374.15);
  EXPECT_GT(e.loss_bottom, 0.0);
  EXPECT_GT(e.loss_top, 0.0);
  EXPECT_LT(e.transmitted, 1e-9 * e.incident);
  EXPECT_GT(col.stats().steps, 0);
}
