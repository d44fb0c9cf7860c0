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

namespace sinter::granular {

namespace {
constexpr double kPi = std::numbers::pi;

// A contact that ended forgets its history. Most slots are already zero, and
// reading them is far cheaper than rewriting them every step.
inline void clear_history(double* shear, double* roll) {
  if (shear[0] != 0.0 || shear[1] != 0.0 || shear[2] != 0.0 || roll[0] != 0.0 || roll[1] != 0.0 || roll[2] != 0.0) {
    shear[0] = shear[1] = shear[2] = 0.0;
    roll[0] = roll[1] = roll[2] = 0.0;
  }
}
// The touching slots of rows [row_begin, row_end), compacted without a branch
// into ts (slot) and tr (row) from position m; slots that stopped touching
// forget their history. Returns the new end of the compacted list.
// kPeriodic: img holds each slot's partner image shift (3 per slot), added to x_i - x_j.
template <bool kPeriodic>
inline std::size_t scan_slots(std::size_t row_begin, std::size_t row_end, const std::int64_t* __restrict offset,
                              const std::int32_t* __restrict nbr, const double* __restrict x,
                              const double* __restrict y, const double* __restrict z, const double* __restrict r,
                              const double* __restrict img, std::uint8_t* __restrict live, double* __restrict shear,
                              double* __restrict roll, std::int32_t* __restrict ts, std::int32_t* __restrict tr,
                              std::size_t m) {
  for (std::size_t i = row_begin; i < row_end; ++i) {
    const double xi = x[i], yi = y[i], zi = z[i], ri = r[i];
    const auto se = static_cast<std::size_t>(offset[i + 1]);
    for (auto s = static_cast<std::size_t>(offset[i]); s < se; ++s) {
      const auto j = static_cast<std::size_t>(nbr[s]);
      double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
      if constexpr (kPeriodic) {
        dx += img[3 * s];
        dy += img[3 * s + 1];
        dz += img[3 * s + 2];
      }
      const double rsum = ri + r[j];
      const bool touching = dx * dx + dy * dy + dz * dz < rsum * rsum;
      ts[m] = static_cast<std::int32_t>(s);
      tr[m] = static_cast<std::int32_t>(i);
      m += touching ? 1 : 0;
      // One predictable branch (rarely taken), not one on `touching`.
      const unsigned stale = static_cast<unsigned>(live[s]) & static_cast<unsigned>(!touching);
      if (stale) {
        clear_history(&shear[3 * s], &roll[3 * s]);
        live[s] = 0;
      }
    }
  }
  return m;
}

// Forces, torques and history of a batch of pairs back to the particles, in
// lane order. A function of its own so that every array is a restrict
// parameter: in the lambda, each store (the uint8_t live flag above all) made
// the compiler reload every captured pointer and keep the running maximum in
// memory. The lanes of one row i are consecutive and no lane of the row writes
// particle i's entries as a partner (partners j > i), so i's sums are carried
// in registers from its first lane to its last: the same additions in the same
// order as a load and a store per lane, without the store-to-load chain.
template <int N>
inline double scatter_pairs(const ContactBatch<N>& b, int cnt, const std::int32_t* __restrict bs,
                            const std::int32_t* __restrict bi, const std::int32_t* __restrict wr,
                            double* __restrict fx, double* __restrict fy, double* __restrict fz,
                            double* __restrict tx, double* __restrict ty, double* __restrict tz,
                            std::int32_t* __restrict nc, double* __restrict shear, double* __restrict roll,
                            std::uint8_t* __restrict live, double* __restrict fn_out, double overlap_max) {
  if (cnt == 0) return overlap_max;
  auto row = static_cast<std::size_t>(bi[0]);
  double ax = fx[row], ay = fy[row], az = fz[row], bx = tx[row], by = ty[row], bz = tz[row];
  std::int32_t an = nc[row];
  for (int l = 0; l < cnt; ++l) {
    const auto s = static_cast<std::size_t>(bs[l]);
    const auto i = static_cast<std::size_t>(bi[l]);
    const auto jw = static_cast<std::size_t>(wr[s]);
    if (i != row) {  // the next row: store the finished one, load this one
      fx[row] = ax; fy[row] = ay; fz[row] = az; tx[row] = bx; ty[row] = by; tz[row] = bz; nc[row] = an;
      row = i;
      ax = fx[row]; ay = fy[row]; az = fz[row]; bx = tx[row]; by = ty[row]; bz = tz[row]; an = nc[row];
    }
    shear[3 * s] = b.sx[l]; shear[3 * s + 1] = b.sy[l]; shear[3 * s + 2] = b.sz[l];
    roll[3 * s] = b.rx[l]; roll[3 * s + 1] = b.ry[l]; roll[3 * s + 2] = b.rz[l];
    live[s] = 1;
    if (fn_out) fn_out[s] = b.fn[l];
    ax += b.fx[l]; ay += b.fy[l]; az += b.fz[l];
    fx[jw] -= b.fx[l]; fy[jw] -= b.fy[l]; fz[jw] -= b.fz[l];
    bx += b.tix[l]; by += b.tiy[l]; bz += b.tiz[l];
    tx[jw] += b.tjx[l]; ty[jw] += b.tjy[l]; tz[jw] += b.tjz[l];
    ++an;
    ++nc[jw];
    overlap_max = std::max(overlap_max, b.overlap[l]);
  }
  fx[row] = ax; fy[row] = ay; fz[row] = az; tx[row] = bx; ty[row] = by; tz[row] = bz; nc[row] = an;
  return overlap_max;
}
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

void DemSystem::derive_per_particle() {
  const std::size_t n = p_.size();
  mass_.resize(n);
  inertia_.resize(n);
  inv_mass_.resize(n);
  inv_inertia_.resize(n);
  index_of_id_.assign(n, -1);
  identity_ = true;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p_.radius[i];
    mass_[i] = types_[static_cast<std::size_t>(p_.type[i] - 1)].density * 4.0 / 3.0 * kPi * r * r * r;
    inertia_[i] = 0.4 * mass_[i] * r * r;
    inv_mass_[i] = 1.0 / mass_[i];
    inv_inertia_[i] = 1.0 / inertia_[i];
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




// The rows are cut into blocks of consecutive rows with about equal neighbour
// counts: one block with one thread, else max(32, 4 nt) blocks, so that the
// split, and with it the result, is the same for every count from 2 to 8
// threads (a test runs 2, 3, 4 and 8 on the same bed). Each block
// owns its particles and is one task of every parallel phase, taken by
// whichever thread is free: a slower or descheduled core (a shared VM) then
// does fewer blocks instead of holding the step back. Partners in another
// block get ghost slots, added after the force phase by the partner's block.
// All of it is a function of the neighbour list and the thread count, never
// of which thread ran which block: deterministic, and the same after a restore.
void DemSystem::setup_threads() {
  constexpr std::size_t kMinBlocks = 32, kBlocksPerThread = 4;
  const std::size_t n = p_.size();
  const auto nt = static_cast<std::size_t>(std::max(1, settings_.threads));
  const std::size_t nb = nt == 1 ? 1 : std::max(kMinBlocks, kBlocksPerThread * nt);
  split_threads_ = nt;
  row_split_.assign(nb + 1, n);
  row_split_[0] = 0;
  if (!nl_.offset.empty()) {
    const auto total = static_cast<double>(nl_.partner.size());
    std::size_t t = 1;
    for (std::size_t i = 0; i < n && t < nb; ++i)
      while (t < nb && static_cast<double>(nl_.offset[i + 1]) >= total * static_cast<double>(t) / static_cast<double>(nb))
        row_split_[t++] = i + 1;
  }
  owner_.assign(n, 0);
  for (std::size_t bl = 0; bl < nb; ++bl)
    for (std::size_t i = row_split_[bl]; i < row_split_[bl + 1]; ++i) owner_[i] = static_cast<std::int32_t>(bl);
  ghost_split_.assign(nb + 1, 0);
  ghost_target_.clear();
  nbr_write_.clear();
  ghost_in_offset_.assign(nb + 1, 0);
  ghost_in_.clear();
  if (nb > 1 && !nl_.offset.empty()) {
    nbr_write_.resize(nl_.partner.size());
    // Per block (on the team): its foreign partners, sorted; then, once every
    // block's ghost base is known, where each of its slots writes.
    ghost_scratch_.resize(std::max(ghost_scratch_.size(), nb));
    auto slots_of = [&](std::size_t bl) {
      return std::pair{static_cast<std::size_t>(nl_.offset[row_split_[bl]]),
                       static_cast<std::size_t>(nl_.offset[row_split_[bl + 1]])};
    };
    auto find_foreign = [&](std::size_t bl) {
      std::vector<std::int32_t>& foreign = ghost_scratch_[bl];
      foreign.clear();
      const auto [s0, s1] = slots_of(bl);
      for (std::size_t s = s0; s < s1; ++s)
        if (owner_[static_cast<std::size_t>(nl_.partner[s])] != static_cast<std::int32_t>(bl)) foreign.push_back(nl_.partner[s]);
      std::sort(foreign.begin(), foreign.end());
      foreign.erase(std::unique(foreign.begin(), foreign.end()), foreign.end());
    };
    run_parts(find_foreign, nb);
    for (std::size_t bl = 0; bl < nb; ++bl) ghost_split_[bl + 1] = ghost_split_[bl] + ghost_scratch_[bl].size();
    auto write_slots = [&](std::size_t bl) {
      const std::vector<std::int32_t>& foreign = ghost_scratch_[bl];
      const auto [s0, s1] = slots_of(bl);
      const std::size_t base = n + ghost_split_[bl];
      for (std::size_t s = s0; s < s1; ++s) {
        const std::int32_t j = nl_.partner[s];
        nbr_write_[s] = owner_[static_cast<std::size_t>(j)] == static_cast<std::int32_t>(bl)
                            ? j
                            : static_cast<std::int32_t>(base + static_cast<std::size_t>(std::lower_bound(foreign.begin(), foreign.end(), j) - foreign.begin()));
      }
    };
    run_parts(write_slots, nb);
    ghost_target_.reserve(ghost_split_[nb]);
    for (std::size_t bl = 0; bl < nb; ++bl) ghost_target_.insert(ghost_target_.end(), ghost_scratch_[bl].begin(), ghost_scratch_[bl].end());
    // Per block, the ghosts that add to its particles, in ghost order (so in
    // the order of the blocks that wrote them): a fixed summation order.
    for (const std::int32_t j : ghost_target_) ++ghost_in_offset_[static_cast<std::size_t>(owner_[static_cast<std::size_t>(j)]) + 1];
    for (std::size_t bl = 0; bl < nb; ++bl) ghost_in_offset_[bl + 1] += ghost_in_offset_[bl];
    ghost_in_.resize(ghost_target_.size());
    std::vector<std::size_t> fill(ghost_in_offset_.begin(), ghost_in_offset_.end() - 1);
    for (std::size_t g = 0; g < ghost_target_.size(); ++g)
      ghost_in_[fill[static_cast<std::size_t>(owner_[static_cast<std::size_t>(ghost_target_[g])])]++] = static_cast<std::int32_t>(g);
  }
  const std::size_t len = n + ghost_target_.size();
  for (auto* v : {&fx_, &fy_, &fz_, &tx_, &ty_, &tz_}) v->resize(len, 0.0);
  ncontact_.resize(len, 0);
  touch_slot_.resize(nl_.partner.size());
  touch_row_.resize(nl_.partner.size());
  wall_split_.assign(nb + 1, wall_i_.size());
  for (std::size_t bl = 0; bl <= nb; ++bl)
    wall_split_[bl] = static_cast<std::size_t>(
        std::lower_bound(wall_i_.begin(), wall_i_.end(), static_cast<std::int32_t>(row_split_[bl])) - wall_i_.begin());
  tally_.resize(nb);
  for (auto& tl : tally_) tl.loads.assign(planes_.size() + cylinders_.size(), {});
  moved_.assign(nb, 0);
}

// Pairs, then walls, of block bl's own particles. The first pass over the
// pairs finds the touching slots (and forgets the history of those that
// stopped touching) and compacts them; the second gathers them in batches of
// one material pair, computes their geometry and calls the contact law on the
// batch (contact_law.hpp), then scatters forces and history back.
void DemSystem::thread_forces(std::size_t bl, bool zero_own) {
  if (nl_.image.empty()) thread_forces_impl<false>(bl, zero_own);
  else thread_forces_impl<true>(bl, zero_own);
}

template <bool kPeriodic>
void DemSystem::thread_forces_impl(std::size_t bl, bool zero_own) {
  constexpr int kB = 64;
  const std::size_t n = p_.size();
  const double dt = settings_.dt;
  const double* __restrict x = p_.x.data();
  const double* __restrict y = p_.y.data();
  const double* __restrict z = p_.z.data();
  const double* __restrict r = p_.radius.data();
  const double* __restrict vx = p_.vx.data();
  const double* __restrict vy = p_.vy.data();
  const double* __restrict vz = p_.vz.data();
  const double* __restrict wx = p_.wx.data();
  const double* __restrict wy = p_.wy.data();
  const double* __restrict wz = p_.wz.data();
  const double* __restrict m = mass_.data();
  const std::int32_t* __restrict type = p_.type.data();
  double* __restrict fx = fx_.data();
  double* __restrict fy = fy_.data();
  double* __restrict fz = fz_.data();
  double* __restrict tx = tx_.data();
  double* __restrict ty = ty_.data();
  double* __restrict tz = tz_.data();
  std::int32_t* __restrict nc = ncontact_.data();
  const std::int32_t* __restrict nbr = nl_.partner.data();
  const std::int32_t* __restrict wr = nbr_write_.empty() ? nbr : nbr_write_.data();
  std::uint8_t* __restrict live = nl_.live.data();
  double* __restrict shear = nl_.shear.data();
  double* __restrict roll = nl_.roll.data();
  const double* __restrict img = nl_.image.data();
  // Zero this block's particles and ghosts.
  auto zero = [&](std::size_t a, std::size_t e) {
    for (std::size_t i = a; i < e; ++i) { fx[i] = fy[i] = fz[i] = tx[i] = ty[i] = tz[i] = 0.0; nc[i] = 0; }
  };
  // Own particles: zeroed by the kick and drift that used their old forces (zero_own false), or here.
  if (zero_own) zero(row_split_[bl], row_split_[bl + 1]);
  zero(n + ghost_split_[bl], n + ghost_split_[bl + 1]);
  long n_contacts = 0;
  double overlap_max = 0.0;
  ContactBatch<kB> b;
  if (!nl_.offset.empty()) {
    std::int32_t* __restrict ts = touch_slot_.data();
    std::int32_t* __restrict tr = touch_row_.data();
    const PairCoefficients* cur = nullptr;
    const bool single_type = ntypes_ == 1;  // no type lookups
    auto pair_coeff = [&](std::size_t k) {
      return &coeff(type[static_cast<std::size_t>(tr[k])], type[static_cast<std::size_t>(nbr[static_cast<std::size_t>(ts[k])])]);
    };
    // A batch is a contiguous range [k0, k0 + cnt) of the compacted contacts, all
    // of one material pair: gathered and its geometry computed in one vector loop
    // (indexed loads), evaluated, and scattered back in lane order.
    auto flush = [&](std::size_t k0, int cnt) {
      const std::int32_t* __restrict bs = ts + k0;
      const std::int32_t* __restrict bi = tr + k0;
      b.count = cnt;
#pragma omp simd
      for (int l = 0; l < cnt; ++l) {
        const auto s = static_cast<std::size_t>(bs[l]);
        const auto i = static_cast<std::size_t>(bi[l]);
        const auto j = static_cast<std::size_t>(nbr[s]);
        double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
        if constexpr (kPeriodic) {
          dx += img[3 * s];
          dy += img[3 * s + 1];
          dz += img[3 * s + 2];
        }
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double ri = r[i], rj = r[j];
        const double rs = ri + rj;
        const double dist = std::sqrt(d2);
        const double inv = 1.0 / dist;
        b.enx[l] = dx * inv;
        b.eny[l] = dy * inv;
        b.enz[l] = dz * inv;
        const double ov = rs - dist;
        b.overlap[l] = ov;
        b.r_eff[l] = ri * rj / rs;
        const double mi = m[i], mj = m[j];
        b.m_eff[l] = mi * mj / (mi + mj);
        b.cr_i[l] = ri - 0.5 * ov;
        b.cr_j[l] = rj - 0.5 * ov;
        const double dr = ri - rj;
        b.area[l] = kPi * std::max(0.0, (d2 - dr * dr) * (rs * rs - d2)) * (0.25 * inv * inv);
        b.vx[l] = vx[i] - vx[j];
        b.vy[l] = vy[i] - vy[j];
        b.vz[l] = vz[i] - vz[j];
        b.wix[l] = wx[i]; b.wiy[l] = wy[i]; b.wiz[l] = wz[i];
        b.wjx[l] = wx[j]; b.wjy[l] = wy[j]; b.wjz[l] = wz[j];
        b.sx[l] = shear[3 * s]; b.sy[l] = shear[3 * s + 1]; b.sz[l] = shear[3 * s + 2];
        b.rx[l] = roll[3 * s]; b.ry[l] = roll[3 * s + 1]; b.rz[l] = roll[3 * s + 2];
      }
      evaluate(*cur, b, dt);
      overlap_max = scatter_pairs(b, cnt, bs, bi, wr, fx, fy, fz, tx, ty, tz, nc, shear, roll, live,
                                  record_fn_ ? slot_fn_.data() : nullptr, overlap_max);
      b.count = 0;
    };
    std::size_t m_end = 0, k = 0;
    // Batches from the compacted contacts [k, m_end): full ones (kB lanes or up
    // to a change of material pair) as they come, the rest when final.
    auto drain = [&](bool final) {
      while (k < m_end) {
        std::size_t e = std::min(m_end, k + static_cast<std::size_t>(kB));
        const PairCoefficients* cc = single_type ? &coeffs_[0] : pair_coeff(k);
        bool complete = e == k + static_cast<std::size_t>(kB);
        if (!single_type) {
          std::size_t q = k + 1;
          while (q < e && pair_coeff(q) == cc) ++q;
          if (q < e) { e = q; complete = true; }
        }
        if (!complete && !final) return;
        cur = cc;
        flush(k, static_cast<int>(e - k));
        k = e;
      }
    };
    // The slots are scanned and their touching pairs gathered chunk by chunk
    // (about kChunk slots), so the partners' data are still in L1 when gathered;
    // the order of the contacts (and so of every sum) is that of the slots.
    constexpr std::int64_t kChunk = 256;
    const std::size_t row_begin = row_split_[bl], row_end = row_split_[bl + 1];
    const auto slot_begin = static_cast<std::size_t>(nl_.offset[row_begin]);  // the block's compacted list starts here
    m_end = k = slot_begin;
    for (std::size_t row = row_begin; row < row_end;) {
      const auto chunk_end = static_cast<std::int64_t>(nl_.offset[row]) + kChunk;
      const std::size_t row0 = row;
      while (row < row_end && nl_.offset[row] < chunk_end) ++row;
      m_end = scan_slots<kPeriodic>(row0, row, nl_.offset.data(), nbr, x, y, z, r, img, live, shear, roll, ts, tr,
                                    m_end);
      drain(false);
    }
    drain(true);
    n_contacts += static_cast<long>(m_end - slot_begin);
  }

  // Walls: the (particle, wall) list, its history alongside (3 per entry).
  ThreadTally& tally = tally_[bl];
  for (auto& l : tally.loads) l.fill(0.0);
  std::size_t li[kB], lw[kB], le[kB];
  double ldist[kB];
  const PairCoefficients* cur = nullptr;
  auto flush_walls = [&] {
    evaluate(*cur, b, dt);
    for (int l = 0; l < b.count; ++l) {
      const std::size_t i = li[l], w = lw[l], h = 3 * le[l];
      wall_shear_[h] = b.sx[l]; wall_shear_[h + 1] = b.sy[l]; wall_shear_[h + 2] = b.sz[l];
      wall_roll_[h] = b.rx[l]; wall_roll_[h + 1] = b.ry[l]; wall_roll_[h + 2] = b.rz[l];
      fx[i] += b.fx[l]; fy[i] += b.fy[l]; fz[i] += b.fz[l];
      tx[i] += b.tix[l]; ty[i] += b.tiy[l]; tz[i] += b.tiz[l];
      ++nc[i];
      overlap_max = std::max(overlap_max, b.overlap[l]);
      const double dist = ldist[l];
      const double contact_point[3] = {x[i] - dist * b.enx[l], y[i] - dist * b.eny[l], z[i] - dist * b.enz[l]};
      const double fw[3] = {-b.fx[l], -b.fy[l], -b.fz[l]};
      double tw[3];
      cross(contact_point, fw, tw);
      auto& load = tally.loads[w];
      const double tj[3] = {b.tjx[l], b.tjy[l], b.tjz[l]};
      for (int a = 0; a < 3; ++a) {
        load[static_cast<std::size_t>(a)] += fw[a];
        load[static_cast<std::size_t>(3 + a)] += tw[a] + tj[a];
      }
    }
    b.count = 0;
  };
  for (std::size_t e = wall_split_[bl]; e < wall_split_[bl + 1]; ++e) {
    const auto i = static_cast<std::size_t>(wall_i_[e]);
    const auto w = static_cast<std::size_t>(wall_w_[e]);
    const std::size_t h = 3 * e;
    const bool plane = w < planes_.size();
    const WallContact wc = plane ? planes_[w].contact(x[i], y[i], z[i]) : cylinders_[w - planes_.size()].contact(x[i], y[i], z[i]);
    const std::int32_t wtype = plane ? planes_[w].type : cylinders_[w - planes_.size()].type;
    const double dist = wc.distance;
    const double* en = wc.normal;
    const double* wall_v = wc.velocity;
    const double* ww = wc.spin;
    if (dist >= r[i]) {
      clear_history(&wall_shear_[h], &wall_roll_[h]);
      continue;
    }
    const PairCoefficients* cc = &coeff(type[i], wtype);
    if (cc != cur) {
      if (b.count > 0) flush_walls();
      cur = cc;
    }
    const int l = b.count++;
    li[l] = i;
    le[l] = e;
    lw[l] = w;
    ldist[l] = dist;
    const double ov = r[i] - dist;
    b.enx[l] = en[0]; b.eny[l] = en[1]; b.enz[l] = en[2];
    b.overlap[l] = ov;
    b.r_eff[l] = r[i];
    b.m_eff[l] = m[i];
    b.cr_i[l] = dist;
    b.cr_j[l] = 0.0;
    b.vx[l] = vx[i] - wall_v[0];
    b.vy[l] = vy[i] - wall_v[1];
    b.vz[l] = vz[i] - wall_v[2];
    b.wix[l] = wx[i]; b.wiy[l] = wy[i]; b.wiz[l] = wz[i];
    b.wjx[l] = ww[0]; b.wjy[l] = ww[1]; b.wjz[l] = ww[2];
    b.area[l] = kPi * (2.0 * r[i] * ov - ov * ov);
    b.sx[l] = wall_shear_[h]; b.sy[l] = wall_shear_[h + 1]; b.sz[l] = wall_shear_[h + 2];
    b.rx[l] = wall_roll_[h]; b.ry[l] = wall_roll_[h + 1]; b.rz[l] = wall_roll_[h + 2];
    if (b.count == kB) flush_walls();
  }
  if (b.count > 0) flush_walls();
  tally.contacts = n_contacts;
  tally.overlap = overlap_max;
}

// After every block's own pass: the ghosts of block bl's particles (their
// partners' reactions written by other blocks), in ghost order.
void DemSystem::add_ghosts(std::size_t bl) {
  const std::size_t n = p_.size();
  for (std::size_t k = ghost_in_offset_[bl]; k < ghost_in_offset_[bl + 1]; ++k) {
    const auto gu = n + static_cast<std::size_t>(ghost_in_[k]);
    const auto ju = static_cast<std::size_t>(ghost_target_[gu - n]);
    fx_[ju] += fx_[gu]; fy_[ju] += fy_[gu]; fz_[ju] += fz_[gu];
    tx_[ju] += tx_[gu]; ty_[ju] += ty_[gu]; tz_[ju] += tz_[gu];
    ncontact_[ju] += ncontact_[gu];
  }
}

void DemSystem::finish_forces() {
  contacts_ = 0;
  max_overlap_ = 0.0;
  for (auto& l : plane_load_) l.fill(0.0);
  for (auto& l : cylinder_load_) l.fill(0.0);
  for (const ThreadTally& tl : tally_) {  // block order: deterministic
    contacts_ += tl.contacts;
    max_overlap_ = std::max(max_overlap_, tl.overlap);
    for (std::size_t w = 0; w < tl.loads.size(); ++w) {
      auto& load = w < planes_.size() ? plane_load_[w] : cylinder_load_[w - planes_.size()];
      for (std::size_t a = 0; a < 6; ++a) load[a] += tl.loads[w][a];
    }
  }
  contacts_ += mesh_contacts_;
  max_overlap_ = std::max(max_overlap_, mesh_overlap_);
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
template <bool Drift, bool Pending = false>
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
    // The half kick; first the previous step's closing one when it is pending (the same forces and gravity).
    for (int k = 0; k < (Pending ? 2 : 1); ++k) {
      vx[i] += h * (fx[i] * im + gx);
      vy[i] += h * (fy[i] * im + gy);
      vz[i] += h * (fz[i] * im + gz);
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
  integrate<false>(begin, end, 0.5 * settings_.dt, 0.0, 0.0, g[0], g[1], g[2], fx_.data(), fy_.data(), fz_.data(),
                   tx_.data(), ty_.data(), tz_.data(), nullptr, inv_mass_.data(), inv_inertia_.data(), p_.vx.data(),
                   p_.vy.data(), p_.vz.data(), p_.wx.data(), p_.wy.data(), p_.wz.data(), nullptr, nullptr, nullptr,
                   nullptr, nullptr, nullptr);
}

// Half kick and drift of particles [begin, end), one pass; true if one of them
// has moved half the skin since the last build.
bool DemSystem::kick_drift(std::size_t begin, std::size_t end, const double g[3]) {
  if (kick_deferred_)
    return integrate<true, true>(begin, end, 0.5 * settings_.dt, settings_.dt, 0.25 * skin_ * skin_, g[0], g[1], g[2],
                                 fx_.data(), fy_.data(), fz_.data(), tx_.data(), ty_.data(), tz_.data(), ncontact_.data(),
                                 inv_mass_.data(), inv_inertia_.data(), p_.vx.data(), p_.vy.data(), p_.vz.data(),
                                 p_.wx.data(), p_.wy.data(), p_.wz.data(), p_.x.data(), p_.y.data(), p_.z.data(),
                                 nl_.x0.data(), nl_.y0.data(), nl_.z0.data());
  return integrate<true>(begin, end, 0.5 * settings_.dt, settings_.dt, 0.25 * skin_ * skin_, g[0], g[1], g[2],
                         fx_.data(), fy_.data(), fz_.data(), tx_.data(), ty_.data(), tz_.data(), ncontact_.data(), inv_mass_.data(),
                         inv_inertia_.data(), p_.vx.data(), p_.vy.data(), p_.vz.data(), p_.wx.data(), p_.wy.data(),
                         p_.wz.data(), p_.x.data(), p_.y.data(), p_.z.data(), nl_.x0.data(), nl_.y0.data(), nl_.z0.data());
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
