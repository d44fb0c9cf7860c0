#pragma once
// A SUNDIALS "matrix-embedded" SUNLinearSolver that hands each Newton linear
// system (I - gamma J) x = b to a C++ object. CVODE then calls no lsetup: the
// object decides itself when to re-evaluate its Jacobian (it can read gamma and
// the state with CVodeGetCurrentGamma / CVodeGetNonlinearSystemData).
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include "sundials_handles.hpp"

namespace sinter::thermal::detail {

class EmbeddedLinearSystem {
public:
  virtual ~EmbeddedLinearSystem() = default;
  // Solve into x; tol is CVODE's requested tolerance (weighted 2-norm). Return
  // 0 on success, > 0 for a recoverable failure (CVODE retries with a smaller
  // step or a fresh Jacobian), < 0 for an unrecoverable one. Must not throw.
  virtual int solve(N_Vector x, N_Vector b, double tol) noexcept = 0;
  // Linear iterations of the last solve.
  virtual int last_iterations() const noexcept = 0;
};

// The system must outlive the returned solver.
UniqueLinearSolver make_embedded_solver(EmbeddedLinearSystem& system, SUNContext ctx);

}  // namespace sinter::thermal::detail
