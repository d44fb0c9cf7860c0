// gtest main for the fv3d tests: PETSc (and MPI) for the whole run. PETSc options
// may be given on the command line after the gtest flags, e.g. -ksp_type gmres.
#include <gtest/gtest.h>

#include "sinter/thermal/petsc_session.hpp"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const sinter::thermal::PetscSession petsc(&argc, &argv);
  if (sinter::thermal::PetscSession::rank() != 0) {
    // One rank reports; the others still run every (collective) test.
    auto& listeners = testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
