#pragma once
// PETSc (and MPI) for the lifetime of the object: create one at program start
// before any fv3d solver, e.g. `sinter::thermal::PetscSession petsc(argc, argv);`.
// PETSc options come from argv (if given) and from the PETSC_OPTIONS environment
// variable, e.g. PETSC_OPTIONS="-ksp_type cg -pc_type gamg" sinter run ...
// If PETSc is already initialised (by the caller), the session does nothing.
namespace sinter::thermal {

class PetscSession {
public:
  PetscSession();                       // no command-line options (PETSC_OPTIONS still applies)
  PetscSession(int* argc, char*** argv);
  ~PetscSession();
  PetscSession(const PetscSession&) = delete;
  PetscSession& operator=(const PetscSession&) = delete;

  // Start PETSc for the rest of the process unless it is already running (a session
  // finalised at exit). For library code that may run without a session in main().
  static void ensure();
  static bool active();                 // PETSc is initialised and not yet finalised
  static int rank();                    // of PETSC_COMM_WORLD (0 if not active)
  static int size();

private:
  bool owner_ = false;
};

}  // namespace sinter::thermal
