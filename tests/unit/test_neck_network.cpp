// Sintering at every neck (neck_contact_law.hpp, neck_network.hpp) against theory: the contact law's closed
// forms against Pokluda's geometry and ODE, two spheres against the project's Pokluda model, a load against
// the energy balance's (1 + F / F_s), and the step's bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <memory>
#include <numbers>

#include "sinter/sintering/neck_contact_law.hpp"
#include "sinter/sintering/neck_growth.hpp"
#include "sinter/sintering/neck_network.hpp"

using namespace sinter::sintering;

namespace {
constexpr double kA0 = 40e-6;     // m, the 80 um PS powder
constexpr double kT = 473.15;     // K: WLF's reference, eta = 1.1e4 Pa s
constexpr double kRho = 1050.0;   // kg/m^3

std::shared_ptr<const ViscosityModel> ps_wlf() { return std::make_shared<WLFViscosity>(WLFParameters{}); }
double clock_rate() { return SurfaceTension{}(kT) / (WLFViscosity(WLFParameters{}).viscosity(kT) * kA0); }

// Pokluda's geometry written out independently: r = a/a0, centre distance / a0, surface / a0^2.
double geometry_r(double th) {
  const double c = std::cos(th);
  return std::cbrt(4.0 / ((1.0 + c) * (1.0 + c) * (2.0 - c)));
}
double distance_of(double th) { return 2.0 * geometry_r(th) * std::cos(th); }
double surface_of(double th) {
  const double r = geometry_r(th);
  return 4.0 * std::numbers::pi * r * r * (1.0 + std::cos(th));
}

// Two touching spheres along x; the first fixed, or free too (then the network pins one of the pair).
NeckNetwork two_spheres(bool both_free) {
  NeckNetworkParticles p;
  p.push_back(0.0, 0.0, 0.0, kA0, kT, both_free ? ParticleMotion::Free : ParticleMotion::Fixed);
  p.push_back(2.0 * kA0, 0.0, 0.0, kA0, kT, ParticleMotion::Free);
  NeckNetworkSettings s;
  s.solid_density = kRho;
  s.max_approach_step = 1e-3;
  return NeckNetwork(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
}
}  // namespace

// The law's closed forms: its neck and approach are Pokluda's geometry, its force is the release of surface
// per approach (a finite difference of the surface and distance written out above), and its free rate is
// Pokluda's ODE (dtheta/dtau times dD/dtheta). All to 1e-7 over the whole coalescence.
TEST(NeckContactLaw, PokludaLawIsTheModelsGeometryAndEnergyBalance) {
  const PokludaNeckContact law;
  for (double th : {0.01, 0.05, 0.2, 0.5, 0.9, 1.2, 1.5}) {
    const double u = 2.0 - distance_of(th);
    const NeckContactState st = law.at_approach(u);
    EXPECT_NEAR(st.angle, th, 1e-7 * std::max(1.0, 1.0 / th)) << th;
    EXPECT_NEAR(st.neck_ratio, geometry_r(th) * std::sin(th), 1e-9) << th;
    const double h = 1e-4 * th;
    const double dS = surface_of(th + h) - surface_of(th - h), dD = distance_of(th + h) - distance_of(th - h);
    EXPECT_NEAR(st.force, dS / dD, 1e-7 * st.force) << th;
    const double c = std::cos(th), s = std::sin(th);
    const double dtheta_dtau =
        std::pow(2.0, -5.0 / 3.0) * c * s * std::cbrt(2.0 - c) / ((1.0 - c) * std::cbrt(1.0 + c));
    EXPECT_NEAR(st.free_rate, -dD / (2.0 * h) * dtheta_dtau, 1e-7 * st.free_rate) << th;
  }
  // At contact both coefficients are 2 pi (sintering force 2 pi gamma a0, drag 2 pi eta a0: u = tau).
  const NeckContactState touch = law.at_approach(0.0);
  EXPECT_NEAR(touch.force, 2.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(touch.resistance, 2.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(touch.free_rate, 1.0, 1e-12);
  EXPECT_EQ(make_neck_contact_law("pokluda")->name(), "pokluda");
  EXPECT_THROW(make_neck_contact_law("nope"), std::invalid_argument);
}

// Two spheres at constant temperature, one fixed: the neck radius and the approach follow the project's
// Pokluda model (state(tau)) within 2 % over the early stage (tau <= 0.3, x/a0 up to 0.53), the issue's
// bound; forward Euler with du <= 1e-3 per step is first order: measured 3.7e-4 (approach), 1.9e-4 (neck).
TEST(NeckNetwork, TwoSpheresFollowPokludasModel) {
  for (bool both_free : {false, true}) {
    NeckNetwork net = two_spheres(both_free);
    ASSERT_EQ(net.contacts().size(), 1u);
    const PokludaNeckGrowth model;
    double worst_neck = 0.0, worst_approach = 0.0;
    for (double tau : {0.01, 0.03, 0.1, 0.2, 0.3}) {
      net.advance(tau / clock_rate() - net.time());
      const NeckState want = model.state(tau, 0.6);
      const NeckContact& k = net.contacts()[0];
      const double neck = k.neck_radius / kA0, approach = k.approach;
      const auto& p = net.particles();
      const double d = std::hypot(p.x[1] - p.x[0], p.y[1] - p.y[0], p.z[1] - p.z[0]);
      worst_neck = std::max(worst_neck, std::abs(neck / want.neck_ratio - 1.0));
      worst_approach = std::max(worst_approach, std::abs(approach / (2.0 * want.shrinkage) - 1.0));
      // The centres moved by exactly the contact's approach.
      EXPECT_NEAR((2.0 * kA0 - d) / kA0, approach, 1e-9) << tau;
    }
    RecordProperty("worst_neck_error", std::to_string(worst_neck));
    RecordProperty("worst_approach_error", std::to_string(worst_approach));
    EXPECT_LT(worst_neck, 0.02);
    EXPECT_LT(worst_approach, 0.02);
    // First order: a tenth of the step bound gives a tenth of the error (checked loosely, to a factor 3).
    EXPECT_LT(worst_approach, 3e-3);
  }
}

// A load F pressing the free sphere onto the fixed one: the approach rate is (1 + F / (gamma a0 S)) times the
// free one (the energy balance), here with F = S gamma a0 (twice as fast) and F = -S gamma a0 / 2 (half).
TEST(NeckNetwork, ALoadChangesTheApproachRateAsTheViscousLawPredicts) {
  const double mass = kRho * 4.0 / 3.0 * std::numbers::pi * kA0 * kA0 * kA0;
  const double Fs = SurfaceTension{}(kT) * kA0 * 2.0 * std::numbers::pi;  // at contact
  for (double load : {1.0, -0.5}) {
    NeckNetworkParticles p;
    p.push_back(0.0, 0.0, 0.0, kA0, kT, ParticleMotion::Fixed);
    p.push_back(2.0 * kA0, 0.0, 0.0, kA0, kT, ParticleMotion::Free);
    NeckNetworkSettings s;
    s.solid_density = kRho;
    s.gravity = {-load * Fs / mass, 0.0, 0.0};  // toward the fixed sphere
    NeckNetwork net(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
    const NeckStepReport r = net.step(1e-3);
    EXPECT_NEAR(r.max_rate / clock_rate(), 1.0 + load, 1e-8) << load;
  }
}

// Below the glass transition nothing flows: the step takes the whole interval and moves nothing.
TEST(NeckNetwork, NothingMovesBelowTheGlassTransition) {
  NeckNetworkParticles p;
  p.push_back(0.0, 0.0, 0.0, kA0, 300.0, ParticleMotion::Fixed);
  p.push_back(2.0 * kA0, 0.0, 0.0, kA0, 300.0, ParticleMotion::Free);
  NeckNetwork net(std::move(p), NeckNetworkSettings{}, std::make_shared<PokludaNeckContact>(), ps_wlf(),
                  SurfaceTension{});
  const NeckStepReport r = net.step(10.0);
  EXPECT_EQ(r.dt, 10.0);
  EXPECT_EQ(net.particles().x[1], 2.0 * kA0);
  EXPECT_EQ(net.contacts()[0].approach, 0.0);
}

namespace {
// tests/data/periodic_bed_1500.csv: a DEM settle periodic in x and y (0.64 mm square), spheres of 40 um.
NeckNetworkParticles settled_bed(double T, double z_lo, double z_hi) {
  std::ifstream in(std::string(SINTER_SOURCE_DIR) + "/tests/data/periodic_bed_1500.csv");
  EXPECT_TRUE(in.good());
  NeckNetworkParticles p;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
    double v[4];
    char comma;
    std::istringstream row(line);
    row >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3];
    if (v[2] >= z_lo && v[2] < z_hi) p.push_back(v[0], v[1], v[2], v[3], T, ParticleMotion::Free);
  }
  return p;
}
constexpr double kBedSide = 0.64e-3;  // m

// Least-squares slope of z(now) against z(start) over the particles that started in [lo, hi).
double vertical_stretch(const std::vector<double>& z0, const std::vector<double>& z1, double lo, double hi) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < z0.size(); ++i)
    if (z0[i] >= lo && z0[i] < hi) n += 1, sx += z0[i], sy += z1[i], sxx += z0[i] * z0[i], sxy += z0[i] * z1[i];
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}
}  // namespace

// A random packing (the interior of a settled bed, free to shrink laterally through its periodic lengths and
// vertically through its free top and bottom) under an isothermal hold, against the continuum model (pokluda,
// rho = rho0 / (1 - dL/L0)^3 with every contact approaching as a free pair). The network's densification is
// the product of the three measured stretches of the interior.
TEST(NeckNetwork, RandomPackingDensifiesLikeTheContinuumModel) {
  NeckNetworkParticles p = settled_bed(kT, 0.0, 1.6e-3);  // 20 d of the bed, its floor layer included
  const std::vector<double> z0 = p.z;
  NeckNetworkSettings s;
  s.period = {kBedSide, kBedSide, 0.0};
  s.free_strain = {true, true, false};
  s.solid_density = kRho;
  NeckNetwork net(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
  const PokludaNeckGrowth model;
  const double lo = 0.4e-3, hi = 1.2e-3;  // the interior: 5 d from the floor and from the top
  double rho0 = 0.0;
  {
    std::size_t n = 0;
    for (double z : z0) n += (z >= lo && z < hi);
    rho0 = n * 4.0 / 3.0 * std::numbers::pi * kA0 * kA0 * kA0 / (kBedSide * kBedSide * (hi - lo));
  }
  // Identical contacts approaching at the free rate make every contact force zero, and isotropic shrinkage is
  // compatible with that, so the continuum model is this packing's exact solution while all contacts have one
  // approach. They do not: contacts formed during the hold (4,396 at tau = 0.05, 4,876 at 0.1) start at u = 0
  // and approach faster than the older ones (free rate 1 at contact, 0.95 at u = 0.1). A tenth of the contacts
  // 5 % off bounds the density's departure by 0.5 %; measured 0.02 %. The three stretches stay equal.
  for (double tau : {0.02, 0.05, 0.1}) {
    net.advance(tau / clock_rate() - net.time());
    const auto L = net.period();
    const double sx = L[0] / kBedSide, sy = L[1] / kBedSide, sz = vertical_stretch(z0, net.particles().z, lo, hi);
    const double rho = rho0 / (sx * sy * sz);
    const NeckState want = model.state(tau, rho0);
    EXPECT_NEAR(rho / want.density, 1.0, 5e-3) << tau;
    for (double stretch : {sx, sy, sz}) EXPECT_NEAR(stretch, 1.0 - want.shrinkage, 5e-3 * want.shrinkage) << tau;
    RecordProperty("density_tau_" + std::to_string(tau), std::to_string(rho / want.density - 1.0));
  }
}

namespace {
// A periodic lattice of touching spheres (overlap 1e-9 a0, so every contact is found), n cells a side.
NeckNetwork lattice(bool fcc, int n, double pressure) {
  NeckNetworkParticles p;
  const double a = (fcc ? 2.0 * std::sqrt(2.0) : 2.0) * kA0 * (1.0 - 1e-9);
  const std::vector<std::array<double, 3>> basis =
      fcc ? std::vector<std::array<double, 3>>{{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}
          : std::vector<std::array<double, 3>>{{0, 0, 0}};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& b : basis)
          p.push_back((i + b[0] + 0.25) * a, (j + b[1] + 0.25) * a, (k + b[2] + 0.25) * a, kA0, kT,
                      ParticleMotion::Free);
  NeckNetworkSettings s;
  s.period = {n * a, n * a, n * a};
  s.free_strain = {true, true, true};
  s.box_pressure = pressure;
  return NeckNetwork(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
}
}  // namespace

// Isotropic pressure on a periodic lattice: every contact carries the same force, which the virial fixes at
// F = 4 pi a0^2 p / (phi Z) (3 p V = sum over contacts of F d), so the strain rate is the free one times
// 1 + F / (2 pi gamma a0) (the law's load factor) exactly: simple cubic (Z = 6) and fcc (Z = 12).
TEST(NeckNetwork, IsotropicPressureSpeedsALatticeByTheVirialLoadFactor) {
  for (bool fcc : {false, true}) {
    const double phi = fcc ? std::numbers::pi / (3.0 * std::sqrt(2.0)) : std::numbers::pi / 6.0, Z = fcc ? 12 : 6;
    NeckNetwork free = lattice(fcc, fcc ? 3 : 4, 0.0);
    EXPECT_EQ(free.contacts().size(), free.particles().size() * Z / 2);
    const NeckStepReport r0 = free.step(1e-3);
    // Free: each axis shrinks at half the pair's approach rate (dL/L0 = u/2), u = tau at contact.
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(r0.strain_rate[a] / clock_rate(), -0.5, 1e-7) << fcc;
    for (double p : {1e3, 8.87e3, 1e5}) {
      NeckNetwork loaded = lattice(fcc, fcc ? 3 : 4, p);
      const NeckStepReport r = loaded.step(1e-3);
      const double F = 4.0 * std::numbers::pi * kA0 * kA0 * p / (phi * Z);
      const double factor = 1.0 + F / (2.0 * std::numbers::pi * SurfaceTension{}(kT) * kA0);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.strain_rate[a] / r0.strain_rate[a], factor, 1e-6 * factor) << p;
    }
  }
}

// The random bed on the window under the platform (its top 2 d bound to it, loaded; lateral lengths held, as
// in the column): the platform's descent rate rises with the load, and linearly once the load keeps the bed
// on the window (the viscous law is linear; the window, which only pushes, is not: unloaded, the shrinking
// layer lifts off it but for 7 spheres). So the rate's increments from P to 2P and from 2P to 3P are equal
// to the solver's tolerance.
TEST(NeckNetwork, APlatformLoadSpeedsTheBedsCompactionLinearly) {
  std::vector<double> rate;
  for (double pressure : {0.0, 8.87e3, 2 * 8.87e3, 3 * 8.87e3}) {
    NeckNetworkParticles p = settled_bed(kT, 0.0, 1.2e-3);
    double top = 0.0;
    for (double z : p.z) top = std::max(top, z);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.z[i] > top - 2 * kA0 * 2) p.motion[i] = ParticleMotion::Platform;
    NeckNetworkSettings s;
    s.period = {kBedSide, kBedSide, 0.0};
    s.window_z = 0.0;
    s.platform_loaded = true;
    s.platform_force = pressure * kBedSide * kBedSide;
    s.solver_tolerance = 1e-12;
    NeckNetwork net(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
    const NeckStepReport r = net.step(1e-3);
    if (pressure > 0.0) EXPECT_GT(r.window_contacts, 40u);
    rate.push_back(-r.platform_velocity);
    RecordProperty("descent_at_" + std::to_string(static_cast<int>(pressure)) + "_Pa", std::to_string(rate.back()));
  }
  EXPECT_GT(rate[0], 0.0);  // sintering alone pulls the part down (the layer shrinks toward the window side)
  EXPECT_GT(rate[1], rate[0]);
  EXPECT_NEAR(rate[3] - rate[2], rate[2] - rate[1], 1e-6 * (rate[2] - rate[1]));
}

// The network limit: a neck that has approached u_limit stops flowing; two spheres held past it end within one
// step (max_approach_step) beyond the limit, where the unlimited pair goes on (u = 0.30 at tau = 0.3).
TEST(NeckNetwork, ANeckStopsAtTheApproachLimit) {
  NeckNetworkParticles p;
  p.push_back(0.0, 0.0, 0.0, kA0, kT, ParticleMotion::Fixed);
  p.push_back(2.0 * kA0, 0.0, 0.0, kA0, kT, ParticleMotion::Free);
  NeckNetworkSettings s;
  s.approach_limit = 2.0 * 0.0314;  // the continuum cases' network_strain_limit
  s.max_approach_step = 1e-3;
  NeckNetwork net(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
  net.advance(0.3 / clock_rate());
  EXPECT_GE(net.contacts()[0].approach, s.approach_limit);
  EXPECT_LE(net.contacts()[0].approach, s.approach_limit + s.max_approach_step);
}

// Rigid groups: a neck at the limit joins its spheres into one body. In the chain A (fixed) - B - C with B-C
// arrested, the flowing neck A-B approaches at the free rate of its own approach (nothing else loads it) and
// C moves exactly with B.
TEST(NeckNetwork, AnArrestedNeckMovesItsSpheresAsOne) {
  NeckNetworkParticles p;
  p.push_back(0.0, 0.0, 0.0, kA0, kT, ParticleMotion::Fixed);
  p.push_back(2.0 * kA0, 0.0, 0.0, kA0, kT, ParticleMotion::Free);
  p.push_back(4.0 * kA0 * (1.0 - 0.01), 0.0, 0.0, kA0, kT, ParticleMotion::Free);  // overlap 0.04 a0 with B
  NeckNetworkSettings s;
  s.approach_limit = 0.03;  // B-C starts past it
  NeckNetwork net(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
  ASSERT_EQ(net.contacts().size(), 2u);
  const double xb = net.particles().x[1], xc = net.particles().x[2];
  const NeckStepReport r = net.step(1e-3);
  EXPECT_EQ(r.rigid_contacts, 1u);
  EXPECT_NEAR(r.max_rate / clock_rate(), 1.0, 1e-8);  // A-B at u = 0: the free rate
  EXPECT_NEAR(net.particles().x[2] - xc, net.particles().x[1] - xb, 1e-18);
  EXPECT_LT(net.particles().x[1], xb);
}

// A loaded platform whose bound spheres reach the window is held by it: the window only pushes. Sphere A is
// bound to the platform and rests on the window; B beside it (u = 0.04) joins A's group through a neck past
// the network limit 0.03, so nothing flows between the platform and the window, while a free pair D-E
// elsewhere (u = 0.02) flows. The load must be carried by the window (the platform stays, no sphere enters
// it), not make the platform's balance singular. With B's neck flowing instead (limit 1), the load would drive
// the platform into the window at -F / (beta eta a0 C); held, it does not move, and B approaches it as an
// unloaded pair. Either way the fastest neck is D-E's, at the law's free rate at u = 0.02.
TEST(NeckNetwork, ALoadedPlatformOnTheWindowIsHeldByIt) {
  for (const double limit : {0.03, 1.0}) {
    NeckNetworkParticles p;
    p.push_back(0.0, 0.0, kA0, kA0, kT, ParticleMotion::Platform);                                   // A
    p.push_back(2.0 * kA0 * (1.0 - 0.02), 0.0, kA0 + 1e-3 * kA0, kA0, kT, ParticleMotion::Free);    // B
    p.push_back(10.0 * kA0, 0.0, kA0, kA0, kT, ParticleMotion::Free);                                // D
    p.push_back(10.0 * kA0 + 2.0 * kA0 * (1.0 - 0.01), 0.0, kA0 + 1e-3 * kA0, kA0, kT, ParticleMotion::Free);  // E
    NeckNetworkSettings s;
    s.window_z = 0.0;
    s.platform_loaded = true;
    s.platform_force = 1e-6;  // N: 300x a pair's sintering force
    s.approach_limit = limit;
    NeckNetwork net(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
    ASSERT_EQ(net.contacts().size(), 2u);
    NeckStepReport r;
    ASSERT_NO_THROW(r = net.step(1e-3)) << "limit " << limit;
    EXPECT_EQ(r.rigid_contacts, limit < 0.5 ? 1u : 0u);
    EXPECT_EQ(r.platform_velocity, 0.0) << "limit " << limit;
    EXPECT_EQ(net.particles().z[0], kA0) << "limit " << limit;
    double u_de = 0.0;
    for (const auto& c : net.contacts())
      if (c.i >= 2) u_de = c.approach;
    EXPECT_NEAR(u_de, 0.02 + r.max_rate * r.dt, 1e-6);
    const double free_de = PokludaNeckContact().at_approach(0.02 + 1e-12).free_rate;
    EXPECT_NEAR(r.max_rate / clock_rate(), free_de, 1e-6) << "limit " << limit;
  }
}
