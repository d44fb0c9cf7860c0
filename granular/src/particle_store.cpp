#include "sinter/granular/particle_store.hpp"

#include <numbers>

namespace sinter::granular {

void ParticleStore::reserve(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &radius}) v->reserve(n);
  type.reserve(n);
  id.reserve(n);
}

void ParticleStore::push_back(double px, double py, double pz, double r, std::int32_t t) {
  x.push_back(px); y.push_back(py); z.push_back(pz);
  for (auto* v : {&vx, &vy, &vz, &wx, &wy, &wz}) v->push_back(0.0);
  radius.push_back(r);
  type.push_back(t);
  id.push_back(static_cast<std::int32_t>(id.size()));
}

double ParticleStore::solid_volume() const {
  double v = 0.0;
  for (double r : radius) v += r * r * r;
  return 4.0 / 3.0 * std::numbers::pi * v;
}

}  // namespace sinter::granular
