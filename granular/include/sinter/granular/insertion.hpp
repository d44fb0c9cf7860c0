#pragma once
// Sequential random insertion (the paper's "sequential generation"): spheres
// are placed one after another at uniformly random positions inside a region,
// rejecting any that would overlap an earlier one or leave the region, until a
// count or a target packing fraction is reached. Same seed, same packing.
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>

#include "sinter/granular/particle_store.hpp"

namespace sinter::granular {

struct BoxRegion {
  double lo[3], hi[3];
  double volume() const { return (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]); }
};

// Optional restriction of the box to a z-aligned cylindrical shell, e.g. the
// annulus between the printer's inner cylinder and outer tube: centres lie
// within r_min + radius .. r_max - radius of the axis (cx, cy).
struct AnnulusRegion {
  double cx = 0.0, cy = 0.0, r_min = 0.0, r_max = 0.0;
};

struct InsertionRequest {
  BoxRegion region;
  std::optional<AnnulusRegion> annulus;  // the box must contain the disc of r_max
  double radius = 1e-3;                 // m, mean radius
  double radius_spread = 0.0;           // relative half-width of a uniform radius distribution
  std::int64_t count = 0;               // > 0: insert this many
  double packing_fraction = 0.0;        // > 0 (and count == 0): insert until this solid fraction
  std::int32_t type = 1;
  std::uint64_t seed = 1;
  std::int64_t max_attempts = 10000000; // gives up with an error beyond this
  // Rejects a candidate (centre x, y, z, radius) that would overlap a wall,
  // e.g. the printer's screw blades inside the annulus. Empty: none.
  std::function<bool(double, double, double, double)> blocked;
  // Periodic axes (the region is then the periodic box along them): centres anywhere in [lo, hi), and no
  // overlap with any sphere's image across the faces. The region must be at least 3 diameters long there.
  bool periodic[3] = {false, false, false};
};

// Throws std::runtime_error if the target cannot be reached (random sequential
// addition jams near a packing fraction of ~0.38 for equal spheres).
ParticleStore insert_random(const InsertionRequest& r);

}  // namespace sinter::granular
