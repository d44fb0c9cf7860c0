#pragma once
// The particle file format other tools and tests rely on: a CSV with header
// x,y,z,vx,vy,vz,wx,wy,wz,radius,type in SI units, one sphere per line.
#include <string>

#include "sinter/granular/particle_store.hpp"

namespace sinter::granular {

// Throws std::runtime_error naming the file, line and column on malformed input.
ParticleStore read_particles_csv(const std::string& path);
// Writes with 17 significant digits so a round trip is exact.
void write_particles_csv(const std::string& path, const ParticleStore& particles);

}  // namespace sinter::granular
