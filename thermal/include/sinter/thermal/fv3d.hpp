#pragma once
// Three-dimensional finite-volume heat conduction through the fused-silica window
// and the powder/part above it, on a structured PETSc DMDA, integrated with
// SUNDIALS CVODE (BDF) on SUNDIALS' PETSc N_Vector, Newton with an assembled
// 7-point Jacobian solved by a PETSc KSP (default CG + block-Jacobi ILU). MPI-parallel over
// PETSC_COMM_WORLD: every public call is collective unless stated otherwise.
//
// Geometry: x, y lateral (uniform spacing, the footprint centred on the lamp map's
// origin), z vertical from the lamp-side face of the window (z = 0) up to the
// platform, graded by explicit cell thicknesses so a build's layer stack maps onto
// the z rows. The lamp shines from below (z < 0) into the window. PETSc must be
// initialised (sinter::thermal::PetscSession) before a solver is constructed.
// Energies are in J (not per area), powers in W.
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sinter/thermal/column1d.hpp"
#include "sinter/thermal/lamp_irradiance_map.hpp"

namespace sinter::thermal {

struct Fv3dGrid {
  int nx = 1, ny = 1;                 // cells along x and y (1 allowed)
  double width = 0.065;               // m, extent along x
  double depth = 0.065;               // m, extent along y
  std::vector<double> dz;             // m, z-row thicknesses from the lamp side up (nz = dz.size())
  std::vector<ColumnBody> body;       // per z row; window rows must precede powder rows
  // Solid volume fraction: either per z row (size nz) or per cell (size nx*ny*nz,
  // index i + nx*(j + ny*k)). Ignored (1) in window rows.
  std::vector<double> packing;
  std::size_t nz() const { return dz.size(); }
  std::size_t cells() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * dz.size(); }
};

// Exchange at the outer faces: bottom = the window's lamp-side face, top = the
// platform side, lateral = the four side faces (h = emissivity = 0: adiabatic;
// a contact conductance to the aluminium container is an h with T_env = its temperature).
struct Fv3dBoundaries {
  FaceExchange bottom, top, lateral;
};

struct Fv3dOptions {
  double rtol = 1e-6;
  double atol = 1e-6;          // K
  long max_steps = 100000;     // per advance() call
  double max_step = 0.0;       // s, 0 = unlimited
  // Linear solver defaults; PETSc options (-ksp_type, -pc_type, -ksp_rtol, ...) override them.
  // Default CG + block Jacobi with ILU(0) per rank (for these M-matrices a symmetric
  // preconditioner): robust at any conductivity contrast. -pc_type hypre (BoomerAMG)
  // needs fewer iterations on large grids; -pc_type gamg needs
  // -pc_gamg_use_sa_esteig 0 -mg_levels_ksp_chebyshev_esteig 0,0.1,0,1.2 at high contrast
  // (its default Chebyshev eigenvalue estimate makes the preconditioner indefinite there).
  std::string ksp_type = "cg";
  std::string pc_type = "bjacobi";
  double ksp_rtol = 1e-8;      // relative to the right-hand side of each Newton correction
  int ksp_max_it = 1000;
  long jacobian_max_age = 20;  // steps between Jacobian evaluations (also re-evaluated on Newton failure)
  bool this_rank_only = false; // solve on PETSC_COMM_SELF instead of PETSC_COMM_WORLD (a serial reference)
};

// Throws std::invalid_argument unless PETSc knows ksp_type as a Krylov method and pc_type as a
// preconditioner (a scene's names are checked before any layer is built, not when the first solver is).
// Starts PETSc if it is not running.
void check_linear_solver_types(const std::string& ksp_type, const std::string& pc_type);

struct Fv3dEnergy {          // J, accumulated over advance() calls
  double incident = 0.0;             // lamp power onto the footprint x time
  double reflected = 0.0;            // at the window faces and by the powder
  double absorbed_window = 0.0;
  double absorbed_powder = 0.0;
  double transmitted = 0.0;          // through the whole stack (lost)
  double volumetric = 0.0;           // extra volumetric source (tests)
  double loss_bottom = 0.0, loss_top = 0.0, loss_lateral = 0.0;
  double absorbed() const { return absorbed_window + absorbed_powder + volumetric; }
  double losses() const { return loss_bottom + loss_top + loss_lateral; }
};

struct Fv3dStats {
  long steps = 0, rhs_evals = 0, newton_iters = 0, newton_failures = 0, error_test_failures = 0,
       jacobian_evals = 0, preconditioner_setups = 0, linear_iters = 0, linear_failures = 0;
};

// Where the lamp's power goes, W (at lamp_scale 1), summed over the footprint.
struct Fv3dLampBudget {
  double incident = 0.0, reflected = 0.0, absorbed_window = 0.0, absorbed_powder = 0.0, transmitted = 0.0;
};

class Fv3dSolver {
public:
  Fv3dSolver(Fv3dGrid grid, ColumnMaterials materials, Fv3dBoundaries boundaries, LampSplit lamp,
             Fv3dOptions options = {});
  ~Fv3dSolver();
  Fv3dSolver(const Fv3dSolver&) = delete;
  Fv3dSolver& operator=(const Fv3dSolver&) = delete;

  // Incident irradiance at the window's outer face: the map's mean over each
  // column's footprint rectangle (the grid is centred on the map's origin).
  void set_lamp(const LampIrradianceMap& map);
  // The same from explicit per-column values (W/m^2, index i + nx*j, size nx*ny).
  void set_irradiance(std::span<const double> per_column);
  // An extra volumetric source, W/m^3 (the mean over the cell box [x0,x1]x[y0,y1]x[z0,z1]).
  using CellSource = std::function<double(double x0, double x1, double y0, double y1, double z0, double z1)>;
  void set_volumetric_source(const CellSource& source);

  void set_temperature_rows(std::span<const double> per_row);                     // K, size nz
  void set_temperature(const std::function<double(double x, double y, double z)>& at_centre);

  // Advance from t0 to t1 with the lamp at lamp_scale x the set irradiance (0 = off).
  // Segment ends are integration boundaries (CVODE is re-initialised). The observer
  // is called (on every rank) at t0 + k*sample_dt and at t1 (sample_dt <= 0: only t1).
  using Observer = std::function<void(double t)>;
  void advance(double t0, double t1, double lamp_scale, double sample_dt, const Observer& observer);

  std::vector<double> row_means() const;       // K, lateral mean of each z row (every rank)
  std::vector<double> column_profile(int i, int j) const;  // K, the z rows of lateral cell (i, j) (every rank)
  std::vector<double> gather() const;          // K, every cell, index i + nx*(j + ny*k) (every rank)
  double max_temperature() const;
  // K, the hottest cell of the z rows k with in_row[k] != 0 (size nz; every rank): a local maximum and one
  // MPI_MAX reduction, no gather.
  double max_temperature(std::span<const char> in_row) const;
  double stored_heat(double T_ref = 273.15) const;  // J, exact integral of rho c_p dT
  Fv3dLampBudget lamp_budget() const;
  const Fv3dEnergy& energy() const { return energy_; }
  const Fv3dStats& stats() const { return stats_; }
  // The Krylov method and preconditioner in use, as PETSc reports them after the options
  // (PETSC_OPTIONS="-ksp_type ..." overrides the scene): "PETSc KSP cg + PC bjacobi".
  std::string linear_solver() const;
  const Fv3dGrid& grid() const { return grid_; }
  double footprint_area() const { return grid_.width * grid_.depth; }
  int ranks() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Fv3dGrid grid_;
  Fv3dEnergy energy_;
  Fv3dStats stats_;
};

}  // namespace sinter::thermal
