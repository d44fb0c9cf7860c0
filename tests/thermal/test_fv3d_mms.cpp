// Manufactured solution: observed order of spatial convergence of Fv3dSolver.
//
// On the box [-L/2, L/2]^2 x [0, L] of a constant-property solid (k, rho c) with
// adiabatic faces, T*(x, y, z) = T0 + A cos(pi x'/L) cos(pi y'/L) cos(pi z/L)
// (x' = x + L/2) has zero normal gradient on every face and is the steady state
// of rho c dT/dt = k lap T + S with S = 3 k A (pi/L)^2 cos cos cos. The solver
// gets S as exact cell averages, whose sum is exactly zero, so the total enthalpy
// (and hence the mean, fixed by the initial condition T*) is conserved and the
// discrete steady state is unique. The z spacing is graded by a smooth map
// z = L (e^{s xi} - 1)/(e^s - 1) (cell ratio ~ e^{s/n}), refined with xi uniform.
// A second-order scheme gives error ~ h^2: the observed order between successive
// grids must lie within 0.2 of 2 (L2 norm on every pair; max norm on the finest pair).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "fv3d_test_support.hpp"

using namespace fv3d_test;

namespace {

struct MmsError { double l2 = 0.0, max = 0.0; };

MmsError solve_mms(int n) {
  const double L = 4e-3, A = 10.0, T0 = 350.0, k = 1.4, rho = 2200.0, cp = 700.0, s = 1.5;
  const double pi = std::numbers::pi, w = pi / L;
  Fv3dGrid g;
  g.nx = g.ny = n;
  g.width = g.depth = L;
  const int nz = n;
  auto map = [&](double xi) { return L * (std::exp(s * xi) - 1.0) / (std::exp(s) - 1.0); };
  for (int kz = 0; kz < nz; ++kz) {
    g.dz.push_back(map((kz + 1.0) / nz) - map(static_cast<double>(kz) / nz));
    g.body.push_back(ColumnBody::Window);
    g.packing.push_back(1.0);
  }
  ColumnMaterials mat = thermal_test::constant_materials();
  mat.window.conductivity = PiecewiseLinear(k);
  mat.window.density = rho;
  mat.window.specific_heat = PiecewiseLinear(cp);
  Fv3dOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-10;
  opt.ksp_rtol = 1e-10;
  Fv3dSolver solver(g, mat, {kAdiabatic, kAdiabatic, kAdiabatic}, LampSplit{}, opt);
  auto cavg = [&](double a0, double a1) { return (std::sin(w * a1) - std::sin(w * a0)) / (w * (a1 - a0)); };
  solver.set_volumetric_source([&](double x0, double x1, double y0, double y1, double z0, double z1) {
    return 3.0 * k * A * w * w * cavg(x0 + 0.5 * L, x1 + 0.5 * L) * cavg(y0 + 0.5 * L, y1 + 0.5 * L) * cavg(z0, z1);
  });
  auto exact = [&](double x, double y, double z) {
    return T0 + A * std::cos(w * (x + 0.5 * L)) * std::cos(w * (y + 0.5 * L)) * std::cos(w * z);
  };
  solver.set_temperature(exact);
  // Slowest mode: the (1,0,0) mode, rate a (pi/L)^2 with a = k/(rho c): 40 time constants.
  const double tau = rho * cp / (k * w * w);
  solver.advance(0.0, 40.0 * tau, 0.0, 0.0, {});
  const auto T = solver.gather();
  MmsError e;
  double vol = 0.0;
  const double dx = L / n;
  double zf = 0.0;
  for (int kz = 0; kz < nz; ++kz) {
    const double dz = g.dz[static_cast<std::size_t>(kz)], zc = zf + 0.5 * dz;
    zf += dz;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = -0.5 * L + (i + 0.5) * dx, y = -0.5 * L + (j + 0.5) * dx;
        const double d = T[static_cast<std::size_t>(i + n * (j + n * kz))] - exact(x, y, zc);
        e.l2 += d * d * dz;
        e.max = std::max(e.max, std::abs(d));
        vol += dz;
      }
  }
  e.l2 = std::sqrt(e.l2 / vol);
  std::printf("[ fv3d mms ] n %2d: L2 err %.4e K, max err %.4e K, steps %ld, linear/newton %.1f\n", n, e.l2, e.max,
              solver.stats().steps,
              static_cast<double>(solver.stats().linear_iters) / static_cast<double>(solver.stats().newton_iters));
  return e;
}

}  // namespace

TEST(Fv3dMms, SecondOrderInSpace) {
  std::vector<MmsError> errs;
  for (int n : {6, 12, 24}) errs.push_back(solve_mms(n));
  for (std::size_t i = 1; i < errs.size(); ++i) {
    const double p_l2 = std::log2(errs[i - 1].l2 / errs[i].l2);
    const double p_max = std::log2(errs[i - 1].max / errs[i].max);
    std::printf("[ fv3d mms ] observed order: L2 %.3f, max %.3f\n", p_l2, p_max);
    RecordProperty("observed_order_l2_" + std::to_string(i), std::to_string(p_l2));
    EXPECT_NEAR(p_l2, 2.0, 0.2);
    // The max norm is pre-asymptotic on the coarsest (6-cell, graded) grid: assert it on the finest pair.
    if (i + 1 == errs.size()) {
      EXPECT_NEAR(p_max, 2.0, 0.2);
    }
  }
}
