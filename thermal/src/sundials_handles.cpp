#include "sundials_handles.hpp"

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

}  // namespace sinter::thermal::detail
