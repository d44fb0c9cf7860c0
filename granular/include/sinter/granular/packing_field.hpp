#pragma once
// Coarse-grained packing fraction of a particle bed on the z-bins of a
// disc-shaped region, from the radical Voronoi tessellation (voro++). Every
// particle's solid volume V_i is spread uniformly over its cell C_i, so
//
//   phi_b = sum_i V_i vol(C_i ∩ B_b) / vol(C_i) / vol(B_b)
//
// where B_b is bin b (a slab of the region). Because the cells tile the
// container, this conserves solid volume exactly (sum_b phi_b vol(B_b) equals
// the particles' volume apportioned to the region by their cells) and it is
// exact for a uniform packing: if every V_i/vol(C_i) = phi, phi_b = phi for any
// bin shape. The disc is clipped as a regular polygon of the same area
// (`polygon_sides` planes), the bins by z planes, each with voro++'s
// voronoicell::plane(). With a container cylinder every cell is first clipped
// to that cylinder's polygon as well (voro++ bounds a cell at a cylinder wall by
// one tangent plane, so wall cells reach beyond it), so the cells tile the
// container and a region as wide as it holds all the solid.
#include <cstddef>
#include <vector>

#include "sinter/granular/particle_store.hpp"
#include "sinter/granular/voronoi_packing.hpp"

namespace sinter::granular {

struct PackingFieldRegion {
  double cx = 0.0, cy = 0.0;  // m, the disc's axis
  double z_bottom = 0.0;      // m
  double radius = 0.0;        // m
  double height = 0.0;        // m
  std::size_t bins = 1;       // equal slabs from z_bottom up
  int polygon_sides = 256;    // the disc as an equal-area regular polygon
};

struct PackingBin {
  double z_lo = 0.0, z_hi = 0.0;   // m
  double volume = 0.0;             // m^3, pi R^2 (z_hi - z_lo)
  double phi = 0.0;                // coarse-grained packing fraction
  double solid_volume = 0.0;       // m^3, phi * volume
  double tessellated_volume = 0.0; // m^3 of cells inside the bin (= volume when the container covers it)
  std::size_t particles = 0;       // centres in the bin (inside the disc)
  std::size_t used = 0;            // of those, cells not on a wall (local statistics)
  double local_mean = 0.0;         // mean of V_i / vol(C_i) over the used particles
  double local_std = 0.0;          // their standard deviation
};

struct PackingField {
  std::vector<PackingBin> bins;         // bottom to top
  double solid_volume = 0.0;            // m^3, sum of the bins' solid volume
  double region_volume = 0.0;           // m^3, pi R^2 H
  double tessellated_volume = 0.0;      // m^3
  std::size_t particles = 0;            // centres in the region
  std::size_t used = 0;
  double local_mean = 0.0, local_std = 0.0;  // of V_i / vol(C_i), cells not on a wall, centres in the region
  std::size_t not_computed = 0;         // particles voro++ gave no cell (centre outside the container)
  double mean() const { return region_volume > 0.0 ? solid_volume / region_volume : 0.0; }
};

// Throws std::invalid_argument for an empty region or container (naming which).
PackingField packing_field(const ParticleStore& p, const VoronoiContainer& c, const PackingFieldRegion& r);

}  // namespace sinter::granular
