// fv3d benchmark: one build layer (the first layer's stack: 24 graded window cells,
// the fresh 0.5 mm layer in 10 cells, the 2 mm substrate in 8 cells) over the 65 mm
// box, heated under the hot-zone lamp map (500 W x 0.85) for a given time.
//   bench_fv3d NX NY HEAT_SECONDS [PETSc options, e.g. -pc_type hypre]
// Prints one line: ranks, cells, wall time, steps, Newton and linear iterations,
// unknowns x steps per second, linear iterations per Newton iteration.
// Material values are those of cases/materials.toml (PS, fused_silica, air).
#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sinter/thermal/effective_conductivity.hpp"
#include "sinter/thermal/fv3d.hpp"
#include "sinter/thermal/petsc_session.hpp"

using namespace sinter::thermal;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: bench_fv3d NX NY HEAT_SECONDS [PETSc options]\n");
    return 2;
  }
  const int nx = std::atoi(argv[1]), ny = std::atoi(argv[2]);
  const double heat = std::atof(argv[3]);
  PetscSession petsc(&argc, &argv);
  ColumnMaterials m;
  m.window.density = 2203.0;
  m.window.conductivity = PiecewiseLinear({{293.15, 1.38}, {473.15, 1.52}, {673.15, 1.70}});
  m.window.specific_heat = PiecewiseLinear({{293.15, 703.0}, {473.15, 880.0}, {673.15, 990.0}});
  m.powder_solid.density = 1050.0;
  m.powder_solid.conductivity = PiecewiseLinear({{298.15, 0.15}, {373.15, 0.16}, {573.15, 0.16}});
  m.powder_solid.specific_heat = PiecewiseLinear(
      {{298.15, 1200.0}, {368.15, 1600.0}, {378.15, 1900.0}, {473.15, 2100.0}, {573.15, 2250.0}});
  m.gas.density = 1.1;
  m.gas.conductivity = PiecewiseLinear({{273.15, 0.0243}, {373.15, 0.0314}, {473.15, 0.0386}, {573.15, 0.0449}});
  m.gas.specific_heat = 1007.0;
  m.bed_conductivity = make_effective_conductivity("zehner_schlunder");

  Fv3dGrid g;
  g.nx = nx;
  g.ny = ny;
  g.width = g.depth = 0.065;
  const int nw = 24;
  double sum = 0.0;
  for (int i = 0; i < nw; ++i) sum += std::pow(1.2, nw - 1 - i);
  for (int i = 0; i < nw; ++i) {
    g.dz.push_back(10e-3 * std::pow(1.2, nw - 1 - i) / sum);
    g.body.push_back(ColumnBody::Window);
    g.packing.push_back(1.0);
  }
  for (int i = 0; i < 10; ++i) {
    g.dz.push_back(50e-6);
    g.body.push_back(ColumnBody::Powder);
    g.packing.push_back(0.64);
  }
  for (int i = 0; i < 8; ++i) {
    g.dz.push_back(0.25e-3);
    g.body.push_back(ColumnBody::Powder);
    g.packing.push_back(0.70);
  }
  LampSplit lamp;
  lamp.window_reflectance = 0.07;
  lamp.window_absorbed_fraction = 0.12;
  lamp.powder_absorptivity = 0.2;
  lamp.particle_diameter = 80e-6;
  const Fv3dBoundaries bc{{60.0, 0.9, 298.15}, {200.0, 0.0, 298.15}, {0.0, 0.0, 298.15}};
  Fv3dOptions opt;  // the model's defaults: rtol = atol = 1e-6, CG + block-Jacobi ILU unless overridden
  const auto t_setup = std::chrono::steady_clock::now();
  Fv3dSolver s(g, m, bc, lamp, opt);
  s.set_lamp(LampIrradianceMap::analytic(0.0775, 0.0775, {{0.0, 0.0, 0.010, 0.030}, {0.020, 0.0, 0.010, 0.030}},
                                         1.5, 500.0 * 0.85));
  s.set_temperature_rows(std::vector<double>(g.nz(), 298.15));
  MPI_Barrier(MPI_COMM_WORLD);
  const auto t0 = std::chrono::steady_clock::now();
  s.advance(0.0, heat, 1.0, 0.0, {});
  MPI_Barrier(MPI_COMM_WORLD);
  const auto t1 = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(t1 - t0).count();
  const double setup = std::chrono::duration<double>(t0 - t_setup).count();
  const double Tmax = s.max_temperature();
  const auto& st = s.stats();
  if (PetscSession::rank() == 0) {
    const double cells = static_cast<double>(g.cells());
    std::printf("ranks %d cells %.0f heat %.3g s wall %.3f s setup %.3f s steps %ld newton %ld linear %ld "
                "jac %ld pc_setups %ld unknown_steps_per_s %.4g linear_per_newton %.2f T_max %.3f K\n",
                s.ranks(), cells, heat, wall, setup, st.steps, st.newton_iters, st.linear_iters, st.jacobian_evals,
                st.preconditioner_setups, cells * static_cast<double>(st.steps) / wall,
                static_cast<double>(st.linear_iters) / static_cast<double>(st.newton_iters), Tmax);
  }
  return 0;
}
