// The DEM system's neighbour lists: the cell list and half Verlet list of a build (with the contact history
// carried over from the last one), the Morton reordering of the storage, the slots' live flags, and the
// particle-wall lists of the analytic walls with their distances.
#include "sinter/granular/dem_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>
#include "dem_parallel.hpp"

namespace sinter::granular {

// One range with one thread; else 4 per thread, a few thousand particles each.
std::size_t DemSystem::build_part_count() const {
  const auto nt = static_cast<std::size_t>(std::max(1, settings_.threads));
  return nt == 1 ? 1 : 4 * nt;
}

void DemSystem::build_neighbours() {
  const std::size_t n = p_.size();
  ++builds_;
  const PeriodicBox& box = settings_.periodic;
  if (box.any()) wrap_positions();
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double c[3] = {p_.x[i], p_.y[i], p_.z[i]};
    if (!std::isfinite(c[0] + c[1] + c[2])) {
      std::ostringstream o;
      o << "DEM blow-up at step " << steps_ << " (t = " << time_ << " s): particle " << i
        << " has a non-finite position; reduce dt (safe dt " << stability().safe_dt << " s)";
      throw DemBlowUp(o.str());
    }
    for (int a = 0; a < 3; ++a) { lo[a] = std::min(lo[a], c[a]); hi[a] = std::max(hi[a], c[a]); }
    rmax = std::max(rmax, p_.radius[i]);
  }
  double h = 2.0 * rmax + skin_;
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
  long dims[3];
  double hc[3] = {h, h, h}, length[3] = {0.0, 0.0, 0.0};
  for (int a = 0; a < 3; ++a) {
    dims[a] = std::max(1L, static_cast<long>((hi[a] - lo[a]) / h) + 1);
    if (!box.axis[a]) continue;
    length[a] = box.length(a);
    dims[a] = std::max(3L, static_cast<long>(length[a] / h));
    hc[a] = length[a] / static_cast<double>(dims[a]);
    if (hc[a] < 2.0 * rmax + skin_) check_periodic_box();  // throws: the box is narrower than 3 cells
  }
  if (settings_.reorder_interval > 0 && n > 1 && (builds_ - 1) % settings_.reorder_interval == 0) reorder(lo, hc, dims);
  const long ncell = n > 0 ? dims[0] * dims[1] * dims[2] : 1;
  auto cell_of = [&](std::size_t i, long c[3]) {
    const double pos[3] = {p_.x[i], p_.y[i], p_.z[i]};
    for (int a = 0; a < 3; ++a) c[a] = std::min(dims[a] - 1, static_cast<long>((pos[a] - lo[a]) / hc[a]));
  };
  const bool px = box.axis[0], py = box.axis[1], pz = box.axis[2];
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
      cell_xyzr_[4 * k] = p_.x[i];
      cell_xyzr_[4 * k + 1] = p_.y[i];
      cell_xyzr_[4 * k + 2] = p_.z[i];
      cell_xyzr_[4 * k + 3] = p_.radius[i];
    }
    for (std::size_t c = static_cast<std::size_t>(ncell); c > 0; --c) fill[c] = fill[c - 1];
    fill[0] = 0;
  }
  // The rows, in particle ranges on the team: each range lists its rows'
  // partners (sorted) and their counts; the ranges are joined in order.
  std::vector<std::int64_t> new_offset(n + 1, 0);
  const std::size_t parts = build_part_count();
  build_rows_.resize(parts);
  auto search = [&](std::size_t k) {
    // Local copies of the pointers: the appends could alias the members, which the
    // compiler would then reload on every candidate.
    const std::int64_t* __restrict cstart = cell_start_.data();
    const std::int32_t* __restrict cmem = cell_members_.data();
    const double* __restrict cpos = cell_xyzr_.data();
    const double skin = skin_;
    std::vector<std::int32_t>& out = build_rows_[k];
    out.clear();
    for (std::size_t i = k * n / parts, ie = (k + 1) * n / parts; i < ie; ++i) {
      long c[3];
      cell_of(i, c);
      const double xi = p_.x[i], yi = p_.y[i], zi = p_.z[i], ri = p_.radius[i];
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
              if (static_cast<std::size_t>(j) <= i) continue;
              const double* pj = cpos + 4 * q;
              const double ddx = xi - pj[0] + sx, ddy = yi - pj[1] + sy, ddz = zi - pj[2] + sz;
              const double cut = ri + pj[3] + skin;
              if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) out.push_back(j);
            }
          }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(row_start), out.end());
      new_offset[i + 1] = static_cast<std::int64_t>(out.size() - row_start);
    }
  };
  run_parts(search, parts);
  for (std::size_t i = 0; i < n; ++i) new_offset[i + 1] += new_offset[i];
  std::vector<std::int32_t> new_nbr(static_cast<std::size_t>(new_offset[n]));
  std::vector<double> new_shear(3 * new_nbr.size(), 0.0), new_roll(3 * new_nbr.size(), 0.0);
  // Per range: its rows into the joined list, and the contact history of the
  // pairs present in both lists carried (rows are sorted).
  const bool carry = !nbr_offset_.empty();
  auto join = [&](std::size_t k) {
    const std::size_t i0 = k * n / parts, ie = (k + 1) * n / parts;
    std::copy(build_rows_[k].begin(), build_rows_[k].end(), new_nbr.begin() + new_offset[i0]);
    if (!carry) return;
    for (std::size_t i = i0; i < ie; ++i) {
      std::int64_t a = nbr_offset_[i], b = new_offset[i];
      const std::int64_t ae = nbr_offset_[i + 1], be = new_offset[i + 1];
      while (a < ae && b < be) {
        if (nbr_[static_cast<std::size_t>(a)] < new_nbr[static_cast<std::size_t>(b)]) ++a;
        else if (nbr_[static_cast<std::size_t>(a)] > new_nbr[static_cast<std::size_t>(b)]) ++b;
        else {
          for (int q = 0; q < 3; ++q) {
            new_shear[static_cast<std::size_t>(3 * b + q)] = shear_[static_cast<std::size_t>(3 * a + q)];
            new_roll[static_cast<std::size_t>(3 * b + q)] = roll_[static_cast<std::size_t>(3 * a + q)];
          }
          ++a;
          ++b;
        }
      }
    }
  };
  run_parts(join, parts);
  nbr_offset_ = std::move(new_offset);
  nbr_ = std::move(new_nbr);
  shear_ = std::move(new_shear);
  roll_ = std::move(new_roll);
  x0_ = p_.x;
  y0_ = p_.y;
  z0_ = p_.z;
  plane_points0_.clear();
  for (const auto& w : planes_) plane_points0_.insert(plane_points0_.end(), {w.point[0], w.point[1], w.point[2]});
  build_wall_lists();
  build_mesh_near();
  derive_live();
  derive_images();
  setup_threads();
}

void DemSystem::wrap_positions() {
  const PeriodicBox& box = settings_.periodic;
  std::vector<double>* pos[3] = {&p_.x, &p_.y, &p_.z};
  for (int a = 0; a < 3; ++a) {
    if (!box.axis[a]) continue;
    const double lo = box.lo[a], len = box.length(a);
    for (double& v : *pos[a]) {
      if (v >= lo && v < lo + len) continue;
      v -= len * std::floor((v - lo) / len);
      if (v >= lo + len) v -= len;  // rounding of a value just below a face
      if (v < lo) v = lo;
    }
  }
}

// The nearest image of each slot's partner from the build positions: within the list's cut-off (under a third
// of the box) only one image is, so it is the one the build found.
void DemSystem::derive_images() {
  const PeriodicBox& box = settings_.periodic;
  if (!box.any()) {
    image_.clear();
    return;
  }
  const std::size_t n = p_.size();
  image_.assign(3 * nbr_.size(), 0.0);
  const std::vector<double>* pos[3] = {&x0_, &y0_, &z0_};
  for (int a = 0; a < 3; ++a) {
    if (!box.axis[a]) continue;
    const double len = box.length(a);
    const std::vector<double>& v = *pos[a];
    for (std::size_t i = 0; i < n; ++i)
      for (auto s = static_cast<std::size_t>(nbr_offset_[i]); s < static_cast<std::size_t>(nbr_offset_[i + 1]); ++s) {
        const double d = v[i] - v[static_cast<std::size_t>(nbr_[s])];
        image_[3 * s + static_cast<std::size_t>(a)] = -len * std::round(d / len);
      }
  }
}

namespace {
// Spreads the low 21 bits of v to every third bit (Morton interleaving).
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

template <class T>
void permute(std::vector<T>& v, const std::vector<std::int32_t>& order, std::vector<T>& scratch) {
  const std::size_t n = order.size();
  scratch.resize(n);
  for (std::size_t k = 0; k < n; ++k) scratch[k] = v[static_cast<std::size_t>(order[k])];
  std::copy(scratch.begin(), scratch.end(), v.begin());
}
}  // namespace

void DemSystem::reorder(const double lo[3], const double h[3], const long dims[3]) {
  const std::size_t n = p_.size();
  // Cell coordinates on at most 21 bits per axis (coarsened for huge grids).
  int shift = 0;
  while ((std::max({dims[0], dims[1], dims[2]}) >> shift) >= (1L << 21)) ++shift;
  std::vector<std::pair<std::uint64_t, std::int32_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double pos[3] = {p_.x[i], p_.y[i], p_.z[i]};
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const long c = std::min(dims[a] - 1, static_cast<long>((pos[a] - lo[a]) / h[a])) >> shift;
      code |= spread3(static_cast<std::uint64_t>(c)) << a;
    }
    key[i] = {code, static_cast<std::int32_t>(i)};
  }
  std::sort(key.begin(), key.end());  // (code, current index): unique keys, deterministic
  std::vector<std::int32_t> order(n), rank(n);
  bool same = true;
  for (std::size_t k = 0; k < n; ++k) {
    order[k] = key[k].second;
    rank[static_cast<std::size_t>(key[k].second)] = static_cast<std::int32_t>(k);
    same = same && key[k].second == static_cast<std::int32_t>(k);
  }
  if (same) return;
  ++reorders_;
  std::vector<double> sd;
  std::vector<std::int32_t> si;
  for (auto* v : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.radius}) permute(*v, order, sd);
  permute(p_.type, order, si);
  permute(p_.id, order, si);
  // Forces are recomputed after every build; permuted anyway so the arrays stay consistent.
  for (auto* v : {&fx_, &fy_, &fz_, &tx_, &ty_, &tz_}) permute(*v, order, sd);
  permute(ncontact_, order, si);
  if (x0_.size() == n)
    for (auto* v : {&x0_, &y0_, &z0_}) permute(*v, order, sd);
  for (auto& m : meshes_) m.permute(order);
  // The wall list in the new numbering, sorted by (particle, wall), history alongside.
  if (!wall_i_.empty()) {
    std::vector<std::tuple<std::int32_t, std::int32_t, std::size_t>> ent(wall_i_.size());
    for (std::size_t e = 0; e < wall_i_.size(); ++e) ent[e] = {rank[static_cast<std::size_t>(wall_i_[e])], wall_w_[e], e};
    std::sort(ent.begin(), ent.end());
    std::vector<double> ns(wall_shear_.size()), nr(wall_roll_.size());
    for (std::size_t e = 0; e < ent.size(); ++e) {
      const auto [ni, w, old] = ent[e];
      wall_i_[e] = ni;
      wall_w_[e] = w;
      for (std::size_t k = 0; k < 3; ++k) {
        ns[3 * e + k] = wall_shear_[3 * old + k];
        nr[3 * e + k] = wall_roll_[3 * old + k];
      }
    }
    wall_shear_ = std::move(ns);
    wall_roll_ = std::move(nr);
  }
  derive_per_particle();  // the same formula per particle: bitwise the values they had
  // The old neighbour list in the new numbering, rows sorted, history alongside,
  // so that build_neighbours() carries it as usual.
  if (!nbr_offset_.empty()) {
    std::vector<std::int64_t> off(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::int64_t s = nbr_offset_[i]; s < nbr_offset_[i + 1]; ++s) {
        const std::int32_t a = rank[i], b2 = rank[static_cast<std::size_t>(nbr_[static_cast<std::size_t>(s)])];
        ++off[static_cast<std::size_t>(std::min(a, b2)) + 1];
      }
    for (std::size_t i = 0; i < n; ++i) off[i + 1] += off[i];
    std::vector<std::int64_t> fill(off.begin(), off.end() - 1);
    std::vector<std::pair<std::int32_t, std::int64_t>> ent(nbr_.size());  // (new partner, old slot)
    for (std::size_t i = 0; i < n; ++i)
      for (std::int64_t s = nbr_offset_[i]; s < nbr_offset_[i + 1]; ++s) {
        const std::int32_t a = rank[i], b2 = rank[static_cast<std::size_t>(nbr_[static_cast<std::size_t>(s)])];
        ent[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b2))]++)] = {std::max(a, b2), s};
      }
    std::vector<std::int32_t> nn(nbr_.size());
    std::vector<double> ns(shear_.size()), nr(roll_.size());
    for (std::size_t i = 0; i < n; ++i) {
      std::sort(ent.begin() + off[i], ent.begin() + off[i + 1]);
      for (std::int64_t s = off[i]; s < off[i + 1]; ++s) {
        const auto& e = ent[static_cast<std::size_t>(s)];
        nn[static_cast<std::size_t>(s)] = e.first;
        for (int k = 0; k < 3; ++k) {
          ns[static_cast<std::size_t>(3 * s + k)] = shear_[static_cast<std::size_t>(3 * e.second + k)];
          nr[static_cast<std::size_t>(3 * s + k)] = roll_[static_cast<std::size_t>(3 * e.second + k)];
        }
      }
    }
    nbr_offset_ = std::move(off);
    nbr_ = std::move(nn);
    shear_ = std::move(ns);
    roll_ = std::move(nr);
  }
  ++version_;
}

void DemSystem::derive_live() {
  live_.resize(nbr_.size());
  const std::size_t ns = nbr_.size(), parts = build_part_count();
  auto part = [&](std::size_t k) {
    for (std::size_t s = k * ns / parts, se = (k + 1) * ns / parts; s < se; ++s) {
      const double* a = &shear_[3 * s];
      const double* b = &roll_[3 * s];
      live_[s] = (a[0] != 0.0 || a[1] != 0.0 || a[2] != 0.0 || b[0] != 0.0 || b[1] != 0.0 || b[2] != 0.0) ? 1 : 0;
    }
  };
  run_parts(part, parts);
}

// The (particle, wall) list from the build positions; the history of pairs in
// both the old and the new list is carried (both are sorted by (particle,
// wall)), the others start from zero.
void DemSystem::build_wall_lists() {
  const std::size_t n = p_.size(), nw = planes_.size() + cylinders_.size();
  std::vector<std::int32_t> ni, nwl;
  ni.reserve(wall_i_.size());
  nwl.reserve(wall_w_.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t w = 0; w < nw; ++w)
      if (wall_distance(w, x0_[i], y0_[i], z0_[i], plane_points0_) < p_.radius[i] + skin_) {
        ni.push_back(static_cast<std::int32_t>(i));
        nwl.push_back(static_cast<std::int32_t>(w));
      }
  std::vector<double> ns(3 * ni.size(), 0.0), nr(3 * ni.size(), 0.0);
  const std::size_t old = std::min(wall_i_.size(), wall_shear_.size() / 3);
  for (std::size_t a = 0, b = 0; a < old && b < ni.size();) {
    const auto ka = std::pair{wall_i_[a], wall_w_[a]}, kb = std::pair{ni[b], nwl[b]};
    if (ka < kb) ++a;
    else if (kb < ka) ++b;
    else {
      for (std::size_t k = 0; k < 3; ++k) {
        ns[3 * b + k] = wall_shear_[3 * a + k];
        nr[3 * b + k] = wall_roll_[3 * a + k];
      }
      ++a;
      ++b;
    }
  }
  wall_i_ = std::move(ni);
  wall_w_ = std::move(nwl);
  wall_shear_ = std::move(ns);
  wall_roll_ = std::move(nr);
}

double DemSystem::wall_distance(std::size_t w, double x, double y, double z, const std::vector<double>& pp) const {
  if (w < planes_.size()) {
    const PlaneWall& pw = planes_[w];
    const double* q = &pp[3 * w];
    const double d = (x - q[0]) * pw.normal[0] + (y - q[1]) * pw.normal[1] + (z - q[2]) * pw.normal[2];
    if (pw.extent > 0.0) {
      const double px = x - d * pw.normal[0] - q[0], py = y - d * pw.normal[1] - q[1], pz = z - d * pw.normal[2] - q[2];
      if (px * px + py * py + pz * pz > pw.extent * pw.extent) return 1e300;
    }
    return d;
  }
  const CylinderWall& cw = cylinders_[w - planes_.size()];
  const double ux = x - cw.centre[0], uy = y - cw.centre[1];
  const double rho = std::sqrt(ux * ux + uy * uy);
  if (z < cw.z_min || z > cw.z_max || rho == 0.0) return 1e300;
  return cw.inside ? cw.radius - rho : rho - cw.radius;
}
}  // namespace sinter::granular
