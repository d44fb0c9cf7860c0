#include "sinter/coupling/build_state.hpp"

#include <cmath>

#include "sinter/coupling/stages.hpp"

namespace sinter::coupling {

namespace {
template <class F>
void for_each_column(ColumnCells& c, F&& f) {
  f(c.thickness); f(c.body); f(c.layer); f(c.initial_packing); f(c.packing);
  f(c.tau); f(c.neck_ratio); f(c.temperature); f(c.peak_temperature);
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

void TemperatureHistory::append(double t, std::span<const double> T) {
  if (!times.empty() && t <= times.back()) {  // same instant reported twice: keep the latest
    std::copy(T.begin(), T.end(), temperatures.end() - static_cast<std::ptrdiff_t>(cells));
    return;
  }
  times.push_back(t);
  temperatures.insert(temperatures.end(), T.begin(), T.end());
}

}  // namespace sinter::coupling
