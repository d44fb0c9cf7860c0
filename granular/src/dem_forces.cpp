// The DEM step's force phase: the rows cut into blocks for the threads (with ghost slots for partners in
// other blocks), each block's pairs gathered in batches of one material pair and passed to the contact law,
// its analytic-wall contacts, the ghosts added back, and the block tallies joined in block order.
#include "sinter/granular/dem_system.hpp"
#include "sinter/granular/thread_team.hpp"
#include "dem_parallel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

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

}  // namespace sinter::granular
