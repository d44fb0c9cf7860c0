// The particle-scale build; see particle_column.hpp.
#include "sinter/coupling/particle_column.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <sys/resource.h>

#include "sinter/granular/dem_system.hpp"
#include "sinter/granular/insertion.hpp"

namespace sinter::coupling {

using granular::DemSystem;
using sintering::ParticleMotion;

namespace {
constexpr std::int32_t kFresh = 1, kPart = 2;

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

double sphere_slab_volume(double zc, double r, double a, double b) {
  const double lo = std::max(a, zc - r) - zc, hi = std::min(b, zc + r) - zc;
  if (!(hi > lo)) return 0.0;
  return std::numbers::pi * (r * r * (hi - lo) - (hi * hi * hi - lo * lo * lo) / 3.0);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

ParticleColumn::ParticleColumn(ParticleColumnSettings settings, std::shared_ptr<const sintering::NeckContactLaw> law,
                               std::shared_ptr<const sintering::ViscosityModel> viscosity,
                               sintering::SurfaceTension gamma)
    : s_(settings), law_(std::move(law)), viscosity_(std::move(viscosity)), gamma_(gamma) {
  if (!law_ || !viscosity_) throw std::invalid_argument("particle column: a contact law and a viscosity are needed");
  if (!(s_.radius > 0.0)) throw std::invalid_argument("column.radius: must be > 0");
  // The periodic minimum of both engines: 3 neighbour cells of 2 r + skin (skin 0.2 r).
  if (!(s_.width >= 3.0 * 2.2 * s_.radius))
    throw std::invalid_argument("column.width: must be at least 3 (2 radius + skin) = " +
                                std::to_string(3.0 * 2.2 * s_.radius) + " m");
  if (!(s_.descent >= 0.0 && s_.rise - s_.descent >= 2.0 * s_.radius))
    throw std::invalid_argument("compression.descent: the particle column's layer (deposition.thickness - "
                                "compression.descent = " + std::to_string(s_.rise - s_.descent) +
                                " m) must be at least one particle diameter (" + std::to_string(2.0 * s_.radius) +
                                " m) thick");
  if (!(s_.fill_packing > 0.0 && s_.fill_packing <= 0.35))
    throw std::invalid_argument("column.fill_packing: must be in (0, 0.35] (random sequential addition jams near 0.38)");
}

ParticleColumn::~ParticleColumn() = default;

void ParticleColumn::restore(ColumnState state) {
  const std::size_t n = state.size();
  if (state.degraded.empty()) state.degraded.assign(n, 0.0);  // a column from before thermal degradation
  if (state.y.size() != n || state.z.size() != n || state.radius.size() != n || state.temperature.size() != n ||
      state.layer.size() != n || state.degraded.size() != n)
    throw std::invalid_argument("particle column: the state's sphere arrays differ in length");
  for (const auto& c : state.necks)
    if (c.i >= n || c.j >= n || c.i == c.j) throw std::invalid_argument("particle column: a neck names no pair of spheres");
  for (std::size_t i = 0; i < n; ++i)
    if (state.layer[i] < 1 || state.layer[i] > static_cast<std::int32_t>(state.layers.size()))
      throw std::invalid_argument("particle column: a sphere's layer is not one of the state's layers");
  st_ = std::move(state);
}

ParticleColumnLayer& ParticleColumn::place_layer() {
  const auto t0 = std::chrono::steady_clock::now();
  ParticleColumnLayer L;
  L.index = static_cast<int>(st_.layers.size()) + 1;
  const double W = s_.width, r = s_.radius, d = 2.0 * r;

  // Rise: the part and the platform together.
  st_.platform_z += s_.rise;
  for (double& z : st_.z) z += s_.rise;
  const std::size_t n_part = st_.x.size();
  double part_bottom = st_.platform_z;
  for (std::size_t i = 0; i < n_part; ++i) part_bottom = std::min(part_bottom, st_.z[i] - st_.radius[i]);

  // The part's spheres the fresh ones can reach: within 3 d of its lowest point.
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < n_part; ++i)
    if (st_.z[i] - st_.radius[i] < part_bottom + 3.0 * d) near.push_back(i);

  // Fill: random sequential addition in the gap, clear of the part.
  granular::InsertionRequest req;
  req.region = {{0.0, 0.0, 0.0}, {W, W, std::min(st_.platform_z, part_bottom + d)}};
  req.periodic[0] = req.periodic[1] = true;
  req.radius = r;
  req.count = static_cast<std::int64_t>(std::llround(s_.fill_packing * W * W * part_bottom / sphere_volume(r)));
  req.type = kFresh;
  req.seed = s_.seed + static_cast<std::uint64_t>(L.index) * 7919u;
  req.blocked = [&](double px, double py, double pz, double pr) {
    for (std::size_t i : near) {
      double dx = px - st_.x[i], dy = py - st_.y[i];
      dx -= W * std::round(dx / W);
      dy -= W * std::round(dy / W);
      const double dz = pz - st_.z[i], reach = pr + st_.radius[i];
      if (dx * dx + dy * dy + dz * dz < reach * reach) return true;
    }
    return false;
  };
  granular::ParticleStore fresh = granular::insert_random(req);
  L.particles = static_cast<long>(fresh.size());
  L.fill_packing = static_cast<double>(fresh.size()) * sphere_volume(r) / (W * W * part_bottom);

  // DEM: the fresh spheres, the reachable part (kinematic), the window and the platform.
  granular::ParticleStore dem_p = fresh;
  for (std::size_t i : near) dem_p.push_back(st_.x[i], st_.y[i], st_.z[i], st_.radius[i], kPart);
  for (std::size_t k = 0; k < dem_p.size(); ++k) dem_p.id[k] = static_cast<std::int32_t>(k);
  granular::MaterialType powder{s_.density, s_.youngs_modulus, s_.poisson};
  granular::MaterialType part = powder;
  part.kinematic = true;
  granular::DemSettings set;
  set.threads = s_.threads;
  set.periodic.axis[0] = set.periodic.axis[1] = true;
  set.periodic.hi[0] = set.periodic.hi[1] = W;
  set.max_impact_speed = std::sqrt(2.0 * std::abs(s_.gravity) * part_bottom) + s_.compression_speed + 0.05;
  set.dt = s_.dt > 0.0 ? s_.dt : 1e-9;
  auto make_dem = [&] {
    auto dem = std::make_unique<DemSystem>(dem_p, std::vector<granular::MaterialType>{powder, part}, set);
    granular::PairParameters pp;
    pp.youngs_modulus_i = pp.youngs_modulus_j = s_.youngs_modulus;
    pp.poisson_i = pp.poisson_j = s_.poisson;
    pp.restitution = s_.restitution;
    pp.friction = s_.friction;
    if (s_.rolling_friction > 0.0) {
      pp.rolling = granular::RollingModel::EPSD2;
      pp.rolling_friction = s_.rolling_friction;
    }
    pp.cohesion_energy_density = s_.cohesion_energy_density;
    for (std::int32_t a = 1; a <= 2; ++a)
      for (std::int32_t b = a; b <= 2; ++b) dem->set_pair(a, b, pp);
    granular::PlaneWall window;  // z = 0, facing +z
    window.type = kFresh;
    dem->add_plane(window);
    granular::PlaneWall platform;
    platform.point[2] = st_.platform_z;
    platform.normal[2] = -1.0;
    platform.type = kFresh;
    dem->add_plane(platform);
    dem->set_gravity(0.0, 0.0, s_.gravity);
    return dem;
  };
  // dt 0: the engine's own stable step for these spheres, walls and speeds (its stability analysis).
  if (!(s_.dt > 0.0)) set.dt = make_dem()->stability().safe_dt;
  std::unique_ptr<DemSystem> dem_owner = make_dem();
  DemSystem& dem = *dem_owner;
  dem.check_time_step();

  auto steps_for = [&](double t) { return static_cast<long>(std::ceil(t / set.dt)); };
  dem.run(steps_for(s_.settle_time));
  {
    double top = 0.0, low = 1e300;
    const auto& q = dem.particles();
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      top = std::max(top, q.z[k] + q.radius[k]);
      low = std::min(low, q.z[k] - q.radius[k]);
    }
    L.settled_height = top;
    L.settled_low = low;
  }
  // The platform stress: what the fresh spheres push on the part's spheres and on the platform's face.
  auto platform_stress = [&] {
    double f = dem.plane_load(1)[2];
    const auto& fz = dem.force_z();
    for (std::size_t k = fresh.size(); k < dem_p.size(); ++k) f += fz[k];
    return f / (W * W);
  };
  // The speed trimmed so that a whole number of steps travels the descent exactly.
  const long descent_steps = steps_for(s_.descent / s_.compression_speed);
  const double speed = s_.descent / (static_cast<double>(descent_steps) * set.dt);
  dem.set_type_velocity(kPart, 0.0, 0.0, -speed);
  dem.plane(1).velocity[2] = -speed;
  for (long done = 0; done < descent_steps;) {
    const long chunk = std::min<long>(50, descent_steps - done);
    dem.run(chunk);
    done += chunk;
    L.compaction_pressure = std::max(L.compaction_pressure, platform_stress());
  }
  dem.set_type_velocity(kPart, 0.0, 0.0, 0.0);
  dem.plane(1).velocity[2] = 0.0;
  dem.run(steps_for(s_.relax_time));
  L.final_pressure = platform_stress();
  L.dem_steps = dem.steps_done();

  // The part moved by exactly what it was driven by; the fresh spheres are where the DEM left them.
  const double moved = dem.plane(1).point[2] - st_.platform_z;
  st_.platform_z += moved;
  for (std::size_t i = 0; i < n_part; ++i) st_.z[i] += moved;
  const auto& q = dem.particles();
  for (std::size_t k = 0; k < fresh.size(); ++k) {
    st_.x.push_back(q.x[k] - W * std::floor(q.x[k] / W));
    st_.y.push_back(q.y[k] - W * std::floor(q.y[k] / W));
    st_.z.push_back(q.z[k]);
    st_.radius.push_back(q.radius[k]);
    st_.temperature.push_back(s_.initial_temperature);
    st_.degraded.push_back(0.0);
    st_.layer.push_back(L.index);
  }
  L.dem_seconds = seconds_since(t0);
  measure_layer(L, false);
  st_.layers.push_back(L);
  return st_.layers.back();
}

void ParticleColumn::sinter(const ColumnTemperature& temperature, std::span<const double> sample_times) {
  if (st_.layers.empty()) throw std::logic_error("particle column: sinter before place_layer");
  const auto t0 = std::chrono::steady_clock::now();
  ParticleColumnLayer& L = st_.layers.back();
  const std::size_t n = st_.x.size();
  sintering::NeckNetworkParticles p;
  for (std::size_t i = 0; i < n; ++i) p.push_back(st_.x[i], st_.y[i], st_.z[i], st_.radius[i], st_.temperature[i], ParticleMotion::Free);
  sintering::NeckNetworkSettings ns;
  ns.period = {s_.width, s_.width, 0.0};
  ns.window_z = 0.0;
  ns.platform_loaded = s_.hold_pressure > 0.0;
  ns.platform_force = s_.hold_pressure * s_.width * s_.width;
  ns.gravity = {0.0, 0.0, s_.gravity};
  ns.solid_density = s_.density;
  ns.tangential_ratio = s_.tangential_ratio;
  ns.max_approach_step = s_.max_approach_step;
  ns.viscosity_contrast = s_.viscosity_contrast;
  // Necks start at the touching point: the DEM's overlap belongs to its softened modulus.
  ns.overlap_to_approach = 0.0;
  if (s_.network_strain_limit > 0.0) ns.approach_limit = 2.0 * s_.network_strain_limit;
  sintering::NeckNetwork net(std::move(p), ns, law_, viscosity_, gamma_, st_.necks);
  const double no_flow = viscosity_->no_flow_below();
  std::vector<double> T(st_.temperature);
  std::vector<ParticleMotion> motion(n);
  std::optional<sintering::ThermalDegradation> degradation;
  if (s_.degradation.pre_exponential > 0.0) degradation.emplace(s_.degradation);
  std::vector<double> exposure(degradation ? n : 0, 0.0);
  for (std::size_t k = 0; k + 1 < sample_times.size(); ++k) {
    const double ta = sample_times[k], tb = sample_times[k + 1], tm = 0.5 * (ta + tb);
    const auto& q = net.particles();
    bool any_flow = false;
    for (std::size_t i = 0; i < n; ++i) {
      T[i] = temperature(q.z[i], tm);
      if (!(T[i] > 0.0 && std::isfinite(T[i])))
        throw std::invalid_argument("thermal: the particle column's layer " + std::to_string(L.index) +
                                    " got a temperature of " + std::to_string(T[i]) + " K from the thermal stage");
      // The fresh layer always moves by the balance, the part where it is soft enough to flow; a sphere on the
      // platform's face (the first layer's, on the substrate) is bonded to it.
      const bool soft = T[i] >= no_flow;
      any_flow = any_flow || soft;
      const bool on_platform = q.z[i] + st_.radius[i] >= st_.platform_z;
      motion[i] = !on_platform && (st_.layer[i] == L.index || soft) ? ParticleMotion::Free : ParticleMotion::Platform;
      if (st_.layer[i] == L.index) L.max_temperature = std::max(L.max_temperature, T[i]);
    }
    // The solid lost over the interval, at its middle's temperature (midpoint rule: a relative error of
    // (d ln k)^2 / 24 per interval). An interval too cold to count for its hottest sphere is skipped whole.
    if (degradation) {
      const double hottest = *std::max_element(T.begin(), T.end());
      if (!degradation->negligible(hottest, tb - ta))
        for (std::size_t i = 0; i < n; ++i) exposure[i] += degradation->integral(T[i], T[i], tb - ta);
    }
    if (!any_flow) continue;  // nothing flows over this interval: the network would not move
    net.set_temperatures(T);
    net.set_motions(motion);
    double done = 0.0;
    while (done < tb - ta) {
      const auto rep = net.step(tb - ta - done);
      done = rep.dt >= tb - ta - done ? tb - ta : done + rep.dt;
      ++L.sinter_steps;
      L.solver_iterations += rep.solver_iterations;
    }
  }
  const auto& q = net.particles();
  for (std::size_t i = 0; i < n; ++i) {
    st_.x[i] = q.x[i];
    st_.y[i] = q.y[i];
    st_.z[i] = q.z[i];
    st_.temperature[i] = T[i];
  }
  st_.necks.assign(net.contacts().begin(), net.contacts().end());
  if (degradation) degrade(*degradation, exposure, L.index);
  L.sinter_seconds = seconds_since(t0);
  if (rusage u{}; ::getrusage(RUSAGE_SELF, &u) == 0) L.peak_memory = static_cast<double>(u.ru_maxrss) * 1024.0;  // KiB
  measure_layer(L, true);
}

void ParticleColumn::degrade(const sintering::ThermalDegradation& law, std::span<const double> exposure, int layer) {
  // The lost solid leaves as gas and the sphere shrinks about its centre, keeping its necks (clamped to its new
  // radius); each sphere starts with the same solid, so a layer's loss is the mean of its spheres'.
  double worst = 0.0;
  std::size_t worst_i = 0;
  for (std::size_t i = 0; i < st_.x.size(); ++i) {
    if (!(exposure[i] > 0.0)) continue;
    st_.degraded[i] = law.degraded(st_.degraded[i], exposure[i]);
    st_.radius[i] = s_.radius * std::cbrt(1.0 - st_.degraded[i]);
    if (st_.degraded[i] > worst) worst = st_.degraded[i], worst_i = i;
  }
  for (auto& c : st_.necks) c.neck_radius = std::min({c.neck_radius, st_.radius[c.i], st_.radius[c.j]});
  std::vector<double> lost(st_.layers.size(), 0.0), count(st_.layers.size(), 0.0);
  for (std::size_t i = 0; i < st_.x.size(); ++i) {
    lost[static_cast<std::size_t>(st_.layer[i] - 1)] += st_.degraded[i];
    count[static_cast<std::size_t>(st_.layer[i] - 1)] += 1.0;
  }
  for (std::size_t k = 0; k < st_.layers.size(); ++k)
    st_.layers[k].degraded_mass_fraction = count[k] > 0.0 ? lost[k] / count[k] : 0.0;
  if (worst > s_.max_degraded_fraction)
    throw std::invalid_argument(
        "thermal.lamp.power: in layer " + std::to_string(layer) + "'s cycle a sphere of layer " +
        std::to_string(st_.layer[worst_i]) + ", " + std::to_string(st_.z[worst_i] * 1e6) +
        " um from the window, has lost " + std::to_string(100.0 * worst) + " % of its solid to thermal degradation "
        "(column.max_degraded_fraction = " + std::to_string(s_.max_degraded_fraction) +
        "): the melt decomposes there, which the particle column does not model; lower the lamp power or shorten "
        "thermal.sintering_time");
}

void ParticleColumn::measure_layer(ParticleColumnLayer& L, bool sintered) const {
  // Spheres with no neck (rattlers, left where they were) count in the slab's volume but do not set the
  // layer's band or its gap to the window.
  std::vector<int> per(st_.x.size(), 0);
  double neck = 0.0;
  std::size_t count = 0, late = 0;
  for (const auto& c : st_.necks) {
    ++per[c.i];
    ++per[c.j];
    if (st_.layer[c.i] == L.index || st_.layer[c.j] == L.index) {
      neck += c.neck_radius / s_.radius;
      ++count;
      late += c.neck_radius > 0.5 * s_.radius;
    }
  }
  L.late_neck_fraction = count ? static_cast<double>(late) / static_cast<double>(count) : 0.0;
  double lo = 1e300, hi = -1e300, bottom = 1e300, z_sum = 0.0, n_layer = 0.0;
  for (std::size_t i = 0; i < st_.x.size(); ++i)
    if (st_.layer[i] == L.index) {
      z_sum += per[i];
      n_layer += 1.0;
      if (sintered && per[i] == 0) continue;
      lo = std::min(lo, st_.z[i]);
      hi = std::max(hi, st_.z[i]);
      bottom = std::min(bottom, st_.z[i] - st_.radius[i]);
    }
  L.band_low = lo;
  L.band_high = hi;
  const double rho = hi > lo ? solid_fraction_in_slab(lo, hi) : 0.0;
  (sintered ? L.density_sintered : L.density_compressed) = rho;
  if (!sintered) return;
  L.lift_off = std::max(0.0, bottom);
  L.mean_neck_ratio = count ? neck / static_cast<double>(count) : 0.0;
  L.coordination = n_layer > 0.0 ? z_sum / n_layer : 0.0;
}

double ParticleColumn::solid_fraction_in_slab(double z0, double z1) const {
  double v = 0.0;
  for (std::size_t i = 0; i < st_.z.size(); ++i) v += sphere_slab_volume(st_.z[i], st_.radius[i], z0, z1);
  return v / (s_.width * s_.width * (z1 - z0));
}

}  // namespace sinter::coupling
