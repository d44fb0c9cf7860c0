// One-dimensional finite-volume heat conduction through the window + powder
// column, integrated with CVODE (BDF, banded Newton, difference-quotient band
// Jacobian).
//
// Discretisation (cell-centred finite volumes, cell i of thickness dz_i):
//   C_i(T_i) dz_i dT_i/dt = q0 s_i dz_i + F_{i-1/2} - F_{i+1/2}
// with C = rho c_p, s_i the lamp source profile (lamp_source.cpp), F the upward
// heat flux through a face:
//   interior:  F = (T_i - T_{i+1}) / ((dz_i/2)/k_i(T_i) + (dz_{i+1}/2)/k_{i+1}(T_{i+1}))
//   bottom:    F_{-1/2} = -loss_bottom(T_0),  top: F_{N-1/2} = loss_top(T_{N-1})
// where a face loss solves the half cell in series with convection + radiation
// for the face temperature (face_exchange.cpp).
//
// Energy accounting. The plain CVODE package has no quadratures (those are in
// CVODES, whose symbols clash with CVODE's), so the two cumulative face losses
// are integrated as extra ODE components with full error control, placed at the
// ends of the state vector so the Jacobian stays tridiagonal:
//   y = [E_bottom, T_0, ..., T_{N-1}, E_top],  dE_bottom/dt = loss_bottom(T_0),
//   dE_top/dt = loss_top(T_{N-1}).
// Summing the cell equations gives d/dt sum_i dz_i H_i(T_i) = q0 sum_i s_i dz_i
// - loss_bottom - loss_top exactly, with H_i(T) = integral of C_i (computed
// exactly by PiecewiseLinear::integral), so the balance closes to the
// integration tolerance.
#include "sinter/thermal/column1d.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_types.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "face_exchange.hpp"
#include "lamp_source.hpp"
#include "sundials_handles.hpp"

namespace sinter::thermal {

static_assert(std::is_same_v<sunrealtype, double>, "SUNDIALS must be built in double precision");

namespace {

std::string at_cell(std::size_t i) { return " (cell " + std::to_string(i) + ")"; }

using detail::format_time;

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }
bool in_unit(double v) { return v >= 0.0 && v <= 1.0; }  // false for NaN

void validate_cells(const std::vector<ColumnCell>& cells) {
  if (cells.empty()) throw std::invalid_argument("Column1D: no cells");
  bool seen_powder = false;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    if (!(c.thickness > 0.0) || !std::isfinite(c.thickness)) {
      throw std::invalid_argument("Column1D: cell thickness must be positive and finite" +
                                  at_cell(i));
    }
    if (c.body == ColumnBody::Powder) {
      seen_powder = true;
      if (!(c.packing > 0.0 && c.packing <= 1.0)) {
        throw std::invalid_argument("Column1D: powder packing must lie in (0, 1]" + at_cell(i));
      }
    } else if (c.body == ColumnBody::Window) {
      if (seen_powder) {
        throw std::invalid_argument(
            "Column1D: window cells must precede all powder cells (the lamp is below)" +
            at_cell(i));
      }
    } else {
      throw std::invalid_argument("Column1D: unknown cell body" + at_cell(i));
    }
  }
}

void validate_solid(const SolidProperties& s, const char* what) {
  if (!(s.density > 0.0) || !std::isfinite(s.density)) {
    throw std::invalid_argument(std::string("Column1D: ") + what + " density must be positive");
  }
  if (s.conductivity.empty() || s.specific_heat.empty()) {
    throw std::invalid_argument(std::string("Column1D: ") + what +
                                " needs conductivity and specific_heat tables");
  }
}

void validate_face(const FaceExchange& f, const char* what) {
  if (!finite_nonneg(f.h) || !in_unit(f.emissivity) || !(f.T_env > 0.0) ||
      !std::isfinite(f.T_env)) {
    throw std::invalid_argument(std::string("Column1D: invalid ") + what +
                                " face exchange (need h >= 0, emissivity in [0, 1], T_env > 0)");
  }
}

void validate_lamp(const LampSplit& l, bool has_window) {
  if (!in_unit(l.window_reflectance) || !in_unit(l.window_absorbed_fraction) ||
      l.window_reflectance + l.window_absorbed_fraction > 1.0 + 1e-12 ||
      !in_unit(l.powder_absorptivity)) {
    throw std::invalid_argument(
        "Column1D: lamp fractions must lie in [0, 1] with reflectance + window absorption <= 1");
  }
  if (!(l.particle_diameter > 0.0) || !std::isfinite(l.particle_diameter) ||
      !(l.extinction_scale >= 0.0)) {
    throw std::invalid_argument(
        "Column1D: particle diameter must be positive and extinction scale non-negative");
  }
  if (!has_window && l.window_absorbed_fraction > 0.0) {
    throw std::invalid_argument(
        "Column1D: window_absorbed_fraction > 0 but the column has no window cells");
  }
}

void validate_options(const Column1DOptions& o) {
  if (!(o.rtol > 0.0) || !(o.atol > 0.0) || !std::isfinite(o.rtol) || !std::isfinite(o.atol) ||
      o.max_steps <= 0 || !finite_nonneg(o.max_step)) {
    throw std::invalid_argument(
        "Column1D: options need rtol > 0, atol > 0, max_steps > 0, max_step >= 0");
  }
}

}  // namespace

struct Column1D::Impl {
  // ---- configuration (fixed after construction)
  std::size_t n = 0;
  std::vector<double> dz, half_dz, packing;
  std::vector<unsigned char> is_window;
  ColumnMaterials mat;
  FaceExchange bottom, top;
  Column1DOptions opt;
  detail::LampDeposition lamp;

  // ---- current segment
  double irradiance = 0.0;

  // ---- preallocated RHS work arrays
  std::vector<double> k;     // conductivity per cell
  std::vector<double> flux;  // upward heat flux per face (n + 1 faces), W/m^2

  // ---- diagnostics from callbacks
  std::exception_ptr pending;  // exception thrown inside the RHS
  std::string last_message;    // last CVODE error/warning message

  // ---- SUNDIALS objects; declaration order = construction order, so the
  // context (declared first) is destroyed last.
  detail::UniqueContext ctx;
  detail::UniqueVector y;     // [E_bottom, T_0 .. T_{n-1}, E_top]
  detail::UniqueVector abstol;
  detail::UniqueMatrix A;
  detail::UniqueLinearSolver ls;
  detail::UniqueCvode cvode;

  double cell_conductivity(std::size_t i, double T) const {
    if (is_window[i]) return mat.window.conductivity(T);
    return mat.bed_conductivity->conductivity(mat.powder_solid.conductivity(T),
                                              mat.gas.conductivity(T), packing[i]);
  }

  double cell_capacity(std::size_t i, double T) const {
    if (is_window[i]) return mat.window.density * mat.window.specific_heat(T);
    const double phi = packing[i];
    return phi * mat.powder_solid.density * mat.powder_solid.specific_heat(T) +
           (1.0 - phi) * mat.gas.density * mat.gas.specific_heat;
  }

  // integral_{T_ref}^{T} C_i dT, J/m^3.
  double cell_enthalpy(std::size_t i, double T, double T_ref) const {
    if (is_window[i]) return mat.window.density * mat.window.specific_heat.integral(T_ref, T);
    const double phi = packing[i];
    return phi * mat.powder_solid.density * mat.powder_solid.specific_heat.integral(T_ref, T) +
           (1.0 - phi) * mat.gas.density * mat.gas.specific_heat * (T - T_ref);
  }

  double loss_bottom(double T0, double k0) const {
    return detail::face_loss(bottom, T0, half_dz.front() / k0);
  }
  double loss_top(double Tn, double kn) const {
    return detail::face_loss(top, Tn, half_dz.back() / kn);
  }

  // y, ydot: full state (n + 2). Returns 0, or 1 (recoverable) on a non-finite value.
  int rhs(const double* y_in, double* ydot) {
    const double* T = y_in + 1;
    double* dT = ydot + 1;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(T[i])) return 1;
      k[i] = cell_conductivity(i, T[i]);
    }
    const double q_bottom = loss_bottom(T[0], k[0]);
    const double q_top = loss_top(T[n - 1], k[n - 1]);
    flux[0] = -q_bottom;
    for (std::size_t f = 1; f < n; ++f) {
      const double r = half_dz[f - 1] / k[f - 1] + half_dz[f] / k[f];
      flux[f] = (T[f - 1] - T[f]) / r;
    }
    flux[n] = q_top;
    const double q0 = irradiance;
    bool ok = std::isfinite(q_bottom) && std::isfinite(q_top);
    for (std::size_t i = 0; i < n; ++i) {
      dT[i] = (q0 * lamp.profile[i] * dz[i] + flux[i] - flux[i + 1]) /
              (cell_capacity(i, T[i]) * dz[i]);
      ok = ok && std::isfinite(dT[i]);
    }
    ydot[0] = q_bottom;
    ydot[n + 1] = q_top;
    return ok ? 0 : 1;
  }

  double total_capacity(std::span<const double> T) const {
    double c = 0.0;
    for (std::size_t i = 0; i < n; ++i) c += cell_capacity(i, T[i]) * dz[i];
    return c;
  }

  [[noreturn]] void fail(int flag, const char* function, double t) {
    if (pending) {
      std::exception_ptr e = std::exchange(pending, nullptr);
      std::rethrow_exception(e);
    }
    std::string msg = "Column1D at t = " + format_time(t) + " s";
    if (!last_message.empty()) msg += ": " + last_message;
    detail::check_cvode(flag < 0 ? flag : -1, function, msg);
    throw std::runtime_error(msg);  // unreachable: check_cvode throws for flag < 0
  }

  // ---- CVODE callbacks (user_data = this)
  static int rhs_callback(sunrealtype /*t*/, N_Vector y_in, N_Vector ydot, void* user_data) noexcept {
    auto& impl = *static_cast<Impl*>(user_data);
    try {
      return impl.rhs(N_VGetArrayPointer(y_in), N_VGetArrayPointer(ydot));
    } catch (...) {
      impl.pending = std::current_exception();
      return -1;  // unrecoverable: CVode returns CV_RHSFUNC_FAIL, advance() rethrows
    }
  }

  static void error_callback(int error_code, const char* module, const char* function, char* msg,
                             void* user_data) noexcept {
    auto& impl = *static_cast<Impl*>(user_data);
    try {
      impl.last_message = std::string("[") + (module ? module : "") + " " +
                          (function ? function : "") +
                          (error_code == CV_WARNING ? " warning" : "") + "] " + (msg ? msg : "");
    } catch (...) {  // out of memory while reporting: keep the flag-only diagnosis
    }
  }
};

Column1D::Column1D(std::vector<ColumnCell> cells, ColumnMaterials materials, FaceExchange bottom,
                   FaceExchange top, LampSplit lamp, Column1DOptions options)
    : impl_(std::make_unique<Impl>()), cells_(std::move(cells)) {
  validate_cells(cells_);
  const bool has_window = std::any_of(cells_.begin(), cells_.end(),
                                      [](const ColumnCell& c) { return c.body == ColumnBody::Window; });
  const bool has_powder = std::any_of(cells_.begin(), cells_.end(),
                                      [](const ColumnCell& c) { return c.body == ColumnBody::Powder; });
  if (has_window) validate_solid(materials.window, "window");
  if (has_powder) {
    validate_solid(materials.powder_solid, "powder solid");
    if (materials.gas.conductivity.empty() || !finite_nonneg(materials.gas.density) ||
        !finite_nonneg(materials.gas.specific_heat)) {
      throw std::invalid_argument(
          "Column1D: gas needs a conductivity table and non-negative density, specific heat");
    }
    if (!materials.bed_conductivity) {
      throw std::invalid_argument("Column1D: powder cells need a bed conductivity model");
    }
  }
  validate_face(bottom, "bottom");
  validate_face(top, "top");
  validate_lamp(lamp, has_window);
  validate_options(options);

  Impl& m = *impl_;
  m.n = cells_.size();
  m.dz.resize(m.n);
  m.half_dz.resize(m.n);
  m.packing.resize(m.n);
  m.is_window.resize(m.n);
  for (std::size_t i = 0; i < m.n; ++i) {
    m.dz[i] = cells_[i].thickness;
    m.half_dz[i] = 0.5 * cells_[i].thickness;
    m.is_window[i] = cells_[i].body == ColumnBody::Window ? 1 : 0;
    m.packing[i] = m.is_window[i] ? 1.0 : cells_[i].packing;
  }
  m.mat = std::move(materials);
  m.bottom = bottom;
  m.top = top;
  m.opt = options;
  m.lamp = detail::deposit_lamp(cells_, lamp);
  m.k.assign(m.n, 0.0);
  m.flux.assign(m.n + 1, 0.0);

  const long neq = static_cast<long>(m.n) + 2;
  m.ctx = detail::make_context();
  m.y = detail::make_serial_vector(neq, m.ctx.get());
  m.abstol = detail::make_serial_vector(neq, m.ctx.get());
  N_VConst(300.0, m.y.get());
  N_VConst(options.atol, m.abstol.get());
  m.A = detail::make_band_matrix(neq, 1, 1, m.ctx.get());
  m.ls = detail::make_band_solver(m.y.get(), m.A.get(), m.ctx.get());
  m.cvode = detail::make_cvode_bdf(m.ctx.get());
  void* mem = m.cvode.get();
  detail::check_cvode(CVodeSetErrHandlerFn(mem, &Impl::error_callback, &m), "CVodeSetErrHandlerFn");
  detail::check_cvode(CVodeInit(mem, &Impl::rhs_callback, 0.0, m.y.get()), "CVodeInit");
  detail::check_cvode(CVodeSetUserData(mem, &m), "CVodeSetUserData");
  detail::check_cvode(CVodeSVtolerances(mem, options.rtol, m.abstol.get()), "CVodeSVtolerances");
  detail::check_cvls(CVodeSetLinearSolver(mem, m.ls.get(), m.A.get()), "CVodeSetLinearSolver");
  detail::check_cvode(CVodeSetMaxNumSteps(mem, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0) {
    detail::check_cvode(CVodeSetMaxStep(mem, options.max_step), "CVodeSetMaxStep");
  }
}

Column1D::~Column1D() = default;

void Column1D::advance(std::span<double> T, double t0, double t1, double irradiance,
                       double sample_dt, const Observer& observer) {
  Impl& m = *impl_;
  if (T.size() != m.n) {
    throw std::invalid_argument("Column1D::advance: T has " + std::to_string(T.size()) +
                                " values for " + std::to_string(m.n) + " cells");
  }
  if (!std::isfinite(t0) || !std::isfinite(t1) || t1 < t0) {
    throw std::invalid_argument("Column1D::advance: need finite t0 <= t1");
  }
  if (!finite_nonneg(irradiance)) {
    throw std::invalid_argument("Column1D::advance: irradiance must be finite and >= 0");
  }
  for (std::size_t i = 0; i < m.n; ++i) {
    if (!(T[i] > 0.0) || !std::isfinite(T[i])) {
      throw std::invalid_argument("Column1D::advance: temperatures must be positive and finite" +
                                  at_cell(i));
    }
  }
  if (t1 == t0) {
    if (observer) observer(t1, T);
    return;
  }

  void* mem = m.cvode.get();
  double* y = N_VGetArrayPointer(m.y.get());
  y[0] = 0.0;
  std::copy(T.begin(), T.end(), y + 1);
  y[m.n + 1] = 0.0;
  m.irradiance = irradiance;
  m.pending = nullptr;
  m.last_message.clear();

  // The cumulative losses [J/m^2] get the absolute tolerance that corresponds to
  // the temperature tolerance: atol [K] times the column's heat capacity [J/(m^2 K)].
  double* atol = N_VGetArrayPointer(m.abstol.get());
  const double e_tol = m.opt.atol * m.total_capacity(T);
  atol[0] = e_tol;
  atol[m.n + 1] = e_tol;

  detail::check_cvode(CVodeReInit(mem, t0, m.y.get()), "CVodeReInit");
  detail::check_cvode(CVodeSVtolerances(mem, m.opt.rtol, m.abstol.get()), "CVodeSVtolerances");
  std::function<void(double)> sample;
  if (observer) sample = [&](double t) { observer(t, std::span<const double>(y + 1, m.n)); };
  detail::integrate_segment(mem, m.y.get(), t0, t1, sample_dt, m.opt.max_steps, "Column1D", sample,
                            [&](int flag, double t) { m.fail(flag, "CVode", t); });

  // Energy tally of the segment.
  const double dt = t1 - t0;
  const double e_in = irradiance * dt;
  tally_.incident += e_in;
  tally_.reflected += e_in * m.lamp.reflected;
  tally_.absorbed_window += e_in * m.lamp.absorbed_window;
  tally_.absorbed_powder += e_in * m.lamp.absorbed_powder;
  tally_.transmitted += e_in * m.lamp.transmitted;
  tally_.loss_bottom += y[0];
  tally_.loss_top += y[m.n + 1];

  // Solver statistics (CVodeReInit resets CVODE's counters: accumulate).
  long v = 0;
  detail::check_cvode(CVodeGetNumSteps(mem, &v), "CVodeGetNumSteps");
  stats_.steps += v;
  detail::check_cvode(CVodeGetNumRhsEvals(mem, &v), "CVodeGetNumRhsEvals");
  stats_.rhs_evals += v;
  detail::check_cvls(CVodeGetNumLinRhsEvals(mem, &v), "CVodeGetNumLinRhsEvals");
  stats_.rhs_evals += v;  // RHS evaluations of the difference-quotient Jacobian
  detail::check_cvode(CVodeGetNumNonlinSolvIters(mem, &v), "CVodeGetNumNonlinSolvIters");
  stats_.newton_iters += v;
  detail::check_cvode(CVodeGetNumNonlinSolvConvFails(mem, &v), "CVodeGetNumNonlinSolvConvFails");
  stats_.newton_failures += v;
  detail::check_cvode(CVodeGetNumErrTestFails(mem, &v), "CVodeGetNumErrTestFails");
  stats_.error_test_failures += v;
  detail::check_cvls(CVodeGetNumJacEvals(mem, &v), "CVodeGetNumJacEvals");
  stats_.jacobian_evals += v;
  detail::check_cvode(CVodeGetNumLinSolvSetups(mem, &v), "CVodeGetNumLinSolvSetups");
  stats_.linear_setups += v;

  std::copy(y + 1, y + 1 + m.n, T.begin());
  if (observer) observer(t1, std::span<const double>(T.data(), T.size()));
}

double Column1D::stored_heat(std::span<const double> T, double T_ref) const {
  const Impl& m = *impl_;
  if (T.size() != m.n) {
    throw std::invalid_argument("Column1D::stored_heat: T has " + std::to_string(T.size()) +
                                " values for " + std::to_string(m.n) + " cells");
  }
  double e = 0.0;
  for (std::size_t i = 0; i < m.n; ++i) e += m.dz[i] * m.cell_enthalpy(i, T[i], T_ref);
  return e;
}

std::span<const double> Column1D::source_profile() const { return impl_->lamp.profile; }

double Column1D::conductivity(std::size_t cell, double T) const {
  if (cell >= impl_->n) throw std::out_of_range("Column1D::conductivity: cell" + at_cell(cell));
  return impl_->cell_conductivity(cell, T);
}

double Column1D::heat_capacity(std::size_t cell, double T) const {
  if (cell >= impl_->n) throw std::out_of_range("Column1D::heat_capacity: cell" + at_cell(cell));
  return impl_->cell_capacity(cell, T);
}

}  // namespace sinter::thermal
