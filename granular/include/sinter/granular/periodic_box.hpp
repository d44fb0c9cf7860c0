#pragma once
// Periodic boundaries: along each flagged axis the box [lo, hi) repeats. A sphere that leaves through one face
// enters through the other (positions are wrapped at each neighbour build), and pairs interact across the faces
// at their nearest image. Along a periodic axis the box must be at least 3 neighbour cells, 3 (2 r_max + skin),
// long. Cylinder and mesh walls, and planes with a normal component along a periodic axis, are refused.
namespace sinter::granular {

struct PeriodicBox {
  bool axis[3] = {false, false, false};
  double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {0.0, 0.0, 0.0};  // m
  bool any() const { return axis[0] || axis[1] || axis[2]; }
  double length(int a) const { return hi[a] - lo[a]; }
};

}  // namespace sinter::granular
