// Extreme inputs: Fv3dSolver stays stable (finite, energy closing) or stops with a
// clear exception.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "fv3d_test_support.hpp"

using namespace fv3d_test;
using thermal_test::append;
using thermal_test::graded;

namespace {

std::vector<ColumnCell> layer_stack() {
  std::vector<ColumnCell> cells;
  append(cells, graded(10e-3, 8, 0.7), ColumnBody::Window, 1.0);
  append(cells, graded(2e-3, 10, 1.1), ColumnBody::Powder, 0.6);
  return cells;
}

LampSplit paper_split() {
  LampSplit l;
  l.window_reflectance = 0.07;
  l.window_absorbed_fraction = 0.12;
  l.powder_absorptivity = 0.2;
  return l;
}

const Fv3dBoundaries kLossy{{60.0, 0.9, 298.15}, {200.0, 0.0, 298.15}, {20.0, 0.0, 298.15}};

double residual(const Fv3dSolver& s, double H0) {
  const auto& e = s.energy();
  return (e.absorbed() - (s.stored_heat() - H0) - e.losses()) / e.absorbed();
}

}  // namespace

// 100 x the paper's lamp (42.5 kW radiated): the powder runs far past the property
// tables (constant beyond their ends) and radiation at the window dominates; the
// integration must stay stable and conserve energy (rtol 1e-8 -> 1e-6 of the input).
TEST(Fv3dExtremes, LampPowerTimes100) {
  const auto cells = layer_stack();
  Fv3dOptions opt;
  opt.rtol = opt.atol = 1e-8;
  Fv3dSolver s(grid_from_column(cells, 4, 4, 0.065, 0.065), thermal_test::temperature_dependent_materials(), kLossy,
               paper_split(), opt);
  s.set_lamp(LampIrradianceMap::analytic(0.0775, 0.0775, {{0.0, 0.0, 0.01, 0.03}}, 2.0, 100.0 * 425.0));
  s.set_temperature_rows(std::vector<double>(cells.size(), 298.15));
  const double H0 = s.stored_heat();
  s.advance(0.0, 20.0, 1.0, 0.0, {});
  s.advance(20.0, 40.0, 0.0, 0.0, {});
  const double r = residual(s, H0), Tmax = s.max_temperature();
  std::printf("[ fv3d x100 ] T_max after cooling %.1f K, residual %.3e, steps %ld\n", Tmax, r, s.stats().steps);
  EXPECT_TRUE(std::isfinite(Tmax));
  EXPECT_GT(Tmax, 600.0);
  EXPECT_LT(std::abs(r), 1e-6);
}

// Window conductivity 1e4 x the powder's (k_w = 1e3 W/mK against ~0.1): the window
// is then nearly isothermal. Steady state of a window-absorbed lamp cooled at the
// top: T(0) - T_env = q/h + q L_p/k_p + q L_w/(2 k_w) within 1e-4 of the rise.
TEST(Fv3dExtremes, ConductivityContrast1e4) {
  std::vector<ColumnCell> cells;
  append(cells, graded(4e-3, 20, 1.0), ColumnBody::Window, 1.0);
  append(cells, graded(1e-3, 20, 1.0), ColumnBody::Powder, 0.6);
  auto mat = thermal_test::constant_materials();
  const double k_p = mat.bed_conductivity->conductivity(0.15, 0.026, 0.6), k_w = 1e4 * k_p;
  mat.window.conductivity = PiecewiseLinear(k_w);
  LampSplit lamp;
  lamp.window_absorbed_fraction = 1.0;
  Fv3dOptions opt;
  opt.rtol = opt.atol = 1e-10;
  const double q0 = 2000.0, h = 1000.0, T_env = 300.0;
  Fv3dSolver s(grid_from_column(cells, 2, 3, 0.01, 0.01), mat,
               {FaceExchange{0.0, 0.0, T_env}, FaceExchange{h, 0.0, T_env}, kAdiabatic}, lamp, opt);
  s.set_lamp(LampIrradianceMap::uniform(0.01, 0.01, q0 * 1e-4));
  s.set_temperature_rows(std::vector<double>(cells.size(), T_env));
  s.advance(0.0, 1e4, 1.0, 0.0, {});
  const double rise = q0 / h + q0 * 1e-3 / k_p + q0 * 4e-3 / (2.0 * k_w);
  const double got = s.row_means().front() - T_env;
  std::printf("[ fv3d contrast ] rise %.6f K, exact %.6f K, rel err %.3e, steps %ld, newton %ld, linear %ld, "
              "linear failures %ld\n",
              got, rise, (got - rise) / rise, s.stats().steps, s.stats().newton_iters, s.stats().linear_iters,
              s.stats().linear_failures);
  EXPECT_NEAR(got, rise, 1e-4 * rise);
}

// Cells 100 x wider than thick (dx = 1 mm, dz = 10 um): a laterally uniform lamp
// must give the same as the column (Column1D) to the integration tolerance.
TEST(Fv3dExtremes, CellAspectRatio100) {
  std::vector<ColumnCell> cells;
  append(cells, graded(0.5e-3, 50, 1.0), ColumnBody::Powder, 0.6);  // dz = 10 um
  const auto mat = thermal_test::constant_materials();
  LampSplit lamp;
  lamp.powder_absorptivity = 1.0;
  const FaceExchange top{200.0, 0.0, 300.0};
  Column1DOptions o1;
  o1.rtol = o1.atol = 1e-9;
  Column1D col(cells, mat, kAdiabatic, top, lamp, o1);
  std::vector<double> T1(cells.size(), 300.0);
  col.advance(T1, 0.0, 5.0, 5000.0, 0.0, {});
  Fv3dOptions o3;
  o3.rtol = o3.atol = 1e-9;
  o3.ksp_rtol = 1e-12;
  Fv3dSolver s(grid_from_column(cells, 5, 5, 5e-3, 5e-3), mat, {kAdiabatic, top, kAdiabatic}, lamp, o3);
  s.set_irradiance(std::vector<double>(25, 5000.0));
  s.set_temperature_rows(std::vector<double>(cells.size(), 300.0));
  s.advance(0.0, 5.0, 1.0, 0.0, {});
  const auto T3 = s.row_means();
  double worst = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) worst = std::max(worst, std::abs(T3[i] - T1[i]));
  std::printf("[ fv3d aspect 100 ] worst |dT| vs column1d %.3e K (rise %.2f K)\n", worst, T1[0] - 300.0);
  EXPECT_LT(worst, 1e-4);
}

// Output every 1 us over 0.1 ms: exactly 100 samples at the requested times (the
// last at t1), and the energy still closes. Output every 100 s over a 20 s segment:
// only t1 is reported.
TEST(Fv3dExtremes, OutputIntervals1usAnd100s) {
  const auto cells = layer_stack();
  Fv3dOptions opt;
  opt.rtol = opt.atol = 1e-8;
  Fv3dSolver s(grid_from_column(cells, 3, 3, 0.065, 0.065), thermal_test::temperature_dependent_materials(), kLossy,
               paper_split(), opt);
  s.set_lamp(LampIrradianceMap::uniform(0.0775, 0.0775, 425.0));
  s.set_temperature_rows(std::vector<double>(cells.size(), 298.15));
  const double H0 = s.stored_heat();
  std::vector<double> times;
  s.advance(0.0, 1e-4, 1.0, 1e-6, [&](double t) { times.push_back(t); });
  ASSERT_EQ(times.size(), 100u);
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], 1e-6 * static_cast<double>(i + 1), 1e-15);
  times.clear();
  s.advance(1e-4, 20.0, 1.0, 100.0, [&](double t) { times.push_back(t); });
  ASSERT_EQ(times.size(), 1u);
  EXPECT_EQ(times[0], 20.0);
  const double r = residual(s, H0);
  std::printf("[ fv3d intervals ] residual %.3e, steps %ld\n", r, s.stats().steps);
  EXPECT_LT(std::abs(r), 1e-6);
}

// One cell along x (nx = 1) with a lamp varying along y: a 2D problem on the 3D
// solver. Energy closes, and the hot half is hotter.
TEST(Fv3dExtremes, OneCellInADirection) {
  const auto cells = layer_stack();
  Fv3dOptions opt;
  opt.rtol = opt.atol = 1e-8;
  Fv3dSolver s(grid_from_column(cells, 1, 6, 0.065, 0.065), thermal_test::temperature_dependent_materials(), kLossy,
               paper_split(), opt);
  s.set_irradiance(std::vector<double>{120e3, 120e3, 120e3, 30e3, 30e3, 30e3});
  s.set_temperature_rows(std::vector<double>(cells.size(), 298.15));
  const double H0 = s.stored_heat();
  s.advance(0.0, 20.0, 1.0, 0.0, {});
  const auto T = s.gather();
  const std::size_t kp = 8;  // first powder row
  const double r = residual(s, H0);
  std::printf("[ fv3d nx=1 ] hot %.2f K, cold %.2f K, residual %.3e\n", T[0 + 6 * kp], T[5 + 6 * kp], r);
  EXPECT_GT(T[0 + 6 * kp], T[5 + 6 * kp] + 10.0);
  EXPECT_LT(std::abs(r), 1e-6);
  // And the one-cell-everywhere grid (a single cell) integrates too.
  Fv3dGrid one;
  one.dz = {1e-3};
  one.body = {ColumnBody::Powder};
  one.packing = {0.6};
  LampSplit powder_only;
  powder_only.powder_absorptivity = 0.2;
  Fv3dSolver single(one, thermal_test::constant_materials(), kLossy, powder_only, opt);
  single.set_irradiance(std::vector<double>{1e4});
  single.set_temperature_rows(std::vector<double>{300.0});
  EXPECT_NO_THROW(single.advance(0.0, 1.0, 1.0, 0.0, {}));
  EXPECT_GT(single.max_temperature(), 300.0);
}

// Bad input stops with a message naming the problem.
TEST(Fv3dExtremes, ClearMessages) {
  const auto cells = layer_stack();
  auto g = grid_from_column(cells, 2, 2, 0.01, 0.01);
  auto bad = g;
  bad.body.back() = ColumnBody::Window;  // a window row above powder rows
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const auto mat = thermal_test::constant_materials();
  EXPECT_NE(message([&] { Fv3dSolver s(bad, mat, kLossy, paper_split()); }).find("window rows must precede"),
            std::string::npos);
  auto neg = g;
  neg.dz[3] = -1.0;
  EXPECT_NE(message([&] { Fv3dSolver s(neg, mat, kLossy, paper_split()); }).find("non-positive thickness"),
            std::string::npos);
  Fv3dOptions opt;
  opt.max_steps = 3;
  Fv3dSolver s(g, mat, kLossy, paper_split(), opt);
  s.set_irradiance(std::vector<double>(4, 1e5));
  s.set_temperature_rows(std::vector<double>(cells.size(), 300.0));
  EXPECT_NE(message([&] { s.advance(0.0, 20.0, 1.0, 0.0, {}); }).find("CV_TOO_MUCH_WORK"), std::string::npos);
  Fv3dOptions bad_ksp;
  bad_ksp.ksp_type = "no_such_krylov_method";
  EXPECT_NE(message([&] { Fv3dSolver t(g, mat, kLossy, paper_split(), bad_ksp); }).find("KSPSetType"),
            std::string::npos);
}
