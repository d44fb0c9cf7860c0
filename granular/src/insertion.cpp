#include "sinter/granular/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

namespace sinter::granular {

ParticleStore insert_random(const InsertionRequest& r) {
  if (!(r.radius > 0.0)) throw std::invalid_argument("insertion: radius must be positive");
  if (r.count <= 0 && !(r.packing_fraction > 0.0 && r.packing_fraction < 1.0))
    throw std::invalid_argument("insertion: give a count or a packing fraction in (0, 1)");
  const double rmax = r.radius * (1.0 + r.radius_spread);
  for (int a = 0; a < 3; ++a) {
    if (r.region.hi[a] - r.region.lo[a] <= 2.0 * rmax)
      throw std::invalid_argument("insertion: region is thinner than a particle");
    if (r.periodic[a] && r.region.hi[a] - r.region.lo[a] < 6.0 * rmax)
      throw std::invalid_argument("insertion: a periodic region must be at least 3 diameters long");
  }
  double region_volume = r.region.volume();
  if (r.annulus) {
    const AnnulusRegion& a = *r.annulus;
    if (!(a.r_max > a.r_min) || a.r_min < 0.0) throw std::invalid_argument("insertion: annulus needs 0 <= r_min < r_max");
    if (a.r_max - a.r_min <= 2.0 * rmax) throw std::invalid_argument("insertion: annulus is thinner than a particle");
    if (a.cx - a.r_max < r.region.lo[0] || a.cx + a.r_max > r.region.hi[0] || a.cy - a.r_max < r.region.lo[1] ||
        a.cy + a.r_max > r.region.hi[1])
      throw std::invalid_argument("insertion: the box must contain the annulus' outer circle");
    region_volume = std::numbers::pi * (a.r_max * a.r_max - a.r_min * a.r_min) * (r.region.hi[2] - r.region.lo[2]);
  }
  const double target_volume = r.packing_fraction * region_volume;
  std::mt19937_64 rng(r.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // Hash grid of cell size 2 rmax: a new sphere can only overlap spheres in the 27 cells around it.
  const double h = 2.0 * rmax;
  // Cells count from the region's corner: an index is at most its extent over h, refused above 2^40 (a region
  // 10^12 diameters across holds no insertion), so the casts below stay in range.
  for (int a = 0; a < 3; ++a)
    if (!((r.region.hi[a] - r.region.lo[a]) / h < 1099511627776.0))
      throw std::invalid_argument("insertion: the region is more than 1e12 particle diameters across");
  auto key = [&](long i, long j, long k) {  // wraps as unsigned: defined for any index
    return static_cast<long>((static_cast<unsigned long>(i) * 73856093UL) ^ (static_cast<unsigned long>(j) * 19349663UL) ^
                             (static_cast<unsigned long>(k) * 83492791UL));
  };
  std::unordered_map<long, std::vector<std::int32_t>> grid;
  ParticleStore p;
  double volume = 0.0;
  std::int64_t attempts = 0;
  auto done = [&] {
    return r.count > 0 ? static_cast<std::int64_t>(p.size()) >= r.count : volume >= target_volume;
  };
  while (!done()) {
    if (++attempts > r.max_attempts)
      throw std::runtime_error("insertion: placed " + std::to_string(p.size()) + " spheres (packing " +
                               std::to_string(volume / region_volume) + ") after " +
                               std::to_string(r.max_attempts) + " attempts; the target is beyond random sequential "
                               "addition (~0.38): insert fewer and let them settle");
    const double rad = r.radius * (1.0 + r.radius_spread * (2.0 * u01(rng) - 1.0));
    double c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = r.periodic[a] ? r.region.lo[a] + (r.region.hi[a] - r.region.lo[a]) * u01(rng)
                           : r.region.lo[a] + rad + (r.region.hi[a] - r.region.lo[a] - 2.0 * rad) * u01(rng);
    if (r.annulus) {
      const double rr = std::hypot(c[0] - r.annulus->cx, c[1] - r.annulus->cy);
      if (rr < r.annulus->r_min + rad || rr > r.annulus->r_max - rad) continue;
    }
    if (r.blocked && r.blocked(c[0], c[1], c[2], rad)) continue;
    // The candidate's images across periodic faces it is within h of: each is checked as a sphere of its own.
    bool free = true;
    for (int ix = -1; ix <= 1 && free; ++ix)
      for (int iy = -1; iy <= 1 && free; ++iy)
        for (int iz = -1; iz <= 1 && free; ++iz) {
          const int image[3] = {ix, iy, iz};
          double q[3];
          bool needed = true;
          for (int a = 0; a < 3; ++a) {
            const double len = r.region.hi[a] - r.region.lo[a];
            if (image[a] != 0 && (!r.periodic[a] || (image[a] < 0 ? c[a] - r.region.lo[a] : r.region.hi[a] - c[a]) > h))
              needed = false;
            q[a] = c[a] - image[a] * len;
          }
          if (!needed) continue;
          const long ci = static_cast<long>(std::floor((q[0] - r.region.lo[0]) / h)),
                     cj = static_cast<long>(std::floor((q[1] - r.region.lo[1]) / h)),
                     ck = static_cast<long>(std::floor((q[2] - r.region.lo[2]) / h));
          for (long di = -1; di <= 1 && free; ++di)
            for (long dj = -1; dj <= 1 && free; ++dj)
              for (long dk = -1; dk <= 1 && free; ++dk) {
                auto it = grid.find(key(ci + di, cj + dj, ck + dk));
                if (it == grid.end()) continue;
                for (std::int32_t k : it->second) {
                  const auto qu = static_cast<std::size_t>(k);
                  const double dx = q[0] - p.x[qu], dy = q[1] - p.y[qu], dz = q[2] - p.z[qu];
                  const double m = rad + p.radius[qu];
                  if (dx * dx + dy * dy + dz * dz < m * m) { free = false; break; }
                }
              }
        }
    if (!free) continue;
    const long ci = static_cast<long>(std::floor((c[0] - r.region.lo[0]) / h)),
               cj = static_cast<long>(std::floor((c[1] - r.region.lo[1]) / h)),
               ck = static_cast<long>(std::floor((c[2] - r.region.lo[2]) / h));
    grid[key(ci, cj, ck)].push_back(static_cast<std::int32_t>(p.size()));
    p.push_back(c[0], c[1], c[2], rad, r.type);
    volume += 4.0 / 3.0 * std::numbers::pi * rad * rad * rad;
  }
  return p;
}

}  // namespace sinter::granular
