#pragma once
#include <memory>

#include "sinter/coupling/context.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/stages.hpp"
#include "sinter/thermal/fv3d.hpp"
#include "sinter/thermal/lamp_irradiance_map.hpp"

namespace sinter::coupling {

// thermal.model = "fv3d": 3D conduction (thermal::Fv3dSolver) over the printing
// area under the lamp's irradiance map. Its z rows are the build's stack cells
// (window, layers, substrate). Hand-off (current limitation): the stage
// interface carries one temperature per stack cell, so each cycle starts from
// the stack's (laterally uniform) temperatures and writes back the lateral MEAN
// of every row to state.cells.temperature and the history; sintering is per row
// until the pipeline carries lateral fields.
class Fv3dThermal final : public ThermalModel {
public:
  Fv3dThermal(const ParameterView& p, const BuildContext& ctx);
  ThermalCycleResult run_cycle(BuildState& state, TemperatureHistory& history,
                               const std::function<void(const ThermalSample&)>& on_sample) override;
  double lamp_on_time() const override { return on_time_; }
  double cycle_time() const override { return on_time_ + off_time_; }
  double lamp_power() const override { return power_; }
  double history_interval() const override { return history_dt_; }
  bool set_probe(double x, double y) override;
  const TemperatureHistory* probe_history() const override { return probe_ ? &probe_history_ : nullptr; }
  static ModelDescription description();

  // The last cycle's lamp split (W on the footprint at lamp on) and solver statistics.
  const thermal::Fv3dLampBudget& last_lamp_budget() const { return budget_; }
  const thermal::Fv3dStats& last_stats() const { return stats_; }

private:
  thermal::ColumnMaterials materials_;
  thermal::Fv3dBoundaries boundaries_;
  thermal::LampSplit split_;
  thermal::Fv3dOptions options_;
  std::shared_ptr<const thermal::LampIrradianceMap> map_;
  int nx_ = 1, ny_ = 1;
  double width_ = 0.0, depth_ = 0.0;
  double power_, on_time_, off_time_, history_dt_;
  thermal::Fv3dLampBudget budget_;
  thermal::Fv3dStats stats_;
  bool probe_ = false;
  int probe_i_ = 0, probe_j_ = 0;  // the lateral cell holding the probe
  TemperatureHistory probe_history_;
};

}  // namespace sinter::coupling
