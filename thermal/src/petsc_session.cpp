#include "sinter/thermal/petsc_session.hpp"

#include <petscsys.h>

#include "petsc_handles.hpp"

namespace sinter::thermal {

namespace {
void start(int* argc, char*** argv, bool& owner) {
  PetscBool up = PETSC_FALSE;
  detail::check_petsc(PetscInitialized(&up), "PetscInitialized");
  if (up) return;
  detail::check_petsc(PetscInitialize(argc, argv, nullptr, nullptr), "PetscInitialize");
  owner = true;
  // Errors come back as return codes (turned into exceptions by check_petsc) instead of
  // PETSc printing a traceback and aborting.
  detail::check_petsc(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
}
}  // namespace

PetscSession::PetscSession() { start(nullptr, nullptr, owner_); }
PetscSession::PetscSession(int* argc, char*** argv) { start(argc, argv, owner_); }

PetscSession::~PetscSession() {
  if (owner_) {
    (void)PetscPopErrorHandler();
    (void)PetscFinalize();
  }
}

void PetscSession::ensure() {
  if (active()) return;
  static PetscSession process_session;  // finalised during static destruction, after main()
}

bool PetscSession::active() {
  PetscBool up = PETSC_FALSE, down = PETSC_FALSE;
  if (PetscInitialized(&up) != 0 || PetscFinalized(&down) != 0) return false;
  return up && !down;
}

int PetscSession::rank() {
  if (!active()) return 0;
  PetscMPIInt r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}

int PetscSession::size() {
  if (!active()) return 1;
  PetscMPIInt s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

}  // namespace sinter::thermal
