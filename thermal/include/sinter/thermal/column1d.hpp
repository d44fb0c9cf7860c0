#pragma once
// One-dimensional finite-volume heat conduction through a vertical column:
// the fused-silica window at the bottom, the powder layers above it (the fresh
// layer first, then the part), and the platform on top. The lamp shines from
// below. Integrated in time with SUNDIALS CVODE (BDF, banded Newton).
// All energies are per unit area of the column (J/m^2).
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "sinter/thermal/effective_conductivity.hpp"
#include "sinter/thermal/materials.hpp"

namespace sinter::thermal {

enum class ColumnBody : int { Window = 0, Powder = 1 };

struct ColumnCell {
  double thickness = 0.0;   // m, along z
  ColumnBody body = ColumnBody::Powder;
  double packing = 1.0;     // solid volume fraction (1 for the window)
};

// Heat exchange of an end face with its surroundings:
// q_out = h (T - T_env) + emissivity * sigma (T^4 - T_env^4)  [W/m^2]
struct FaceExchange {
  double h = 0.0;            // W/(m^2 K)
  double emissivity = 0.0;   // 0 disables radiation
  double T_env = 293.15;     // K
};

// How the lamp's irradiance is split. Fractions are of the irradiance that
// reaches the window's outer face.
struct LampSplit {
  double window_reflectance = 0.0;         // reflected at the window faces (lost)
  double window_absorbed_fraction = 0.0;   // absorbed in the glass (mid-IR tail), uniform in its volume
  double powder_absorptivity = 1.0;        // of what reaches the powder; the rest is reflected (lost)
  double particle_diameter = 80e-6;        // m, for the extinction coefficient
  double extinction_scale = 1.0;           // multiplies beta = 1.5 phi / ((1 - phi) d)
};

struct Column1DOptions {
  double rtol = 1e-6;
  double atol = 1e-6;        // K
  long max_steps = 100000;   // per segment
  double max_step = 0.0;     // s, 0 = unlimited
};

struct EnergyTally {        // J/m^2, accumulated over advance() calls
  double incident = 0.0;
  double reflected = 0.0;           // at the window and at the powder
  double absorbed_window = 0.0;
  double absorbed_powder = 0.0;
  double transmitted = 0.0;         // passed through the whole column into the platform
  double loss_bottom = 0.0;         // window outer face to the lamp chamber
  double loss_top = 0.0;            // top face to the platform
};

struct SolverStats {
  long steps = 0, rhs_evals = 0, newton_iters = 0, newton_failures = 0,
       error_test_failures = 0, jacobian_evals = 0;
  long linear_setups = 0;  // CVODE's linear-solver setups: band LU factorisations of I - gamma J
};

struct ColumnMaterials {
  SolidProperties window;
  SolidProperties powder_solid;
  GasProperties gas;
  std::shared_ptr<const EffectiveConductivityModel> bed_conductivity;
};

class Column1D {
public:
  // cells[0] touches the lamp-side face; cells.back() touches the platform.
  Column1D(std::vector<ColumnCell> cells, ColumnMaterials materials, FaceExchange bottom,
           FaceExchange top, LampSplit lamp, Column1DOptions options = {});
  ~Column1D();
  Column1D(const Column1D&) = delete;
  Column1D& operator=(const Column1D&) = delete;

  using Observer = std::function<void(double t, std::span<const double> T)>;

  // Advance T (size = cells) from t0 to t1 under a constant incident irradiance
  // [W/m^2] (0 = lamp off). Segment ends are integration boundaries. The
  // observer is called at t0 + k*sample_dt and at t1 (sample_dt <= 0: only t1).
  // Throws std::runtime_error with CVODE's diagnosis if integration fails.
  void advance(std::span<double> T, double t0, double t1, double irradiance, double sample_dt,
               const Observer& observer);

  // Heat stored in the column relative to T_ref, J/m^2 (exact integral of rho c_p dT).
  double stored_heat(std::span<const double> T, double T_ref = 273.15) const;

  // Absorbed source density of each cell per unit incident irradiance (1/m):
  // q_cell [W/m^3] = irradiance * source_profile()[i]. Fixed by the packing.
  std::span<const double> source_profile() const;

  const EnergyTally& energy() const { return tally_; }
  const SolverStats& stats() const { return stats_; }
  std::span<const ColumnCell> cells() const { return cells_; }

  // Cell properties at temperature T (for tests and output).
  double conductivity(std::size_t cell, double T) const;
  double heat_capacity(std::size_t cell, double T) const;  // J/(m^3 K)

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<ColumnCell> cells_;
  EnergyTally tally_;
  SolverStats stats_;
};

}  // namespace sinter::thermal
