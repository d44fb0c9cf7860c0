// gtest main for the fv3d tests: PETSc (and MPI) for the whole run. PETSc options
// may be given on the command line after the gtest flags, e.g. -ksp_type gmres.
#include <gtest/gtest.h>

#include "sinter/thermal/petsc_session.hpp"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  // Listing the tests (ctest's discovery at build time) needs no PETSc: do not start
  // MPI for it (under ASan, OpenMPI's finalisation leaks would fail the build).
  if (testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  const sinter::thermal::PetscSession petsc(&argc, &argv);
  if (sinter::thermal::PetscSession::rank() != 0) {
    // One rank reports; the others still run every (collective) test.
    auto& listeners = testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
