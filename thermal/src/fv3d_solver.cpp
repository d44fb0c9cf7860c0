// Three-dimensional finite-volume heat conduction (see fv3d.hpp and docs/thermal.md).
//
// Discretisation: cell-centred finite volumes on a DMDA, cell (i,j,k) of size
// dx x dy x dz_k, volume V:
//   C(T) V dT/dt = S V + sum_faces G_f (T_nb - T) - sum_boundary_faces A_f q_f(T)
// C = rho c_p of the cell (window: silica; powder: phi rho_s c_s + (1-phi) rho_g c_g),
// S the absorbed lamp power density (LampSplit + Beer-Lambert along each column,
// lamp_source.cpp) plus an optional volumetric source, G_f the harmonic-mean face
// conductance A_f / (h_a/k_a + h_b/k_b) with h the half cell widths normal to the
// face and k = k(T, phi) from the bed model; q_f the face exchange (convection +
// radiation through the half cell, face_exchange.cpp). G_f is computed from the
// same operands in the same order on both sides of a face, so interior fluxes
// cancel bitwise and the balance closes to the integration tolerance.
//
// State vector: a PETSc Vec whose local part is the DMDA's owned cells followed,
// on rank 0 only, by three cumulative boundary losses [J] (bottom, top, lateral),
// integrated as ODE components with error control (as in Column1D).
//
// Linear algebra: a matrix-embedded SUNLinearSolver (sundials_embedded_solver).
// The Jacobian is the frozen-property one: K = d(net heat)/dT with k and C held
// at the evaluation state, plus the exact derivative of the face losses. Multiplying
// the Newton system (I - gamma C^-1 V^-1 K) x = b by C V gives the symmetric
// positive definite (C V - gamma K) x_T = C V b_T, solved with a PETSc KSP; the loss
// components follow by substitution, x_E = b_E + gamma g . x_T (g = dLoss/dT).
#include "sinter/thermal/fv3d.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_petsc.h>
#include <petscdmda.h>
#include <petscksp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "face_exchange.hpp"
#include "lamp_source.hpp"
#include "petsc_handles.hpp"
#include "sinter/thermal/petsc_session.hpp"
#include "sundials_embedded_solver.hpp"
#include "sundials_handles.hpp"

namespace sinter::thermal {

using detail::check_petsc;

namespace {

constexpr int kLossComponents = 3;  // bottom, top, lateral
enum LossIndex : int { kBottom = 0, kTop = 1, kLateral = 2 };

using detail::format_time;

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }
bool in_unit(double v) { return v >= 0.0 && v <= 1.0; }

void fail_input(const std::string& what) { throw std::invalid_argument("Fv3dSolver: " + what); }

void validate(const Fv3dGrid& g, const ColumnMaterials& m, const Fv3dBoundaries& b, const LampSplit& l,
              const Fv3dOptions& o) {
  if (g.nx < 1 || g.ny < 1) fail_input("nx and ny must be >= 1");
  if (g.dz.empty()) fail_input("no z rows");
  if (!(g.width > 0.0) || !(g.depth > 0.0) || !std::isfinite(g.width) || !std::isfinite(g.depth))
    fail_input("width and depth must be positive and finite");
  if (g.body.size() != g.dz.size()) fail_input("body needs one entry per z row");
  const std::size_t n2 = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  if (g.packing.size() != g.dz.size() && g.packing.size() != n2 * g.dz.size())
    fail_input("packing needs one value per z row or per cell");
  bool powder = false, window = false;
  for (std::size_t k = 0; k < g.dz.size(); ++k) {
    if (!(g.dz[k] > 0.0) || !std::isfinite(g.dz[k]))
      fail_input("z row " + std::to_string(k) + " has a non-positive thickness");
    if (g.body[k] == ColumnBody::Powder) powder = true;
    else if (g.body[k] == ColumnBody::Window) {
      window = true;
      if (powder) fail_input("window rows must precede all powder rows (the lamp is below), row " + std::to_string(k));
    } else fail_input("unknown body in row " + std::to_string(k));
  }
  for (double p : g.packing)
    if (!(p > 0.0 && p <= 1.0)) fail_input("packing must lie in (0, 1]");
  auto solid = [](const SolidProperties& s, const char* what) {
    if (!(s.density > 0.0) || s.conductivity.empty() || s.specific_heat.empty())
      fail_input(std::string(what) + " needs a positive density and conductivity, specific_heat tables");
  };
  if (window) solid(m.window, "window");
  if (powder) {
    solid(m.powder_solid, "powder solid");
    if (m.gas.conductivity.empty() || !finite_nonneg(m.gas.density) || !finite_nonneg(m.gas.specific_heat))
      fail_input("gas needs a conductivity table and non-negative density, specific heat");
    if (!m.bed_conductivity) fail_input("powder rows need a bed conductivity model");
  }
  for (const auto* f : {&b.bottom, &b.top, &b.lateral}) {
    if (!finite_nonneg(f->h) || !in_unit(f->emissivity) || !(f->T_env > 0.0) || !std::isfinite(f->T_env))
      fail_input("invalid face exchange (need h >= 0, emissivity in [0, 1], T_env > 0)");
  }
  if (!in_unit(l.window_reflectance) || !in_unit(l.window_absorbed_fraction) ||
      l.window_reflectance + l.window_absorbed_fraction > 1.0 + 1e-12 || !in_unit(l.powder_absorptivity))
    fail_input("lamp fractions must lie in [0, 1] with reflectance + window absorption <= 1");
  if (!(l.particle_diameter > 0.0) || !(l.extinction_scale >= 0.0))
    fail_input("particle diameter must be positive and extinction scale non-negative");
  if (!window && l.window_absorbed_fraction > 0.0) fail_input("window_absorbed_fraction > 0 but no window rows");
  if (!(o.rtol > 0.0) || !(o.atol > 0.0) || o.max_steps <= 0 || !finite_nonneg(o.max_step) || !(o.ksp_rtol > 0.0) ||
      o.ksp_max_it < 1 || o.jacobian_max_age < 1)
    fail_input("options need rtol, atol, ksp_rtol > 0, max_steps, ksp_max_it, jacobian_max_age >= 1, max_step >= 0");
}

}  // namespace

struct Fv3dSolver::Impl final : detail::EmbeddedLinearSystem {
  // ---- configuration
  Fv3dGrid g;
  ColumnMaterials mat;
  Fv3dBoundaries bc;
  LampSplit split;
  Fv3dOptions opt;
  MPI_Comm comm = PETSC_COMM_WORLD;
  int rank = 0, size = 1;
  PetscInt nx = 1, ny = 1, nz = 1;
  PetscInt xs = 0, ys = 0, zs = 0, xm = 0, ym = 0, zm = 0;       // owned box
  PetscInt gxs = 0, gys = 0, gzs = 0, gxm = 0, gym = 0, gzm = 0; // ghosted box
  PetscInt nloc = 0;                // owned cells
  PetscInt nstate = 0;              // local length of the state vector
  double dx = 0.0, dy = 0.0;
  std::vector<double> zface;        // nz + 1 face positions
  std::vector<unsigned char> window_row;

  // ---- per ghosted cell (fixed)
  std::vector<double> phi_g;
  // ---- per owned cell
  std::vector<double> profile;      // absorbed W/m^3 per W/m^2 incident (fixed)
  std::vector<double> lamp_src;     // W/m^3 at lamp_scale 1
  std::vector<double> extra_src;    // W/m^3
  std::vector<double> vol;          // m^3
  // ---- per owned column (i, j), rows of the lamp deposition (only where zs == 0)
  std::vector<double> col_reflected, col_transmitted, col_irradiance;  // fractions and W/m^2
  double lamp_scale = 0.0;

  // ---- RHS scratch
  std::vector<double> k_g;          // conductivity per ghosted cell
  // ---- Jacobian state
  std::vector<double> cv_jac;       // C V at the Jacobian state, per owned cell
  double gamma_matrix = -1.0, gamma_pc = -1.0;
  long jac_step = -1000000, jac_newton_fails = -1;
  bool need_jacobian = true;
  int last_its = 0;
  long pc_setups = 0, jac_evals = 0, lin_failures = 0;

  std::exception_ptr pending;
  std::string last_message;

  // ---- PETSc objects
  detail::UniqueDM da;
  detail::UniqueVec Tg, Tl, Bg, Xg, CVg;   // DMDA global/local work vectors
  std::array<detail::UniqueVec, kLossComponents> gvec;  // dLoss/dT per cell, J/(s K)
  detail::UniqueMat K, M, P;   // frozen Jacobian, C V - gamma K, and M at the last preconditioner setup
  detail::UniqueKSP ksp;
  detail::UniqueVec Y;                     // the state Vec wrapped by y
  // ---- SUNDIALS objects (declared after the Vec they wrap; context first of them)
  detail::UniqueContext ctx;
  detail::UniqueVector y, abstol;
  detail::UniqueLinearSolver ls;
  detail::UniqueCvode cvode;

  // ---- indexing
  PetscInt gidx(PetscInt i, PetscInt j, PetscInt k) const { return (i - gxs) + gxm * ((j - gys) + gym * (k - gzs)); }
  PetscInt oidx(PetscInt i, PetscInt j, PetscInt k) const { return (i - xs) + xm * ((j - ys) + ym * (k - zs)); }
  double zc(PetscInt k) const { return 0.5 * (zface[static_cast<std::size_t>(k)] + zface[static_cast<std::size_t>(k) + 1]); }
  double dzk(PetscInt k) const { return g.dz[static_cast<std::size_t>(k)]; }
  bool is_window(PetscInt k) const { return window_row[static_cast<std::size_t>(k)] != 0; }
  double packing_at(PetscInt i, PetscInt j, PetscInt k) const {
    if (g.packing.size() == g.dz.size()) return g.packing[static_cast<std::size_t>(k)];
    return g.packing[static_cast<std::size_t>(i + nx * (j + ny * k))];
  }

  double conductivity(bool window, double phi, double T) const {
    if (window) return mat.window.conductivity(T);
    return mat.bed_conductivity->conductivity(mat.powder_solid.conductivity(T), mat.gas.conductivity(T), phi);
  }
  double capacity(bool window, double phi, double T) const {
    if (window) return mat.window.density * mat.window.specific_heat(T);
    return phi * mat.powder_solid.density * mat.powder_solid.specific_heat(T) +
           (1.0 - phi) * mat.gas.density * mat.gas.specific_heat;
  }
  double enthalpy(bool window, double phi, double T, double T_ref) const {
    if (window) return mat.window.density * mat.window.specific_heat.integral(T_ref, T);
    return phi * mat.powder_solid.density * mat.powder_solid.specific_heat.integral(T_ref, T) +
           (1.0 - phi) * mat.gas.density * mat.gas.specific_heat * (T - T_ref);
  }
  // Conductance of the face between cell a (lower index) and cell b: the operands are
  // always passed in this order so both owners compute the same bits.
  static double conductance(double area, double ha, double ka, double hb, double kb) {
    return area / (ha / ka + hb / kb);
  }

  // Copies the temperatures of state vector v into Tg and scatters them to Tl.
  void load_temperatures(N_Vector v) {
    {
      const detail::VecReadView src(N_VGetVector_Petsc(v));
      const detail::VecWriteView dst(Tg.get());
      std::memcpy(dst.data(), src.data(), sizeof(PetscScalar) * static_cast<std::size_t>(nloc));
    }
    check_petsc(DMGlobalToLocalBegin(da.get(), Tg.get(), INSERT_VALUES, Tl.get()), "DMGlobalToLocalBegin");
    check_petsc(DMGlobalToLocalEnd(da.get(), Tg.get(), INSERT_VALUES, Tl.get()), "DMGlobalToLocalEnd");
  }

  // Conductivities of every ghosted cell from Tl; false if an owned temperature is not finite/positive.
  bool update_conductivity(const PetscScalar* T) {
    bool ok = true;
    for (PetscInt k = gzs; k < gzs + gzm; ++k) {
      const bool w = is_window(k);
      for (PetscInt j = gys; j < gys + gym; ++j) {
        for (PetscInt i = gxs; i < gxs + gxm; ++i) {
          const PetscInt c = gidx(i, j, k);
          const double t = T[c];
          const bool owned = i >= xs && i < xs + xm && j >= ys && j < ys + ym && k >= zs && k < zs + zm;
          if (!(t > 0.0) || !std::isfinite(t)) {
            if (owned) ok = false;
            k_g[static_cast<std::size_t>(c)] = 1.0;  // a star-stencil corner ghost (unused) or a failure
            continue;
          }
          k_g[static_cast<std::size_t>(c)] = conductivity(w, phi_g[static_cast<std::size_t>(c)], t);
        }
      }
    }
    return ok;
  }

  // Visits the six faces of owned cell (i,j,k): for interior faces f(neighbour ghost index,
  // conductance), for boundary faces b(loss index, exchange, area, half width).
  template <class Interior, class Boundary>
  void for_faces(PetscInt i, PetscInt j, PetscInt k, Interior&& f, Boundary&& b) const {
    const PetscInt c = gidx(i, j, k);
    const double kc = k_g[static_cast<std::size_t>(c)];
    const double hz = 0.5 * dzk(k), hx = 0.5 * dx, hy = 0.5 * dy;
    const double ax = dy * dzk(k), ay = dx * dzk(k), az = dx * dy;
    auto kg = [&](PetscInt n) { return k_g[static_cast<std::size_t>(n)]; };
    // x
    if (i > 0) { const PetscInt n = gidx(i - 1, j, k); f(n, conductance(ax, hx, kg(n), hx, kc)); }
    else b(kLateral, bc.lateral, ax, hx / kc);
    if (i < nx - 1) { const PetscInt n = gidx(i + 1, j, k); f(n, conductance(ax, hx, kc, hx, kg(n))); }
    else b(kLateral, bc.lateral, ax, hx / kc);
    // y
    if (j > 0) { const PetscInt n = gidx(i, j - 1, k); f(n, conductance(ay, hy, kg(n), hy, kc)); }
    else b(kLateral, bc.lateral, ay, hy / kc);
    if (j < ny - 1) { const PetscInt n = gidx(i, j + 1, k); f(n, conductance(ay, hy, kc, hy, kg(n))); }
    else b(kLateral, bc.lateral, ay, hy / kc);
    // z
    if (k > 0) { const PetscInt n = gidx(i, j, k - 1); f(n, conductance(az, 0.5 * dzk(k - 1), kg(n), hz, kc)); }
    else b(kBottom, bc.bottom, az, hz / kc);
    if (k < nz - 1) { const PetscInt n = gidx(i, j, k + 1); f(n, conductance(az, hz, kc, 0.5 * dzk(k + 1), kg(n))); }
    else b(kTop, bc.top, az, hz / kc);
  }

  int rhs(N_Vector yv, N_Vector ydot) {
    load_temperatures(yv);
    std::array<double, kLossComponents> loss{0.0, 0.0, 0.0};
    bool ok = true;
    {
      const detail::VecReadView Tv(Tl.get());
      const PetscScalar* T = Tv.data();
      ok = update_conductivity(T);
      const detail::VecWriteView out(N_VGetVector_Petsc(ydot));
      if (ok) {
        for (PetscInt k = zs; k < zs + zm; ++k) {
          const bool w = is_window(k);
          for (PetscInt j = ys; j < ys + ym; ++j) {
            for (PetscInt i = xs; i < xs + xm; ++i) {
              const PetscInt c = gidx(i, j, k), o = oidx(i, j, k);
              const double Tc = T[c];
              const auto so = static_cast<std::size_t>(o);
              double net = (lamp_scale * lamp_src[so] + extra_src[so]) * vol[so];
              for_faces(
                  i, j, k, [&](PetscInt n, double G) { net += G * (T[n] - Tc); },
                  [&](int which, const FaceExchange& fx, double area, double r_half) {
                    const double q = area * detail::face_loss(fx, Tc, r_half);
                    net -= q;
                    loss[static_cast<std::size_t>(which)] += q;
                  });
              const double d = net / (capacity(w, phi_g[static_cast<std::size_t>(c)], Tc) * vol[so]);
              if (!std::isfinite(d)) ok = false;
              out[o] = d;
            }
          }
        }
      }
    }
    // Collective in every case (all ranks must take part even if one failed).
    std::array<double, kLossComponents + 1> send{loss[0], loss[1], loss[2], ok ? 0.0 : 1.0}, recv{};
    MPI_Allreduce(send.data(), recv.data(), kLossComponents + 1, MPI_DOUBLE, MPI_SUM, comm);
    if (recv[kLossComponents] > 0.0) return 1;  // recoverable: CVODE retries with a smaller step
    if (rank == 0) {
      const detail::VecWriteView out(N_VGetVector_Petsc(ydot));
      for (int e = 0; e < kLossComponents; ++e) out[nloc + e] = recv[static_cast<std::size_t>(e)];
    }
    return 0;
  }

  // Frozen-property Jacobian at state v: K, C V and the loss derivatives g.
  void assemble_jacobian(N_Vector v) {
    load_temperatures(v);
    const detail::VecReadView Tv(Tl.get());
    const PetscScalar* T = Tv.data();
    if (!update_conductivity(T)) throw std::runtime_error("Fv3dSolver: non-finite temperature in the Jacobian");
    check_petsc(MatZeroEntries(K.get()), "MatZeroEntries");
    std::array<detail::VecWriteView*, kLossComponents> gv{};
    detail::VecWriteView g0(gvec[0].get()), g1(gvec[1].get()), g2(gvec[2].get());
    gv = {&g0, &g1, &g2};
    for (auto* gg : gv) std::fill(gg->data(), gg->data() + nloc, 0.0);
    for (PetscInt k = zs; k < zs + zm; ++k) {
      const bool w = is_window(k);
      for (PetscInt j = ys; j < ys + ym; ++j) {
        for (PetscInt i = xs; i < xs + xm; ++i) {
          const PetscInt c = gidx(i, j, k), o = oidx(i, j, k);
          const double Tc = T[c];
          const auto so = static_cast<std::size_t>(o);
          std::array<MatStencil, 7> cols{};
          std::array<PetscScalar, 7> vals{};
          int n = 1;
          cols[0].i = i; cols[0].j = j; cols[0].k = k;
          double diag = 0.0;
          for_faces(
              i, j, k,
              [&](PetscInt nb, double G) {
                // Recover the stencil position of the ghost index nb.
                const PetscInt li = nb % gxm, lj = (nb / gxm) % gym, lk = nb / (gxm * gym);
                cols[static_cast<std::size_t>(n)].i = li + gxs;
                cols[static_cast<std::size_t>(n)].j = lj + gys;
                cols[static_cast<std::size_t>(n)].k = lk + gzs;
                vals[static_cast<std::size_t>(n)] = G;
                ++n;
                diag -= G;
              },
              [&](int which, const FaceExchange& fx, double area, double r_half) {
                if (fx.h == 0.0 && fx.emissivity == 0.0) return;
                const double dT = 1e-3;
                const double dq = area * (detail::face_loss(fx, Tc + dT, r_half) -
                                          detail::face_loss(fx, Tc - dT, r_half)) / (2.0 * dT);
                diag -= dq;
                (*gv[static_cast<std::size_t>(which)])[o] += dq;
              });
          vals[0] = diag;
          MatStencil row = cols[0];
          check_petsc(MatSetValuesStencil(K.get(), 1, &row, n, cols.data(), vals.data(), INSERT_VALUES),
                      "MatSetValuesStencil");
          cv_jac[so] = capacity(w, phi_g[static_cast<std::size_t>(c)], Tc) * vol[so];
        }
      }
    }
    check_petsc(MatAssemblyBegin(K.get(), MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    check_petsc(MatAssemblyEnd(K.get(), MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
    {
      const detail::VecWriteView cvw(CVg.get());
      std::copy(cv_jac.begin(), cv_jac.end(), cvw.data());
    }
    ++jac_evals;
  }

  // M = C V - gamma K.
  void build_matrix(double gamma) {
    check_petsc(MatCopy(K.get(), M.get(), SAME_NONZERO_PATTERN), "MatCopy");
    check_petsc(MatScale(M.get(), -gamma), "MatScale");
    check_petsc(MatDiagonalSet(M.get(), CVg.get(), ADD_VALUES), "MatDiagonalSet");
    gamma_matrix = gamma;
  }

  void solve_or_throw(N_Vector x, N_Vector b) {
    void* mem = cvode.get();
    double gamma = 0.0;
    detail::check_cvode(CVodeGetCurrentGamma(mem, &gamma), "CVodeGetCurrentGamma");
    long nst = 0, ncf = 0;
    detail::check_cvode(CVodeGetNumSteps(mem, &nst), "CVodeGetNumSteps");
    detail::check_cvode(CVodeGetNumNonlinSolvConvFails(mem, &ncf), "CVodeGetNumNonlinSolvConvFails");
    bool new_pc = false;
    if (need_jacobian || nst >= jac_step + opt.jacobian_max_age || ncf != jac_newton_fails) {
      double tcur = 0.0, rl1 = 0.0;
      N_Vector ypred = nullptr, ycur = nullptr, fn = nullptr, zn1 = nullptr;
      void* user = nullptr;
      detail::check_cvode(CVodeGetNonlinearSystemData(mem, &tcur, &ypred, &ycur, &fn, &gamma, &rl1, &zn1, &user),
                          "CVodeGetNonlinearSystemData");
      assemble_jacobian(ypred);
      need_jacobian = false;
      jac_step = nst;
      jac_newton_fails = ncf;
      new_pc = true;
    }
    if (new_pc || gamma != gamma_matrix) build_matrix(gamma);
    if (new_pc || std::abs(gamma / gamma_pc - 1.0) > 0.3) {
      new_pc = true;
      gamma_pc = gamma;
      // The preconditioner is built from its own copy P of M: when gamma later moves
      // (by < 30 %) the Krylov method uses the exact M while the preconditioner (GAMG's
      // smoothers and their eigenvalue estimates) stays consistent with P.
      check_petsc(MatCopy(M.get(), P.get(), SAME_NONZERO_PATTERN), "MatCopy");
    }
    check_petsc(KSPSetOperators(ksp.get(), M.get(), P.get()), "KSPSetOperators");
    check_petsc(KSPSetReusePreconditioner(ksp.get(), new_pc ? PETSC_FALSE : PETSC_TRUE),
                "KSPSetReusePreconditioner");
    if (new_pc) ++pc_setups;
    {
      const detail::VecReadView bv(N_VGetVector_Petsc(b));
      const detail::VecWriteView rhs(Bg.get());
      for (PetscInt o = 0; o < nloc; ++o) rhs[o] = cv_jac[static_cast<std::size_t>(o)] * bv[o];
    }
    check_petsc(KSPSolve(ksp.get(), Bg.get(), Xg.get()), "KSPSolve");
    PetscInt its = 0;
    check_petsc(KSPGetIterationNumber(ksp.get(), &its), "KSPGetIterationNumber");
    last_its = static_cast<int>(its);
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    check_petsc(KSPGetConvergedReason(ksp.get(), &reason), "KSPGetConvergedReason");
    if (reason < 0) {
      ++lin_failures;
      // Running out of iterations still leaves a reduced residual: hand the correction to
      // the Newton iteration, which tests convergence itself (as SUNDIALS' own Krylov
      // solvers do with SUNLS_RES_REDUCED). A breakdown or NaN is a recoverable failure.
      if (reason != KSP_DIVERGED_ITS) {
        need_jacobian = true;
        throw std::range_error("KSP did not converge (reason " + std::to_string(static_cast<int>(reason)) + ")");
      }
    }
    std::array<PetscScalar, kLossComponents> dots{};
    std::array<Vec, kLossComponents> gs{gvec[0].get(), gvec[1].get(), gvec[2].get()};
    check_petsc(VecMDot(Xg.get(), kLossComponents, gs.data(), dots.data()), "VecMDot");
    const detail::VecReadView xs_(Xg.get());
    const detail::VecReadView bv(N_VGetVector_Petsc(b));
    const detail::VecWriteView xv(N_VGetVector_Petsc(x));
    std::memcpy(xv.data(), xs_.data(), sizeof(PetscScalar) * static_cast<std::size_t>(nloc));
    if (rank == 0) {
      for (int e = 0; e < kLossComponents; ++e) xv[nloc + e] = bv[nloc + e] + gamma * dots[static_cast<std::size_t>(e)];
    }
  }

  int solve(N_Vector x, N_Vector b, double /*tol*/) noexcept override {
    try {
      solve_or_throw(x, b);
      return 0;
    } catch (const std::range_error&) {
      return 1;  // recoverable: CVODE retries (with a fresh Jacobian, need_jacobian is set)
    } catch (...) {
      pending = std::current_exception();
      return -1;
    }
  }
  int last_iterations() const noexcept override { return last_its; }

  [[noreturn]] void fail(int flag, const char* function, double t) {
    if (pending) std::rethrow_exception(std::exchange(pending, nullptr));
    std::string msg = "Fv3dSolver at t = " + format_time(t) + " s";
    if (!last_message.empty()) msg += ": " + last_message;
    detail::check_cvode(flag < 0 ? flag : -1, function, msg);
    throw std::runtime_error(msg);
  }

  static int rhs_callback(sunrealtype, N_Vector yv, N_Vector ydot, void* user) noexcept {
    auto& m = *static_cast<Impl*>(user);
    try {
      return m.rhs(yv, ydot);
    } catch (...) {
      m.pending = std::current_exception();
      return -1;
    }
  }
  static void error_callback(int code, const char* module, const char* function, char* msg, void* user) noexcept {
    auto& m = *static_cast<Impl*>(user);
    try {
      m.last_message = std::string("[") + (module ? module : "") + " " + (function ? function : "") +
                       (code == CV_WARNING ? " warning" : "") + "] " + (msg ? msg : "");
    } catch (...) {
    }
  }

  double total_capacity_local() {
    const detail::VecReadView Y_(Y.get());
    double c = 0.0;
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) {
          const PetscInt o = oidx(i, j, k);
          c += capacity(is_window(k), phi_g[static_cast<std::size_t>(gidx(i, j, k))], Y_[o]) *
               vol[static_cast<std::size_t>(o)];
        }
    return c;
  }
};

Fv3dSolver::Fv3dSolver(Fv3dGrid grid, ColumnMaterials materials, Fv3dBoundaries boundaries, LampSplit lamp,
                       Fv3dOptions options)
    : impl_(std::make_unique<Impl>()), grid_(std::move(grid)) {
  if (!PetscSession::active())
    throw std::logic_error("Fv3dSolver: PETSc is not initialised (create a sinter::thermal::PetscSession first)");
  validate(grid_, materials, boundaries, lamp, options);
  Impl& m = *impl_;
  m.g = grid_;
  m.mat = std::move(materials);
  m.bc = boundaries;
  m.split = lamp;
  m.opt = options;
  m.comm = options.this_rank_only ? PETSC_COMM_SELF : PETSC_COMM_WORLD;
  MPI_Comm_rank(m.comm, &m.rank);
  MPI_Comm_size(m.comm, &m.size);
  m.nx = m.g.nx;
  m.ny = m.g.ny;
  m.nz = static_cast<PetscInt>(m.g.nz());
  m.dx = m.g.width / m.nx;
  m.dy = m.g.depth / m.ny;
  m.zface.assign(m.g.nz() + 1, 0.0);
  for (std::size_t k = 0; k < m.g.nz(); ++k) m.zface[k + 1] = m.zface[k] + m.g.dz[k];
  m.window_row.resize(m.g.nz());
  for (std::size_t k = 0; k < m.g.nz(); ++k) m.window_row[k] = m.g.body[k] == ColumnBody::Window ? 1 : 0;

  DM da = nullptr;
  check_petsc(DMDACreate3d(m.comm, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_STAR, m.nx,
                           m.ny, m.nz, PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, 1, 1, nullptr, nullptr, nullptr, &da),
              "DMDACreate3d");
  m.da.reset(da);
  check_petsc(DMSetUp(da), "DMSetUp");
  check_petsc(DMDAGetCorners(da, &m.xs, &m.ys, &m.zs, &m.xm, &m.ym, &m.zm), "DMDAGetCorners");
  check_petsc(DMDAGetGhostCorners(da, &m.gxs, &m.gys, &m.gzs, &m.gxm, &m.gym, &m.gzm), "DMDAGetGhostCorners");
  m.nloc = m.xm * m.ym * m.zm;
  m.nstate = m.nloc + (m.rank == 0 ? kLossComponents : 0);

  auto global = [&](detail::UniqueVec& v) {
    Vec t = nullptr;
    check_petsc(DMCreateGlobalVector(da, &t), "DMCreateGlobalVector");
    v.reset(t);
  };
  global(m.Tg);
  global(m.Bg);
  global(m.Xg);
  global(m.CVg);
  for (auto& gv : m.gvec) global(gv);
  {
    Vec t = nullptr;
    check_petsc(DMCreateLocalVector(da, &t), "DMCreateLocalVector");
    m.Tl.reset(t);
    check_petsc(VecSet(t, 300.0), "VecSet");
  }
  {
    Mat a = nullptr;
    check_petsc(DMCreateMatrix(da, &a), "DMCreateMatrix");
    m.K.reset(a);
    check_petsc(MatSetOption(a, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
    Mat b = nullptr;
    check_petsc(DMCreateMatrix(da, &b), "DMCreateMatrix");
    m.M.reset(b);
    Mat c = nullptr;
    check_petsc(DMCreateMatrix(da, &c), "DMCreateMatrix");
    m.P.reset(c);
  }
  {
    KSP k = nullptr;
    check_petsc(KSPCreate(m.comm, &k), "KSPCreate");
    m.ksp.reset(k);
    check_petsc(KSPSetType(k, m.opt.ksp_type.c_str()), "KSPSetType");
    PC pc = nullptr;
    check_petsc(KSPGetPC(k, &pc), "KSPGetPC");
    check_petsc(PCSetType(pc, m.opt.pc_type.c_str()), "PCSetType");
    check_petsc(KSPSetTolerances(k, m.opt.ksp_rtol, PETSC_DEFAULT, PETSC_DEFAULT, m.opt.ksp_max_it),
                "KSPSetTolerances");
    check_petsc(KSPSetFromOptions(k), "KSPSetFromOptions");
  }

  // Fixed per-cell data.
  const std::size_t ng = static_cast<std::size_t>(m.gxm * m.gym * m.gzm);
  m.phi_g.assign(ng, 1.0);
  m.k_g.assign(ng, 1.0);
  for (PetscInt k = m.gzs; k < m.gzs + m.gzm; ++k)
    for (PetscInt j = m.gys; j < m.gys + m.gym; ++j)
      for (PetscInt i = m.gxs; i < m.gxs + m.gxm; ++i)
        m.phi_g[static_cast<std::size_t>(m.gidx(i, j, k))] = m.is_window(k) ? 1.0 : m.packing_at(i, j, k);
  const auto no = static_cast<std::size_t>(m.nloc);
  m.profile.assign(no, 0.0);
  m.lamp_src.assign(no, 0.0);
  m.extra_src.assign(no, 0.0);
  m.vol.assign(no, 0.0);
  m.cv_jac.assign(no, 0.0);
  const std::size_t ncol = static_cast<std::size_t>(m.xm * m.ym);
  m.col_reflected.assign(ncol, 0.0);
  m.col_transmitted.assign(ncol, 0.0);
  m.col_irradiance.assign(ncol, 0.0);
  std::vector<ColumnCell> column(m.g.nz());
  for (PetscInt j = m.ys; j < m.ys + m.ym; ++j) {
    for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) {
      for (PetscInt k = 0; k < m.nz; ++k) {
        auto& c = column[static_cast<std::size_t>(k)];
        c.thickness = m.dzk(k);
        c.body = m.is_window(k) ? ColumnBody::Window : ColumnBody::Powder;
        c.packing = m.is_window(k) ? 1.0 : m.packing_at(i, j, k);
      }
      const auto dep = detail::deposit_lamp(column, m.split);
      const auto col = static_cast<std::size_t>((i - m.xs) + m.xm * (j - m.ys));
      m.col_reflected[col] = dep.reflected;
      m.col_transmitted[col] = dep.transmitted;
      for (PetscInt k = m.zs; k < m.zs + m.zm; ++k) {
        const auto o = static_cast<std::size_t>(m.oidx(i, j, k));
        m.profile[o] = dep.profile[static_cast<std::size_t>(k)];
        m.vol[o] = m.dx * m.dy * m.dzk(k);
      }
    }
  }

  // State vector and CVODE.
  {
    Vec v = nullptr;
    check_petsc(VecCreateMPI(m.comm, m.nstate, PETSC_DETERMINE, &v), "VecCreateMPI");
    m.Y.reset(v);
    check_petsc(VecSet(v, 300.0), "VecSet");
  }
  m.ctx = detail::make_context();
  m.y.reset(N_VMake_Petsc(m.Y.get(), m.ctx.get()));
  if (!m.y) throw std::runtime_error("N_VMake_Petsc failed");
  m.abstol.reset(N_VClone(m.y.get()));
  if (!m.abstol) throw std::runtime_error("N_VClone failed");
  N_VConst(m.opt.atol, m.abstol.get());
  m.ls = detail::make_embedded_solver(m, m.ctx.get());
  m.cvode = detail::make_cvode_bdf(m.ctx.get());
  void* mem = m.cvode.get();
  detail::check_cvode(CVodeSetErrHandlerFn(mem, &Impl::error_callback, &m), "CVodeSetErrHandlerFn");
  detail::check_cvode(CVodeInit(mem, &Impl::rhs_callback, 0.0, m.y.get()), "CVodeInit");
  detail::check_cvode(CVodeSetUserData(mem, &m), "CVodeSetUserData");
  detail::check_cvode(CVodeSVtolerances(mem, m.opt.rtol, m.abstol.get()), "CVodeSVtolerances");
  detail::check_cvls(CVodeSetLinearSolver(mem, m.ls.get(), nullptr), "CVodeSetLinearSolver");
  detail::check_cvode(CVodeSetMaxNumSteps(mem, m.opt.max_steps), "CVodeSetMaxNumSteps");
  if (m.opt.max_step > 0.0) detail::check_cvode(CVodeSetMaxStep(mem, m.opt.max_step), "CVodeSetMaxStep");
}

Fv3dSolver::~Fv3dSolver() = default;

std::string Fv3dSolver::linear_solver() const {
  const Impl& m = *impl_;
  KSPType kt = nullptr;
  check_petsc(KSPGetType(m.ksp.get(), &kt), "KSPGetType");
  PC pc = nullptr;
  check_petsc(KSPGetPC(m.ksp.get(), &pc), "KSPGetPC");
  PCType pt = nullptr;
  check_petsc(PCGetType(pc, &pt), "PCGetType");
  return std::string("PETSc KSP ") + (kt ? kt : "?") + " + PC " + (pt ? pt : "?");
}

void check_linear_solver_types(const std::string& ksp_type, const std::string& pc_type) {
  PetscSession::ensure();
  KSP k = nullptr;
  check_petsc(KSPCreate(PETSC_COMM_SELF, &k), "KSPCreate");
  const detail::UniqueKSP ksp(k);
  if (KSPSetType(k, ksp_type.c_str()) != 0)
    throw std::invalid_argument("ksp_type: '" + ksp_type + "' is not a PETSc Krylov method (e.g. cg, gmres, bcgs)");
  PC pc = nullptr;
  check_petsc(KSPGetPC(k, &pc), "KSPGetPC");
  if (PCSetType(pc, pc_type.c_str()) != 0)
    throw std::invalid_argument("pc_type: '" + pc_type + "' is not a PETSc preconditioner (e.g. bjacobi, jacobi, gamg, hypre)");
}

int Fv3dSolver::ranks() const { return impl_->size; }

void Fv3dSolver::set_lamp(const LampIrradianceMap& map) {
  Impl& m = *impl_;
  std::vector<double> local(static_cast<std::size_t>(m.xm * m.ym));
  for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
    for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) {
      const double x0 = -0.5 * m.g.width + static_cast<double>(i) * m.dx;
      const double y0 = -0.5 * m.g.depth + static_cast<double>(j) * m.dy;
      local[static_cast<std::size_t>((i - m.xs) + m.xm * (j - m.ys))] = map.mean_over(x0, x0 + m.dx, y0, y0 + m.dy);
    }
  // Expand to the full lateral field expected by set_irradiance (only owned entries are read).
  std::vector<double> full(static_cast<std::size_t>(m.nx * m.ny), 0.0);
  for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
    for (PetscInt i = m.xs; i < m.xs + m.xm; ++i)
      full[static_cast<std::size_t>(i + m.nx * j)] = local[static_cast<std::size_t>((i - m.xs) + m.xm * (j - m.ys))];
  set_irradiance(full);
}

void Fv3dSolver::set_irradiance(std::span<const double> per_column) {
  Impl& m = *impl_;
  if (per_column.size() != static_cast<std::size_t>(m.nx * m.ny))
    throw std::invalid_argument("Fv3dSolver::set_irradiance: need nx*ny values");
  for (double q : per_column)
    if (!finite_nonneg(q)) throw std::invalid_argument("Fv3dSolver::set_irradiance: values must be finite and >= 0");
  for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
    for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) {
      const double q = per_column[static_cast<std::size_t>(i + m.nx * j)];
      m.col_irradiance[static_cast<std::size_t>((i - m.xs) + m.xm * (j - m.ys))] = q;
      for (PetscInt k = m.zs; k < m.zs + m.zm; ++k) {
        const auto o = static_cast<std::size_t>(m.oidx(i, j, k));
        m.lamp_src[o] = q * m.profile[o];
      }
    }
}

void Fv3dSolver::set_volumetric_source(const CellSource& source) {
  Impl& m = *impl_;
  for (PetscInt k = m.zs; k < m.zs + m.zm; ++k)
    for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
      for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) {
        const double x0 = -0.5 * m.g.width + static_cast<double>(i) * m.dx;
        const double y0 = -0.5 * m.g.depth + static_cast<double>(j) * m.dy;
        const double s = source ? source(x0, x0 + m.dx, y0, y0 + m.dy, m.zface[static_cast<std::size_t>(k)],
                                         m.zface[static_cast<std::size_t>(k) + 1])
                                : 0.0;
        if (!std::isfinite(s)) throw std::invalid_argument("Fv3dSolver::set_volumetric_source: non-finite value");
        m.extra_src[static_cast<std::size_t>(m.oidx(i, j, k))] = s;
      }
}

void Fv3dSolver::set_temperature_rows(std::span<const double> per_row) {
  Impl& m = *impl_;
  if (per_row.size() != m.g.nz()) throw std::invalid_argument("Fv3dSolver::set_temperature_rows: need nz values");
  set_temperature([&](double, double, double z) {
    const auto it = std::upper_bound(m.zface.begin(), m.zface.end(), z);
    const auto k = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - m.zface.begin() - 1, 0,
                                                                       static_cast<std::ptrdiff_t>(m.g.nz()) - 1));
    return per_row[k];
  });
}

void Fv3dSolver::set_temperature(const std::function<double(double, double, double)>& at_centre) {
  Impl& m = *impl_;
  int bad = 0;
  {
    const detail::VecWriteView Y(m.Y.get());
    for (PetscInt k = m.zs; k < m.zs + m.zm; ++k)
      for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
        for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) {
          const double x = -0.5 * m.g.width + (static_cast<double>(i) + 0.5) * m.dx;
          const double yy = -0.5 * m.g.depth + (static_cast<double>(j) + 0.5) * m.dy;
          const double T = at_centre(x, yy, m.zc(k));
          if (!(T > 0.0) || !std::isfinite(T)) bad = 1;
          Y[m.oidx(i, j, k)] = T;
        }
  }
  int any = 0;
  MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, m.comm);
  if (any) throw std::invalid_argument("Fv3dSolver::set_temperature: temperatures must be positive and finite");
}

void Fv3dSolver::advance(double t0, double t1, double lamp_scale, double sample_dt, const Observer& observer) {
  Impl& m = *impl_;
  if (!std::isfinite(t0) || !std::isfinite(t1) || t1 < t0)
    throw std::invalid_argument("Fv3dSolver::advance: need finite t0 <= t1");
  if (!finite_nonneg(lamp_scale)) throw std::invalid_argument("Fv3dSolver::advance: lamp_scale must be >= 0");
  if (t1 == t0) {
    if (observer) observer(t1);
    return;
  }
  void* mem = m.cvode.get();
  m.lamp_scale = lamp_scale;
  m.pending = nullptr;
  m.last_message.clear();
  m.need_jacobian = true;
  m.gamma_pc = -1.0;
  // Loss components restart at zero; their absolute tolerance is the temperature
  // tolerance times the total heat capacity, J (as in Column1D).
  double cap_local = m.total_capacity_local(), cap = 0.0;
  MPI_Allreduce(&cap_local, &cap, 1, MPI_DOUBLE, MPI_SUM, m.comm);
  if (m.rank == 0) {
    const detail::VecWriteView Y(m.Y.get());
    const detail::VecWriteView A(N_VGetVector_Petsc(m.abstol.get()));
    for (int e = 0; e < kLossComponents; ++e) {
      Y[m.nloc + e] = 0.0;
      A[m.nloc + e] = m.opt.atol * cap;
    }
  }
  detail::check_cvode(CVodeReInit(mem, t0, m.y.get()), "CVodeReInit");
  detail::check_cvode(CVodeSVtolerances(mem, m.opt.rtol, m.abstol.get()), "CVodeSVtolerances");
  std::function<void(double)> sample;
  if (observer) sample = [&](double t) { observer(t); };
  detail::integrate_segment(mem, m.y.get(), t0, t1, sample_dt, m.opt.max_steps, "Fv3dSolver", sample,
                            [&](int flag, double t) { m.fail(flag, "CVode", t); });

  // Energy of the segment (the sources are constant within it).
  const double dt = t1 - t0;
  std::array<double, 6> local{}, sum{};  // window, powder, extra, incident, reflected, transmitted
  for (PetscInt k = m.zs; k < m.zs + m.zm; ++k)
    for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
      for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) {
        const auto o = static_cast<std::size_t>(m.oidx(i, j, k));
        local[m.is_window(k) ? 0 : 1] += m.lamp_src[o] * m.vol[o];
        local[2] += m.extra_src[o] * m.vol[o];
      }
  if (m.zs == 0) {
    for (std::size_t c = 0; c < m.col_irradiance.size(); ++c) {
      const double p = m.col_irradiance[c] * m.dx * m.dy;
      local[3] += p;
      local[4] += p * m.col_reflected[c];
      local[5] += p * m.col_transmitted[c];
    }
  }
  MPI_Allreduce(local.data(), sum.data(), 6, MPI_DOUBLE, MPI_SUM, m.comm);
  energy_.absorbed_window += lamp_scale * dt * sum[0];
  energy_.absorbed_powder += lamp_scale * dt * sum[1];
  energy_.volumetric += dt * sum[2];
  energy_.incident += lamp_scale * dt * sum[3];
  energy_.reflected += lamp_scale * dt * sum[4];
  energy_.transmitted += lamp_scale * dt * sum[5];
  std::array<double, kLossComponents> losses{};
  if (m.rank == 0) {
    const detail::VecReadView Y(m.Y.get());
    for (int e = 0; e < kLossComponents; ++e) losses[static_cast<std::size_t>(e)] = Y[m.nloc + e];
  }
  MPI_Bcast(losses.data(), kLossComponents, MPI_DOUBLE, 0, m.comm);
  energy_.loss_bottom += losses[kBottom];
  energy_.loss_top += losses[kTop];
  energy_.loss_lateral += losses[kLateral];

  long v = 0;
  detail::check_cvode(CVodeGetNumSteps(mem, &v), "CVodeGetNumSteps");
  stats_.steps += v;
  detail::check_cvode(CVodeGetNumRhsEvals(mem, &v), "CVodeGetNumRhsEvals");
  stats_.rhs_evals += v;
  detail::check_cvode(CVodeGetNumNonlinSolvIters(mem, &v), "CVodeGetNumNonlinSolvIters");
  stats_.newton_iters += v;
  detail::check_cvode(CVodeGetNumNonlinSolvConvFails(mem, &v), "CVodeGetNumNonlinSolvConvFails");
  stats_.newton_failures += v;
  detail::check_cvode(CVodeGetNumErrTestFails(mem, &v), "CVodeGetNumErrTestFails");
  stats_.error_test_failures += v;
  detail::check_cvls(CVodeGetNumLinIters(mem, &v), "CVodeGetNumLinIters");
  stats_.linear_iters += v;
  stats_.jacobian_evals = m.jac_evals;
  stats_.preconditioner_setups = m.pc_setups;
  stats_.linear_failures = m.lin_failures;
  if (observer) observer(t1);
}

std::vector<double> Fv3dSolver::row_means() const {
  const Impl& m = *impl_;
  std::vector<double> local(m.g.nz(), 0.0), sum(m.g.nz(), 0.0);
  {
    const detail::VecReadView Y(m.Y.get());
    for (PetscInt k = m.zs; k < m.zs + m.zm; ++k)
      for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
        for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) local[static_cast<std::size_t>(k)] += Y[m.oidx(i, j, k)];
  }
  MPI_Allreduce(local.data(), sum.data(), static_cast<int>(sum.size()), MPI_DOUBLE, MPI_SUM, m.comm);
  const double n = static_cast<double>(m.nx * m.ny);
  for (double& s : sum) s /= n;
  return sum;
}

std::vector<double> Fv3dSolver::column_profile(int i, int j) const {
  const Impl& m = *impl_;
  if (i < 0 || i >= m.nx || j < 0 || j >= m.ny) throw std::out_of_range("Fv3dSolver::column_profile: no such column");
  std::vector<double> local(m.g.nz(), 0.0), all(m.g.nz(), 0.0);
  if (i >= m.xs && i < m.xs + m.xm && j >= m.ys && j < m.ys + m.ym) {
    const detail::VecReadView Y(m.Y.get());
    for (PetscInt k = m.zs; k < m.zs + m.zm; ++k) local[static_cast<std::size_t>(k)] = Y[m.oidx(i, j, k)];
  }
  // Each row is owned by one rank: the sum is its value.
  MPI_Allreduce(local.data(), all.data(), static_cast<int>(all.size()), MPI_DOUBLE, MPI_SUM, m.comm);
  return all;
}

std::vector<double> Fv3dSolver::gather() const {
  const Impl& m = *impl_;
  std::vector<double> local(m.g.cells(), 0.0), all(m.g.cells(), 0.0);
  {
    const detail::VecReadView Y(m.Y.get());
    for (PetscInt k = m.zs; k < m.zs + m.zm; ++k)
      for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
        for (PetscInt i = m.xs; i < m.xs + m.xm; ++i)
          local[static_cast<std::size_t>(i + m.nx * (j + m.ny * k))] = Y[m.oidx(i, j, k)];
  }
  MPI_Allreduce(local.data(), all.data(), static_cast<int>(all.size()), MPI_DOUBLE, MPI_SUM, m.comm);
  return all;
}

double Fv3dSolver::max_temperature() const {
  const Impl& m = *impl_;
  double local = 0.0, mx = 0.0;
  {
    const detail::VecReadView Y(m.Y.get());
    for (PetscInt o = 0; o < m.nloc; ++o) local = std::max(local, Y[o]);
  }
  MPI_Allreduce(&local, &mx, 1, MPI_DOUBLE, MPI_MAX, m.comm);
  return mx;
}

double Fv3dSolver::max_temperature(std::span<const char> in_row) const {
  const Impl& m = *impl_;
  if (in_row.size() != static_cast<std::size_t>(m.nz))
    throw std::invalid_argument("Fv3dSolver::max_temperature: one flag per z row expected");
  double local = -std::numeric_limits<double>::infinity(), mx = local;
  {
    const detail::VecReadView Y(m.Y.get());
    for (PetscInt k = m.zs; k < m.zs + m.zm; ++k) {
      if (!in_row[static_cast<std::size_t>(k)]) continue;
      for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
        for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) local = std::max(local, Y[m.oidx(i, j, k)]);
    }
  }
  MPI_Allreduce(&local, &mx, 1, MPI_DOUBLE, MPI_MAX, m.comm);
  return mx;
}

double Fv3dSolver::stored_heat(double T_ref) const {
  const Impl& m = *impl_;
  double local = 0.0, sum = 0.0;
  {
    const detail::VecReadView Y(m.Y.get());
    for (PetscInt k = m.zs; k < m.zs + m.zm; ++k)
      for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
        for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) {
          const PetscInt o = m.oidx(i, j, k);
          local += m.vol[static_cast<std::size_t>(o)] *
                   m.enthalpy(m.is_window(k), m.phi_g[static_cast<std::size_t>(m.gidx(i, j, k))], Y[o], T_ref);
        }
  }
  MPI_Allreduce(&local, &sum, 1, MPI_DOUBLE, MPI_SUM, m.comm);
  return sum;
}

Fv3dLampBudget Fv3dSolver::lamp_budget() const {
  const Impl& m = *impl_;
  std::array<double, 5> local{}, sum{};
  for (PetscInt k = m.zs; k < m.zs + m.zm; ++k)
    for (PetscInt j = m.ys; j < m.ys + m.ym; ++j)
      for (PetscInt i = m.xs; i < m.xs + m.xm; ++i) {
        const auto o = static_cast<std::size_t>(m.oidx(i, j, k));
        local[m.is_window(k) ? 2 : 3] += m.lamp_src[o] * m.vol[o];
      }
  if (m.zs == 0) {
    for (std::size_t c = 0; c < m.col_irradiance.size(); ++c) {
      const double p = m.col_irradiance[c] * m.dx * m.dy;
      local[0] += p;
      local[1] += p * m.col_reflected[c];
      local[4] += p * m.col_transmitted[c];
    }
  }
  MPI_Allreduce(local.data(), sum.data(), 5, MPI_DOUBLE, MPI_SUM, m.comm);
  return {sum[0], sum[1], sum[2], sum[3], sum[4]};
}

}  // namespace sinter::thermal
