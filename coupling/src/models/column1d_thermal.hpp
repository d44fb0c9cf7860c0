#pragma once
#include <memory>

#include "sinter/coupling/context.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/stages.hpp"
#include "sinter/thermal/column1d.hpp"

namespace sinter::coupling {

// thermal.model = "column1d": conduction through window, fresh layer and part
// along the column under the lamp's mean irradiance (thermal::Column1D).
class Column1DThermal final : public ThermalModel {
public:
  Column1DThermal(const ParameterView& p, const BuildContext& ctx);
  ThermalCycleResult run_cycle(BuildState& state, TemperatureHistory& history,
                               const std::function<void(const ThermalSample&)>& on_sample) override;
  double lamp_on_time() const override { return on_time_; }
  double cycle_time() const override { return on_time_ + off_time_; }
  double lamp_power() const override { return power_; }
  double history_interval() const override { return history_dt_; }
  static ModelDescription description();

private:
  thermal::ColumnMaterials materials_;
  thermal::FaceExchange bottom_, top_;
  thermal::LampSplit split_;
  thermal::Column1DOptions options_;
  double power_, irradiance_, on_time_, off_time_, history_dt_;
  double coarsen_depth_ = 0.0, coarsen_growth_ = 0.5, coarsen_tolerance_ = 1e-3;
  std::vector<double> grouped_;  // the thermal cells' temperatures when coarsened
};

}  // namespace sinter::coupling
