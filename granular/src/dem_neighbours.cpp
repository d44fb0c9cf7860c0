// The DEM system's neighbour builds: the wrap into a periodic box, the particle list's build
// (neighbour_list.cpp) and the Morton reordering of the storage before it, and the particle-wall lists of the
// analytic walls with their distances.
#include "sinter/granular/dem_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>
#include <functional>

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
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(p_.x[i] + p_.y[i] + p_.z[i])) {
      std::ostringstream o;
      o << "DEM blow-up at step " << steps_ << " (t = " << time_ << " s): particle " << i
        << " has a non-finite position; reduce dt (safe dt " << stability().safe_dt << " s)";
      throw DemBlowUp(o.str());
    }
  bool cell_too_small = false;
  const CellGrid g = NeighbourList::grid(p_, box, skin_, cell_too_small);
  if (cell_too_small) check_periodic_box();  // throws: the box is narrower than 3 cells
  if (settings_.reorder_interval > 0 && n > 1 && (builds_ - 1) % settings_.reorder_interval == 0) reorder(g);
  const PartRunner runner = part_runner();
  nl_.build(p_, g, skin_, build_part_count(), runner, has_kinematic_ ? kinematic_.data() : nullptr);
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

void DemSystem::derive_images() { nl_.derive_images(settings_.periodic); }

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

}  // namespace

void DemSystem::reorder(const CellGrid& g) {
  const std::size_t n = p_.size();
  // Cell coordinates on at most 21 bits per axis (coarsened for huge grids).
  int shift = 0;
  const long* dims = g.dims;
  while ((std::max({dims[0], dims[1], dims[2]}) >> shift) >= (1L << 21)) ++shift;
  std::vector<std::pair<std::uint64_t, std::int32_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double pos[3] = {p_.x[i], p_.y[i], p_.z[i]};
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const long c = std::min(dims[a] - 1, static_cast<long>((pos[a] - g.lo[a]) / g.h[a])) >> shift;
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
  // The old neighbour list in the new numbering, rows sorted, history alongside, so that the build carries
  // it as usual.
  nl_.renumber(order, rank);
  ++version_;
}

PartRunner DemSystem::part_runner() {
  return [this](const std::function<void(std::size_t)>& f, std::size_t parts) {
    std::function<void(std::size_t)> task = f;  // the team takes a task it may call through a non-const pointer
    run_parts(task, parts);
  };
}

void DemSystem::derive_live() {
  const PartRunner runner = part_runner();
  nl_.derive_live(build_part_count(), runner);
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
      if (wall_distance(w, nl_.x0[i], nl_.y0[i], nl_.z0[i], plane_points0_) < p_.radius[i] + skin_) {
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
  if (w < planes_.size()) return planes_[w].contact(x, y, z, &pp[3 * w]).distance;
  return cylinders_[w - planes_.size()].contact(x, y, z).distance;
}
}  // namespace sinter::granular
