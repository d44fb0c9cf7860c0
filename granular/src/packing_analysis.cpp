#include "sinter/granular/packing_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sinter::granular {

PackingReport analyse_packing(const ParticleStore& p, const PackingAnalysisSpec& spec, LocalPacking* cells) {
  if (p.size() == 0) throw std::invalid_argument("packing analysis: no particles");
  if (!(spec.region.radius > 0.0) || !(spec.region.height > 0.0))
    throw std::invalid_argument("packing analysis: the printing region needs a radius and a height > 0");
  if (!(spec.ring_width > 0.0) || !(spec.ring_max > 0.0))
    throw std::invalid_argument("packing analysis: ring width and extent must be > 0");
  PackingReport rep;
  rep.container = spec.container;
  VoronoiContainer& c = rep.container;
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  const std::vector<double>* axes[3] = {&p.x, &p.y, &p.z};
  for (int a = 0; a < 3; ++a) {
    if (c.hi[a] > c.lo[a]) continue;
    const auto [lo, hi] = std::minmax_element(axes[a]->begin(), axes[a]->end());
    c.lo[a] = *lo - rmax;
    c.hi[a] = *hi + rmax;
  }
  // voro++ needs every centre inside its box; a particle pushed through a wall
  // by a moving part would otherwise abort the whole analysis.
  for (int a = 0; a < 3; ++a) {
    const auto [lo, hi] = std::minmax_element(axes[a]->begin(), axes[a]->end());
    c.lo[a] = std::min(c.lo[a], *lo - 1e-9);
    c.hi[a] = std::max(c.hi[a], *hi + 1e-9);
  }
  LocalPacking local;
  LocalPacking& lp = cells ? *cells : local;
  lp = local_packing_fractions(p, c);
  rep.particles = p.size();
  rep.discarded = lp.discarded;
  rep.open = lp.open;
  rep.not_computed = lp.not_computed;
  for (auto w : lp.on_wall) rep.on_wall += w;

  const PrintingRegion& r = spec.region;
  rep.region = region_stats(p, lp, r);
  rep.region_volume = std::numbers::pi * r.radius * r.radius * r.height;
  rep.solid_fraction = rep.region.solid_volume / rep.region_volume;
  const auto rings = ring_stats(p, lp, r, spec.ring_width, spec.ring_max);
  for (std::size_t k = 0; k < rings.size(); ++k) {
    RingReport rr;
    rr.r_inner = static_cast<double>(k) * spec.ring_width;
    rr.r_outer = std::min(rr.r_inner + spec.ring_width, spec.ring_max);
    rr.stats = rings[k];
    const double v = std::numbers::pi * (rr.r_outer * rr.r_outer - rr.r_inner * rr.r_inner) * r.height;
    rr.solid_fraction = rr.stats.solid_volume / v;
    rep.rings.push_back(rr);
  }
  return rep;
}

}  // namespace sinter::granular
