#pragma once
// Local packing fraction of every particle from a Voronoi tessellation
// (voro++, radical/Laguerre cells, which are the plain Voronoi cells for equal
// spheres): phi_i = particle volume / cell volume (Schaller et al. 2015, the
// paper's analysis). The container's walls are given to voro++, so every cell
// is bounded; cells with a face on a wall are "cut by a boundary" and, as in
// the paper, discarded unless asked for.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "sinter/granular/particle_store.hpp"

namespace sinter::granular {

struct VoronoiContainer {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // box, m; must hold every particle centre
  struct Cylinder { double cx, cy, radius; };   // z-aligned, particles inside
  std::optional<Cylinder> cylinder;
  // The printer's inner cylinder: a solid z-aligned cylinder of `radius`
  // whose base (the printing platform) is at height z; particles are outside
  // it (below the platform or around it). Given to voro++ as a wall, so cells
  // under the platform end at the platform instead of reaching into the
  // empty cylinder.
  struct Platform { double cx, cy, radius, z; };
  std::optional<Platform> platform;
  // Keep cells whose only wall faces are the layer's own boundaries, the box
  // bottom (the window) and the platform: the printed layer is bounded by them
  // and the void against them is the layer's porosity. Other wall cells are
  // still discarded.
  bool keep_layer_boundary_cells = false;
  bool keep_wall_cells = false;  // keep cells with a face on a wall or the box (default: discard them)
  // A cell reaching farther than this many radii from its centre has no
  // neighbour on some side: it borders empty space (a free surface, the void
  // under a raised platform that voro++ does not know as a wall) and its
  // volume means nothing. Such "open" cells are discarded. 0: keep them.
  double max_reach = 0.0;
};

struct LocalPacking {
  std::vector<double> phi;            // per particle; NaN where discarded
  std::vector<double> cell_volume;    // m^3 per particle; NaN where no cell was computed
  std::vector<std::uint8_t> on_wall;  // 1: the cell has a face on a wall
  std::size_t discarded = 0;          // cells on a wall (when not kept) or not computed
  std::size_t not_computed = 0;       // voro++ found no cell (a centre outside the container)
  std::size_t open = 0;               // discarded because the cell reaches beyond max_reach (not on a wall)
  double total_cell_volume = 0.0;     // m^3, sum of every computed cell (= the container's volume)
};

// Throws std::invalid_argument for an empty or inconsistent container.
LocalPacking local_packing_fractions(const ParticleStore& p, const VoronoiContainer& c);

// The paper's printing region: a disc of `radius` about the axis (cx, cy),
// from `z_bottom` up to `z_bottom + height` (particle centres).
struct PrintingRegion {
  double cx = 0, cy = 0, z_bottom = 0, radius = 0, height = 0;
};

struct PackingStats {
  std::size_t particles = 0;  // centres in the region
  std::size_t used = 0;       // with a valid (kept) cell
  double mean = 0.0, std = 0.0;
  double solid_volume = 0.0;  // m^3, volume of the particles whose centres are in the region
};

PackingStats region_stats(const ParticleStore& p, const LocalPacking& lp, const PrintingRegion& r);

// <phi> per concentric ring of the region's slab [z_bottom, z_bottom + height]:
// ring k holds centres with k w <= r < (k+1) w, out to r_max.
std::vector<PackingStats> ring_stats(const ParticleStore& p, const LocalPacking& lp, const PrintingRegion& slab,
                                     double ring_width, double r_max);

}  // namespace sinter::granular
