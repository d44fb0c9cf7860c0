// The same build layer on all ranks of PETSC_COMM_WORLD and on each rank alone
// (PETSC_COMM_SELF): the temperatures must agree to the solver tolerance. ctest
// runs this under `mpirun -np 2` (FV3D_EXPECT_RANKS=2); without it the test is skipped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fv3d_test_support.hpp"
#include "sinter/thermal/petsc_session.hpp"

using namespace fv3d_test;
using thermal_test::append;
using thermal_test::graded;

TEST(Fv3dMpi, RanksAgreeWithSerial) {
  // On one rank the world and the self solve are the same solve: comparing them proves nothing, so the test
  // runs only under mpirun (ctest's fv3d.mpi_two_ranks) and reports itself skipped otherwise.
  const char* want = std::getenv("FV3D_EXPECT_RANKS");
  if (!want) GTEST_SKIP() << "needs mpirun -np 2 with FV3D_EXPECT_RANKS=2 (ctest's fv3d.mpi_two_ranks)";
  ASSERT_EQ(PetscSession::size(), std::atoi(want)) << "run under mpirun -np " << want;
  ASSERT_GE(PetscSession::size(), 2) << "a 1-rank run compares the serial solve with itself";
  std::vector<ColumnCell> cells;
  append(cells, graded(10e-3, 8, 0.7), ColumnBody::Window, 1.0);
  append(cells, graded(2e-3, 12, 1.1), ColumnBody::Powder, 0.62);
  const auto g = grid_from_column(cells, 10, 7, 0.065, 0.065);
  const Fv3dBoundaries bc{{60.0, 0.9, 298.15}, {200.0, 0.0, 298.15}, {20.0, 0.3, 298.15}};
  LampSplit lamp;
  lamp.window_reflectance = 0.07;
  lamp.window_absorbed_fraction = 0.12;
  lamp.powder_absorptivity = 0.2;
  const auto map = LampIrradianceMap::analytic(0.0775, 0.0775, {{0.0, 0.0, 0.01, 0.03}, {0.02, 0.0, 0.01, 0.03}},
                                               2.0, 425.0);
  auto run = [&](bool self) {
    Fv3dOptions opt;
    opt.rtol = opt.atol = 1e-8;
    opt.ksp_rtol = 1e-10;
    opt.this_rank_only = self;
    Fv3dSolver s(g, thermal_test::temperature_dependent_materials(), bc, lamp, opt);
    s.set_lamp(map);
    s.set_temperature_rows(std::vector<double>(g.nz(), 298.15));
    s.advance(0.0, 20.0, 1.0, 0.0, {});
    s.advance(20.0, 30.0, 0.0, 0.0, {});
    return std::make_pair(s.gather(), s.ranks());
  };
  const auto [world, n_world] = run(false);
  const auto [self, n_self] = run(true);
  EXPECT_EQ(n_self, 1);
  double worst = 0.0, rise = 0.0;
  for (std::size_t i = 0; i < world.size(); ++i) {
    worst = std::max(worst, std::abs(world[i] - self[i]));
    rise = std::max(rise, self[i] - 298.15);
  }
  if (PetscSession::rank() == 0)
    std::printf("[ fv3d mpi ] %d ranks vs 1: worst |dT| %.3e K over a %.1f K rise\n", n_world, worst, rise);
  RecordProperty("mpi_worst_K", std::to_string(worst));
  // Different partitions give different (block-Jacobi) linear iterates, so the runs
  // differ by the integration error: rtol 1e-8 on ~400 K, accumulated over ~1e2 steps.
  EXPECT_LT(worst, 1e-4);
}
