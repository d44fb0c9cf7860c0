#include "sinter/granular/voronoi_packing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <voro++.hh>

namespace sinter::granular {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void accumulate(PackingStats& s, double& sum, double& sum2, double phi, double radius) {
  ++s.particles;
  s.solid_volume += 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  if (std::isnan(phi)) return;
  ++s.used;
  sum += phi;
  sum2 += phi * phi;
}
void finish(PackingStats& s, double sum, double sum2) {
  if (s.used == 0) return;
  s.mean = sum / static_cast<double>(s.used);
  s.std = std::sqrt(std::max(0.0, sum2 / static_cast<double>(s.used) - s.mean * s.mean));
}

// voro++ wall ids: the platform face, the cylinder's side and its edge.
constexpr int kPlatformFace = -20, kPlatformSide = -21, kPlatformEdge = -22;
constexpr int kBoxBottom = -5;  // voro++ numbers box faces -1..-6 (x lo, x hi, y lo, y hi, z lo, z hi)

// A solid cylinder {r < R, z > z0} as a voro++ wall: each cell is cut by the
// plane through the point of the solid closest to its particle, perpendicular
// to the direction to it (voro++'s own convention for curved walls).
class PlatformWall : public voro::wall {
public:
  explicit PlatformWall(const VoronoiContainer::Platform& p) : p_(p) {}
  bool point_inside(double x, double y, double z) override {
    return !(std::hypot(x - p_.cx, y - p_.cy) < p_.radius && z > p_.z);
  }
  bool cut_cell(voro::voronoicell& c, double x, double y, double z) override { return cut(c, x, y, z); }
  bool cut_cell(voro::voronoicell_neighbor& c, double x, double y, double z) override { return cut(c, x, y, z); }

private:
  template <class Cell>
  bool cut(Cell& c, double x, double y, double z) const {
    const double dx = x - p_.cx, dy = y - p_.cy, r = std::hypot(dx, dy);
    double n[3], h;
    int id;
    if (r < p_.radius) {  // under the platform
      n[0] = 0.0; n[1] = 0.0; n[2] = 1.0;
      h = p_.z - z;
      id = kPlatformFace;
    } else if (z >= p_.z) {  // beside the cylinder
      n[0] = -dx / r; n[1] = -dy / r; n[2] = 0.0;
      h = r - p_.radius;
      id = kPlatformSide;
    } else {  // below and outside: the platform's rim is closest
      const double a = r - p_.radius, b = p_.z - z;
      h = std::hypot(a, b);
      n[0] = -dx / r * a / h; n[1] = -dy / r * a / h; n[2] = b / h;
      id = kPlatformEdge;
    }
    if (!(h > 0.0)) return false;
    return c.nplane(n[0], n[1], n[2], 2.0 * h, id);  // keeps n . X <= h relative to the particle
  }
  VoronoiContainer::Platform p_;
};
}  // namespace

LocalPacking local_packing_fractions(const ParticleStore& p, const VoronoiContainer& c) {
  const std::size_t n = p.size();
  for (int a = 0; a < 3; ++a)
    if (!(c.hi[a] > c.lo[a])) throw std::invalid_argument("Voronoi container: empty box along axis " + std::to_string(a));
  if (c.cylinder && !(c.cylinder->radius > 0.0)) throw std::invalid_argument("Voronoi container: cylinder radius must be > 0");
  LocalPacking lp;
  lp.phi.assign(n, kNaN);
  lp.cell_volume.assign(n, kNaN);
  lp.on_wall.assign(n, 0);
  if (n == 0) return lp;
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("Voronoi container: too many particles for voro++");
  // Blocks of about 5 particles each (voro++'s recommendation).
  const double L[3] = {c.hi[0] - c.lo[0], c.hi[1] - c.lo[1], c.hi[2] - c.lo[2]};
  const double block = std::cbrt(5.0 * L[0] * L[1] * L[2] / static_cast<double>(n));
  int nb[3];
  for (int a = 0; a < 3; ++a) nb[a] = std::clamp(static_cast<int>(std::ceil(L[a] / block)), 1, 1 << 10);
  voro::container_poly con(c.lo[0], c.hi[0], c.lo[1], c.hi[1], c.lo[2], c.hi[2], nb[0], nb[1], nb[2], false, false,
                           false, 8);
  std::optional<voro::wall_cylinder> wall;
  if (c.cylinder) {
    wall.emplace(c.cylinder->cx, c.cylinder->cy, 0.5 * (c.lo[2] + c.hi[2]), 0.0, 0.0, 1.0, c.cylinder->radius);
    con.add_wall(*wall);
  }
  std::optional<PlatformWall> platform;
  if (c.platform) {
    platform.emplace(*c.platform);
    con.add_wall(*platform);
  }
  for (std::size_t i = 0; i < n; ++i) con.put(static_cast<int>(i), p.x[i], p.y[i], p.z[i], p.radius[i]);

  voro::c_loop_all loop(con);
  voro::voronoicell_neighbor cell;
  std::vector<int> neighbours;
  std::vector<std::uint8_t> computed(n, 0);
  if (loop.start()) do {
      if (!con.compute_cell(cell, loop)) continue;
      const auto i = static_cast<std::size_t>(loop.pid());
      computed[i] = 1;
      const double v = cell.volume();
      lp.cell_volume[i] = v;
      lp.total_cell_volume += v;
      cell.neighbors(neighbours);
      // voro++ numbers box faces -1..-6 and added walls from -7 down.
      const bool keep_layer = c.keep_layer_boundary_cells;
      lp.on_wall[i] = std::any_of(neighbours.begin(), neighbours.end(), [keep_layer](int k) {
                        return k < 0 && !(keep_layer && (k == kBoxBottom || k == kPlatformFace));
                      }) ? 1 : 0;
      const double r = p.radius[i];
      // voro++ keeps vertices in doubled coordinates: max_radius_squared() is 4 x the squared distance.
      const bool open = c.max_reach > 0.0 && !lp.on_wall[i] && 0.25 * cell.max_radius_squared() > c.max_reach * c.max_reach * r * r;
      if (open) ++lp.open;
      else if (!lp.on_wall[i] || c.keep_wall_cells) lp.phi[i] = 4.0 / 3.0 * std::numbers::pi * r * r * r / v;
    } while (loop.inc());
  for (std::size_t i = 0; i < n; ++i) {
    if (!computed[i]) ++lp.not_computed;
    if (std::isnan(lp.phi[i])) ++lp.discarded;
  }
  return lp;
}

PackingStats region_stats(const ParticleStore& p, const LocalPacking& lp, const PrintingRegion& r) {
  PackingStats s;
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - r.cx, dy = p.y[i] - r.cy, dz = p.z[i] - r.z_bottom;
    if (dx * dx + dy * dy > r.radius * r.radius || dz < 0.0 || dz > r.height) continue;
    accumulate(s, sum, sum2, lp.phi[i], p.radius[i]);
  }
  finish(s, sum, sum2);
  return s;
}

std::vector<PackingStats> ring_stats(const ParticleStore& p, const LocalPacking& lp, const PrintingRegion& slab,
                                     double ring_width, double r_max) {
  if (!(ring_width > 0.0)) throw std::invalid_argument("ring width must be > 0");
  const auto rings = static_cast<std::size_t>(std::ceil(r_max / ring_width - 1e-12));
  std::vector<PackingStats> out(rings);
  std::vector<double> sum(rings, 0.0), sum2(rings, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dz = p.z[i] - slab.z_bottom;
    if (dz < 0.0 || dz > slab.height) continue;
    const double rr = std::hypot(p.x[i] - slab.cx, p.y[i] - slab.cy);
    if (rr >= r_max) continue;
    const auto k = std::min(rings - 1, static_cast<std::size_t>(rr / ring_width));
    accumulate(out[k], sum[k], sum2[k], lp.phi[i], p.radius[i]);
  }
  for (std::size_t k = 0; k < rings; ++k) finish(out[k], sum[k], sum2[k]);
  return out;
}

}  // namespace sinter::granular
