#pragma once
// The particle file format other tools and tests rely on: a CSV with header
// x[m],y[m],z[m],vx[m/s],vy[m/s],vz[m/s],wx[rad/s],wy[rad/s],wz[rad/s],radius[m],type[-], one sphere per
// line; the reader also takes the header without the units (x,y,z,...,radius,type).
#include <string>

#include "sinter/granular/particle_store.hpp"

namespace sinter::granular {

// Throws std::runtime_error naming the file, line and column on malformed input.
ParticleStore read_particles_csv(const std::string& path);
// Writes with 17 significant digits so a round trip is exact.
void write_particles_csv(const std::string& path, const ParticleStore& particles);

}  // namespace sinter::granular
