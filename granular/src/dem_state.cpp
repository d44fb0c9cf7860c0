// The DEM system's whole state (DemSystem::state) and its restore: what a checkpoint holds, written and read
// back so that a restored run continues bitwise; restore() refuses a state that does not fit the system.
#include "sinter/granular/dem_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sinter::granular {

DemState DemSystem::state() const {
  DemState s;
  s.particles = p_;
  s.time = time_;
  s.steps = steps_;
  s.builds = builds_;
  for (int a = 0; a < 3; ++a) s.gravity[a] = g_[a];
  for (const auto& c : gravity_schedule_) s.gravity_schedule.insert(s.gravity_schedule.end(), {c.time, c.g[0], c.g[1], c.g[2]});
  const std::size_t n = p_.size();
  s.forces.resize(6 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const double f[6] = {fx_[i], fy_[i], fz_[i], tx_[i], ty_[i], tz_[i]};
    std::copy(f, f + 6, s.forces.begin() + static_cast<std::ptrdiff_t>(6 * i));
  }
  s.contacts_per_particle.assign(ncontact_.begin(), ncontact_.begin() + static_cast<std::ptrdiff_t>(n));
  s.nbr_offset = nl_.offset;
  s.nbr = nl_.partner;
  s.shear = nl_.shear;
  s.roll = nl_.roll;
  // Wall history in the dense layout of the checkpoints: 3 per (particle, wall).
  const std::size_t nw = planes_.size() + cylinders_.size();
  s.wall_shear.assign(3 * n * nw, 0.0);
  s.wall_roll.assign(3 * n * nw, 0.0);
  for (std::size_t e = 0; e < wall_i_.size() && 3 * e + 2 < wall_shear_.size(); ++e) {
    const std::size_t h = 3 * (static_cast<std::size_t>(wall_i_[e]) * nw + static_cast<std::size_t>(wall_w_[e]));
    for (std::size_t k = 0; k < 3; ++k) {
      s.wall_shear[h + k] = wall_shear_[3 * e + k];
      s.wall_roll[h + k] = wall_roll_[3 * e + k];
    }
  }
  s.build_positions.resize(nl_.x0.size() * 3);
  for (std::size_t i = 0; i < nl_.x0.size(); ++i) {
    s.build_positions[3 * i] = nl_.x0[i];
    s.build_positions[3 * i + 1] = nl_.y0[i];
    s.build_positions[3 * i + 2] = nl_.z0[i];
  }
  for (const auto& w : planes_) s.plane_points.insert(s.plane_points.end(), {w.point[0], w.point[1], w.point[2]});
  s.plane_points_build = plane_points0_;
  s.last_ke = last_ke_;
  s.peak_overlap = peak_overlap_;
  s.max_overlap = max_overlap_;
  s.contacts = contacts_;
  for (const auto& m : meshes_) {
    s.mesh_features.insert(s.mesh_features.end(), m.slot_features().begin(), m.slot_features().end());
    s.mesh_shear.insert(s.mesh_shear.end(), m.slot_shear().begin(), m.slot_shear().end());
    s.mesh_roll.insert(s.mesh_roll.end(), m.slot_roll().begin(), m.slot_roll().end());
    s.mesh_normals.insert(s.mesh_normals.end(), m.slot_normals().begin(), m.slot_normals().end());
    s.mesh_build_times.push_back(m.build_time());
  }
  s.mesh_builds = mesh_builds_;
  return s;
}

void DemSystem::restore(const DemState& s) {
  const std::size_t n = s.particles.size();
  if (n != p_.size()) throw std::invalid_argument("DEM restore: the state has " + std::to_string(n) +
                                                  " particles, the system " + std::to_string(p_.size()));
  if (s.plane_points.size() != 3 * planes_.size() || s.wall_shear.size() != 3 * n * (planes_.size() + cylinders_.size()) ||
      s.wall_roll.size() != s.wall_shear.size())
    throw std::invalid_argument("DEM restore: the state's walls do not match the scene's");
  if (s.forces.size() != 6 * n || s.nbr_offset.size() != (s.nbr_offset.empty() ? 0 : n + 1))
    throw std::invalid_argument("DEM restore: inconsistent state arrays");
  // The neighbour list indexes the history and the particles: it must be a valid CSR list of them.
  if (!s.nbr_offset.empty()) {
    if (s.nbr_offset.front() != 0 || s.nbr_offset.back() != static_cast<std::int64_t>(s.nbr.size()))
      throw std::invalid_argument("DEM restore: the neighbour list's offsets do not span it");
    for (std::size_t i = 0; i < n; ++i)
      if (s.nbr_offset[i + 1] < s.nbr_offset[i]) throw std::invalid_argument("DEM restore: neighbour offsets decrease");
    for (const std::int32_t j : s.nbr)
      if (j < 0 || static_cast<std::size_t>(j) >= n) throw std::invalid_argument("DEM restore: a neighbour index is out of range");
  }
  if (s.shear.size() != 3 * s.nbr.size() || s.roll.size() != s.shear.size())
    throw std::invalid_argument("DEM restore: the contact history does not match the neighbour list");
  if (s.build_positions.size() != (s.nbr_offset.empty() ? s.build_positions.size() : 3 * n) ||
      s.build_positions.size() % 3 != 0 || s.gravity_schedule.size() % 4 != 0 ||
      s.plane_points_build.size() % 3 != 0)
    throw std::invalid_argument("DEM restore: inconsistent state arrays");
  for (const auto* v : {&s.particles.x, &s.particles.y, &s.particles.z, &s.particles.radius})
    for (const double x : *v)
      if (!std::isfinite(x)) throw std::invalid_argument("DEM restore: a particle position or radius is not finite");
  const std::size_t slots = n * MeshWall::kSlots;
  if (s.mesh_build_times.size() != meshes_.size() || s.mesh_features.size() != slots * meshes_.size() ||
      s.mesh_shear.size() != 3 * slots * meshes_.size() || s.mesh_roll.size() != s.mesh_shear.size() ||
      s.mesh_normals.size() != s.mesh_shear.size())
    throw std::invalid_argument("DEM restore: the state's mesh walls do not match the scene's");
  p_ = s.particles;
  if (p_.id.size() != n) {  // a state without ids: stored in id order
    p_.id.resize(n);
    for (std::size_t i = 0; i < n; ++i) p_.id[i] = static_cast<std::int32_t>(i);
  }
  derive_per_particle();  // throws if the ids are not a permutation
  ++version_;
  time_ = s.time;
  steps_ = s.steps;
  builds_ = s.builds;
  mesh_builds_ = s.mesh_builds;
  for (int a = 0; a < 3; ++a) g_[a] = s.gravity[a];
  gravity_schedule_.clear();
  for (std::size_t k = 0; k + 3 < s.gravity_schedule.size(); k += 4)
    gravity_schedule_.push_back({s.gravity_schedule[k], {s.gravity_schedule[k + 1], s.gravity_schedule[k + 2], s.gravity_schedule[k + 3]}});
  apply_friction_schedule();
  nl_.offset = s.nbr_offset;
  nl_.partner = s.nbr;
  nl_.shear = s.shear;
  nl_.roll = s.roll;
  const std::size_t nb = s.build_positions.size() / 3;
  nl_.x0.resize(nb); nl_.y0.resize(nb); nl_.z0.resize(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    nl_.x0[i] = s.build_positions[3 * i];
    nl_.y0[i] = s.build_positions[3 * i + 1];
    nl_.z0[i] = s.build_positions[3 * i + 2];
  }
  for (std::size_t w = 0; w < planes_.size(); ++w)
    for (int a = 0; a < 3; ++a) planes_[w].point[a] = s.plane_points[3 * w + static_cast<std::size_t>(a)];
  plane_points0_ = s.plane_points_build;
  wall_i_.clear();
  wall_w_.clear();
  wall_shear_.clear();
  wall_roll_.clear();
  if (!nl_.offset.empty()) {
    build_wall_lists();  // the list of the last build, then its history from the dense layout
    const std::size_t nw = planes_.size() + cylinders_.size();
    for (std::size_t e = 0; e < wall_i_.size(); ++e) {
      const std::size_t h = 3 * (static_cast<std::size_t>(wall_i_[e]) * nw + static_cast<std::size_t>(wall_w_[e]));
      for (std::size_t k = 0; k < 3; ++k) {
        wall_shear_[3 * e + k] = s.wall_shear[h + k];
        wall_roll_[3 * e + k] = s.wall_roll[h + k];
      }
    }
  }
  for (std::size_t w = 0; w < meshes_.size(); ++w) {
    MeshWall& m = meshes_[w];
    const auto off = static_cast<std::ptrdiff_t>(w * slots);
    // The near list is a function of the build positions and the mesh pose at its own build: rebuild it
    // exactly as it was, then put the history back.
    if (!nl_.offset.empty())
      m.build_near(nl_.x0.data(), nl_.y0.data(), nl_.z0.data(), p_.radius.data(), n, skin_, s.mesh_build_times[w]);
    std::copy(s.mesh_features.begin() + off, s.mesh_features.begin() + off + static_cast<std::ptrdiff_t>(slots),
              m.slot_features().begin());
    std::copy(s.mesh_shear.begin() + 3 * off, s.mesh_shear.begin() + 3 * off + static_cast<std::ptrdiff_t>(3 * slots),
              m.slot_shear().begin());
    std::copy(s.mesh_roll.begin() + 3 * off, s.mesh_roll.begin() + 3 * off + static_cast<std::ptrdiff_t>(3 * slots),
              m.slot_roll().begin());
    std::copy(s.mesh_normals.begin() + 3 * off,
              s.mesh_normals.begin() + 3 * off + static_cast<std::ptrdiff_t>(3 * slots), m.slot_normals().begin());
  }
  last_ke_ = s.last_ke;
  peak_overlap_ = s.peak_overlap;
  max_overlap_ = s.max_overlap;
  contacts_ = s.contacts;
  derive_live();
  derive_images();
  setup_threads();
  for (std::size_t i = 0; i < n; ++i) {
    fx_[i] = s.forces[6 * i]; fy_[i] = s.forces[6 * i + 1]; fz_[i] = s.forces[6 * i + 2];
    tx_[i] = s.forces[6 * i + 3]; ty_[i] = s.forces[6 * i + 4]; tz_[i] = s.forces[6 * i + 5];
    ncontact_[i] = i < s.contacts_per_particle.size() ? s.contacts_per_particle[i] : 0;
  }
}
}  // namespace sinter::granular
