#include "sundials_embedded_solver.hpp"

#include <stdexcept>

namespace sinter::thermal::detail {
namespace {

EmbeddedLinearSystem& system_of(SUNLinearSolver s) { return *static_cast<EmbeddedLinearSystem*>(s->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_MATRIX_EMBEDDED; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype tol) {
  const int r = system_of(s).solve(x, b, tol);
  if (r == 0) return SUNLS_SUCCESS;
  return r > 0 ? SUNLS_PACKAGE_FAIL_REC : SUNLS_PACKAGE_FAIL_UNREC;
}

int num_iters(SUNLinearSolver s) { return system_of(s).last_iterations(); }

int free_solver(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

UniqueLinearSolver make_embedded_solver(EmbeddedLinearSystem& system, SUNContext ctx) {
  UniqueLinearSolver ls(SUNLinSolNewEmpty(ctx));
  if (!ls) throw std::runtime_error("SUNLinSolNewEmpty failed");
  ls->ops->gettype = get_type;
  ls->ops->getid = get_id;
  ls->ops->solve = solve;
  ls->ops->numiters = num_iters;
  ls->ops->free = free_solver;
  ls->content = &system;
  return ls;
}

}  // namespace sinter::thermal::detail
