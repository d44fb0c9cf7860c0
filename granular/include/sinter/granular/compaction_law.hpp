#pragma once
// A powder bed's packing under uniaxial pressure (a Kawakita-type law), and
// the compression of a layer between the platform and the window by it.
//
// The law. A bed deposited at packing phi_d rearranges under a uniaxial
// pressure P toward the powder's jammed packing phi_j (what rigid frictional
// spheres reach under an unbounded load), with the volume strain of Kawakita:
//   C(P) = (V_d - V) / V_d = a b P / (1 + b P),   a = 1 - phi_d / phi_j,
// i.e.  1/phi(P) = (1 - s)/phi_d + s/phi_j  with  s = b P / (1 + b P).
// b = 1/P_half: half the rearrangement is made at P_half. A bed deposited at
// or above phi_j does not rearrange (the spheres' elastic compaction, below
// 1e-3 for PS at 15 kPa, is left out). phi_j and P_half are the powder's
// (a friction, rolling friction and cohesion property), fitted to DEM
// compactions: bench/compaction/powders.sh, docs/calibration.md.
#include <cstddef>
#include <vector>

namespace sinter::granular {

struct CompactionLaw {
  double jammed_packing = 0.0;  // phi_j
  double half_pressure = 0.0;   // P_half = 1/b, Pa

  // The rearranged fraction s = b P / (1 + b P) in [0, 1).
  double progress(double pressure) const { return pressure / (pressure + half_pressure); }
  // Packing of a bed deposited at phi_d under pressure P (phi_d itself at or above phi_j, or for P = 0).
  double packing(double deposited, double pressure) const;
  // The pressure that brings a bed deposited at phi_d to phi (phi_d <= phi < phi_j); infinite at or past phi_j.
  double pressure_for(double deposited, double phi) const;
};

// A layer of solid per unit area and a packing per equal slice, pressed to a
// final thickness (the platform's descent) or by a given pressure (a weight).
struct LayerCompaction {
  std::vector<double> packing;  // per equal slice of the compressed thickness, window side first
  double thickness = 0.0;       // m
  double pressure = 0.0;        // Pa, the bed's pressure at the end of the compression
  double escaped_fraction = 0.0;  // of the deposited solid, pushed out laterally
};

// The platform descends to `thickness` (< the deposited thickness). The bed takes the pressure its
// rearrangement needs; if that passes `escape_pressure` (the pressure at which powder flows out from
// under the platform), the bed stops there and the solid that no longer fits escapes laterally, from
// every slice alike. `deposited` holds the deposited packing per equal slice of `deposited_thickness`.
LayerCompaction compact_to_thickness(const CompactionLaw& law, const std::vector<double>& deposited,
                                     double deposited_thickness, double thickness, double escape_pressure);

// A confined bed (a die, no escape) under a given pressure: its thickness follows from the law.
LayerCompaction compact_under_pressure(const CompactionLaw& law, const std::vector<double>& deposited,
                                       double deposited_thickness, double pressure);

}  // namespace sinter::granular
