// Energy conservation of Fv3dSolver over a lamp-on + lamp-off cycle with
// temperature-dependent properties, a hot-zone lamp map, convection + radiation
// at the window's outer face, contact at the top and convection on the sides.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fv3d_test_support.hpp"

using namespace fv3d_test;
using thermal_test::append;
using thermal_test::graded;

namespace {

struct Scene {
  Fv3dGrid grid;
  Fv3dBoundaries bc{{10.0, 0.9, 293.15}, {200.0, 0.0, 298.15}, {15.0, 0.5, 293.15}};
  LampSplit lamp;
  LampIrradianceMap map = LampIrradianceMap::uniform(1.0, 1.0, 1.0);
};

Scene make_scene(double power) {
  Scene s;
  std::vector<ColumnCell> cells;
  append(cells, graded(10e-3, 10, 0.75), ColumnBody::Window, 1.0);
  append(cells, graded(1.5e-3, 12, 1.0), ColumnBody::Powder, 0.6);
  s.grid = grid_from_column(cells, 8, 6, 0.065, 0.065);
  // Packing varies laterally in the powder (a per-cell field).
  const std::size_t n2 = 48;
  std::vector<double> phi(n2 * cells.size(), 1.0);
  for (std::size_t k = 0; k < cells.size(); ++k)
    for (std::size_t c = 0; c < n2; ++c)
      phi[c + n2 * k] = cells[k].body == ColumnBody::Window ? 1.0 : 0.55 + 0.002 * static_cast<double>(c);
  s.grid.packing = phi;
  s.lamp.window_reflectance = 0.07;
  s.lamp.window_absorbed_fraction = 0.12;
  s.lamp.powder_absorptivity = 0.25;
  s.lamp.particle_diameter = 80e-6;
  s.map = LampIrradianceMap::analytic(0.0775, 0.0775, {{0.0, 0.0, 0.010, 0.030}, {0.020, 0.0, 0.010, 0.030}}, 2.0,
                                      power);
  return s;
}

}  // namespace

// The semi-discrete system conserves sum V H(T) exactly (H the exact integral of the
// same c_p tables the RHS uses; interior fluxes cancel bitwise; losses are ODE
// components), so the residual is the time-integration error. With rtol = atol =
// 1e-8 CVODE's local errors are ~1e-8 of the state; summed over ~1e2 steps they stay
// below 1e-6 of the absorbed energy.
TEST(Fv3dEnergy, BalanceClosesOverLampOnOffCycle) {
  Scene s = make_scene(425.0);
  Fv3dOptions opt;
  opt.rtol = 1e-8;
  opt.atol = 1e-8;
  Fv3dSolver solver(s.grid, thermal_test::temperature_dependent_materials(), s.bc, s.lamp, opt);
  solver.set_lamp(s.map);
  solver.set_temperature_rows(std::vector<double>(s.grid.nz(), 353.15));
  const double H0 = solver.stored_heat();

  // The map's integral is the radiated power; the footprint (65 mm square) catches part of it.
  EXPECT_NEAR(s.map.integral(), 425.0, 1e-12 * 425.0);
  const auto b = solver.lamp_budget();
  const double on_footprint = s.map.mean_over(-0.0325, 0.0325, -0.0325, 0.0325) * 0.065 * 0.065;
  EXPECT_NEAR(b.incident, on_footprint, 1e-12 * on_footprint);
  EXPECT_NEAR(b.reflected + b.absorbed_window + b.absorbed_powder + b.transmitted, b.incident, 1e-12 * b.incident);
  EXPECT_NEAR(b.absorbed_window, 0.12 * b.incident, 1e-12 * b.incident);
  std::printf("[ fv3d energy ] lamp %.2f W on the footprint: reflected %.4f, window %.4f, powder %.4f, "
              "transmitted %.2e\n",
              b.incident, b.reflected / b.incident, b.absorbed_window / b.incident, b.absorbed_powder / b.incident,
              b.transmitted / b.incident);

  double T_max = 0.0;
  auto observe = [&](double) { T_max = std::max(T_max, solver.max_temperature()); };
  solver.advance(0.0, 20.0, 1.0, 1.0, observe);
  solver.advance(20.0, 40.0, 0.0, 1.0, observe);
  const auto& e = solver.energy();
  const double stored = solver.stored_heat() - H0;
  const double residual = (e.absorbed() - stored - e.losses()) / e.absorbed();
  std::printf("[ fv3d energy ] absorbed %.3f J, stored %.3f J, losses %.3f J (bottom %.3f, top %.3f, lateral %.3f), "
              "residual %.3e, T_max %.2f K, steps %ld\n",
              e.absorbed(), stored, e.losses(), e.loss_bottom, e.loss_top, e.loss_lateral, residual, T_max,
              solver.stats().steps);
  RecordProperty("energy_residual", std::to_string(residual));
  EXPECT_LT(std::abs(residual), 1e-6);
  EXPECT_NEAR(e.incident, 20.0 * b.incident, 1e-12 * e.incident);
  EXPECT_GT(e.loss_lateral, 0.0);
  EXPECT_GT(T_max, 374.15);  // the powder crossed the c_p step
}

// The hot zones are hotter: the column under zone 1 peaks above the corner column.
TEST(Fv3dEnergy, HotZonesHeatMore) {
  Scene s = make_scene(425.0);
  Fv3dSolver solver(s.grid, thermal_test::temperature_dependent_materials(), s.bc, s.lamp);
  solver.set_lamp(s.map);
  solver.set_temperature_rows(std::vector<double>(s.grid.nz(), 298.15));
  solver.advance(0.0, 10.0, 1.0, 0.0, {});
  const auto T = solver.gather();
  const std::size_t kw = 10;  // first powder row
  const double centre = T[4 + 8 * 3 + 48 * kw], corner = T[0 + 48 * kw];
  std::printf("[ fv3d zones ] first powder row: centre %.2f K, corner %.2f K\n", centre, corner);
  EXPECT_GT(centre - corner, 1.0);
}
