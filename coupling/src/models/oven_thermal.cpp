#include "oven_thermal.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sinter::coupling {

ModelDescription OvenThermal::description() {
  return {"oven",
          "Prescribed uniform temperature: the part follows an oven set point with a first-order lag, then cools "
          "to ambient (the paper's oven reference; no heat solve, no energy balance).",
          {number("temperature", 473.15, "K", "oven set point").above(0.0),
           number("hold_time", 3600.0, "s", "time in the oven").at_least(0.0),
           number("cooling_time", 1800.0, "s", "time to cool after the hold").at_least(0.0),
           number("ambient_temperature", 298.15, "K", "temperature the part cools towards").above(0.0),
           number("lag", 0.0, "s", "first-order time constant of the part's temperature (0: follows at once)")
               .at_least(0.0),
           number("history_interval", 5.0, "s", "temperature sampling interval handed to the sintering stage")
               .above(0.0)}};
}

OvenThermal::OvenThermal(const ParameterView& p, const BuildContext&)
    : oven_(p.number("temperature")), ambient_(p.number("ambient_temperature")), hold_(p.number("hold_time")),
      cooling_(p.number("cooling_time")), lag_(p.number("lag")), dt_(p.number("history_interval")) {}

ThermalCycleResult OvenThermal::run_cycle(BuildState& state, TemperatureHistory& history,
                                          const std::function<void(const ThermalSample&)>& on_sample) {
  std::vector<double>& T = state.cells.temperature;
  history.clear(T.size());
  const double t0 = state.time;
  if (lag_ == 0.0) std::fill(T.begin(), T.end(), oven_);  // follows at once: at the set point from the start
  history.append(t0, T);
  // Relaxation towards `target` from `from` after `elapsed` seconds.
  const auto relax = [&](double from, double target, double elapsed) {
    return lag_ > 0.0 ? target + (from - target) * std::exp(-elapsed / lag_) : target;
  };
  const auto segment = [&](double duration, bool heating) {
    if (duration <= 0.0) return;
    const std::vector<double> from = T;
    const double begin = history.times.back();
    const auto n = static_cast<long>(std::ceil(duration / dt_ - 1e-9));
    for (long k = 1; k <= n; ++k) {
      const double elapsed = std::min(duration, static_cast<double>(k) * dt_);
      for (std::size_t i = 0; i < T.size(); ++i) T[i] = relax(from[i], heating ? oven_ : ambient_, elapsed);
      history.append(begin + elapsed, T);
      if (on_sample) on_sample(ThermalSample{begin + elapsed, heating, T});
    }
  };
  segment(hold_, true);
  segment(cooling_, false);
  return {};
}

}  // namespace sinter::coupling
