#pragma once
// The paper's packing analysis of one particle configuration, as `sinter
// analyze` and the per-move analysis of `sinter dem` run it: Voronoi local
// packing fractions (voronoi_packing.hpp), then <phi> and its spread in the
// printing region and per concentric ring of the bottom layer, beside the
// region's plain solid fraction (solid volume of the centres inside / region
// volume), which is 0 for an empty region where <phi> has no cells to average.
#include <vector>

#include "sinter/granular/particle_store.hpp"
#include "sinter/granular/voronoi_packing.hpp"

namespace sinter::granular {

struct PackingAnalysisSpec {
  VoronoiContainer container;  // a box with hi <= lo along an axis is taken from the particles' extent
  PrintingRegion region;       // m
  double ring_width = 0.004;   // m (2 d for d = 2 mm)
  double ring_max = 0.040;     // m (20 d)
};

struct RingReport {
  double r_inner = 0.0, r_outer = 0.0;  // m
  PackingStats stats;
  double solid_fraction = 0.0;          // solid volume / ring volume (ring of the region's slab)
};

struct PackingReport {
  PackingStats region;
  double region_volume = 0.0;           // m^3
  double solid_fraction = 0.0;          // region.solid_volume / region_volume
  std::vector<RingReport> rings;
  std::size_t particles = 0, discarded = 0, on_wall = 0, open = 0, not_computed = 0;
  VoronoiContainer container;           // as resolved
};

// Throws std::invalid_argument for an empty configuration or a region or
// ring width that is not positive.
PackingReport analyse_packing(const ParticleStore& p, const PackingAnalysisSpec& spec, LocalPacking* cells = nullptr);

}  // namespace sinter::granular
