#pragma once
// Sphere lattices with exact Voronoi cells, shared by the packing tests.
#include <numbers>

#include "sinter/granular/particle_store.hpp"

namespace sinter::test {

// Simple cubic: n^3 spheres of radius r, spacing a, first centre at a/2 (cells: cubes a^3).
inline granular::ParticleStore cubic_lattice(int n, double a, double r) {
  granular::ParticleStore p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.push_back((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a, r, 1);
  return p;
}

// Face-centred cubic: n^3 cubes of side a, 4 touching spheres each (r = a / (2 sqrt 2)), offset by a/4
// (cells: rhombic dodecahedra of a^3/4, phi = pi / (3 sqrt 2)).
inline granular::ParticleStore fcc_lattice(int n, double a) {
  const double r = a / (2.0 * std::numbers::sqrt2);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  granular::ParticleStore p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& b : basis) p.push_back((i + b[0] + 0.25) * a, (j + b[1] + 0.25) * a, (k + b[2] + 0.25) * a, r, 1);
  return p;
}

}  // namespace sinter::test
