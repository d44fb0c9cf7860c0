// The neighbour list's build from a cell list, its renumbering after a reorder of the storage, and the slots'
// derived flags and image shifts (neighbour_list.hpp).
#include "sinter/granular/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sinter::granular {

CellGrid NeighbourList::grid(const ParticleStore& p, const PeriodicBox& box, double skin, bool& cell_too_small) {
  const std::size_t n = p.size();
  CellGrid g;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a) { lo[a] = std::min(lo[a], c[a]); hi[a] = std::max(hi[a], c[a]); }
    rmax = std::max(rmax, p.radius[i]);
  }
  double h = 2.0 * rmax + skin;
  // Sparse or exploding systems: grow the cells until their count is bounded
  // (computed in floating point so a far-flung particle cannot overflow it).
  auto cells_for = [&](double size) {
    double total = 1.0;
    for (int a = 0; a < 3; ++a) total *= std::floor((hi[a] - lo[a]) / size) + 1.0;
    return total;
  };
  // A periodic axis spans the box: a whole number (>= 3) of cells of at least h tiles it, so the cells either
  // side of the faces are neighbours.
  for (int a = 0; a < 3; ++a)
    if (box.axis[a]) { lo[a] = box.lo[a]; hi[a] = box.hi[a]; }
  while (n > 0 && cells_for(h) > static_cast<double>(4 * n + 64)) h *= 1.5;
  cell_too_small = false;
  for (int a = 0; a < 3; ++a) {
    g.lo[a] = lo[a];
    g.h[a] = h;
    g.dims[a] = std::max(1L, static_cast<long>((hi[a] - lo[a]) / h) + 1);
    if (!box.axis[a]) continue;
    g.periodic[a] = true;
    g.length[a] = box.length(a);
    g.dims[a] = std::max(3L, static_cast<long>(g.length[a] / h));
    g.h[a] = g.length[a] / static_cast<double>(g.dims[a]);
    if (g.h[a] < 2.0 * rmax + skin) cell_too_small = true;
  }
  return g;
}

void NeighbourList::build(const ParticleStore& p, const CellGrid& g, double skin, std::size_t parts,
                          const PartRunner& run, const std::uint8_t* rigid) {
  const std::size_t n = p.size();
  const long* dims = g.dims;
  const double* length = g.length;
  const long ncell = n > 0 ? dims[0] * dims[1] * dims[2] : 1;
  auto cell_of = [&](std::size_t i, long c[3]) {
    const double pos[3] = {p.x[i], p.y[i], p.z[i]};
    g.cell_of(pos, c);
  };
  const bool px = g.periodic[0], py = g.periodic[1], pz = g.periodic[2];
  // A counting sort by cell; filled in increasing index, so each cell lists its
  // particles in increasing index.
  cell_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
  cell_id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    long c[3];
    cell_of(i, c);
    cell_id_[i] = static_cast<std::int32_t>((c[2] * dims[1] + c[1]) * dims[0] + c[0]);
    ++cell_start_[static_cast<std::size_t>(cell_id_[i]) + 1];
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(ncell); ++c) cell_start_[c + 1] += cell_start_[c];
  cell_members_.resize(n);
  cell_xyzr_.resize(4 * n);
  {
    std::vector<std::int64_t>& fill = cell_start_;  // advanced per cell, restored below
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_id_[i])]++);
      cell_members_[k] = static_cast<std::int32_t>(i);
      cell_xyzr_[4 * k] = p.x[i];
      cell_xyzr_[4 * k + 1] = p.y[i];
      cell_xyzr_[4 * k + 2] = p.z[i];
      cell_xyzr_[4 * k + 3] = p.radius[i];
    }
    for (std::size_t c = static_cast<std::size_t>(ncell); c > 0; --c) fill[c] = fill[c - 1];
    fill[0] = 0;
  }
  // The rows, in particle ranges on the team: each range lists its rows'
  // partners (sorted) and their counts; the ranges are joined in order.
  std::vector<std::int64_t> new_offset(n + 1, 0);
  rows_.resize(parts);
  auto search = [&](std::size_t k) {
    // Local copies of the pointers: the appends could alias the members, which the
    // compiler would then reload on every candidate.
    const std::int64_t* __restrict cstart = cell_start_.data();
    const std::int32_t* __restrict cmem = cell_members_.data();
    const double* __restrict cpos = cell_xyzr_.data();
    const double cut_skin = skin;
    std::vector<std::int32_t>& out = rows_[k];
    out.clear();
    for (std::size_t i = k * n / parts, ie = (k + 1) * n / parts; i < ie; ++i) {
      long c[3];
      cell_of(i, c);
      const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
      const bool i_rigid = rigid && rigid[i];
      const std::size_t row_start = out.size();
      for (long dz = -1; dz <= 1; ++dz)
        for (long dy = -1; dy <= 1; ++dy)
          for (long dx = -1; dx <= 1; ++dx) {
            long cx = c[0] + dx, cy = c[1] + dy, cz = c[2] + dz;
            // Across a periodic face: the cell on the other side, its spheres at their image's position.
            double sx = 0.0, sy = 0.0, sz = 0.0;
            if (cx < 0) { if (!px) continue; cx += dims[0]; sx = length[0]; }
            else if (cx >= dims[0]) { if (!px) continue; cx -= dims[0]; sx = -length[0]; }
            if (cy < 0) { if (!py) continue; cy += dims[1]; sy = length[1]; }
            else if (cy >= dims[1]) { if (!py) continue; cy -= dims[1]; sy = -length[1]; }
            if (cz < 0) { if (!pz) continue; cz += dims[2]; sz = length[2]; }
            else if (cz >= dims[2]) { if (!pz) continue; cz -= dims[2]; sz = -length[2]; }
            const auto cell = static_cast<std::size_t>((cz * dims[1] + cy) * dims[0] + cx);
            for (auto q = static_cast<std::size_t>(cstart[cell]), qe = static_cast<std::size_t>(cstart[cell + 1]); q < qe; ++q) {
              const std::int32_t j = cmem[q];
              if (static_cast<std::size_t>(j) <= i || (i_rigid && rigid[j])) continue;
              const double* pj = cpos + 4 * q;
              const double ddx = xi - pj[0] + sx, ddy = yi - pj[1] + sy, ddz = zi - pj[2] + sz;
              const double cut = ri + pj[3] + cut_skin;
              if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) out.push_back(j);
            }
          }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(row_start), out.end());
      new_offset[i + 1] = static_cast<std::int64_t>(out.size() - row_start);
    }
  };
  run(search, parts);
  for (std::size_t i = 0; i < n; ++i) new_offset[i + 1] += new_offset[i];
  std::vector<std::int32_t> new_nbr(static_cast<std::size_t>(new_offset[n]));
  std::vector<double> new_shear(3 * new_nbr.size(), 0.0), new_roll(3 * new_nbr.size(), 0.0);
  // Per range: its rows into the joined list, and the contact history of the
  // pairs present in both lists carried (rows are sorted).
  const bool carry = !offset.empty();
  auto join = [&](std::size_t k) {
    const std::size_t i0 = k * n / parts, ie = (k + 1) * n / parts;
    std::copy(rows_[k].begin(), rows_[k].end(), new_nbr.begin() + new_offset[i0]);
    if (!carry) return;
    for (std::size_t i = i0; i < ie; ++i) {
      std::int64_t a = offset[i], b = new_offset[i];
      const std::int64_t ae = offset[i + 1], be = new_offset[i + 1];
      while (a < ae && b < be) {
        if (partner[static_cast<std::size_t>(a)] < new_nbr[static_cast<std::size_t>(b)]) ++a;
        else if (partner[static_cast<std::size_t>(a)] > new_nbr[static_cast<std::size_t>(b)]) ++b;
        else {
          for (int q = 0; q < 3; ++q) {
            new_shear[static_cast<std::size_t>(3 * b + q)] = shear[static_cast<std::size_t>(3 * a + q)];
            new_roll[static_cast<std::size_t>(3 * b + q)] = roll[static_cast<std::size_t>(3 * a + q)];
          }
          ++a;
          ++b;
        }
      }
    }
  };
  run(join, parts);
  offset = std::move(new_offset);
  partner = std::move(new_nbr);
  shear = std::move(new_shear);
  roll = std::move(new_roll);
  x0 = p.x;
  y0 = p.y;
  z0 = p.z;
}

void NeighbourList::renumber(const std::vector<std::int32_t>& order, const std::vector<std::int32_t>& rank) {
  const std::size_t n = order.size();
  std::vector<double> sd;
  if (x0.size() == n)
    for (auto* v : {&x0, &y0, &z0}) permute(*v, order, sd);
  // The old neighbour list in the new numbering, rows sorted, history alongside,
  // so that build_neighbours() carries it as usual.
  if (!offset.empty()) {
    std::vector<std::int64_t> off(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::int64_t s = offset[i]; s < offset[i + 1]; ++s) {
        const std::int32_t a = rank[i], b2 = rank[static_cast<std::size_t>(partner[static_cast<std::size_t>(s)])];
        ++off[static_cast<std::size_t>(std::min(a, b2)) + 1];
      }
    for (std::size_t i = 0; i < n; ++i) off[i + 1] += off[i];
    std::vector<std::int64_t> fill(off.begin(), off.end() - 1);
    std::vector<std::pair<std::int32_t, std::int64_t>> ent(partner.size());  // (new partner, old slot)
    for (std::size_t i = 0; i < n; ++i)
      for (std::int64_t s = offset[i]; s < offset[i + 1]; ++s) {
        const std::int32_t a = rank[i], b2 = rank[static_cast<std::size_t>(partner[static_cast<std::size_t>(s)])];
        ent[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b2))]++)] = {std::max(a, b2), s};
      }
    std::vector<std::int32_t> nn(partner.size());
    std::vector<double> ns(shear.size()), nr(roll.size());
    for (std::size_t i = 0; i < n; ++i) {
      std::sort(ent.begin() + off[i], ent.begin() + off[i + 1]);
      for (std::int64_t s = off[i]; s < off[i + 1]; ++s) {
        const auto& e = ent[static_cast<std::size_t>(s)];
        nn[static_cast<std::size_t>(s)] = e.first;
        for (int k = 0; k < 3; ++k) {
          ns[static_cast<std::size_t>(3 * s + k)] = shear[static_cast<std::size_t>(3 * e.second + k)];
          nr[static_cast<std::size_t>(3 * s + k)] = roll[static_cast<std::size_t>(3 * e.second + k)];
        }
      }
    }
    offset = std::move(off);
    partner = std::move(nn);
    shear = std::move(ns);
    roll = std::move(nr);
  }
}

void NeighbourList::derive_live(std::size_t parts, const PartRunner& run) {
  live.resize(partner.size());
  const std::size_t ns = partner.size();
  auto part = [&](std::size_t k) {
    for (std::size_t s = k * ns / parts, se = (k + 1) * ns / parts; s < se; ++s) {
      const double* a = &shear[3 * s];
      const double* b = &roll[3 * s];
      live[s] = (a[0] != 0.0 || a[1] != 0.0 || a[2] != 0.0 || b[0] != 0.0 || b[1] != 0.0 || b[2] != 0.0) ? 1 : 0;
    }
  };
  run(part, parts);
}

void NeighbourList::derive_images(const PeriodicBox& box) {
  if (!box.any()) {
    image.clear();
    return;
  }
  const std::size_t n = offset.empty() ? 0 : offset.size() - 1;
  image.assign(3 * partner.size(), 0.0);
  const std::vector<double>* pos[3] = {&x0, &y0, &z0};
  for (int a = 0; a < 3; ++a) {
    if (!box.axis[a]) continue;
    const double len = box.length(a);
    const std::vector<double>& v = *pos[a];
    for (std::size_t i = 0; i < n; ++i)
      for (auto s = static_cast<std::size_t>(offset[i]); s < static_cast<std::size_t>(offset[i + 1]); ++s) {
        const double d = v[i] - v[static_cast<std::size_t>(partner[s])];
        image[3 * s + static_cast<std::size_t>(a)] = -len * std::round(d / len);
      }
  }
}

}  // namespace sinter::granular
