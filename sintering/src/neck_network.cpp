// The force balance of a packing of viscous sintering contacts; see neck_network.hpp.
#include "sinter/sintering/neck_network.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace sinter::sintering {

void NeckNetworkParticles::push_back(double px, double py, double pz, double r, double T, ParticleMotion m) {
  x.push_back(px);
  y.push_back(py);
  z.push_back(pz);
  radius.push_back(r);
  temperature.push_back(T);
  motion.push_back(m);
}

namespace {

using Vec3 = std::array<double, 3>;
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// One column of a contact's Jacobian: how generalized velocity `dof` moves the contact's v_rel.
struct Column {
  int dof;
  Vec3 c;
};

std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) { return (std::uint64_t{i} << 32) | j; }

// Volume of a sphere of radius r centred at zc between heights a and b.
double sphere_slab_volume(double zc, double r, double a, double b) {
  const double lo = std::max(a, zc - r) - zc, hi = std::min(b, zc + r) - zc;
  if (!(hi > lo)) return 0.0;
  return std::numbers::pi * (r * r * (hi - lo) - (hi * hi * hi - lo * lo * lo) / 3.0);
}

}  // namespace

struct NeckNetwork::Impl {
  NeckNetworkParticles p;
  NeckNetworkSettings s;
  std::shared_ptr<const NeckContactLaw> law;
  std::shared_ptr<const ViscosityModel> viscosity;
  SurfaceTension gamma;
  Vec3 L{0.0, 0.0, 0.0};
  double time = 0.0;
  double r_max = 0.0, skin = 0.0;

  std::vector<NeckContact> contacts;
  std::unordered_set<std::uint64_t> contact_keys;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates;
  std::vector<double> moved;  // per particle, distance moved since the candidate list was built
  double box_change = 0.0;    // summed |dL| since then

  // Work arrays of a step, kept between steps (no allocation once sized).
  std::vector<Vec3> branch, normal;
  std::vector<double> a0, eta, temp, rate;
  std::vector<NeckContactState> state;
  std::vector<double> law_u, visc_T, visc;  // state[c] is the law at approach law_u[c]; visc[c] = eta(visc_T[c])
  std::vector<int> dof;  // 3 per particle: its velocity component's unknown, or -1
  std::vector<Vec3> velocity, force;
  // Per contact, what it does this step: flows, is rigid (joins its spheres' group), or is idle (both spheres
  // bound alike).
  static constexpr std::uint8_t kFlowing = 0, kRigid = 1, kIdle = 2;
  std::vector<std::uint8_t> rigid, window, touching;  // per contact; per group root (window, touching)
  std::vector<ParticleMotion> motion, group_motion;      // per sphere: its group's; per group root
  std::vector<int> group_dof, component;
  std::vector<double> group_force;
  std::vector<int> parent;
  std::vector<std::uint8_t> anchored, root_anchored, root_pinned;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd q, rhs;
  int platform_dof = -1;
  // A loaded platform whose bound spheres reach the window is held by it (the window only pushes): it loses its
  // unknown, as a free group on the window loses its vertical one.
  bool platform_held = false;
  std::array<int, 3> strain_dof{-1, -1, -1};

  bool periodic(int a) const { return L[a] > 0.0; }
  bool strain_dof_possible() const {
    return (periodic(0) && s.free_strain[0]) || (periodic(1) && s.free_strain[1]) || (periodic(2) && s.free_strain[2]);
  }
  double coord(std::size_t i, int a) const { return a == 0 ? p.x[i] : a == 1 ? p.y[i] : p.z[i]; }
  double& coord(std::size_t i, int a) { return a == 0 ? p.x[i] : a == 1 ? p.y[i] : p.z[i]; }

  Vec3 min_image(std::size_t i, std::size_t j) const {
    Vec3 l{};
    for (int a = 0; a < 3; ++a) {
      l[a] = coord(i, a) - coord(j, a);
      if (periodic(a)) l[a] -= L[a] * std::round(l[a] / L[a]);
    }
    return l;
  }

  void check_box() const {
    for (int a = 0; a < 3; ++a)
      if (periodic(a) && L[a] < 3.0 * (2.0 * r_max + skin)) {
        std::ostringstream m;
        m << "neck network: the periodic length along " << "xyz"[a] << " (" << L[a]
          << " m) is shorter than 3 (2 r_max + skin) = " << 3.0 * (2.0 * r_max + skin) << " m";
        throw std::invalid_argument(m.str());
      }
  }

  void build_candidates() {
    check_box();
    const double cell = 2.0 * r_max + skin;
    const std::size_t n = p.size();
    std::array<int, 3> nc{};
    Vec3 lo{}, size{};
    for (int a = 0; a < 3; ++a) {
      if (periodic(a)) {
        lo[a] = 0.0;
        nc[a] = std::max(3, static_cast<int>(L[a] / cell));
        size[a] = L[a] / nc[a];
      } else {
        double mn = std::numeric_limits<double>::infinity(), mx = -mn;
        for (std::size_t i = 0; i < n; ++i) mn = std::min(mn, coord(i, a)), mx = std::max(mx, coord(i, a));
        lo[a] = n ? mn : 0.0;
        nc[a] = n ? static_cast<int>((mx - mn) / cell) + 1 : 1;
        size[a] = cell;
      }
    }
    auto cell_of = [&](std::size_t i, int a) {
      int c = static_cast<int>(std::floor((coord(i, a) - lo[a]) / size[a]));
      return periodic(a) ? ((c % nc[a]) + nc[a]) % nc[a] : std::clamp(c, 0, nc[a] - 1);
    };
    const std::size_t cells = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
    std::vector<std::uint32_t> head(cells, UINT32_MAX), next(n, UINT32_MAX);
    std::vector<std::array<int, 3>> where(n);
    for (std::size_t i = 0; i < n; ++i) {
      where[i] = {cell_of(i, 0), cell_of(i, 1), cell_of(i, 2)};
      const std::size_t c = (static_cast<std::size_t>(where[i][2]) * nc[1] + where[i][1]) * nc[0] + where[i][0];
      next[i] = head[c];
      head[c] = static_cast<std::uint32_t>(i);
    }
    candidates.clear();
    const double reach = cell;
    for (std::size_t i = 0; i < n; ++i) {
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            std::array<int, 3> c{where[i][0] + dx, where[i][1] + dy, where[i][2] + dz};
            bool inside = true;
            for (int a = 0; a < 3; ++a) {
              if (periodic(a)) c[a] = (c[a] + nc[a]) % nc[a];
              else if (c[a] < 0 || c[a] >= nc[a]) inside = false;
            }
            if (!inside) continue;
            for (std::uint32_t j = head[(static_cast<std::size_t>(c[2]) * nc[1] + c[1]) * nc[0] + c[0]];
                 j != UINT32_MAX; j = next[j]) {
              if (j <= i) continue;
              const Vec3 l = min_image(i, j);
              if (dot(l, l) < reach * reach) candidates.emplace_back(static_cast<std::uint32_t>(i), j);
            }
          }
    }
    std::sort(candidates.begin(), candidates.end());
    std::fill(moved.begin(), moved.end(), 0.0);
    box_change = 0.0;
  }

  double pair_radius(std::size_t i, std::size_t j) const {
    return 2.0 * p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
  }

  // New contacts among the candidates; contacts whose neck has come apart are dropped.
  void update_contacts() {
    std::size_t kept = 0;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const NeckContact& k = contacts[c];
      const Vec3 l = min_image(k.i, k.j);
      const bool apart = std::sqrt(dot(l, l)) > p.radius[k.i] + p.radius[k.j];
      if (k.approach <= 0.0 && apart) {
        contact_keys.erase(pair_key(k.i, k.j));
        continue;
      }
      // The per-contact caches move with their contact.
      if (c < state.size()) {
        state[kept] = state[c];
        law_u[kept] = law_u[c];
        visc_T[kept] = visc_T[c];
        visc[kept] = visc[c];
      }
      contacts[kept++] = k;
    }
    contacts.resize(kept);
    if (state.size() > kept) {
      state.resize(kept);
      law_u.resize(kept);
      visc_T.resize(kept);
      visc.resize(kept);
    }
    for (const auto& [i, j] : candidates) {
      // Two bound spheres do not move toward each other: no new neck between them.
      if (p.motion[i] != ParticleMotion::Free && p.motion[j] != ParticleMotion::Free) continue;
      const Vec3 l = min_image(i, j);
      const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dot(l, l));
      if (overlap < 0.0 || contact_keys.count(pair_key(i, j))) continue;
      NeckContact k;
      k.i = i;
      k.j = j;
      k.approach = s.overlap_to_approach * overlap / pair_radius(i, j);
      k.neck_radius = law->at_approach(k.approach).neck_ratio * pair_radius(i, j);
      contacts.push_back(k);
      contact_keys.insert(pair_key(i, j));
    }
  }

  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  int find_component(int a) {
    while (component[a] != a) a = component[a] = component[component[a]];
    return a;
  }

  // Rigid groups: spheres joined by necks that cannot flow (colder than the flow range, or at the network
  // limit) move as one, with one velocity (spheres do not rotate). A group holding a platform-bound or fixed
  // sphere is bound likewise. Solving for groups rather than putting an infinite viscosity between spheres
  // keeps the system's condition number that of the flowing necks. Once per step.
  void form_groups() {
    const std::size_t n = p.size();
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t c = 0; c < contacts.size(); ++c)
      if (rigid[c] == kRigid) parent[find(static_cast<int>(contacts[c].i))] = find(static_cast<int>(contacts[c].j));
    group_motion.assign(n, ParticleMotion::Free);
    for (std::size_t i = 0; i < n; ++i) {
      ParticleMotion& g = group_motion[static_cast<std::size_t>(find(static_cast<int>(i)))];
      if (p.motion[i] == ParticleMotion::Fixed || (p.motion[i] == ParticleMotion::Platform && g == ParticleMotion::Free))
        g = p.motion[i];
    }
    motion.resize(n);
    for (std::size_t i = 0; i < n; ++i) motion[i] = group_motion[static_cast<std::size_t>(find(static_cast<int>(i)))];
    // The window: a free group touching it starts held by it (the active set below releases it).
    window.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      if (motion[i] == ParticleMotion::Free && p.z[i] - p.radius[i] <= s.window_z)
        window[static_cast<std::size_t>(find(static_cast<int>(i)))] = 1;
    platform_held = s.platform_loaded && platform_on_window();
  }

  // A sphere bound to the platform (alone or in a rigid group) touches the window.
  bool platform_on_window() const {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (motion[i] == ParticleMotion::Platform && p.z[i] - p.radius[i] <= s.window_z + 1e-12 * p.radius[i]) return true;
    return false;
  }

  // Unknown numbering, per round of the window's active set: three per free group (two on the window). A set
  // of free groups joined by flowing necks that touches nothing bound (a rattler, or a fully periodic packing)
  // has one group pinned, which removes its rigid translation (it has no other null mode while beta > 0).
  int number_unknowns(std::size_t& pinned) {
    const std::size_t n = p.size();
    component.resize(n);
    std::iota(component.begin(), component.end(), 0);
    anchored.assign(n, 0);
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      if (rigid[c] != kFlowing) continue;
      const int gi = find(static_cast<int>(contacts[c].i)), gj = find(static_cast<int>(contacts[c].j));
      const bool fi = motion[contacts[c].i] == ParticleMotion::Free, fj = motion[contacts[c].j] == ParticleMotion::Free;
      if (fi && fj) component[find_component(gi)] = find_component(gj);
      else if (fi) anchored[static_cast<std::size_t>(gi)] = 1;
      else if (fj) anchored[static_cast<std::size_t>(gj)] = 1;
    }
    root_anchored.assign(n, 0);
    root_pinned.assign(n, 0);
    for (std::size_t g = 0; g < n; ++g)
      if (anchored[g]) root_anchored[static_cast<std::size_t>(find_component(static_cast<int>(g)))] = 1;
    group_dof.assign(3 * n, -1);
    int count = 0;
    pinned = 0;
    for (std::size_t g = 0; g < n; ++g) {
      if (find(static_cast<int>(g)) != static_cast<int>(g) || group_motion[g] != ParticleMotion::Free) continue;
      const auto r = static_cast<std::size_t>(find_component(static_cast<int>(g)));
      if (!root_anchored[r] && !root_pinned[r]) {
        root_pinned[r] = 1;
        ++pinned;
        continue;
      }
      for (int a = 0; a < 3; ++a)
        if (!(a == 2 && window[g])) group_dof[3 * g + a] = count++;
    }
    dof.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto g = static_cast<std::size_t>(find(static_cast<int>(i)));
      for (int a = 0; a < 3; ++a) dof[3 * i + a] = group_dof[3 * g + a];
    }
    platform_dof = -1;
    if (s.platform_loaded && !platform_held &&
        std::any_of(motion.begin(), motion.end(), [](ParticleMotion m) { return m == ParticleMotion::Platform; }))
      platform_dof = count++;
    for (int a = 0; a < 3; ++a) strain_dof[a] = (periodic(a) && s.free_strain[a]) ? count++ : -1;
    return count;
  }

  int columns(const NeckContact& k, const Vec3& l, std::array<Column, 12>& col) const {
    int m = 0;
    auto add = [&](int d, int axis, double v) {
      if (d < 0 || v == 0.0) return;
      for (int h = 0; h < m; ++h)
        if (col[h].dof == d) {
          col[h].c[axis] += v;
          return;
        }
      col[m] = {d, {0.0, 0.0, 0.0}};
      col[m++].c[axis] = v;
    };
    for (int a = 0; a < 3; ++a) {
      add(dof[3 * k.i + a], a, 1.0);
      add(dof[3 * k.j + a], a, -1.0);
    }
    if (platform_dof >= 0) {
      if (motion[k.i] == ParticleMotion::Platform) add(platform_dof, 2, 1.0);
      if (motion[k.j] == ParticleMotion::Platform) add(platform_dof, 2, -1.0);
    }
    for (int a = 0; a < 3; ++a) add(strain_dof[a], a, l[a]);
    // Drop columns that cancelled (both particles on the platform).
    int kept = 0;
    for (int h = 0; h < m; ++h)
      if (col[h].c[0] != 0.0 || col[h].c[1] != 0.0 || col[h].c[2] != 0.0) col[kept++] = col[h];
    return kept;
  }

  Vec3 particle_velocity(std::size_t i) const {
    Vec3 v{};
    for (int a = 0; a < 3; ++a)
      if (dof[3 * i + a] >= 0) v[a] = q[dof[3 * i + a]];
    if (platform_dof >= 0 && motion[i] == ParticleMotion::Platform) v[2] = q[platform_dof];
    return v;
  }

  Vec3 relative_velocity(std::size_t c) const {
    const NeckContact& k = contacts[c];
    const Vec3 vi = particle_velocity(k.i), vj = particle_velocity(k.j);
    Vec3 v{};
    for (int a = 0; a < 3; ++a) {
      v[a] = vi[a] - vj[a];
      if (strain_dof[a] >= 0) v[a] += q[strain_dof[a]] * branch[c][a];
    }
    return v;
  }

  double mass(std::size_t i) const {
    const double r = p.radius[i];
    return s.solid_density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }

  // Assemble and solve; returns false when nothing can flow.
  bool solve(NeckStepReport& rep) {
    const std::size_t nc = contacts.size(), n = p.size();
    branch.resize(nc);
    normal.resize(nc);
    a0.resize(nc);
    eta.resize(nc);
    temp.resize(nc);
    // Caches: the law at a contact's approach and the viscosity at its temperature are evaluated (a virtual
    // call each) only when those change, not every step.
    const double none = std::numeric_limits<double>::quiet_NaN();
    state.resize(nc);
    law_u.resize(nc, none);
    visc_T.resize(nc, none);
    visc.resize(nc, none);
    double eta_min = std::numeric_limits<double>::infinity();
    const bool strain = strain_dof_possible();
    rigid.assign(nc, 0);
    for (std::size_t c = 0; c < nc; ++c) {
      const NeckContact& k = contacts[c];
      // Two spheres bound alike (both to the platform, or both fixed) and no box strain: the neck does
      // nothing this step (most of a tall part's necks); its law is not even evaluated.
      if (!strain && p.motion[k.i] != ParticleMotion::Free && p.motion[k.i] == p.motion[k.j]) {
        rigid[c] = kIdle;
        continue;
      }
      branch[c] = min_image(k.i, k.j);
      const double d = std::sqrt(dot(branch[c], branch[c]));
      for (int a = 0; a < 3; ++a) normal[c][a] = branch[c][a] / d;
      a0[c] = pair_radius(k.i, k.j);
      temp[c] = 0.5 * (p.temperature[k.i] + p.temperature[k.j]);
      if (!(visc_T[c] == temp[c])) visc_T[c] = temp[c], visc[c] = viscosity->viscosity(temp[c]);
      eta[c] = k.approach >= s.approach_limit ? std::numeric_limits<double>::infinity() : visc[c];
      if (std::isfinite(eta[c])) eta_min = std::min(eta_min, eta[c]);
      if (!(law_u[c] == k.approach)) law_u[c] = k.approach, state[c] = law->at_approach(k.approach);
    }
    if (!std::isfinite(eta_min)) return false;
    const double eta_cap = s.viscosity_contrast * eta_min;
    rep.capped_contacts = rep.rigid_contacts = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      if (rigid[c] == kIdle) continue;
      if (!std::isfinite(eta[c])) {
        rigid[c] = kRigid;
        ++rep.rigid_contacts;
      } else if (eta[c] > eta_cap) {
        eta[c] = eta_cap;
        ++rep.capped_contacts;
      }
    }
    form_groups();
    velocity.resize(n);
    force.resize(n);
    for (int round = 0; round < 32; ++round) {
      std::size_t pinned = 0;
      const int unknowns = number_unknowns(pinned);
      rep.pinned_clusters = pinned;
      if (unknowns == 0) return false;
      assemble(unknowns);
      Eigen::SparseMatrix<double> A(unknowns, unknowns);
      A.setFromTriplets(triplets.begin(), triplets.end());
      Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
      cg.setTolerance(s.solver_tolerance);
      cg.setMaxIterations(s.solver_max_iterations);
      cg.compute(A);
      Eigen::VectorXd guess = Eigen::VectorXd::Zero(unknowns);
      for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
          if (dof[3 * i + a] >= 0) guess[dof[3 * i + a]] = velocity[i][a];
      q = cg.solveWithGuess(rhs, guess);
      rep.solver_iterations += static_cast<int>(cg.iterations());
      rep.solver_error = cg.error();
      if (cg.info() != Eigen::Success || !q.allFinite()) {
        std::ostringstream m;
        m << "neck network: the force balance did not converge (" << cg.iterations() << " iterations, relative residual "
          << cg.error() << " > " << s.solver_tolerance << ", " << unknowns << " unknowns, " << nc << " contacts)";
        if (platform_dof >= 0) m << "; a loaded platform needs the layer below it to rest on the window";
        throw std::runtime_error(m.str());
      }
      for (std::size_t i = 0; i < n; ++i) velocity[i] = particle_velocity(i);
      // The window only pushes: release groups it would have to pull, catch those moving into it.
      net_forces();
      group_force.assign(n, 0.0);
      touching.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const auto g = static_cast<std::size_t>(find(static_cast<int>(i)));
        group_force[g] += force[i][2];
        touching[g] = touching[g] || p.z[i] - p.radius[i] <= s.window_z + 1e-12 * p.radius[i];
      }
      bool changed = false;
      for (std::size_t g = 0; g < n; ++g) {
        if (find(static_cast<int>(g)) != static_cast<int>(g) || group_motion[g] != ParticleMotion::Free ||
            group_dof[3 * g] < 0)
          continue;  // bound, or pinned
        if (window[g] && group_force[g] > 0.0) window[g] = 0, changed = true;
        else if (!window[g] && touching[g] && velocity[g][2] < 0.0) window[g] = 1, changed = true;
      }
      if (s.platform_loaded) {
        // The platform's balance without the window: the load and what its spheres' necks push on it.
        double fz = -s.platform_force;
        for (std::size_t i = 0; i < n; ++i)
          if (motion[i] == ParticleMotion::Platform) fz += force[i][2] - mass(i) * s.gravity[2];
        if (platform_held && fz > 0.0) platform_held = false, changed = true;
        else if (!platform_held && platform_dof >= 0 && q[platform_dof] < 0.0 && platform_on_window())
          platform_held = true, changed = true;
      }
      if (!changed) break;
    }
    rep.window_contacts = 0;
    for (std::size_t i = 0; i < n; ++i)
      rep.window_contacts += window[static_cast<std::size_t>(find(static_cast<int>(i)))] &&
                             p.z[i] - p.radius[i] <= s.window_z + 1e-12 * p.radius[i];
    return true;
  }

  void assemble(int unknowns) {
    triplets.clear();
    rhs = Eigen::VectorXd::Zero(unknowns);
    std::array<Column, 12> col;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      if (rigid[c] != kFlowing) continue;
      const int m = columns(contacts[c], branch[c], col);
      if (m == 0) continue;
      const Vec3& nn = normal[c];
      const double Cn = eta[c] * a0[c] * state[c].resistance, Ct = s.tangential_ratio * Cn;
      const double Fs = gamma(temp[c]) * a0[c] * state[c].force;
      for (int a = 0; a < m; ++a) {
        const double na = dot(nn, col[a].c);
        Vec3 K{};  // K c_a
        for (int e = 0; e < 3; ++e) K[e] = Cn * na * nn[e] + Ct * (col[a].c[e] - na * nn[e]);
        rhs[col[a].dof] -= Fs * na;
        for (int b = 0; b < m; ++b) triplets.emplace_back(col[a].dof, col[b].dof, dot(col[b].c, K));
      }
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int a = 0; a < 3; ++a)
        if (dof[3 * i + a] >= 0) rhs[dof[3 * i + a]] += mass(i) * s.gravity[a];
    if (platform_dof >= 0) rhs[platform_dof] -= s.platform_force;
    const double volume = L[0] * L[1] * L[2];
    for (int a = 0; a < 3; ++a)
      if (strain_dof[a] >= 0) rhs[strain_dof[a]] -= s.box_pressure * volume;
  }

  // Force on each particle from its contacts and gravity at the solved velocities (zero on a free particle
  // with all three unknowns; on a window particle its z part is what the window pushes against).
  void net_forces() {
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int a = 0; a < 3; ++a) force[i][a] = mass(i) * s.gravity[a];
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      if (rigid[c] != kFlowing) continue;  // inside a rigid group its force cancels in the group's balance
      const Vec3 v = relative_velocity(c);
      const Vec3& nn = normal[c];
      const double Cn = eta[c] * a0[c] * state[c].resistance, Ct = s.tangential_ratio * Cn;
      const double Fs = gamma(temp[c]) * a0[c] * state[c].force, vn = dot(v, nn);
      for (int e = 0; e < 3; ++e) {
        const double f = -Cn * vn * nn[e] - Ct * (v[e] - vn * nn[e]) - Fs * nn[e];  // on i
        force[contacts[c].i][e] += f;
        force[contacts[c].j][e] -= f;
      }
    }
  }
};

NeckNetwork::NeckNetwork(NeckNetworkParticles particles, NeckNetworkSettings settings,
                         std::shared_ptr<const NeckContactLaw> law, std::shared_ptr<const ViscosityModel> viscosity,
                         SurfaceTension gamma, std::span<const NeckContact> contacts)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.p = std::move(particles);
  m.s = settings;
  m.law = std::move(law);
  m.viscosity = std::move(viscosity);
  m.gamma = gamma;
  if (!m.law || !m.viscosity) throw std::invalid_argument("neck network: a contact law and a viscosity model are needed");
  const std::size_t n = m.p.size();
  if (m.p.y.size() != n || m.p.z.size() != n || m.p.radius.size() != n || m.p.temperature.size() != n ||
      m.p.motion.size() != n)
    throw std::invalid_argument("neck network: particle arrays differ in length");
  if (!(m.s.tangential_ratio > 0.0)) throw std::invalid_argument("neck network: tangential_ratio must be > 0");
  if (!(m.s.max_approach_step > 0.0)) throw std::invalid_argument("neck network: max_approach_step must be > 0");
  if (!(m.s.viscosity_contrast >= 1.0)) throw std::invalid_argument("neck network: viscosity_contrast must be >= 1");
  if (!(m.s.approach_limit > 0.0)) throw std::invalid_argument("neck network: approach_limit must be > 0");
  for (int a = 0; a < 3; ++a) {
    if (!(m.s.period[a] >= 0.0)) throw std::invalid_argument("neck network: periodic lengths must be >= 0");
    if (m.s.free_strain[a] && !(m.s.period[a] > 0.0))
      throw std::invalid_argument("neck network: a free strain needs a periodic axis");
  }
  if (m.s.box_pressure != 0.0 && !(m.s.period[0] > 0.0 && m.s.period[1] > 0.0 && m.s.period[2] > 0.0))
    throw std::invalid_argument("neck network: a box pressure needs all three axes periodic");
  m.L = m.s.period;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(m.p.radius[i] > 0.0)) throw std::invalid_argument("neck network: radii must be positive");
    m.r_max = std::max(m.r_max, m.p.radius[i]);
    for (int a = 0; a < 3; ++a)
      if (m.periodic(a)) m.coord(i, a) -= m.L[a] * std::floor(m.coord(i, a) / m.L[a]);
  }
  m.skin = 0.2 * m.r_max;
  m.moved.assign(n, 0.0);
  m.velocity.assign(n, Vec3{});
  for (const NeckContact& k : contacts) {
    if (k.i >= n || k.j >= n || k.i == k.j) throw std::invalid_argument("neck network: a carried contact names no pair");
    NeckContact c = k;
    if (c.i > c.j) std::swap(c.i, c.j);
    if (m.contact_keys.insert(pair_key(c.i, c.j)).second) m.contacts.push_back(c);
  }
  m.build_candidates();
  m.update_contacts();
}

NeckNetwork::~NeckNetwork() = default;
NeckNetwork::NeckNetwork(NeckNetwork&&) noexcept = default;
NeckNetwork& NeckNetwork::operator=(NeckNetwork&&) noexcept = default;

NeckStepReport NeckNetwork::step(double dt_limit) {
  Impl& m = *impl_;
  NeckStepReport rep;
  rep.contacts = m.contacts.size();
  if (!(dt_limit > 0.0)) return rep;
  if (!m.solve(rep)) {
    rep.dt = dt_limit;
    m.time += dt_limit;
    return rep;
  }
  // The step: no contact's approach changes by more than max_approach_step.
  const std::size_t nc = m.contacts.size();
  std::vector<double>& rate = m.rate;
  rate.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    rate[c] = m.rigid[c] == Impl::kIdle ? 0.0 : -dot(m.relative_velocity(c), m.normal[c]) / m.a0[c];
    rep.max_rate = std::max(rep.max_rate, std::abs(rate[c]));
  }
  double dt = dt_limit;
  if (rep.max_rate > 0.0) dt = std::min(dt, m.s.max_approach_step / rep.max_rate);
  rep.dt = dt;
  for (int a = 0; a < 3; ++a)
    if (m.strain_dof[a] >= 0) rep.strain_rate[a] = m.q[m.strain_dof[a]];
  if (m.platform_dof >= 0) rep.platform_velocity = m.q[m.platform_dof];
  for (std::size_t c = 0; c < nc; ++c) {
    if (rate[c] == 0.0) continue;
    NeckContact& k = m.contacts[c];
    k.approach += rate[c] * dt;
    m.law_u[c] = k.approach;  // evaluated once here, used by the next step's solve
    m.state[c] = m.law->at_approach(k.approach);
    k.neck_radius = m.state[c].neck_ratio * m.pair_radius(k.i, k.j);
  }
  double max_moved = 0.0;
  for (std::size_t i = 0; i < m.p.size(); ++i) {
    double d2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      double v = m.velocity[i][a];
      if (m.strain_dof[a] >= 0) v += rep.strain_rate[a] * m.coord(i, a);
      m.coord(i, a) += v * dt;
      d2 += v * v * dt * dt;
    }
    m.moved[i] += std::sqrt(d2);
    max_moved = std::max(max_moved, m.moved[i]);
  }
  for (int a = 0; a < 3; ++a)
    if (m.strain_dof[a] >= 0) {
      const double dL = rep.strain_rate[a] * m.L[a] * dt;
      m.L[a] += dL;
      m.box_change += std::abs(dL);
    }
  for (std::size_t i = 0; i < m.p.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (m.periodic(a)) m.coord(i, a) -= m.L[a] * std::floor(m.coord(i, a) / m.L[a]);
  m.time += dt;
  if (2.0 * max_moved + m.box_change > m.skin) m.build_candidates();
  m.update_contacts();
  return rep;
}

NeckStepReport NeckNetwork::advance(double duration) {
  NeckStepReport last;
  double done = 0.0;
  int iterations = 0;
  while (done < duration) {
    const double left = duration - done;
    last = step(left);
    iterations += last.solver_iterations;
    // Land on the end exactly rather than leave a sliver of round-off.
    done = (last.dt >= left) ? duration : done + last.dt;
  }
  last.dt = duration;
  last.solver_iterations = iterations;
  return last;
}

void NeckNetwork::set_temperatures(std::span<const double> T) {
  if (T.size() != impl_->p.size()) throw std::invalid_argument("neck network: one temperature per particle is needed");
  std::copy(T.begin(), T.end(), impl_->p.temperature.begin());
}

void NeckNetwork::set_motions(std::span<const ParticleMotion> motion) {
  if (motion.size() != impl_->p.size()) throw std::invalid_argument("neck network: one motion per particle is needed");
  std::copy(motion.begin(), motion.end(), impl_->p.motion.begin());
}

const NeckNetworkParticles& NeckNetwork::particles() const { return impl_->p; }
std::span<const NeckContact> NeckNetwork::contacts() const { return impl_->contacts; }
std::array<double, 3> NeckNetwork::period() const { return impl_->L; }
double NeckNetwork::time() const { return impl_->time; }

double NeckNetwork::solid_fraction_in_slab(double z0, double z1) const {
  const Impl& m = *impl_;
  if (!(m.periodic(0) && m.periodic(1)))
    throw std::invalid_argument("neck network: a slab's solid fraction needs x and y periodic");
  double v = 0.0;
  for (std::size_t i = 0; i < m.p.size(); ++i) v += sphere_slab_volume(m.p.z[i], m.p.radius[i], z0, z1);
  return v / (m.L[0] * m.L[1] * (z1 - z0));
}

double NeckNetwork::solid_fraction() const {
  const Impl& m = *impl_;
  if (!(m.periodic(0) && m.periodic(1) && m.periodic(2)))
    throw std::invalid_argument("neck network: the solid fraction needs all three axes periodic");
  double v = 0.0;
  for (double r : m.p.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v / (m.L[0] * m.L[1] * m.L[2]);
}

}  // namespace sinter::sintering
