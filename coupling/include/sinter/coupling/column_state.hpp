#pragma once
// What the particle column (particle_column.hpp) carries from one layer to the next: the spheres, their
// necks and each layer's record. It is part of BuildState, so a build's checkpoint holds it and a resumed
// particle build continues bit for bit.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "sinter/sintering/neck_network.hpp"

namespace sinter::coupling {

struct ParticleColumnLayer {
  int index = 0;
  long particles = 0;               // fresh spheres of the layer
  double fill_packing = 0.0;        // of the gap as filled
  double settled_height = 0.0;      // m, the fresh spheres' top after settling (their highest sphere top)
  double settled_low = 0.0;         // m, and their bottom (lowest sphere bottom)
  double compaction_pressure = 0.0; // Pa, largest platform stress during the descent
  double final_pressure = 0.0;      // Pa, the platform stress after the relaxation
  double density_compressed = 0.0;  // solid fraction of the layer's band after compression
  double density_sintered = 0.0;    // after sintering
  double band_low = 0.0, band_high = 0.0;  // m, the band: the layer's sphere centres' lowest and highest
  double mean_neck_ratio = 0.0;     // over the layer's contacts, neck radius / a0
  // Of the layer's necks, the fraction past the pairwise law's early stage (x/a0 > 0.5): there neighbouring
  // necks impinge, which the law does not see, and the band's density can pass 1.
  double late_neck_fraction = 0.0;
  double coordination = 0.0;        // contacts per sphere of the layer
  double max_temperature = 0.0;     // K, hottest sphere of the layer during the cycle
  double degraded_mass_fraction = 0.0;  // of the layer's solid as placed, lost to thermal degradation so far
  double lift_off = 0.0;            // m, the layer's gap to the window after sintering
  long dem_steps = 0, sinter_steps = 0, solver_iterations = 0;
  double dem_seconds = 0.0, sinter_seconds = 0.0;  // wall time
  double peak_memory = 0.0;         // bytes, the process's peak resident memory by the end of the layer
};

// ParticleColumnLayer's members as one table (name, member, unit): summary.json's column.layers[],
// column_layers.csv and the checkpoint's /column/layers are written from it and read back through it.
struct ColumnLayerField {
  const char* name;
  std::variant<int ParticleColumnLayer::*, long ParticleColumnLayer::*, double ParticleColumnLayer::*> member;
  const char* unit;
};
const std::vector<ColumnLayerField>& column_layer_fields();
double column_layer_value(const ParticleColumnLayer& layer, const ColumnLayerField& field);
void set_column_layer_value(ParticleColumnLayer& layer, const ColumnLayerField& field, double value);

struct ColumnState {
  std::vector<double> x, y, z, radius, temperature;  // m, K; x and y in [0, width)
  std::vector<double> degraded;                      // per sphere, the fraction of its solid lost (0..1)
  std::vector<std::int32_t> layer;                   // 1-based
  std::vector<sintering::NeckContact> necks;
  std::vector<ParticleColumnLayer> layers;
  double platform_z = 0.0;  // m, the platform's face
  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty() && layers.empty(); }
  bool operator==(const ColumnState&) const;
};

}  // namespace sinter::coupling
