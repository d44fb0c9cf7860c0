#pragma once
// A powder bed's packing under uniaxial pressure (a Kawakita-type law), and
// the compression of a layer between the platform and the window by it.
//
// The law. A bed deposited at packing phi_d rearranges under a uniaxial
// pressure P with the volume strain of Kawakita,
//   C(P) = (V_d - V) / V_d = a s,   s = b P / (1 + b P),   phi(P) = phi_d / (1 - a s),
// a the powder's compressibility (the strain an unbounded load reaches) and
// b = 1/P_half (half of it is made at P_half). DEM compactions of two beds of
// one powder settled to different packings (0.551 and 0.563) give the same a
// (0.0283, 0.0284): the strain, not the final packing, is the powder's. The
// spheres' elastic compaction (below 1e-3 for PS at 15 kPa) is left out. A
// deposit looser than the powder's loosest bed, phi_loose (a sparse 0 g fill,
// or a uniform deposit below it), is not a bed: it packs to phi_loose without
// a load, and the strain applies from there. a, P_half and phi_loose are the
// powder's (a friction, rolling friction and cohesion property):
// bench/compaction/powders.sh, docs/calibration.md.
#include <cstddef>
#include <vector>

namespace sinter::granular {

struct CompactionLaw {
  double compressibility = 0.0;  // a: the volume strain under an unbounded load
  double half_pressure = 0.0;    // P_half = 1/b, Pa
  double loose_packing = 0.0;    // phi_loose: a looser deposit packs to it without a load (0: none)

  // The rearranged fraction s = b P / (1 + b P) in [0, 1).
  double progress(double pressure) const { return pressure / (pressure + half_pressure); }
  // Packing of a bed deposited at phi_d under pressure P > 0 (phi_d itself at P = 0).
  double packing(double deposited, double pressure) const;
  // The pressure that brings a bed deposited at phi_d to phi: 0 up to max(phi_d, phi_loose), infinite from
  // max(phi_d, phi_loose)/(1 - a) on.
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
