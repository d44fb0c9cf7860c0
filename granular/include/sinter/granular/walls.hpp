#pragma once
// Analytic walls: planes and z-aligned cylinders, static or moving with a
// prescribed velocity (and, for cylinders, an angular velocity about their
// axis). The contact law and its history are the same as for particle pairs;
// the wall's velocity at the contact point enters the relative velocity.
// Each wall kind owns its geometry, as MeshWall does: contact() gives a sphere centre's distance, normal and
// the surface's motion, the one place the force loop, the neighbour lists, the elastic energy and the check of
// starting positions take them from. Triangle-mesh walls (mesh_wall.hpp) are separate parts with their own
// lists and history.
#include <cmath>
#include <cstdint>

namespace sinter::granular {

// A sphere centre against an analytic wall.
struct WallContact {
  double distance = 1e300;        // m, signed, from the surface into the domain; 1e300: out of the wall's reach
                                  // (off a finite disc, beyond a cylinder's ends, on its axis)
  double normal[3] = {0, 0, 0};   // unit, from the wall into the domain
  double velocity[3] = {0, 0, 0}; // m/s, the surface's velocity at the contact point
  double spin[3] = {0, 0, 0};     // rad/s, the wall's angular velocity
};

struct PlaneWall {
  double point[3] = {0, 0, 0};
  double normal[3] = {0, 0, 1};   // unit, pointing into the granular domain
  double velocity[3] = {0, 0, 0};
  double extent = 0.0;            // > 0: a finite disc of this radius about `point`; 0: infinite
  std::int32_t type = 1;          // material type of the wall

  // The centre (x, y, z) against the plane through `at` (its point at some time: planes move).
  WallContact contact(double x, double y, double z, const double at[3]) const {
    WallContact c;
    const double d = (x - at[0]) * normal[0] + (y - at[1]) * normal[1] + (z - at[2]) * normal[2];
    if (extent > 0.0) {  // finite disc: the contact point must lie on it
      const double px = x - d * normal[0] - at[0], py = y - d * normal[1] - at[1], pz = z - d * normal[2] - at[2];
      if (px * px + py * py + pz * pz > extent * extent) return c;
    }
    c.distance = d;
    for (int a = 0; a < 3; ++a) { c.normal[a] = normal[a]; c.velocity[a] = velocity[a]; }
    return c;
  }
  WallContact contact(double x, double y, double z) const { return contact(x, y, z, point); }
};

struct CylinderWall {
  double centre[2] = {0, 0};      // axis position (x, y), axis along z
  double radius = 1.0;
  bool inside = true;             // particles inside the cylinder
  double omega_z = 0.0;           // rad/s about +z
  double z_min = -1e300, z_max = 1e300;
  std::int32_t type = 1;

  WallContact contact(double x, double y, double z) const {
    WallContact c;
    c.spin[2] = omega_z;
    const double ux = x - centre[0], uy = y - centre[1];
    const double rho = std::sqrt(ux * ux + uy * uy);
    if (z < z_min || z > z_max || rho == 0.0) return c;
    c.distance = inside ? radius - rho : rho - radius;
    const double sgn = inside ? -1.0 : 1.0;
    c.normal[0] = sgn * ux / rho;
    c.normal[1] = sgn * uy / rho;
    // The surface velocity of the turning cylinder at the contact point.
    c.velocity[0] = -omega_z * radius * uy / rho;
    c.velocity[1] = omega_z * radius * ux / rho;
    return c;
  }
};

}  // namespace sinter::granular
