#include "sinter/granular/packing_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include <voro++.hh>

namespace sinter::granular {
namespace {

// Volume of the part of `cell` (centred at p, vertex coordinates relative to
// p) with z < h. voro++'s plane(x, y, z, rsq) keeps r.(x, y, z) < rsq / 2.
double volume_below(voro::voronoicell_neighbor& work, voro::voronoicell_neighbor& cell, double pz, double h,
                    double zmin, double zmax, double full) {
  if (h <= zmin) return 0.0;
  if (h >= zmax) return full;
  work = cell;
  if (!work.plane(0.0, 0.0, 1.0, 2.0 * (h - pz))) return 0.0;
  return work.volume();
}

// A regular polygon of `sides` sides with the area of the circle of radius R about (cx, cy).
struct Polygon {
  double cx = 0.0, cy = 0.0, apothem = 0.0;
  std::vector<double> nx, ny;  // outward unit normals of the sides
  Polygon(double x, double y, double R, int sides) : cx(x), cy(y) {
    const double circum = R * std::sqrt(2.0 * std::numbers::pi / (sides * std::sin(2.0 * std::numbers::pi / sides)));
    apothem = circum * std::cos(std::numbers::pi / sides);
    for (int j = 0; j < sides; ++j) {
      const double t = 2.0 * std::numbers::pi * (j + 0.5) / sides;
      nx.push_back(std::cos(t));
      ny.push_back(std::sin(t));
    }
  }
  // Clips the cell of the particle at (px, py, pz) to the polygon's prism: keep n.(q - C) < apothem for the sides
  // some vertex crosses. `verts` holds the cell's absolute vertices and is refreshed when the cell is cut.
  // Returns false when nothing is left.
  bool clip(voro::voronoicell_neighbor& cell, double px, double py, double pz, std::vector<double>& verts) const {
    double rmax2 = 0.0;
    for (std::size_t v = 0; v + 2 < verts.size(); v += 3)
      rmax2 = std::max(rmax2, (verts[v] - cx) * (verts[v] - cx) + (verts[v + 1] - cy) * (verts[v + 1] - cy));
    if (rmax2 <= apothem * apothem) return true;
    bool cut = false;
    for (std::size_t j = 0; j < nx.size(); ++j) {
      double proj = -std::numeric_limits<double>::infinity();
      for (std::size_t v = 0; v + 2 < verts.size(); v += 3)
        proj = std::max(proj, nx[j] * (verts[v] - cx) + ny[j] * (verts[v + 1] - cy));
      if (proj <= apothem) continue;
      const double s = apothem - nx[j] * (px - cx) - ny[j] * (py - cy);
      if (!cell.plane(nx[j], ny[j], 0.0, 2.0 * s)) return false;
      cut = true;
    }
    if (cut) cell.vertices(px, py, pz, verts);
    return true;
  }
};

}  // namespace

PackingField packing_field(const ParticleStore& p, const VoronoiContainer& c, const PackingFieldRegion& r) {
  if (!(r.radius > 0.0)) throw std::invalid_argument("packing field: region radius must be > 0");
  if (!(r.height > 0.0)) throw std::invalid_argument("packing field: region height must be > 0");
  if (r.bins == 0) throw std::invalid_argument("packing field: at least one bin");
  if (r.polygon_sides < 8) throw std::invalid_argument("packing field: at least 8 polygon sides");
  for (int a = 0; a < 3; ++a)
    if (!(c.hi[a] > c.lo[a])) throw std::invalid_argument("packing field: empty container box along axis " + std::to_string(a));
  if (c.cylinder && !(c.cylinder->radius > 0.0)) throw std::invalid_argument("packing field: cylinder radius must be > 0");
  const std::size_t n = p.size();
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("packing field: too many particles for voro++");

  PackingField f;
  const std::size_t nb = r.bins;
  const double dz = r.height / static_cast<double>(nb);
  const double area = std::numbers::pi * r.radius * r.radius;
  f.bins.resize(nb);
  std::vector<double> h(nb + 1);
  for (std::size_t k = 0; k <= nb; ++k) h[k] = r.z_bottom + r.height * static_cast<double>(k) / static_cast<double>(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    f.bins[k].z_lo = h[k];
    f.bins[k].z_hi = h[k + 1];
    f.bins[k].volume = area * (h[k + 1] - h[k]);
  }
  f.region_volume = area * r.height;

  // The disc as a regular polygon of the same area. With a container cylinder, every cell is first clipped to
  // its polygon too: voro++ bounds a cell at a cylinder wall by one tangent plane, so wall cells reach beyond
  // the cylinder, and their solid would be lost outside a region as wide as the container.
  const Polygon disc(r.cx, r.cy, r.radius, r.polygon_sides);
  std::optional<Polygon> wall_polygon;
  if (c.cylinder) wall_polygon.emplace(c.cylinder->cx, c.cylinder->cy, c.cylinder->radius, r.polygon_sides);

  std::vector<double> sum(nb, 0.0), sum2(nb, 0.0);
  double rsum = 0.0, rsum2 = 0.0;
  if (n > 0) {
    const double L[3] = {c.hi[0] - c.lo[0], c.hi[1] - c.lo[1], c.hi[2] - c.lo[2]};
    const double block = std::cbrt(5.0 * L[0] * L[1] * L[2] / static_cast<double>(n));
    int nblk[3];
    for (int a = 0; a < 3; ++a) nblk[a] = std::clamp(static_cast<int>(std::ceil(L[a] / block)), 1, 1 << 10);
    voro::container_poly con(c.lo[0], c.hi[0], c.lo[1], c.hi[1], c.lo[2], c.hi[2], nblk[0], nblk[1], nblk[2], false,
                             false, false, 8);
    std::optional<voro::wall_cylinder> wall;
    if (c.cylinder) {
      wall.emplace(c.cylinder->cx, c.cylinder->cy, 0.5 * (c.lo[2] + c.hi[2]), 0.0, 0.0, 1.0, c.cylinder->radius);
      con.add_wall(*wall);
    }
    for (std::size_t i = 0; i < n; ++i) con.put(static_cast<int>(i), p.x[i], p.y[i], p.z[i], p.radius[i]);

    std::vector<std::uint8_t> computed(n, 0);
    voro::c_loop_all loop(con);
    voro::voronoicell_neighbor cell, work;
    std::vector<int> neighbours;
    std::vector<double> verts;
    if (loop.start()) do {
        if (!con.compute_cell(cell, loop)) continue;
        const auto i = static_cast<std::size_t>(loop.pid());
        computed[i] = 1;
        const double px = p.x[i], py = p.y[i], pz = p.z[i];
        cell.neighbors(neighbours);
        const bool on_wall = std::any_of(neighbours.begin(), neighbours.end(), [](int k) { return k < 0; });
        cell.vertices(px, py, pz, verts);
        if (wall_polygon && !wall_polygon->clip(cell, px, py, pz, verts)) continue;
        const double vcell = cell.volume();
        const double Vi = 4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i];

        // Statistics of the particles whose centre is in the region.
        const double rr2 = (px - r.cx) * (px - r.cx) + (py - r.cy) * (py - r.cy);
        if (rr2 <= r.radius * r.radius && pz >= r.z_bottom && pz < r.z_bottom + r.height) {
          const auto k = std::min(nb - 1, static_cast<std::size_t>((pz - r.z_bottom) / dz));
          ++f.bins[k].particles;
          ++f.particles;
          if (!on_wall) {
            const double phi = Vi / vcell;
            ++f.bins[k].used;
            ++f.used;
            sum[k] += phi;
            sum2[k] += phi * phi;
            rsum += phi;
            rsum2 += phi * phi;
          }
        }

        // Cells that miss the region's slab are skipped; the others are clipped to the disc.
        auto z_extent = [&](double& lo, double& hi) {
          lo = std::numeric_limits<double>::infinity();
          hi = -lo;
          for (std::size_t v = 0; v + 2 < verts.size(); v += 3) {
            lo = std::min(lo, verts[v + 2]);
            hi = std::max(hi, verts[v + 2]);
          }
        };
        double zmin = 0.0, zmax = 0.0;
        z_extent(zmin, zmax);
        if (zmax <= h.front() || zmin >= h.back()) continue;
        voro::voronoicell_neighbor& g = cell;
        if (!disc.clip(g, px, py, pz, verts)) continue;
        z_extent(zmin, zmax);
        if (zmax <= h.front() || zmin >= h.back()) continue;
        const double vg = g.volume();
        // vol(G ∩ B_k) = F(h_{k+1}) - F(h_k), F(z) = vol(G ∩ {below z}).
        const auto first = static_cast<std::size_t>(
            std::clamp(std::floor((zmin - r.z_bottom) / dz), 0.0, static_cast<double>(nb - 1)));
        double below = volume_below(work, g, pz, h[first], zmin, zmax, vg);
        for (std::size_t k = first; k < nb; ++k) {
          const double next = volume_below(work, g, pz, h[k + 1], zmin, zmax, vg);
          const double part = std::max(0.0, next - below);
          below = next;
          f.bins[k].tessellated_volume += part;
          f.bins[k].solid_volume += Vi * part / vcell;
          if (h[k + 1] >= zmax) break;
        }
      } while (loop.inc());
    for (std::size_t i = 0; i < n; ++i) f.not_computed += computed[i] ? 0 : 1;
  }

  auto finish = [](double s, double s2, std::size_t used, double& mean, double& sd) {
    if (used == 0) return;
    mean = s / static_cast<double>(used);
    sd = std::sqrt(std::max(0.0, s2 / static_cast<double>(used) - mean * mean));
  };
  for (std::size_t k = 0; k < nb; ++k) {
    PackingBin& b = f.bins[k];
    b.phi = b.solid_volume / b.volume;
    f.solid_volume += b.solid_volume;
    f.tessellated_volume += b.tessellated_volume;
    finish(sum[k], sum2[k], b.used, b.local_mean, b.local_std);
  }
  finish(rsum, rsum2, f.used, f.local_mean, f.local_std);
  return f;
}

}  // namespace sinter::granular
