#pragma once
// Analytic walls: planes and z-aligned cylinders, static or moving with a
// prescribed velocity (and, for cylinders, an angular velocity about their
// axis). The contact law and its history are the same as for particle pairs;
// the wall's velocity at the contact point enters the relative velocity.
// Triangle-mesh walls (issue 4) plug in beside these through the same
// WallContact description.
#include <cstdint>

namespace sinter::granular {

struct PlaneWall {
  double point[3] = {0, 0, 0};
  double normal[3] = {0, 0, 1};   // unit, pointing into the granular domain
  double velocity[3] = {0, 0, 0};
  double extent = 0.0;            // > 0: a finite disc of this radius about `point`; 0: infinite
  std::int32_t type = 1;          // material type of the wall
};

struct CylinderWall {
  double centre[2] = {0, 0};      // axis position (x, y), axis along z
  double radius = 1.0;
  bool inside = true;             // particles inside the cylinder
  double omega_z = 0.0;           // rad/s about +z
  double z_min = -1e300, z_max = 1e300;
  std::int32_t type = 1;
};

}  // namespace sinter::granular
