#pragma once
// The particle fields a DEM snapshot and a DEM checkpoint store, in one table: name, member, unit.
#include <array>
#include <vector>

#include "sinter/granular/particle_store.hpp"

namespace sinter::coupling {

struct ParticleField {
  const char* name;
  std::vector<double> granular::ParticleStore::*member;
  const char* unit;
};

inline constexpr std::array<ParticleField, 10> kParticleFields = {{
    {"x", &granular::ParticleStore::x, "m"},
    {"y", &granular::ParticleStore::y, "m"},
    {"z", &granular::ParticleStore::z, "m"},
    {"vx", &granular::ParticleStore::vx, "m/s"},
    {"vy", &granular::ParticleStore::vy, "m/s"},
    {"vz", &granular::ParticleStore::vz, "m/s"},
    {"wx", &granular::ParticleStore::wx, "rad/s"},
    {"wy", &granular::ParticleStore::wy, "rad/s"},
    {"wz", &granular::ParticleStore::wz, "rad/s"},
    {"radius", &granular::ParticleStore::radius, "m"},
}};

}  // namespace sinter::coupling
