#include "sinter/granular/compaction_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sinter::granular {

double CompactionLaw::packing(double deposited, double pressure) const {
  if (pressure <= 0.0) return deposited;
  return std::max(deposited, loose_packing) / (1.0 - compressibility * progress(pressure));
}

double CompactionLaw::pressure_for(double deposited, double phi) const {
  const double bed = std::max(deposited, loose_packing);
  if (phi <= bed) return 0.0;
  const double s = (1.0 - bed / phi) / compressibility;
  if (s >= 1.0) return std::numeric_limits<double>::infinity();
  return half_pressure * s / (1.0 - s);
}

namespace {
// Slices of solid m_i (per unit area) at packing phi_i, stacked window side first, averaged onto n equal
// slices of their total height: the solid in each equal slice over its volume (solid is conserved).
std::vector<double> resample(const std::vector<double>& solid, const std::vector<double>& phi, double height,
                             std::size_t n) {
  std::vector<double> out(n, 0.0);
  const double dz = height / static_cast<double>(n);
  double z = 0.0;
  for (std::size_t i = 0; i < solid.size(); ++i) {
    if (solid[i] <= 0.0) continue;
    const double top = z + solid[i] / phi[i];
    for (std::size_t k = std::min(n - 1, static_cast<std::size_t>(z / dz)); k < n && dz * static_cast<double>(k) < top;
         ++k) {
      const double lo = std::max(z, dz * static_cast<double>(k)), hi = std::min(top, dz * static_cast<double>(k + 1));
      if (hi > lo) out[k] += phi[i] * (hi - lo) / dz;
    }
    z = top;
  }
  return out;
}

// The height the slices take at pressure P.
double height_at(const CompactionLaw& law, const std::vector<double>& deposited, const std::vector<double>& solid,
                 double P) {
  double h = 0.0;
  for (std::size_t i = 0; i < solid.size(); ++i)
    if (solid[i] > 0.0) h += solid[i] / law.packing(deposited[i], P);
  return h;
}

void check(const CompactionLaw& law, const std::vector<double>& deposited, double deposited_thickness) {
  if (!(law.compressibility > 0.0 && law.compressibility < 1.0) || !(law.half_pressure > 0.0))
    throw std::invalid_argument("compaction law: the compressibility must be in (0, 1) and the half pressure > 0");
  if (deposited.empty() || !(deposited_thickness > 0.0))
    throw std::invalid_argument("compaction law: the deposited layer has no slices or no thickness");
  if (!(law.loose_packing >= 0.0 && law.loose_packing <= 1.0 - law.compressibility))
    throw std::invalid_argument("compaction law: the loose packing must be in [0, 1 - compressibility]");
  for (double p : deposited)
    if (!(p >= 0.0 && p <= 1.0 - law.compressibility))
      throw std::invalid_argument("compaction law: a deposited packing outside [0, 1 - compressibility] (it would "
                                  "pass full density)");
}
}  // namespace

LayerCompaction compact_to_thickness(const CompactionLaw& law, const std::vector<double>& deposited,
                                     double deposited_thickness, double thickness, double escape_pressure) {
  check(law, deposited, deposited_thickness);
  if (!(thickness > 0.0 && thickness <= deposited_thickness))
    throw std::invalid_argument("compaction law: the compressed thickness must be in (0, deposited thickness]");
  const std::size_t n = deposited.size();
  std::vector<double> solid(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += solid[i] = deposited[i] * deposited_thickness / static_cast<double>(n);
  LayerCompaction out;
  out.thickness = thickness;
  if (total <= 0.0 || thickness == deposited_thickness) {  // empty, or no descent: the deposit as it is
    out.packing = total <= 0.0 ? std::vector<double>(n, 0.0) : deposited;
    return out;
  }
  std::vector<double> phi(n);
  const double h_escape = height_at(law, deposited, solid, escape_pressure);
  if (height_at(law, deposited, solid, 0.0) <= thickness) {
    // The platform stops above the bed's top (empty slices at the top of a DEM profile): nothing is pressed.
    phi = deposited;
  } else if (h_escape <= thickness) {
    // The bed fits before the powder flows out: the pressure that packs it into the gap. The height falls
    // monotonically with P; bisection on log P up to the escape pressure, the closed form for one slice.
    double lo = escape_pressure * 1e-15, hi = escape_pressure;
    const bool unloaded = height_at(law, deposited, solid, lo) <= thickness;  // packs freely to the loose bed
    if (unloaded) hi = lo;
    for (int it = 0; it < 200 && hi > lo * (1.0 + 1e-13); ++it) {
      const double mid = std::sqrt(lo * hi);
      (height_at(law, deposited, solid, mid) > thickness ? lo : hi) = mid;
    }
    out.pressure = n == 1 ? law.pressure_for(deposited[0], total / thickness) : unloaded ? 0.0 : hi;
    // Unloaded: the slices at the loose bed (an infinitesimal load), spread to fill the gap.
    const double P_law = unloaded ? lo : out.pressure;
    for (std::size_t i = 0; i < n; ++i) phi[i] = law.packing(deposited[i], P_law);
    // The slices' height equals the gap to the bisection's tolerance; stack them in it exactly.
    const double h = height_at(law, deposited, solid, P_law);
    for (std::size_t i = 0; i < n; ++i) phi[i] *= h / thickness;
  } else {
    // The bed reaches the escape pressure: it stays there, and every slice loses the same fraction of its
    // solid, the part that does not fit into the gap.
    out.pressure = escape_pressure;
    const double keep = thickness / h_escape;
    out.escaped_fraction = 1.0 - keep;
    for (std::size_t i = 0; i < n; ++i) {
      phi[i] = law.packing(deposited[i], escape_pressure);
      solid[i] *= keep;
    }
  }
  out.packing = resample(solid, phi, thickness, n);
  return out;
}

LayerCompaction compact_under_pressure(const CompactionLaw& law, const std::vector<double>& deposited,
                                       double deposited_thickness, double pressure) {
  check(law, deposited, deposited_thickness);
  if (!(pressure >= 0.0 && std::isfinite(pressure)))
    throw std::invalid_argument("compaction law: the pressure must be finite and >= 0");
  const std::size_t n = deposited.size();
  std::vector<double> solid(n), phi(n);
  for (std::size_t i = 0; i < n; ++i) {
    solid[i] = deposited[i] * deposited_thickness / static_cast<double>(n);
    phi[i] = law.packing(deposited[i], pressure);
  }
  LayerCompaction out;
  out.pressure = pressure;
  out.thickness = height_at(law, deposited, solid, pressure);
  if (out.thickness <= 0.0) throw std::invalid_argument("compaction law: the deposited layer holds no solid");
  out.packing = resample(solid, phi, out.thickness, n);
  return out;
}

}  // namespace sinter::granular
