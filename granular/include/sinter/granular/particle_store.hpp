#pragma once
// Structure-of-arrays storage of spheres: each quantity is one contiguous
// array, so the force and integration loops stream memory and vectorise.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sinter::granular {

struct ParticleStore {
  std::vector<double> x, y, z;     // m
  std::vector<double> vx, vy, vz;  // m/s
  std::vector<double> wx, wy, wz;  // rad/s
  std::vector<double> radius;      // m
  std::vector<std::int32_t> type;  // material type, >= 1 (LIGGGHTS convention)
  // Persistent identity: the particle's index in the order it was given (file,
  // scene, insertion). The engine reorders its storage along a space-filling
  // curve; outputs are written in id order, so the reordering is invisible.
  std::vector<std::int32_t> id;

  std::size_t size() const { return x.size(); }
  void reserve(std::size_t n);
  void push_back(double px, double py, double pz, double r, std::int32_t t);
  // Total solid volume of all spheres, m^3.
  double solid_volume() const;
};

}  // namespace sinter::granular
