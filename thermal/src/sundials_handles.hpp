#pragma once
// RAII owners of the SUNDIALS objects Column1D uses, and the return-code check
// that turns a SUNDIALS failure into std::runtime_error. Private to sinter_thermal.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <functional>
#include <memory>
#include <string>
#include <type_traits>

namespace sinter::thermal::detail {

struct ContextDeleter {
  void operator()(std::remove_pointer_t<SUNContext>* p) const noexcept {
    SUNContext c = p;
    SUNContext_Free(&c);
  }
};
struct VectorDeleter {
  void operator()(std::remove_pointer_t<N_Vector>* p) const noexcept { N_VDestroy(p); }
};
struct MatrixDeleter {
  void operator()(std::remove_pointer_t<SUNMatrix>* p) const noexcept { SUNMatDestroy(p); }
};
struct LinearSolverDeleter {
  void operator()(std::remove_pointer_t<SUNLinearSolver>* p) const noexcept { SUNLinSolFree(p); }
};
struct CvodeDeleter {
  void operator()(void* p) const noexcept { CVodeFree(&p); }
};

using UniqueContext = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using UniqueVector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using UniqueMatrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using UniqueLinearSolver =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using UniqueCvode = std::unique_ptr<void, CvodeDeleter>;

// A SUNContext for serial use (SUNDIALS 6.x: comm = NULL).
UniqueContext make_context();
UniqueVector make_serial_vector(long length, SUNContext ctx);
UniqueMatrix make_band_matrix(long n, long mu, long ml, SUNContext ctx);
UniqueLinearSolver make_band_solver(N_Vector y, SUNMatrix A, SUNContext ctx);
UniqueCvode make_cvode_bdf(SUNContext ctx);

// Throw std::runtime_error("<function> failed: <flag name> (<flag>)[: detail]") if
// flag < 0. Flag names come from CVodeGetReturnFlagName (or the linear-solver
// variant for CVLS functions).
void check_cvode(int flag, const char* function, const std::string& detail = {});
void check_cvls(int flag, const char* function, const std::string& detail = {});
void check_sundials(int flag, const char* function);

// A solver's time in seconds to 10 significant digits, for messages.
std::string format_time(double t);

// One segment of a CVODE integration, the stepping loop of every solver written once: from t0 (the problem
// reinitialised there with its tolerances) to t1, stopping exactly at t1, calling on_sample(t) at every
// multiple of sample_dt after t0 strictly before t1 (none when on_sample is empty or sample_dt <= 0), within
// max_steps steps over the whole segment (CV_TOO_MUCH_WORK otherwise, naming `solver`). A CVode error goes
// to fail(flag, t), which throws the solver's own diagnosis.
void integrate_segment(void* mem, N_Vector y, double t0, double t1, double sample_dt, long max_steps,
                       const char* solver, const std::function<void(double t)>& on_sample,
                       const std::function<void(int flag, double t)>& fail);

}  // namespace sinter::thermal::detail
