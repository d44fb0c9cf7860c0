#pragma once
#include <algorithm>
// The five stages every layer passes through, each an interface whose
// implementations are chosen by name in the scene (registry.hpp):
//   Deposition -> Compression -> Heating -> Sintering -> Rise.
#include <cstdint>
#include <functional>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sinter/coupling/build_state.hpp"

namespace sinter::coupling {

// What a particle deposition (deposition.model = "dem" or "library") knows
// about one cell of the fresh layer: the DEM bin it was coarse-grained from.
struct DepositedCellStats {
  std::int64_t particles = 0;   // particle centres in the cell's DEM bin
  std::int64_t used = 0;        // of those, with a Voronoi cell off the walls
  double local_mean = 0.0;      // mean local packing V_i / vol(C_i) of the used particles
  double local_std = 0.0;       // its standard deviation
  double coverage = 0.0;        // tessellated volume / bin volume (1: the bin was fully inside the DEM container)
};

// A freshly deposited layer, before compression.
struct FreshLayer {
  double thickness = 0.0;     // m
  double packing = 0.0;       // solid fraction (the mean over the layer's cells when a profile is given)
  double temperature = 0.0;   // K
  std::string powder_kind;    // "SS", "RS", ...
  // Packing of each of the layer's cells (build.cells_per_layer, equal thickness), from the window side up;
  // empty: every cell at `packing`. With a profile, `packing` is its mean, so packing * thickness is the solid.
  std::vector<double> packing_profile;
  std::vector<DepositedCellStats> cell_stats;  // per cell, beside a profile (may be empty)
};

struct CompressedLayer {
  double thickness = 0.0;
  double packing = 0.0;                 // mean over the cells when a profile is given
  double escaped_solid_fraction = 0.0;  // of the deposited solid volume
  double compaction_pressure = 0.0;     // Pa, the bed's pressure at the end of the compression (0: not modelled)
  double temperature = 0.0;
  std::vector<double> packing_profile;  // per cell, window side up; empty: uniform at `packing`
};

// Temperatures of all cells sampled during a layer's thermal cycle; the
// sintering stage integrates its kinetics over these samples. A sample holds
// one temperature per column: per cell, or (a coarsened deep part,
// column1d's coarsen_depth) per group of consecutive cells that share one.
struct TemperatureHistory {
  std::size_t cells = 0;
  std::vector<std::size_t> group_first;  // empty: a column per cell; else column k is cells [first[k], first[k + 1])
  std::vector<std::uint32_t> column_of;  // cell -> column (empty: the identity)
  std::vector<double> times;
  std::vector<double> temperatures;   // row-major: times.size() x columns()
  void clear(std::size_t n_cells) {
    cells = n_cells;
    group_first.clear();
    column_of.clear();
    times.clear();
    temperatures.clear();
  }
  void clear_grouped(std::size_t n_cells, const std::vector<std::size_t>& first);
  void append(double t, std::span<const double> T);  // T: one value per column
  std::size_t columns() const { return group_first.empty() ? cells : group_first.size() - 1; }
  // Each column's hottest sample (empty for an empty history).
  std::vector<double> column_peaks() const {
    if (times.empty()) return {};
    std::vector<double> peak(row(0).begin(), row(0).end());
    for (std::size_t k = 1; k < times.size(); ++k) {
      const auto r = row(k);
      for (std::size_t j = 0; j < peak.size(); ++j) peak[j] = std::max(peak[j], r[j]);
    }
    return peak;
  }
  std::size_t column(std::size_t cell) const { return column_of.empty() ? cell : column_of[cell]; }
  std::span<const double> row(std::size_t k) const { return {temperatures.data() + k * columns(), columns()}; }
};

// Called by the thermal stage at every history sample, for the timeseries. `temperature` has one value per
// column of the history being filled (per cell unless the model grouped them).
struct ThermalSample {
  double time;
  bool lamp_on;
  std::span<const double> temperature;
};

struct ThermalCycleResult {
  double absorbed_powder = 0.0, absorbed_window = 0.0, boundary_losses = 0.0, stored_heat_change = 0.0;
  // Where the lamp's radiation went over the exposure, J/m^2 (absorbed_* above are the other two parts).
  double lamp_incident = 0.0, lamp_reflected = 0.0, lamp_transmitted = 0.0;
  // K, the hottest powder cell of a solver that resolves more than the rows it hands on (fv3d: the 3-D peak,
  // under a hot zone); 0 = the rows are the cells (column1d), and the layer's max_temperature is it.
  double max_powder_cell_temperature = 0.0;
  long steps = 0, rhs_evals = 0, newton_iters = 0, linear_iters = 0, failures = 0;
  long jacobian_evals = 0, linear_setups = 0;  // linear setups: factorisations (band) or preconditioner setups (KSP)
  std::string linear_solver;  // what solved Newton's linear systems ("PETSc KSP cg + PC bjacobi")
};

class DepositionModel {
public:
  virtual ~DepositionModel() = default;
  virtual FreshLayer deposit(const BuildState& state, int layer_index) = 0;
  // True when the layer is known only by running something expensive that a validating build
  // (BuildContext::validate_only) skips: its deposit() then gives the layer's geometry only (thickness,
  // temperature; packing NaN), for the compression's check of the descent against the thickness.
  virtual bool deposits_only_when_run() const { return false; }
};

class CompressionModel {
public:
  virtual ~CompressionModel() = default;
  virtual CompressedLayer compress(const FreshLayer& layer) = 0;
};

class ThermalModel {
public:
  virtual ~ThermalModel() = default;
  // One exposure: lamp on for the sintering time, then off until the next
  // layer. Updates state.cells.temperature, fills history, reports samples.
  virtual ThermalCycleResult run_cycle(BuildState& state, TemperatureHistory& history,
                                       const std::function<void(const ThermalSample&)>& on_sample) = 0;
  virtual double lamp_on_time() const = 0;
  virtual double cycle_time() const = 0;
  virtual double lamp_power() const = 0;
  // s between the temperature samples handed to the sintering stage (the history's size: cycle_time() / it).
  virtual double history_interval() const = 0;
  // A model with lateral resolution records, beside the history, the temperatures of the lateral column at
  // (x, y) (m from the printing area's centre), as the particle column samples them. False: it has none (its
  // history is already the column's); the position must lie in its grid (else std::invalid_argument).
  virtual bool set_probe(double /*x*/, double /*y*/) { return false; }
  // The last cycle's probe history (same times as the history), or null without a probe.
  virtual const TemperatureHistory* probe_history() const { return nullptr; }
};

// What the sintering stage reports of one exposure.
struct SinteringResult {
  bool loaded = false;        // the platform pressed the layer (and followed its shrinkage)
  double max_pressure = 0.0;  // Pa, largest applied pressure
};

class SinteringModel {
public:
  virtual ~SinteringModel() = default;
  // Advance every powder cell's sintering state over the history and update
  // packing, neck ratio and (mass-conserving) thickness.
  virtual SinteringResult sinter(BuildState& state, const TemperatureHistory& history) = 0;
};

class RiseModel {
public:
  virtual ~RiseModel() = default;
  virtual void rise(BuildState& state, const CompressedLayer& layer) = 0;
};

}  // namespace sinter::coupling
