#pragma once
// Procedural meshes of the printer's four moving parts (the reference paper,
// section "Powder deposition"), centred on the z axis, the container bottom at
// z = 0. The paper gives the diameters (65 mm inner cylinder, 120 mm outer
// tube) but no blade counts, pitches or heights: the defaults below are this
// project's choices (docs/printer.md), all of them parameters.
#include "sinter/granular/triangle_mesh.hpp"

namespace sinter::granular {

struct ApparatusGeometry {
  double inner_radius = 0.0325;      // m, (A) inner cylinder, its base is the printing platform
  double outer_radius = 0.060;       // m, (C) outer tube
  double height = 0.060;             // m, container height (bottom disc to top of the tube)
  int segments = 96;                 // facets around a full circle
  // (A) blades at the inner cylinder's base: radial plates in the annulus
  int inner_blades = 4;
  double inner_blade_width = 0.010;  // m, radial extent from the cylinder wall
  double inner_blade_height = 0.005; // m, above the platform
  double platform_height = 0.010;    // m, initial height of the platform above the bottom
  // (B) annular closing disc with vanes reaching down into the powder
  double closing_disc_height = 0.050;// m, initial height of the disc
  int closing_vanes = 6;
  double closing_vane_depth = 0.010; // m, below the disc
  double closing_vane_span = 0.8;    // fraction of the gap between the cylinders the vanes cover, centred
  // (C) helical screw-conveyor blades on the outer tube's inner wall
  int screw_starts = 2;
  double screw_width = 0.008;        // m, radial extent inwards from the tube wall
  double screw_pitch = 0.030;        // m per turn (per start)
  double screw_bottom = 0.015;       // m, lowest point of the blades (clear of the printing layer)
  double screw_top = 0.055;          // m
  // Right-handed blades rise counter-clockwise seen from above: a tube turning clockwise lifts the powder on
  // them. Left-handed blades rise clockwise: a clockwise-turning tube conveys powder down (docs/printer.md).
  bool screw_left_handed = false;
  // (D) the bottom disc (vibrating; holds the window) at z = 0, radius = outer_radius
};

TriangleMesh make_inner_cylinder(const ApparatusGeometry& g);  // wall + platform + blades
TriangleMesh make_closing_disc(const ApparatusGeometry& g);    // annulus + vanes
TriangleMesh make_outer_tube(const ApparatusGeometry& g);      // wall + helical blades
TriangleMesh make_bottom_disc(const ApparatusGeometry& g);     // disc at z = 0

}  // namespace sinter::granular
