#include "sundials_handles.hpp"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <cstdlib>
#include <stdexcept>

namespace sinter::thermal::detail {
namespace {

struct FreeDeleter {
  void operator()(char* p) const noexcept { std::free(p); }  // NOLINT: SUNDIALS mallocs names
};

[[noreturn]] void fail(const char* function, const char* flag_name, int flag,
                       const std::string& detail) {
  std::string what = std::string(function) + " failed: " + (flag_name ? flag_name : "?") + " (" +
                     std::to_string(flag) + ")";
  if (!detail.empty()) what += ": " + detail;
  throw std::runtime_error(what);
}

}  // namespace

void check_cvode(int flag, const char* function, const std::string& detail) {
  if (flag >= 0) return;
  // CVodeGetReturnFlagName returns malloc'ed storage the caller must free.
  const std::unique_ptr<char, FreeDeleter> name(CVodeGetReturnFlagName(flag));
  fail(function, name.get(), flag, detail);
}

void check_cvls(int flag, const char* function, const std::string& detail) {
  if (flag >= 0) return;
  const std::unique_ptr<char, FreeDeleter> name(CVodeGetLinReturnFlagName(flag));
  fail(function, name.get(), flag, detail);
}

void check_sundials(int flag, const char* function) {
  if (flag != 0) fail(function, "SUNDIALS error", flag, {});
}

UniqueContext make_context() {
  SUNContext ctx = nullptr;
  check_sundials(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  if (ctx == nullptr) throw std::runtime_error("SUNContext_Create returned no context");
  return UniqueContext(ctx);
}

UniqueVector make_serial_vector(long length, SUNContext ctx) {
  UniqueVector v(N_VNew_Serial(static_cast<sunindextype>(length), ctx));
  if (!v) throw std::runtime_error("N_VNew_Serial failed (out of memory?)");
  return v;
}

UniqueMatrix make_band_matrix(long n, long mu, long ml, SUNContext ctx) {
  UniqueMatrix A(SUNBandMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(mu),
                               static_cast<sunindextype>(ml), ctx));
  if (!A) throw std::runtime_error("SUNBandMatrix failed");
  return A;
}

UniqueLinearSolver make_band_solver(N_Vector y, SUNMatrix A, SUNContext ctx) {
  UniqueLinearSolver ls(SUNLinSol_Band(y, A, ctx));
  if (!ls) throw std::runtime_error("SUNLinSol_Band failed");
  return ls;
}

UniqueCvode make_cvode_bdf(SUNContext ctx) {
  UniqueCvode mem(CVodeCreate(CV_BDF, ctx));
  if (!mem) throw std::runtime_error("CVodeCreate failed");
  return mem;
}

std::string format_time(double t) {
  std::ostringstream os;
  os << std::setprecision(10) << t;
  return os.str();
}

void integrate_segment(void* mem, N_Vector y, double t0, double t1, double sample_dt, long max_steps,
                       const char* solver, const std::function<void(double)>& on_sample,
                       const std::function<void(int, double)>& fail) {
  check_cvode(CVodeSetStopTime(mem, t1), "CVodeSetStopTime");
  // CVodeSetMaxNumSteps limits the steps of one CVode call; keep the limit per segment.
  auto integrate_to = [&](double tout) {
    long steps = 0;
    check_cvode(CVodeGetNumSteps(mem, &steps), "CVodeGetNumSteps");
    const long left = max_steps - steps;
    if (left <= 0)
      throw std::runtime_error(std::string("CVode failed: CV_TOO_MUCH_WORK: ") + solver + " used max_steps = " +
                               std::to_string(max_steps) + " before t = " + format_time(tout) + " s");
    check_cvode(CVodeSetMaxNumSteps(mem, left), "CVodeSetMaxNumSteps");
    double tret = t0;
    const int flag = CVode(mem, tout, y, &tret, CV_NORMAL);
    if (flag < 0) {
      fail(flag, tret);
      throw std::runtime_error(std::string(solver) + ": CVode failed at t = " + format_time(tret) + " s");
    }
    return tret;
  };
  if (on_sample && sample_dt > 0.0) {
    for (long j = 1;; ++j) {
      const double tout = t0 + static_cast<double>(j) * sample_dt;
      if (tout >= t1 - 1e-9 * sample_dt) break;  // t1 itself is the caller's
      on_sample(integrate_to(tout));
    }
  }
  integrate_to(t1);
}

}  // namespace sinter::thermal::detail
