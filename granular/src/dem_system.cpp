#include "sinter/granular/dem_system.hpp"
#include "sinter/granular/thread_team.hpp"
#include "dem_parallel.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>
#include <limits>
#include <numbers>
#include <sstream>

// The DEM system composing the step: construction and parameters, walls and gravity, the mesh walls' lists
// and forces, the force phase's order (dem_forces.cpp), the kick-drift integration and the walls' motion.
namespace sinter::granular {
namespace {
constexpr double kPi = std::numbers::pi;
// The mass of a kinematic particle: m_i m_j / (m_i + m_j) = m_j to rounding for any real sphere. Pairs of two
// kinematic ones are not in the neighbour list (their forces would act on nothing, and a sintered part's
// necks overlap far more than a contact may).
constexpr double kKinematicMass = 1e100;
}  // namespace

DemSystem::~DemSystem() = default;
DemSystem::DemSystem(DemSystem&&) noexcept = default;
DemSystem& DemSystem::operator=(DemSystem&&) noexcept = default;

ThreadTeam& DemSystem::team() {
  const auto nt = static_cast<std::size_t>(std::max(1, settings_.threads));
  if (!team_ || team_->size() != nt) team_ = std::make_unique<ThreadTeam>(nt);
  return *team_;
}

DemSystem::DemSystem(ParticleStore particles, std::vector<MaterialType> types, DemSettings settings)
    : p_(std::move(particles)), types_(std::move(types)), ntypes_(static_cast<int>(types_.size())),
      settings_(settings) {
  if (types_.empty()) throw std::invalid_argument("DEM: at least one material type is required");
  if (!(settings_.dt > 0.0)) throw std::invalid_argument("DEM: dt must be positive");
  const std::size_t n = p_.size();
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.type[i] < 1 || p_.type[i] > ntypes_)
      throw std::invalid_argument("DEM: particle " + std::to_string(i) + " has type " + std::to_string(p_.type[i]) +
                                  ", but only " + std::to_string(ntypes_) + " material types are defined");
    rmax = std::max(rmax, p_.radius[i]);
    initial_speed_ = std::max(initial_speed_, std::sqrt(p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]));
  }
  skin_ = settings_.skin > 0.0 ? settings_.skin : 0.2 * rmax;
  p_.id.resize(n);  // the given order is the id order
  for (std::size_t i = 0; i < n; ++i) p_.id[i] = static_cast<std::int32_t>(i);
  derive_per_particle();
  for (auto* v : {&fx_, &fy_, &fz_, &tx_, &ty_, &tz_}) v->assign(n, 0.0);
  ncontact_.assign(n, 0);
  const auto nt = static_cast<std::size_t>(ntypes_ * ntypes_);
  coeffs_.resize(nt);
  params_.resize(nt);
  pair_set_.assign(nt, false);
  if (!(settings_.frictionless_until >= 0.0) || !std::isfinite(settings_.frictionless_until))
    throw std::invalid_argument("DEM: frictionless_until must be a finite time >= 0");
  friction_off_ = !(settings_.frictionless_until <= time_ + 1e-15);
  check_periodic_box();
}

void DemSystem::check_periodic_box() const {
  const PeriodicBox& b = settings_.periodic;
  if (!b.any()) return;
  double rmax = 0.0;
  for (double r : p_.radius) rmax = std::max(rmax, r);
  static const char* const kAxis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!b.axis[a]) continue;
    if (!std::isfinite(b.lo[a]) || !std::isfinite(b.hi[a]) || !(b.hi[a] > b.lo[a]))
      throw std::invalid_argument(std::string("DEM: periodic box along ") + kAxis[a] + " needs finite lo < hi");
    // Three neighbour cells: the cells either side of a cell are distinct, so a pair is found once.
    const double cell = 2.0 * rmax + skin_;
    if (b.length(a) < 3.0 * cell) {
      std::ostringstream o;
      o << "DEM: the periodic box is " << b.length(a) << " m long along " << kAxis[a] << ", less than its minimum "
        << 3.0 * cell << " m (3 neighbour cells of 2 r_max + skin = " << cell << " m)";
      throw std::invalid_argument(o.str());
    }
  }
}

void DemSystem::set_type_velocity(std::int32_t type, double vx, double vy, double vz) {
  if (type < 1 || type > static_cast<std::int32_t>(types_.size()) || !types_[static_cast<std::size_t>(type - 1)].kinematic)
    throw std::invalid_argument("DEM: set_type_velocity needs a kinematic type");
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.type[i] == type) {
      p_.vx[i] = vx, p_.vy[i] = vy, p_.vz[i] = vz;
      p_.wx[i] = p_.wy[i] = p_.wz[i] = 0.0;
    }
  ++version_;
}

void DemSystem::derive_per_particle() {
  const std::size_t n = p_.size();
  mass_.resize(n);
  inertia_.resize(n);
  inv_mass_.resize(n);
  inv_inertia_.resize(n);
  index_of_id_.assign(n, -1);
  identity_ = true;
  has_kinematic_ = false;
  kinematic_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p_.radius[i];
    const MaterialType& t = types_[static_cast<std::size_t>(p_.type[i] - 1)];
    if (t.kinematic) {
      mass_[i] = inertia_[i] = kKinematicMass;
      inv_mass_[i] = inv_inertia_[i] = 0.0;
      has_kinematic_ = true;
      kinematic_[i] = 1;
    } else {
      mass_[i] = t.density * 4.0 / 3.0 * kPi * r * r * r;
      inertia_[i] = 0.4 * mass_[i] * r * r;
      inv_mass_[i] = 1.0 / mass_[i];
      inv_inertia_[i] = 1.0 / inertia_[i];
    }
    const auto id = static_cast<std::size_t>(p_.id[i]);
    if (id >= n || index_of_id_[id] >= 0) throw std::invalid_argument("DEM: particle ids must be a permutation of 0..n-1");
    index_of_id_[id] = static_cast<std::int32_t>(i);
    identity_ = identity_ && id == i;
  }
}

const ParticleStore& DemSystem::particles() const {
  if (identity_) return p_;
  if (view_version_ != version_) {
    const std::size_t n = p_.size();
    view_ = p_;
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(index_of_id_[k]);
      view_.x[k] = p_.x[i]; view_.y[k] = p_.y[i]; view_.z[k] = p_.z[i];
      view_.vx[k] = p_.vx[i]; view_.vy[k] = p_.vy[i]; view_.vz[k] = p_.vz[i];
      view_.wx[k] = p_.wx[i]; view_.wy[k] = p_.wy[i]; view_.wz[k] = p_.wz[i];
      view_.radius[k] = p_.radius[i]; view_.type[k] = p_.type[i];
      view_.id[k] = static_cast<std::int32_t>(k);
    }
    view_version_ = version_;
  }
  return view_;
}

void DemSystem::set_pair(std::int32_t t1, std::int32_t t2, const PairParameters& p) {
  if (t1 < 1 || t2 < 1 || t1 > ntypes_ || t2 > ntypes_) throw std::invalid_argument("DEM: pair type out of range");
  PairParameters q = p;
  if (q.normal == NormalModel::HertzMaterial) {
    const auto& a = types_[static_cast<std::size_t>(t1 - 1)];
    const auto& b = types_[static_cast<std::size_t>(t2 - 1)];
    q.youngs_modulus_i = a.youngs_modulus;
    q.poisson_i = a.poisson;
    q.youngs_modulus_j = b.youngs_modulus;
    q.poisson_j = b.poisson;
  }
  const PairCoefficients c = coefficients_now(q);
  for (auto [u, v] : {std::pair{t1, t2}, std::pair{t2, t1}}) {
    const auto k = static_cast<std::size_t>((u - 1) * ntypes_ + (v - 1));
    coeffs_[k] = c;
    params_[k] = q;
    pair_set_[k] = true;
  }
}

PairCoefficients DemSystem::coefficients_now(const PairParameters& q) const {
  PairCoefficients c = make_coefficients(q);
  if (friction_off_) c.friction = c.rolling_friction = 0.0;
  return c;
}

// The same test as the gravity schedule's: the change takes effect at the first step that ends at or
// after its time, so a branch started before it switches where the straight run does.
void DemSystem::apply_friction_schedule() {
  const bool off = !(settings_.frictionless_until <= time_ + 1e-15);
  if (off == friction_off_) return;
  friction_off_ = off;
  for (std::size_t k = 0; k < coeffs_.size(); ++k)
    if (pair_set_[k]) coeffs_[k] = coefficients_now(params_[k]);
}

void DemSystem::add_plane(const PlaneWall& w) {
  const double n = std::sqrt(w.normal[0] * w.normal[0] + w.normal[1] * w.normal[1] + w.normal[2] * w.normal[2]);
  if (!(n > 0.0)) throw std::invalid_argument("DEM: plane normal must be non-zero");
  PlaneWall u = w;
  for (double& c : u.normal) c /= n;
  for (int a = 0; a < 3; ++a)
    if (settings_.periodic.axis[a] && std::abs(u.normal[a]) > 1e-12)
      throw std::invalid_argument("DEM: a plane wall whose normal has a component along a periodic axis (it would "
                                  "cut the repeating box)");
  if (settings_.periodic.any() && u.extent > 0.0)
    throw std::invalid_argument("DEM: a finite disc plane cannot be used with periodic boundaries (it would not "
                                "repeat across the faces)");
  planes_.push_back(u);
  plane_load_.push_back({});
  wall_shear_.assign(3 * wall_i_.size(), 0.0);
  wall_roll_ = wall_shear_;
}

void DemSystem::add_cylinder(const CylinderWall& w) {
  if (!(w.radius > 0.0)) throw std::invalid_argument("DEM: cylinder radius must be positive");
  if (settings_.periodic.any()) throw std::invalid_argument("DEM: cylinder walls cannot be used with periodic boundaries");
  cylinders_.push_back(w);
  cylinder_load_.push_back({});
  wall_shear_.assign(3 * wall_i_.size(), 0.0);
  wall_roll_ = wall_shear_;
}

std::size_t DemSystem::add_mesh(MeshWall w) {
  if (w.type() < 1 || w.type() > ntypes_) throw std::invalid_argument("DEM: mesh wall '" + w.name() + "' has an unknown type");
  if (settings_.periodic.any())
    throw std::invalid_argument("DEM: mesh wall '" + w.name() + "' cannot be used with periodic boundaries");
  w.resize(p_.size());
  meshes_.push_back(std::move(w));
  nl_.offset.clear();  // force a build (and the mesh's near list) before the next forces
  return meshes_.size() - 1;
}

void DemSystem::set_gravity(double gx, double gy, double gz) {
  g_[0] = gx;
  g_[1] = gy;
  g_[2] = gz;
  g_peak_ = std::max(g_peak_, std::sqrt(gx * gx + gy * gy + gz * gz));
}

void DemSystem::schedule_gravity(const GravityChange& c) {
  g_peak_ = std::max(g_peak_, std::sqrt(c.g[0] * c.g[0] + c.g[1] * c.g[1] + c.g[2] * c.g[2]));
  gravity_schedule_.push_back(c);
  std::sort(gravity_schedule_.begin(), gravity_schedule_.end(),
            [](const GravityChange& a, const GravityChange& b) { return a.time < b.time; });
}




// The mesh walls' near lists, at a build or for a mesh that drifted alone: with threads, in particle ranges on the
// team (any range on any thread; concatenated in range order, so the lists are
// those of the serial build).
void DemSystem::build_mesh_near(const std::vector<char>* due) {
  const auto nt = static_cast<std::size_t>(std::max(1, settings_.threads));
  const std::size_t n = p_.size();
  auto wanted = [&](std::size_t m) { return due == nullptr || (*due)[m] != 0; };
  if (nt == 1 || meshes_.empty()) {
    for (std::size_t m = 0; m < meshes_.size(); ++m)
      if (wanted(m)) meshes_[m].build_near(nl_.x0.data(), nl_.y0.data(), nl_.z0.data(), p_.radius.data(), n, skin_, time_);
    return;
  }
  const std::size_t parts = 4 * nt;
  near_parts_.resize(meshes_.size());
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    if (!wanted(m)) continue;
    meshes_[m].begin_near(time_);
    near_parts_[m].resize(parts);
  }
  auto part = [&](std::size_t k) {
    for (std::size_t m = 0; m < meshes_.size(); ++m)
      if (wanted(m))
        meshes_[m].build_near_part(nl_.x0.data(), nl_.y0.data(), nl_.z0.data(), p_.radius.data(), skin_, k * n / parts,
                                   (k + 1) * n / parts, near_parts_[m][k]);
  };
  team().run(part, parts);
  for (std::size_t m = 0; m < meshes_.size(); ++m)
    if (wanted(m)) meshes_[m].finish_near(near_parts_[m]);
}

// Mesh walls, after the particle forces and before the kick: their pose is a function of the current
// time. Serial here (one thread, the first step); the threaded step runs them per block.
void DemSystem::mesh_forces() {
  mesh_contacts_ = 0;
  mesh_overlap_ = 0.0;
  for (auto& m : meshes_)
    mesh_contacts_ += m.add_forces(p_, mass_, coeffs_.data(), ntypes_, time_, settings_.dt, fx_.data(), fy_.data(),
                                   fz_.data(), tx_.data(), ty_.data(), tz_.data(), ncontact_.data(), mesh_overlap_);
}

// Forces of the current state (the first step; step() does the same inline).
void DemSystem::compute_forces() {
  if (record_fn_) slot_fn_.assign(nl_.partner.size(), 0.0);
  peak_overlap_ = std::max(peak_overlap_, max_overlap_);
  const auto nt = static_cast<std::size_t>(std::max(1, settings_.threads));
  if (split_threads_ != nt) setup_threads();
  if (nt == 1) {
    thread_forces(0, true);
  } else {
    ThreadTeam& tm = team();
    const std::size_t nb = row_split_.size() - 1;
    auto forces = [&](std::size_t bl) { thread_forces(bl, true); };
    tm.run(forces, nb);
    auto ghosts = [&](std::size_t bl) { add_ghosts(bl); };
    tm.run(ghosts, nb);
  }
  mesh_forces();
  finish_forces();
}


namespace {
// Half kick (and drift) of particles [begin, end) with restrict arrays, so the
// loops vectorise without alias checks; per particle the same operations as
// always. Returns whether one of them has moved more than sqrt(lim) since the
// last build (drift only). The drift also zeroes the forces and contact counts
// it has used, saving the force pass a sweep over them.
template <bool Drift, bool Pending = false, bool Kinematic = false>
inline bool integrate(std::size_t begin, std::size_t end, double h, double dt, double lim, double gx, double gy,
                      double gz, double* __restrict fx, double* __restrict fy, double* __restrict fz,
                      double* __restrict tx, double* __restrict ty, double* __restrict tz, std::int32_t* __restrict nc,
                      const double* __restrict inv_m, const double* __restrict inv_i, double* __restrict vx,
                      double* __restrict vy, double* __restrict vz, double* __restrict wx, double* __restrict wy,
                      double* __restrict wz, double* __restrict x, double* __restrict y, double* __restrict z,
                      const double* __restrict x0, const double* __restrict y0, const double* __restrict z0) {
  bool moved = false;
  for (std::size_t i = begin; i < end; ++i) {
    const double im = inv_m[i], ii = inv_i[i];
    // A kinematic particle (inverse mass 0) feels no gravity either.
    const double gs = Kinematic ? (im > 0.0 ? 1.0 : 0.0) : 1.0;
    // The half kick; first the previous step's closing one when it is pending (the same forces and gravity).
    for (int k = 0; k < (Pending ? 2 : 1); ++k) {
      vx[i] += h * (fx[i] * im + gs * gx);
      vy[i] += h * (fy[i] * im + gs * gy);
      vz[i] += h * (fz[i] * im + gs * gz);
      wx[i] += h * tx[i] * ii;
      wy[i] += h * ty[i] * ii;
      wz[i] += h * tz[i] * ii;
    }
    if constexpr (Drift) {
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
      z[i] += dt * vz[i];
      const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
      moved |= dx * dx + dy * dy + dz * dz > lim;
      // The forces have been used: zeroed for this step's force pass (thread_forces).
      fx[i] = fy[i] = fz[i] = tx[i] = ty[i] = tz[i] = 0.0;
      nc[i] = 0;
    }
  }
  return moved;
}
}  // namespace

void DemSystem::kick(std::size_t begin, std::size_t end, const double g[3]) {
  auto run = [&](auto integrator) {
    integrator(begin, end, 0.5 * settings_.dt, 0.0, 0.0, g[0], g[1], g[2], fx_.data(), fy_.data(), fz_.data(),
               tx_.data(), ty_.data(), tz_.data(), nullptr, inv_mass_.data(), inv_inertia_.data(), p_.vx.data(),
               p_.vy.data(), p_.vz.data(), p_.wx.data(), p_.wy.data(), p_.wz.data(), nullptr, nullptr, nullptr, nullptr,
               nullptr, nullptr);
  };
  if (has_kinematic_) run(integrate<false, false, true>);
  else run(integrate<false>);
}

// Half kick and drift of particles [begin, end), one pass; true if one of them
// has moved half the skin since the last build.
bool DemSystem::kick_drift(std::size_t begin, std::size_t end, const double g[3]) {
  auto run = [&](auto integrator) {
    return integrator(begin, end, 0.5 * settings_.dt, settings_.dt, 0.25 * skin_ * skin_, g[0], g[1], g[2],
                      fx_.data(), fy_.data(), fz_.data(), tx_.data(), ty_.data(), tz_.data(), ncontact_.data(),
                      inv_mass_.data(), inv_inertia_.data(), p_.vx.data(), p_.vy.data(), p_.vz.data(), p_.wx.data(),
                      p_.wy.data(), p_.wz.data(), p_.x.data(), p_.y.data(), p_.z.data(), nl_.x0.data(), nl_.y0.data(),
                      nl_.z0.data());
  };
  if (kick_deferred_) return has_kinematic_ ? run(integrate<true, true, true>) : run(integrate<true, true>);
  return has_kinematic_ ? run(integrate<true, false, true>) : run(integrate<true>);
}

// Walls move, time and gravity advance (none of it depends on the particles);
// true if a plane has moved half the skin since the last build.
bool DemSystem::advance_walls_and_time() {
  const double dt = settings_.dt, lim = 0.25 * skin_ * skin_;
  for (auto& w : planes_)
    for (int a = 0; a < 3; ++a) w.point[a] += dt * w.velocity[a];
  time_ += dt;
  while (!gravity_schedule_.empty() && gravity_schedule_.front().time <= time_ + 1e-15) {
    set_gravity(gravity_schedule_.front().g[0], gravity_schedule_.front().g[1], gravity_schedule_.front().g[2]);
    gravity_schedule_.erase(gravity_schedule_.begin());
  }
  if (friction_off_) apply_friction_schedule();
  bool moved = false;
  for (std::size_t w = 0; w < planes_.size() && !moved && 3 * w + 2 < plane_points0_.size(); ++w) {
    const double dx = planes_[w].point[0] - plane_points0_[3 * w], dy = planes_[w].point[1] - plane_points0_[3 * w + 1],
                 dz = planes_[w].point[2] - plane_points0_[3 * w + 2];
    moved = dx * dx + dy * dy + dz * dz > lim;  // a moving wall may not outrun its list either
  }
  return moved;
}

// Velocity Verlet: half kick (gravity of the step's start), drift, forces,
// half kick (gravity of its end). Every per-particle update is exact whatever
// the thread count; with threads the step is three parallel phases of one task
// per block (drift, forces, ghosts and kick; two when the kick is deferred to
// the next drift), serial only for a rebuild and the mesh walls.
void DemSystem::step() { step(false); }

// defer_kick: leave this step's closing half kick to the next step's drift,
// which applies it first in the same pass (the same additions, so the same
// bits): one sweep over the particles and, with threads, one synchronisation
// fewer per step. Only run() defers, never across its last step or a health
// check, so the state is complete whenever anyone can look at it.
void DemSystem::step(bool defer_kick) {
  ++version_;
  const std::size_t n = p_.size();
  if (nl_.offset.empty()) {
    if (kick_deferred_) {  // not reached (run() changes nothing between its steps); kept safe
      if (ghosts_deferred_)
        for (std::size_t bl = 0; bl + 1 < row_split_.size(); ++bl) add_ghosts(bl);
      kick(0, n, g_);
      kick_deferred_ = ghosts_deferred_ = false;
    }
    build_neighbours();
    compute_forces();
  }
  const double g0[3] = {g_[0], g_[1], g_[2]};
  bool wall_moved = advance_walls_and_time();
  // A moving mesh that has drifted half a skin needs its own list rebuilt; the particles' lists only if
  // the particles moved too (or mesh_lists_alone is off).
  bool mesh_due = false;
  mesh_due_.assign(meshes_.size(), 0);
  for (std::size_t m = 0; m < meshes_.size(); ++m)
    if (meshes_[m].drift_since_build(time_) > 0.5 * skin_) mesh_due_[m] = 1, mesh_due = true;
  if (!settings_.mesh_lists_alone) wall_moved = wall_moved || mesh_due;
  auto rebuild_meshes_alone = [&] {
    build_mesh_near(&mesh_due_);
    mesh_builds_ += std::count(mesh_due_.begin(), mesh_due_.end(), 1);
  };
  peak_overlap_ = std::max(peak_overlap_, max_overlap_);
  const auto nt = static_cast<std::size_t>(std::max(1, settings_.threads));
  if (nt == 1) {
    const bool moved = kick_drift(0, n, g0);
    kick_deferred_ = false;
    if (moved || wall_moved) build_neighbours();
    else if (mesh_due) rebuild_meshes_alone();
    if (record_fn_) slot_fn_.assign(nl_.partner.size(), 0.0);
    thread_forces(0, false);
    mesh_forces();
    finish_forces();
    if (!defer_kick) kick(0, n, g_);
  } else {
    if (split_threads_ != nt) setup_threads();
    // Three parallel phases (drift, forces, ghosts and kick) of one task per
    // block; the rebuild is serial between them, the mesh walls run per block in the third. A
    // deferred kick takes its block's ghosts with it into the next drift
    // (without mesh walls, whose forces come after the ghosts): two phases.
    ThreadTeam& tm = team();
    std::size_t nb = row_split_.size() - 1;
    const bool ghosts_pending = ghosts_deferred_;
    auto drift = [&](std::size_t bl) {
      if (ghosts_pending) add_ghosts(bl);  // the previous step's: complete its forces before its kick
      moved_[bl] = kick_drift(row_split_[bl], row_split_[bl + 1], g0) ? 1 : 0;
    };
    tm.run(drift, nb);
    kick_deferred_ = ghosts_deferred_ = false;
    if (wall_moved || std::find(moved_.begin(), moved_.end(), 1) != moved_.end()) build_neighbours();  // may move the split
    else if (mesh_due) rebuild_meshes_alone();
    nb = row_split_.size() - 1;
    if (record_fn_) slot_fn_.assign(nl_.partner.size(), 0.0);
    auto forces = [&](std::size_t bl) { thread_forces(bl, false); };
    tm.run(forces, nb);
    const bool meshes = !meshes_.empty();
    ghosts_deferred_ = defer_kick && !meshes;
    // With mesh walls each block adds its ghosts, then every mesh's contacts of its
    // particles (the order of the serial pass, so the same forces), then kicks.
    if (meshes) {
      mesh_parts_.resize(meshes_.size());
      for (auto& parts : mesh_parts_) parts.resize(nb);
    }
    auto ghosts = [&](std::size_t bl) {
      add_ghosts(bl);
      if (meshes)
        for (std::size_t m = 0; m < meshes_.size(); ++m)
          meshes_[m].add_forces_part(p_, mass_, coeffs_.data(), ntypes_, time_, settings_.dt, row_split_[bl],
                                     row_split_[bl + 1], fx_.data(), fy_.data(), fz_.data(), tx_.data(), ty_.data(),
                                     tz_.data(), ncontact_.data(), mesh_parts_[m][bl]);
      if (!defer_kick) kick(row_split_[bl], row_split_[bl + 1], g_);
    };
    if (!ghosts_deferred_) tm.run(ghosts, nb);
    if (meshes) {
      mesh_contacts_ = 0;
      mesh_overlap_ = 0.0;
      for (std::size_t m = 0; m < meshes_.size(); ++m)
        mesh_contacts_ += meshes_[m].finish_parts(mesh_parts_[m], mesh_overlap_);
    }
    finish_forces();
  }
  kick_deferred_ = defer_kick;
  ++steps_;
  if (settings_.check_interval > 0 && steps_ % settings_.check_interval == 0) check_health();
}

void DemSystem::run(long steps) {
  const long check = settings_.check_interval;
  for (long s = 0; s < steps; ++s) step(s + 1 < steps && !(check > 0 && (steps_ + 1) % check == 0));
}

}  // namespace sinter::granular
