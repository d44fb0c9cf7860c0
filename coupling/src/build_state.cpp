#include "sinter/coupling/build_state.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "sinter/coupling/stages.hpp"

namespace sinter::coupling {

const std::vector<LayerField>& layer_fields() {
  using L = LayerResult;
  static const std::vector<LayerField> f = {
      {"index", &L::index, "1"},
      {"density_mean", &L::density_mean, "1"},
      {"density_std", &L::density_std, "1"},
      {"packing_deposited", &L::packing_deposited, "1"},
      {"packing_compressed", &L::packing_compressed, "1"},
      {"thickness_deposited", &L::thickness_deposited, "m", false},
      {"escaped_solid_fraction", &L::escaped_solid_fraction, "1"},
      {"compaction_pressure", &L::compaction_pressure, "Pa", false},
      {"max_temperature", &L::max_temperature, "K"},
      {"max_window_temperature", &L::max_window_temperature, "K"},
      {"max_cell_temperature", &L::max_cell_temperature, "K", false},
      {"sintered_depth", &L::sintered_depth, "m"},
      {"heated_depth", &L::heated_depth, "m", false},
      {"overheated_thickness", &L::overheated_thickness, "m"},
      {"degraded_mass_fraction", &L::degraded_mass_fraction, "1", false},
      {"sintering_shrinkage", &L::sintering_shrinkage, "m"},
      {"applied_pressure", &L::applied_pressure, "Pa"},
      {"part_height", &L::part_height, "m"},
      {"absorbed_powder", &L::absorbed_powder, "J/m^2"},
      {"absorbed_window", &L::absorbed_window, "J/m^2"},
      {"boundary_losses", &L::boundary_losses, "J/m^2"},
      {"stored_heat_change", &L::stored_heat_change, "J/m^2"},
      {"lamp_incident", &L::lamp_incident, "J/m^2"},
      {"lamp_reflected", &L::lamp_reflected, "J/m^2"},
      {"lamp_transmitted", &L::lamp_transmitted, "J/m^2"},
      {"energy_residual", &L::energy_residual, "1"},
      {"solver_steps", &L::solver_steps, "1"},
  };
  return f;
}

double layer_value(const LayerResult& l, const LayerField& f) {
  return std::visit([&](auto m) { return static_cast<double>(l.*m); }, f.member);
}

void set_layer_value(LayerResult& l, const LayerField& f, double v) {
  std::visit([&](auto m) { l.*m = static_cast<std::remove_reference_t<decltype(l.*m)>>(v); }, f.member);
}

namespace {
template <class F>
void for_each_column(ColumnCells& c, F&& f) {
  f(c.thickness); f(c.body); f(c.layer); f(c.initial_packing); f(c.packing);
  f(c.tau); f(c.neck_ratio); f(c.temperature); f(c.peak_temperature); f(c.degraded);
}
}  // namespace

void ColumnCells::insert_cells(std::size_t at, std::size_t n) {
  for_each_column(*this, [&](auto& v) { v.insert(v.begin() + static_cast<std::ptrdiff_t>(at), n, {}); });
}

void ColumnCells::resize(std::size_t n) {
  for_each_column(*this, [&](auto& v) { v.resize(n); });
}

DensityStats density_stats(const ColumnCells& c, int first_layer, int last_layer) {
  DensityStats s;
  double w = 0.0, m = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.body[i] != static_cast<std::int32_t>(CellBody::Layer)) continue;
    if (c.layer[i] < first_layer || c.layer[i] > last_layer) continue;
    w += c.thickness[i];
    m += c.thickness[i] * c.packing[i];
  }
  if (w <= 0.0) return s;
  s.mean = m / w;
  s.thickness = w;
  double var = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.body[i] != static_cast<std::int32_t>(CellBody::Layer)) continue;
    if (c.layer[i] < first_layer || c.layer[i] > last_layer) continue;
    var += c.thickness[i] * (c.packing[i] - s.mean) * (c.packing[i] - s.mean);
  }
  s.std = std::sqrt(var / w);
  return s;
}

std::vector<DensityStats> layer_density_stats(const ColumnCells& c, int layers) {
  std::vector<DensityStats> s(static_cast<std::size_t>(std::max(0, layers)));
  std::vector<double> w(s.size(), 0.0), m(s.size(), 0.0), var(s.size(), 0.0);
  const auto of = [&](std::size_t i) -> long {
    if (c.body[i] != static_cast<std::int32_t>(CellBody::Layer) || c.layer[i] < 1 || c.layer[i] > layers) return -1;
    return c.layer[i] - 1;
  };
  for (std::size_t i = 0; i < c.size(); ++i)
    if (const long l = of(i); l >= 0) {
      w[static_cast<std::size_t>(l)] += c.thickness[i];
      m[static_cast<std::size_t>(l)] += c.thickness[i] * c.packing[i];
    }
  for (std::size_t l = 0; l < s.size(); ++l)
    if (w[l] > 0.0) {
      s[l].mean = m[l] / w[l];
      s[l].thickness = w[l];
    }
  for (std::size_t i = 0; i < c.size(); ++i)
    if (const long l = of(i); l >= 0 && w[static_cast<std::size_t>(l)] > 0.0) {
      const double d = c.packing[i] - s[static_cast<std::size_t>(l)].mean;
      var[static_cast<std::size_t>(l)] += c.thickness[i] * d * d;
    }
  for (std::size_t l = 0; l < s.size(); ++l)
    if (w[l] > 0.0) s[l].std = std::sqrt(var[l] / w[l]);
  return s;
}

void TemperatureHistory::clear_grouped(std::size_t n_cells, const std::vector<std::size_t>& first) {
  clear(n_cells);
  group_first = first;
  column_of.resize(n_cells);
  for (std::size_t k = 0; k + 1 < first.size(); ++k)
    for (std::size_t i = first[k]; i < first[k + 1]; ++i) column_of[i] = static_cast<std::uint32_t>(k);
}

void TemperatureHistory::append(double t, std::span<const double> T) {
  if (!times.empty() && t <= times.back()) {  // same instant reported twice: keep the latest
    std::copy(T.begin(), T.end(), temperatures.end() - static_cast<std::ptrdiff_t>(columns()));
    return;
  }
  times.push_back(t);
  temperatures.insert(temperatures.end(), T.begin(), T.end());
}

}  // namespace sinter::coupling
