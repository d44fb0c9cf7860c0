#pragma once
// The layer loop: a build is a sequence of layers, each passing through
// Deposition -> Compression -> Heating -> Sintering -> Rise, with the stage
// models chosen by name in the scene.
#include <memory>
#include <span>
#include <string>

#include "sinter/coupling/build_state.hpp"
#include "sinter/coupling/context.hpp"
#include "sinter/coupling/stages.hpp"

namespace sinter::coupling {

class ParticleColumn;  // particle_column.hpp

// Thermal degradation of every printed cell over one exposure's history (docs/models.md, "Thermal degradation"):
// the cell's degraded fraction w grows by the law, the lost solid leaves as gas, so the cell keeps its thickness
// and its packing falls by the solid lost, packing *= (1 - w1) / (1 - w0); the skeleton the sintering stage
// densifies (packing / (1 - w)) is unchanged. w is kept below 1 - kMinRemainingSolid so the skeleton stays
// defined. `exposure` is scratch (one entry per history column). Returns the solid volume per area lost, m.
inline constexpr double kMinRemainingSolid = 1e-12;
// `peaks`: the history's column_peaks() when the caller has them already (null: computed here).
double apply_thermal_degradation(ColumnCells& cells, const TemperatureHistory& history,
                                 const sintering::ThermalDegradation& law, std::vector<double>& exposure,
                                 const std::vector<double>* peaks = nullptr);
// The layer's degraded mass fraction: its cells' w weighted by their solid as compressed, h packing / (1 - w).
std::vector<double> layer_degraded_fractions(const ColumnCells& cells, int layers);

class BuildObserver {
public:
  virtual ~BuildObserver() = default;
  virtual void on_stage(const BuildState& /*state*/, int /*layer*/, const char* /*stage*/) {}
  // Called after each completed layer: the state is a consistent checkpoint.
  virtual void on_layer_done(const BuildState& /*state*/) {}
};

// What a run of a build will need, estimated before it starts from the scene alone (sinter run prints it and
// keeps it in summary.json's "estimate"). The temperature history of one layer's cycle dominates the memory.
struct RunEstimate {
  int layers = 0;
  double samples_per_layer = 0.0;  // temperature samples of one layer's cycle (cycle time / history_interval)
  double cells = 0.0;              // column cells at the end of the build
  double timeseries_rows = 0.0;    // over the whole build (output.interval)
  double memory_bytes = 0.0;       // peak: the history, the cells and the timeseries
  double disk_bytes = 0.0;         // the outputs at the end (timeseries.csv, the checkpoints, fields.h5)
};

class Build {
public:
  // Throws std::invalid_argument with the offending key on inconsistent input
  // (e.g. a powder whose material has no sintering data).
  // validate_only: as `sinter check` needs it, every model built and checked, nothing run (see
  // BuildContext::validate_only); such a Build must not run().
  Build(ParameterValues scene, ParameterValues materials, BuildInputs inputs = {}, bool validate_only = false);
  ~Build();

  BuildState initial_state() const;
  // Runs layers state.layers_done+1 .. total_layers().
  void run(BuildState& state, BuildObserver& observer);
  int total_layers() const { return layers_; }
  // A validating build whose deposition is known only by running it (a DEM deposition): the checks that
  // need the deposited bed (its printing region holds particles, no bin is empty) were not made.
  bool checks_need_run() const;
  const BuildContext& context() const { return ctx_; }
  double printing_area() const { return printing_area_; }
  const RunEstimate& estimate() const { return estimate_; }
  // The particle-scale column ([column] fidelity = "particles"); null for a continuum build.
  const ParticleColumn* particle_column() const { return column_.get(); }
  // [column] snapshot_every: the column is written after every this many layers (and the last); 0: never.
  int column_snapshot_every() const { return column_snapshot_every_; }

private:
  void run_layer(BuildState& state, BuildObserver& observer);
  RunEstimate estimate_run() const;
  void record(BuildState& state, const char* stage, double lamp_power, int layer) const;
  // A timeseries row at a thermal sample (its temperatures per column of `history`'s layout) with the part's
  // density as it stands (it changes only between the stages, not during the thermal cycle).
  void record(BuildState& state, const char* stage, double lamp_power, int layer, double time,
              std::span<const double> temperature, const TemperatureHistory* layout, double density_mean) const;

  BuildContext ctx_;
  int layers_ = 0;
  int cells_per_layer_ = 0;
  double printing_area_ = 0.0;
  double output_interval_ = 1.0;
  std::unique_ptr<DepositionModel> deposition_;
  std::unique_ptr<CompressionModel> compression_;
  std::unique_ptr<ThermalModel> thermal_;
  std::unique_ptr<SinteringModel> sintering_;
  std::unique_ptr<RiseModel> rise_;
  TemperatureHistory history_;  // reused across layers: no allocation once it has grown
  std::unique_ptr<sintering::ThermalDegradation> degradation_;  // null: the powder does not degrade
  std::vector<double> column_exposure_;  // per history column: the degradation law's integral of k dt
  std::vector<double> column_peak_;  // per history column: its hottest sample of the cycle
  RunEstimate estimate_;
  std::unique_ptr<ParticleColumn> column_;
  bool column_two_way_ = true;
  double column_sinter_interval_ = 0.0;  // s; 0: the thermal history's own samples
  int column_snapshot_every_ = 0;
  // The particle column's density into the layer cells (two-way coupling), from the window side up.
  void column_density_to_cells(BuildState& state) const;
};

}  // namespace sinter::coupling
