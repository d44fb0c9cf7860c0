#include "sinter/coupling/column_state.hpp"

namespace sinter::coupling {

const std::vector<ColumnLayerField>& column_layer_fields() {
  using L = ParticleColumnLayer;
  static const std::vector<ColumnLayerField> fields = {
      {"index", &L::index, "1"},
      {"particles", &L::particles, "1"},
      {"fill_packing", &L::fill_packing, "1"},
      {"settled_height", &L::settled_height, "m"},
      {"settled_low", &L::settled_low, "m"},
      {"compaction_pressure", &L::compaction_pressure, "Pa"},
      {"final_pressure", &L::final_pressure, "Pa"},
      {"density_compressed", &L::density_compressed, "1"},
      {"density_sintered", &L::density_sintered, "1"},
      {"band_low", &L::band_low, "m"},
      {"band_high", &L::band_high, "m"},
      {"mean_neck_ratio", &L::mean_neck_ratio, "1"},
      {"late_neck_fraction", &L::late_neck_fraction, "1"},
      {"coordination", &L::coordination, "1"},
      {"max_temperature", &L::max_temperature, "K"},
      {"degraded_mass_fraction", &L::degraded_mass_fraction, "1"},
      {"lift_off", &L::lift_off, "m"},
      {"dem_steps", &L::dem_steps, "1"},
      {"sinter_steps", &L::sinter_steps, "1"},
      {"solver_iterations", &L::solver_iterations, "1"},
      {"dem_seconds", &L::dem_seconds, "s"},
      {"sinter_seconds", &L::sinter_seconds, "s"},
      {"peak_memory", &L::peak_memory, "B"},
  };
  return fields;
}

double column_layer_value(const ParticleColumnLayer& layer, const ColumnLayerField& field) {
  return std::visit([&](auto m) { return static_cast<double>(layer.*m); }, field.member);
}

void set_column_layer_value(ParticleColumnLayer& layer, const ColumnLayerField& field, double value) {
  std::visit([&](auto m) { layer.*m = static_cast<std::remove_reference_t<decltype(layer.*m)>>(value); }, field.member);
}

bool ColumnState::operator==(const ColumnState& o) const {
  if (x != o.x || y != o.y || z != o.z || radius != o.radius || temperature != o.temperature || degraded != o.degraded || layer != o.layer ||
      platform_z != o.platform_z || necks.size() != o.necks.size() || layers.size() != o.layers.size())
    return false;
  for (std::size_t k = 0; k < necks.size(); ++k)
    if (necks[k].i != o.necks[k].i || necks[k].j != o.necks[k].j || necks[k].approach != o.necks[k].approach ||
        necks[k].neck_radius != o.necks[k].neck_radius)
      return false;
  for (std::size_t k = 0; k < layers.size(); ++k)
    for (const auto& f : column_layer_fields())
      if (column_layer_value(layers[k], f) != column_layer_value(o.layers[k], f)) return false;
  return true;
}

}  // namespace sinter::coupling
