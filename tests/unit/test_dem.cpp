// DEM verification against contact theory: Hertz impacts (restitution and
// duration), sliding-to-rolling (5/7), epsd2 rolling resistance, SJKR
// equilibrium, energy conservation, stability analysis and blow-up detection.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <memory>
#include <random>

#include "sinter/granular/dem_system.hpp"

using namespace sinter::granular;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kR = 1e-3, kRho = 1050.0, kY = 5e7, kNu = 0.3;

PairParameters material(double e, bool exact, double mu = 0.3) {
  PairParameters p;
  p.normal = NormalModel::HertzMaterial;
  p.restitution = e;
  p.restitution_exact = exact;
  p.friction = mu;
  return p;
}

double mass() { return kRho * 4.0 / 3.0 * kPi * kR * kR * kR; }
double y_eff() { return effective_youngs(kY, kNu, kY, kNu); }

struct Impact {
  double restitution, duration;
};

// Head-on impact of two equal spheres at relative speed v (or of one sphere on a plane).
Impact impact(double v, const PairParameters& p, bool wall) {
  ParticleStore s;
  const double gap = 1e-7;
  if (wall) {
    s.push_back(0, 0, kR + gap, kR, 1);
    s.vz[0] = -v;
  } else {
    s.push_back(-kR - gap, 0, 0, kR, 1);
    s.push_back(kR + gap, 0, 0, kR, 1);
    s.vx[0] = 0.5 * v;
    s.vx[1] = -0.5 * v;
  }
  const double meff = wall ? mass() : 0.5 * mass(), reff = wall ? kR : 0.5 * kR;
  const double tc = hertz_contact_time(meff, reff, y_eff(), v);
  DemSettings set;
  set.dt = tc / 2000.0;
  set.check_interval = 0;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
  dem.set_pair(1, 1, p);
  if (wall) dem.add_plane(PlaneWall{});
  long in_contact = 0;
  bool touched = false;
  for (long k = 0; k < 100000; ++k) {
    dem.step();
    const bool c = wall ? dem.contacts_per_particle()[0] > 0 : dem.contact_count() > 0;
    if (c) { touched = true; ++in_contact; }
    if (touched && !c) break;
  }
  const auto& q = dem.particles();
  const double vout = wall ? q.vz[0] : q.vx[1] - q.vx[0];
  return {vout / v, static_cast<double>(in_contact) * set.dt / tc};
}
}  // namespace

TEST(DemImpact, RestitutionAndHertzDurationOverImpactSpeeds) {
  for (bool wall : {false, true}) {
    for (double v : {0.01, 0.1, 1.0}) {
      // Elastic: contact duration equals Hertz theory (Johnson 1985), restitution 1.
      const Impact el = impact(v, material(1.0, true), wall);
      EXPECT_NEAR(el.duration, 1.0, 0.01) << "v " << v << (wall ? " wall" : " pair");
      EXPECT_NEAR(el.restitution, 1.0, 0.01);
      for (double e : {0.3, 0.6, 0.9}) {
        const Impact d = impact(v, material(e, true), wall);
        EXPECT_NEAR(d.restitution / e, 1.0, 0.01) << "e " << e << " v " << v << (wall ? " wall" : " pair");
      }
    }
  }
}

TEST(DemImpact, LiggghtsMappingGivesTheRestitutionOfItsDashpot) {
  // LIGGGHTS maps e to beta = ln e / sqrt(ln^2 e + pi^2) and scales the dashpot
  // by 2 sqrt(5/6) sqrt(S_n m*); the dimensionless Hertz-dashpot equation shows
  // this reproduces e exactly (velocity independent) when the force may turn
  // attractive at the end of contact, as in LIGGGHTS without limitForce.
  for (double e : {0.3, 0.6, 0.9}) {
    const double predicted = hertz_restitution(liggghts_beta(e));
    const Impact d = impact(0.1, material(e, false), false);
    EXPECT_NEAR(d.restitution / predicted, 1.0, 0.01) << e;
    EXPECT_NEAR(predicted, e, 1e-6);
  }
}

TEST(DemRolling, SlidingSphereEndsRollingAtFiveSeventhsIndependentOfFriction) {
  for (double mu : {0.2, 0.5}) {
    ParticleStore s;
    const double K = 4.0 / 3.0 * y_eff() * std::sqrt(kR);
    const double d0 = std::pow(mass() * 9.81 / K, 2.0 / 3.0);  // static overlap under gravity
    s.push_back(0, 0, kR - d0, kR, 1);
    const double v0 = 0.5;
    s.vx[0] = v0;
    DemSettings set;
    set.dt = 2e-7;
    DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
    dem.set_pair(1, 1, material(0.5, false, mu));
    dem.add_plane(PlaneWall{});
    dem.set_gravity(0, 0, -9.81);
    // Sliding phase: deceleration mu g until v = omega R at t = 2 v0 / (7 mu g).
    const double t_slip = 2.0 * v0 / (7.0 * mu * 9.81);
    const long n1 = static_cast<long>(0.5 * t_slip / set.dt);
    dem.run(n1);
    const double v_half = dem.particles().vx[0];
    const double decel = (v0 - v_half) / dem.time();
    EXPECT_NEAR(decel / (mu * 9.81), 1.0, 0.02) << mu;
    dem.run(static_cast<long>(1.2 * t_slip / set.dt));
    const auto& q = dem.particles();
    EXPECT_NEAR(q.vx[0] / (5.0 / 7.0 * v0), 1.0, 0.01) << mu;
    EXPECT_NEAR(q.wy[0] * kR / q.vx[0], 1.0, 0.01) << "rolling without slip";
  }
}

namespace {
// A sphere resting on a plane under gravity (at its static overlap), rolling without slip at v0, with epsd2
// rolling resistance mu_r (mu = 0.5), dt = 2e-7 s.
std::unique_ptr<DemSystem> rolling_sphere(double v0, double mur, double frictionless_until = 0.0) {
  ParticleStore s;
  const double K = 4.0 / 3.0 * y_eff() * std::sqrt(kR);
  const double d0 = std::pow(mass() * 9.81 / K, 2.0 / 3.0);
  s.push_back(0, 0, kR - d0, kR, 1);
  s.vx[0] = v0;
  s.wy[0] = v0 / (kR - d0);
  DemSettings set;
  set.dt = 2e-7;
  set.frictionless_until = frictionless_until;
  auto dem = std::make_unique<DemSystem>(s, std::vector<MaterialType>{MaterialType{kRho, kY, kNu}}, set);
  PairParameters p = material(0.5, false, 0.5);
  p.rolling = RollingModel::EPSD2;
  p.rolling_friction = mur;
  dem->set_pair(1, 1, p);
  dem->add_plane(PlaneWall{});
  dem->set_gravity(0, 0, -9.81);
  return dem;
}
}  // namespace

TEST(DemRolling, Epsd2RollingResistanceDecelerationMatchesTheModel) {
  // Resisting torque mu_r |Fn| R on a rolling sphere: (m + I/R^2) dv/dt = -mu_r m g  =>  a = 5/7 mu_r g.
  const double mur = 0.05;
  auto owned = rolling_sphere(0.2, mur);
  DemSystem& dem = *owned;
  dem.run(20000);  // let the rolling spring reach its plastic limit
  const double t1 = dem.time(), v1 = dem.particles().vx[0];
  dem.run(200000);
  const double decel = (v1 - dem.particles().vx[0]) / (dem.time() - t1);
  EXPECT_NEAR(decel / (5.0 / 7.0 * mur * 9.81), 1.0, 0.02);
}

TEST(DemCohesion, TwoSpheresSettleAtTheSJKREquilibriumOverlap) {
  const double kappa = 3e5;  // J/m^3
  // Equilibrium: 4/3 Y* sqrt(R*) d^1.5 = kappa pi a^2, a^2 = R d - d^2/4 for equal spheres.
  const double K = 4.0 / 3.0 * y_eff() * std::sqrt(0.5 * kR);
  double lo = 1e-12, hi = 0.5 * kR;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (K * std::pow(m, 1.5) > kappa * kPi * (kR * m - 0.25 * m * m) ? hi : lo) = m;
  }
  const double d_eq = 0.5 * (lo + hi);
  ParticleStore s;
  s.push_back(-kR + 0.25 * d_eq, 0, 0, kR, 1);
  s.push_back(kR - 0.25 * d_eq, 0, 0, kR, 1);
  DemSettings set;
  set.dt = 5e-8;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
  PairParameters p = material(0.3, false);
  p.cohesion_energy_density = kappa;
  dem.set_pair(1, 1, p);
  dem.run(200000);
  const auto& q = dem.particles();
  const double overlap = 2 * kR - (q.x[1] - q.x[0]);
  EXPECT_NEAR(overlap / d_eq, 1.0, 0.01);
}

TEST(DemEnergy, UndampedFrictionlessDenseGasConservesEnergy) {
  ParticleStore s;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double L = 12e-3;  // box [0, L]^3, 6 x 6 x 6 lattice of 1 mm spheres, 2 mm apart
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) {
        s.push_back(1e-3 + 2e-3 * i, 1e-3 + 2e-3 * j, 1e-3 + 2e-3 * k, 0.95e-3, 1);
        s.vx.back() = u(rng);
        s.vy.back() = u(rng);
        s.vz.back() = u(rng);
      }
  DemSettings set;
  set.dt = 2e-8;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
  PairParameters p = material(1.0, true, 0.0);
  p.tangential = false;
  dem.set_pair(1, 1, p);
  const double n6[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& n : n6) {
    PlaneWall w;
    for (int a = 0; a < 3; ++a) { w.normal[a] = n[a]; w.point[a] = n[a] > 0 ? 0.0 : (n[a] < 0 ? L : 0.0); }
    dem.add_plane(w);
  }
  dem.step();
  const double e0 = dem.translational_energy() + dem.rotational_energy() + dem.elastic_energy();
  dem.run(100000);
  const double e1 = dem.translational_energy() + dem.rotational_energy() + dem.elastic_energy();
  EXPECT_LT(std::abs(e1 - e0) / e0, 1e-6);
  EXPECT_GT(dem.neighbour_builds(), 10);  // the gas really moved and collided
}

TEST(DemStability, PaperStiffnessTableAtItsTimeStep) {
  // paper-data.toml [dem.ps_ps]: kn 1.52e6, kt 2.04e5, gn 4.56e8, gt 4.10e8, dt = 5e-7 s, d = 2 mm PS.
  ParticleStore s;
  s.push_back(0, 0, 0, 1e-3, 1);
  s.push_back(3e-3, 0, 0, 1e-3, 1);
  DemSettings set;
  set.dt = 5e-7;
  PairParameters p;
  p.kn = 1.52e6; p.kt = 2.04e5; p.gn = 4.56e8; p.gt = 4.10e8;
  // Read in the paper's printed form, the damping is beyond any explicit step: refused, naming the damping limit.
  p.normal = NormalModel::HertzPaper;
  DemSystem paper(s, {MaterialType{1050.0, 5e6, 0.3}}, set);
  paper.set_pair(1, 1, p);
  try {
    paper.check_time_step();
    FAIL() << "the paper form at dt = 5e-7 must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("damping limit"), std::string::npos) << e.what();
    EXPECT_LT(paper.stability().damping_limit, 1e-10);
  }
  // Read in LIGGGHTS' hertz/stiffness form the same numbers are soft and over-damped: dt = 5e-7 is safe.
  p.normal = NormalModel::HertzStiffness;
  DemSystem lig(s, {MaterialType{1050.0, 5e6, 0.3}}, set);
  lig.set_pair(1, 1, p);
  EXPECT_NO_THROW(lig.check_time_step());
  EXPECT_GT(lig.stability().safe_dt, 5e-7);
}

namespace {
// A hertz/stiffness pair law on PS spheres at time step dt, no health checks (the dashpot tests drive
// the scheme beyond its limit on purpose).
DemSystem dashpot_system(ParticleStore s, double dt, double kn, double gn, double gt, double kappa, double mu) {
  DemSettings set;
  set.dt = dt;
  set.check_interval = 0;
  DemSystem dem(std::move(s), {MaterialType{kRho, 5e7, kNu}}, set);
  PairParameters p;
  p.normal = NormalModel::HertzStiffness;
  p.kn = kn; p.kt = 0.0; p.gn = gn; p.gt = gt;
  p.tangential = gt > 0.0;
  p.friction = mu;
  p.cohesion_energy_density = kappa;
  p.tangential_reduce = false;  // the cap is mu times the contact force, which holds the cohesion
  dem.set_pair(1, 1, p);
  return dem;
}
}  // namespace

// The tangential dashpot acts on the contact point's slip, which a force changes through both spheres'
// translation and rotation: effective mass m_t = 2/7 m* for solid spheres. The explicit scheme (kicks on
// half-step velocities) multiplies the slip by 1 - c_t dt / m_t each step, so it is stable for
// dt < 2 m_t / c_t and not above. Two spheres held at the SJKR equilibrium overlap, sticking (mu = 10),
// with a tangential dashpot only (kt = 0): per step the slip is multiplied by 1 - c_t dt / m_t, -0.8 at
// 0.9 of the limit (decays) and -1.2 at 1.1 (grows), measured over steps 20-40 to 2 %.
TEST(DemStability, TangentialDashpotIsStableExactlyBelowTwoMtOverCt) {
  const double kn = 3.66e7, gt = 1e10, kappa = 3e5;
  const double K = kn * std::sqrt(0.5 * kR);  // hertz/stiffness: F = kn sqrt(R* d) d
  const double d_eq = std::pow(kappa * kPi * kR / K, 2.0);  // K d^1.5 = kappa pi R d (a^2 ~ R d)
  const double meff = 0.5 * mass(), mt = 2.0 / 7.0 * meff;
  const double ct = gt * meff * std::sqrt(0.5 * kR * d_eq);
  const double limit = 2.0 * mt / ct;
  auto slip_after = [&](double dt, long steps) {
    ParticleStore s;
    s.push_back(-kR + 0.5 * d_eq, 0, 0, kR, 1);
    s.push_back(kR - 0.5 * d_eq, 0, 0, kR, 1);
    s.vy[0] = -1e-4;
    s.vy[1] = 1e-4;
    DemSystem dem = dashpot_system(s, dt, kn, 1e8, gt, kappa, 10.0);
    dem.run(steps);
    const auto& q = dem.particles();
    // slip of sphere 1's contact point against sphere 0's along y; the contact is halfway between the centres
    const double arm = 0.5 * (q.x[1] - q.x[0]);
    return (q.vy[1] - q.wz[1] * arm) - (q.vy[0] + q.wz[0] * arm);
  };
  for (const double f : {0.9, 1.1}) {
    const double factor = std::pow(std::abs(slip_after(f * limit, 40) / slip_after(f * limit, 20)), 1.0 / 20.0);
    EXPECT_NEAR(factor, std::abs(1.0 - 2.0 * f), 0.02) << "dt = " << f << " x 2 m_t/c_t = " << f * limit << " s";
  }
}

// In a bed the dashpots of a sphere act in parallel. A chain of spheres held at the SJKR equilibrium
// overlap (z = 2 contacts each) with a normal dashpot dominating its spring, started in the mode where
// neighbours move opposite ways: per step the velocity is multiplied by 1 - z c dt / m*, so the chain is
// stable only below 2 m* / (z c), half the limit of a lone pair. Measured at the middle of 41 spheres.
TEST(DemStability, ChainDashpotsInParallelHalveTheStableStep) {
  const double kn = 3.66e7, gn = 2e11, kappa = 3e5;  // zeta ~ 100: omega dt ~ 0.004 at the limit
  const double K = kn * std::sqrt(0.5 * kR);
  const double d_eq = std::pow(kappa * kPi * kR / K, 2.0);
  const double meff = 0.5 * mass();
  const double c = gn * meff * std::sqrt(0.5 * kR * d_eq);
  const double limit = 2.0 * meff / (2.0 * c);
  auto velocity_after = [&](double dt, long steps) {
    ParticleStore s;
    for (int i = 0; i < 41; ++i) {
      s.push_back(i * (2 * kR - d_eq), 0, 0, kR, 1);
      s.vx[static_cast<std::size_t>(i)] = (i % 2 ? 1e-5 : -1e-5);
    }
    DemSystem dem = dashpot_system(s, dt, kn, gn, 0.0, kappa, 0.5);
    dem.run(steps);
    return dem.particles().vx[20];
  };
  for (const double f : {0.9, 1.1}) {
    const double factor = std::pow(std::abs(velocity_after(f * limit, 30) / velocity_after(f * limit, 15)), 1.0 / 15.0);
    EXPECT_NEAR(factor, std::abs(1.0 - 2.0 * f), 0.03) << "dt = " << f << " x 2 m*/(2 c) = " << f * limit << " s";
  }
}

// The stability report includes that limit, so a scene with strongly over-damped tangential contacts (the
// paper's damping ratio at a coarse-grained scene's stiffness, bench/deposition/paper_damping.py) is refused
// with the term named, not run into a blow-up.
TEST(DemStability, OverDampedTangentialContactIsRefusedNamingItsLimit) {
  ParticleStore s;
  s.push_back(0, 0, 0, 3e-3, 1);
  s.push_back(7e-3, 0, 0, 3e-3, 1);
  DemSettings set;
  set.dt = 2.6e-6;
  set.max_impact_speed = 10.0;
  PairParameters p;
  p.normal = NormalModel::HertzStiffness;
  p.kn = 3.663e7; p.kt = 4.525e7; p.gn = 2.487e8; p.gt = 6.785e8;
  DemSystem dem(s, {MaterialType{1050.0, 5e7, 0.3}}, set);
  dem.set_pair(1, 1, p);
  const StabilityReport r = dem.stability();
  EXPECT_NE(r.limiting.find("tangential damping"), std::string::npos) << r.limiting;
  // 2 m_t / (6 c_t) with m_t = 2/7 m*, c_t = gt m* sqrt(R* d_max): independent of m*.
  const double dmax = hertz_max_overlap(0.5 * 1050.0 * 4.0 / 3.0 * kPi * 27e-9, 1.5e-3, 0.75 * p.kn, 10.0);
  EXPECT_NEAR(r.tangential_damping_limit, 4.0 / 7.0 / (6.0 * p.gt * std::sqrt(1.5e-3 * dmax)),
              1e-12 * r.tangential_damping_limit);
  EXPECT_THROW(dem.check_time_step(), std::invalid_argument);
}

TEST(DemStability, BlowUpIsDetectedWithADiagnosis) {
  DemSettings set;
  set.dt = 1e-4;  // far above the contact time of a 5 GPa sphere
  set.check_interval = 1;
  {
    ParticleStore s;
    s.push_back(0, 0, 0.7e-3, 1e-3, 1);  // 30 % of its radius inside the wall
    DemSystem dem(s, {MaterialType{kRho, 5e9, kNu}}, set);
    dem.set_pair(1, 1, material(0.9, false));
    dem.add_plane(PlaneWall{});
    EXPECT_THROW(dem.check_time_step(), std::invalid_argument);
    try {
      dem.run(10);
      FAIL() << "expected a blow-up";
    } catch (const DemBlowUp& e) {
      EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
    }
  }
  {
    ParticleStore s;
    s.push_back(0, 0, 5e-3, 1e-3, 1);
    s.vx[0] = std::nan("");
    DemSystem dem(s, {MaterialType{kRho, 5e9, kNu}}, set);
    dem.set_pair(1, 1, material(0.9, false));
    try {
      dem.run(10);
      FAIL() << "expected a blow-up";
    } catch (const DemBlowUp& e) {
      EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    }
  }
}

namespace {
// One sphere 1 % of its radius into a plane, moving in at 0.5 m/s, on a dashpot 10x past its explicit limit
// (c dt / m = gn sqrt(R d) dt = 20 at d = 1e-5 m).
std::unique_ptr<DemSystem> runaway_dashpot(double runaway_speed_factor, int check_interval) {
  ParticleStore s;
  s.push_back(0, 0, kR - 1e-5, kR, 1);
  s.vz[0] = -0.5;
  DemSettings set;
  set.dt = 1e-6;
  set.check_interval = check_interval;
  set.runaway_speed_factor = runaway_speed_factor;
  auto dem = std::make_unique<DemSystem>(s, std::vector<MaterialType>{MaterialType{kRho, kY, kNu}}, set);
  PairParameters p;
  p.normal = NormalModel::HertzStiffness;
  p.kn = 1e8; p.kt = 1e8;
  p.gn = 2e11; p.gt = 0.0;
  dem->set_pair(1, 1, p);
  dem->add_plane(PlaneWall{});
  return dem;
}
}  // namespace

// A dashpot run with dt far above its limit (check_time_step off, as a scene can ask) gains a factor
// c dt / m - 1 of speed per step. The guard stops it on its speed, naming the step's excess over the safe
// dt, before it flings the sphere away or into the wall.
TEST(DemStability, ARunawayDashpotIsStoppedOnItsSpeedNamingTheTimeStep) {
  auto guarded = runaway_dashpot(10.0, 1);
  EXPECT_THROW(guarded->check_time_step(), std::invalid_argument);
  long stopped = 0;
  try {
    guarded->run(200);
    FAIL() << "expected a blow-up";
  } catch (const DemBlowUp& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("moves at"), std::string::npos) << m;
    EXPECT_NE(m.find("x the safe dt"), std::string::npos) << m;
    EXPECT_NE(m.find("damping"), std::string::npos) << m;
    stopped = guarded->steps_done();
  }
  // The reference is max_impact_speed (1 m/s): the sphere is stopped above 10 m/s and within one step's
  // growth of it. One step multiplies the speed by at most c dt / m - 1 = 19 at d = 1e-5 m (more as d
  // grows, hence the 1.5 margin on 10 x 20 m/s); it stops at the first step, at 29 m/s.
  const auto& q = guarded->particles();
  const double v = std::abs(q.vz[0]);
  EXPECT_GT(v, 10.0);
  EXPECT_LT(v, 20.0 * 10.0 * 1.5);
  EXPECT_LE(stopped, 10);
  // Without the guard nothing stops it: the sphere is flung off the wall at over 1,000 m/s (3,184 m/s
  // here) and flies on, with no overlap or non-finite value for the other checks to see.
  auto unguarded = runaway_dashpot(0.0, 1);
  EXPECT_NO_THROW(unguarded->run(200));
  EXPECT_GT(unguarded->particles().vz[0], 1000.0);
  EXPECT_GT(unguarded->particles().z[0], 0.1);
}

// A state kept between two in-step checks is judged by the same checks (require_healthy), and judging it
// changes nothing: the same dashpot with no in-step checks runs on, and the run is bitwise the one of a
// twin judged at every step until the runaway.
TEST(DemStability, AKeptStateIsJudgedByTheSameChecksWithoutChangingTheRun) {
  auto judged = runaway_dashpot(10.0, 0), plain = runaway_dashpot(10.0, 0);  // no checks inside the steps
  long first_refused = -1;
  for (int s = 0; s < 50; ++s) {
    judged->step();
    plain->step();
    if (first_refused < 0 && !judged->health_problem().empty()) first_refused = judged->steps_done();
  }
  EXPECT_EQ(judged->particles().z[0], plain->particles().z[0]);
  EXPECT_EQ(judged->particles().vz[0], plain->particles().vz[0]);
  // Refused from step 1: the dashpot's first step multiplies the speed by c dt / m - 1 = 19 (to 29 m/s
  // measured), past 10 x max_impact_speed.
  EXPECT_EQ(first_refused, 1);
  EXPECT_NE(judged->health_problem().find("moves at"), std::string::npos) << judged->health_problem();
  EXPECT_THROW(judged->require_healthy(), DemBlowUp);
  EXPECT_GT(std::abs(plain->particles().vz[0]), 1000.0);  // nothing inside the steps stopped it
}

// The kinetic-energy check, with the speed check off: a sphere falling at 0.5 m/s onto a dashpot whose
// first step in contact (step 125, overlap 2.5e-7 m) multiplies its speed by c dt / m - 1 = 1,580 raises
// the kinetic energy 2.5e6-fold since the check of step 100, past kinetic_jump_factor (1e6). A state
// kept at step 150 is refused on it, as is the in-step check of step 200.
TEST(DemStability, AKineticEnergyJumpIsCaughtInAKeptStateAndInTheStep) {
  auto make = [] {
    ParticleStore s;
    s.push_back(0, 0, kR + 6.225e-5, kR, 1);
    s.vz[0] = -0.5;
    DemSettings set;
    set.dt = 1e-6;
    set.check_interval = 100;
    set.runaway_speed_factor = 0.0;
    auto dem = std::make_unique<DemSystem>(s, std::vector<MaterialType>{MaterialType{kRho, kY, kNu}}, set);
    PairParameters p;
    p.normal = NormalModel::HertzStiffness;
    p.kn = 1e8; p.kt = 1e8;
    p.gn = 1e14; p.gt = 0.0;  // c dt / m = gn sqrt(R d) dt = 1,581 at d = 2.5e-7 m
    dem->set_pair(1, 1, p);
    dem->add_plane(PlaneWall{});
    return dem;
  };
  auto kept = make();
  kept->run(124);
  EXPECT_EQ(kept->health_problem(), "");  // not yet in contact: the speed is the initial 0.5 m/s
  kept->run(26);
  EXPECT_GT(kept->particles().vz[0], 500.0);  // flung off: (1,581 - 1) x 0.5 m/s, as the comment says
  const std::string m = kept->health_problem();
  EXPECT_NE(m.find("kinetic energy jumped"), std::string::npos) << m;
  EXPECT_THROW(kept->require_healthy(), DemBlowUp);
  auto stepped = make();
  try {
    stepped->run(300);
    FAIL() << "expected a blow-up";
  } catch (const DemBlowUp& e) {
    EXPECT_NE(std::string(e.what()).find("kinetic energy jumped"), std::string::npos) << e.what();
    EXPECT_EQ(stepped->steps_done(), 200);
  }
}

// Fast motion the scene accounts for is not a runaway: a long free fall (gravity x time), and a sphere
// thrown by a wall moving at 20 times max_impact_speed.
TEST(DemStability, FastMotionTheSceneExplainsIsNotARunaway) {
  {
    ParticleStore s;
    s.push_back(0, 0, 0, kR, 1);
    DemSettings set;
    set.dt = 1e-4;
    set.check_interval = 1;
    set.max_impact_speed = 0.1;  // the bound without gravity's share would be 1 m/s
    DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
    dem.set_pair(1, 1, material(0.9, false));
    dem.set_gravity(0, 0, -9.81);
    EXPECT_NO_THROW(dem.run(5000));
    EXPECT_NEAR(dem.particles().vz[0], -9.81 * 0.5, 1e-9);  // 4.9 m/s, 49 x max_impact_speed
  }
  {
    ParticleStore s;
    s.push_back(0, 0, kR + 5e-4, kR, 1);
    DemSettings set;
    set.dt = 1e-7;  // ~80 steps per contact at 20 m/s
    set.check_interval = 1;
    DemSystem dem(s, {MaterialType{kRho, 5e9, kNu}}, set);
    dem.set_pair(1, 1, material(0.9, false));
    PlaneWall w;
    w.velocity[2] = 20.0;
    dem.add_plane(w);
    EXPECT_NO_THROW(dem.run(2000));
    EXPECT_GT(dem.particles().vz[0], 30.0);  // (1 + e) x 20 m/s: 38 m/s, 38 x the bound without the wall
  }
}

TEST(DemDeterminism, SameInputSameResultAndRebuildsKeepHistory) {
  auto make = [](double skin, int threads = 1) {
    ParticleStore s;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        // 0.1 % overlap: every sphere starts in contact with its lattice neighbours.
        for (int k = 0; k < 8; ++k) s.push_back(1e-3 + 1.998e-3 * i + 1e-7 * u(rng), 1e-3 + 1.998e-3 * j, 1e-3 + 1.998e-3 * k, 1e-3, 1);
    DemSettings set;
    set.dt = 2e-7;
    set.skin = skin;
    set.threads = threads;
    auto d = std::make_unique<DemSystem>(s, std::vector<MaterialType>{MaterialType{kRho, kY, kNu}}, set);
    d->set_pair(1, 1, material(0.5, false, 0.5));
    d->add_plane(PlaneWall{});
    d->set_gravity(0, 0, -9.81);
    return d;
  };
  auto a = make(0.02e-3), b = make(0.02e-3), c = make(5e-3);
  a->step();
  EXPECT_EQ(a->contact_count(), 4 * 5 * 8 + 5 * 4 * 8 + 5 * 5 * 7);  // every lattice bond: pairs are exercised
  a->run(19999);
  b->run(20000);
  c->run(20000);
  EXPECT_EQ(a->particles().z, b->particles().z);
  EXPECT_GT(a->neighbour_builds(), c->neighbour_builds());
  // Rebuilding often (carrying history) or never gives the same dynamics up to round-off.
  for (std::size_t i = 0; i < a->particles().size(); ++i) EXPECT_NEAR(a->particles().z[i], c->particles().z[i], 1e-9);
  // Two threads: bitwise reproducible for that thread count, equal to one thread up to round-off.
  auto t1 = make(0.02e-3, 2), t2 = make(0.02e-3, 2);
  t1->run(20000);
  t2->run(20000);
  EXPECT_EQ(t1->particles().z, t2->particles().z);
  EXPECT_EQ(t1->particles().wx, t2->particles().wx);
  for (std::size_t i = 0; i < a->particles().size(); ++i) EXPECT_NEAR(a->particles().z[i], t1->particles().z[i], 1e-9);
}

#include "sinter/granular/insertion.hpp"

namespace {
// Six planes closing the box [0, Lx] x [0, Ly] x [0, Lz].
void add_box(DemSystem& dem, double lx, double ly, double lz) {
  const double L[3] = {lx, ly, lz};
  for (int a = 0; a < 3; ++a) {
    PlaneWall lo, hi;
    lo.normal[0] = lo.normal[1] = lo.normal[2] = 0.0;
    hi.normal[0] = hi.normal[1] = hi.normal[2] = 0.0;
    lo.normal[a] = 1.0;
    hi.normal[a] = -1.0;
    hi.point[a] = L[a];
    dem.add_plane(lo);
    dem.add_plane(hi);
  }
}
}  // namespace

TEST(DemInsertion, SequentialGenerationIsOverlapFreeInsideAndReproducible) {
  InsertionRequest r;
  r.region = BoxRegion{{0, 0, 0}, {20e-3, 20e-3, 30e-3}};
  r.radius = 1e-3;
  r.radius_spread = 0.1;
  r.packing_fraction = 0.25;
  r.seed = 42;
  const ParticleStore a = insert_random(r), b = insert_random(r);
  EXPECT_EQ(a.x, b.x);
  EXPECT_GE(a.solid_volume() / r.region.volume(), 0.25);
  EXPECT_LT(a.solid_volume() / r.region.volume(), 0.25 + 4.0 / 3.0 * kPi * std::pow(1.1e-3, 3) / r.region.volume());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_GE(a.x[i] - a.radius[i], 0.0);
    EXPECT_LE(a.z[i] + a.radius[i], 30e-3);
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      const double d = std::hypot(a.x[i] - a.x[j], a.y[i] - a.y[j], a.z[i] - a.z[j]);
      ASSERT_GE(d, a.radius[i] + a.radius[j]) << i << " " << j;
    }
  }
  r.seed = 43;
  EXPECT_NE(insert_random(r).x, a.x);
  r.packing_fraction = 0.6;  // beyond random sequential addition: refused with advice
  r.max_attempts = 200000;
  EXPECT_THROW(insert_random(r), std::runtime_error);
}

TEST(DemCheckpoint, RestoredStateContinuesBitwise) {
  auto make = [] {
    InsertionRequest r;
    r.region = BoxRegion{{0, 0, 0}, {10e-3, 10e-3, 20e-3}};
    r.radius = 0.8e-3;
    r.count = 120;
    r.seed = 5;
    DemSettings set;
    set.dt = 2e-6;
    auto d = std::make_unique<DemSystem>(insert_random(r), std::vector<MaterialType>{MaterialType{kRho, 5e6, kNu}}, set);
    PairParameters p = material(0.5, false, 0.3);
    p.rolling = RollingModel::EPSD2;
    p.rolling_friction = 0.1;
    p.cohesion_energy_density = 1e3;
    d->set_pair(1, 1, p);
    add_box(*d, 10e-3, 10e-3, 20e-3);
    d->set_gravity(0, 0, -9.81);
    d->schedule_gravity({0.03, {0, 0, 9.81}});
    return d;
  };
  auto full = make();
  full->run(30000);
  auto first = make();
  first->run(12000);
  const DemState saved = first->state();
  auto second = make();
  second->restore(saved);
  second->run(18000);
  EXPECT_EQ(full->particles().x, second->particles().x);
  EXPECT_EQ(full->particles().wz, second->particles().wz);
  EXPECT_EQ(full->time(), second->time());
  EXPECT_GT(full->contact_count(), 0);
}

namespace {
// Solid fraction of the spheres inside a box, sampled on a point grid.
double sampled_packing(const ParticleStore& p, const double lo[3], const double hi[3], double h) {
  long inside = 0, total = 0;
  for (double x = lo[0] + 0.5 * h; x < hi[0]; x += h)
    for (double y = lo[1] + 0.5 * h; y < hi[1]; y += h)
      for (double z = lo[2] + 0.5 * h; z < hi[2]; z += h) {
        ++total;
        for (std::size_t i = 0; i < p.size(); ++i) {
          const double dx = x - p.x[i], dy = y - p.y[i], dz = z - p.z[i];
          if (dx * dx + dy * dy + dz * dz <= p.radius[i] * p.radius[i]) { ++inside; break; }
        }
      }
  return static_cast<double>(inside) / static_cast<double>(total);
}

double settled_packing(double kappa, bool tangential_reduce = false, double frictionless_until = 0.0) {
  InsertionRequest r;
  r.region = BoxRegion{{0, 0, 0}, {12e-3, 12e-3, 40e-3}};
  r.radius = 1e-3;
  r.count = 400;
  r.seed = 11;
  DemSettings set;
  set.dt = 3e-6;
  set.max_impact_speed = 1.5;
  set.frictionless_until = frictionless_until;
  DemSystem dem(insert_random(r), {MaterialType{kRho, 5e6, kNu}}, set);
  PairParameters p = material(0.5, false, 0.3);
  p.cohesion_energy_density = kappa;
  p.tangential_reduce = tangential_reduce;
  dem.set_pair(1, 1, p);
  add_box(dem, 12e-3, 12e-3, 40e-3);
  dem.set_gravity(0, 0, -9.81);
  dem.check_time_step();
  dem.run(70000);  // 0.21 s: poured and at rest
  EXPECT_LT(dem.translational_energy(), 1e-7);
  // Bulk region: 2 diameters from the walls, below the surface layer.
  double top = 0.0;
  for (double z : dem.particles().z) top = std::max(top, z);
  const double lo[3] = {4e-3, 4e-3, 4e-3}, hi[3] = {8e-3, 8e-3, top - 4e-3};
  return sampled_packing(dem.particles(), lo, hi, 1e-4);
}
}  // namespace

TEST(DemCohesion, CohesionMakesASettledPackingLooser) {
  const double free_flowing = settled_packing(0.0);
  // Cohesion ~100x the weight per contact, friction loaded by the contact force (the default, LIGGGHTS 3.8.0's
  // tangential_reduce off).
  const double cohesive = settled_packing(1e5);
  // With tangential_reduce on (mu |F_n| including the pull) the same cohesion unloads friction at the
  // cohesive equilibrium (F_n ~ 0), and the bed packs much denser than with contact-loaded friction. Whether
  // it is looser than the free-flowing bed is within this small bed's seed scatter (~0.007 for one pour), so
  // only the ordering is asserted.
  const double unloaded = settled_packing(1e5, true);
  EXPECT_GT(unloaded, cohesive + 0.03) << "unloaded " << unloaded;
  EXPECT_LT(unloaded, free_flowing + 0.01) << "unloaded " << unloaded;
  // A poured frictional (mu = 0.3) packing lies between random loose and random close packing.
  EXPECT_GT(free_flowing, 0.55);
  EXPECT_LT(free_flowing, 0.64);
  // Strong cohesion locks particles where they first touch: clearly looser (by more than the
  // ~0.01 sampling and seed scatter of this small bed). The 5,000-sphere bed against LIGGGHTS is ctest's
  // peer.cohesion_settle_k1e5.
  EXPECT_LT(cohesive, free_flowing - 0.03) << "free " << free_flowing << " cohesive " << cohesive;
  std::printf("settled packing: free %.4f, cohesive (default: contact-loaded friction) %.4f, cohesive "
              "(tangential_reduce) %.4f\n",
              free_flowing, cohesive, unloaded);
}

// frictionless_until: before it a sphere slides on the plane without friction (its speed and spin stay as
// they are), after it the pair's friction decelerates it at mu g, as in the test of the sliding phase above.
TEST(DemFriction, ASphereSlidesFreelyUntilTheFrictionlessFillEndsThenDeceleratesAtMuG) {
  const double mu = 0.3, v0 = 0.5, t_on = 0.02;
  auto make = [&] {
    ParticleStore s;
    const double K = 4.0 / 3.0 * y_eff() * std::sqrt(kR);
    s.push_back(0, 0, kR - std::pow(mass() * 9.81 / K, 2.0 / 3.0), kR, 1);
    s.vx[0] = v0;
    DemSettings set;
    set.dt = 2e-7;
    set.frictionless_until = t_on;
    auto d = std::make_unique<DemSystem>(s, std::vector<MaterialType>{MaterialType{kRho, kY, kNu}}, set);
    PairParameters p = material(0.5, false, mu);
    p.rolling = RollingModel::EPSD2;
    p.rolling_friction = 0.1;
    d->set_pair(1, 1, p);
    d->add_plane(PlaneWall{});
    d->set_gravity(0, 0, -9.81);
    return d;
  };
  auto dem = make();
  dem->run(static_cast<long>(0.5 * t_on / 2e-7));
  const DemState saved = dem->state();  // frictionless still: a branch or resume must switch at t_on too
  dem->run(static_cast<long>(0.5 * t_on / 2e-7) - 1);
  EXPECT_LT(dem->time(), t_on);
  EXPECT_NEAR(dem->particles().vx[0], v0, 1e-12) << "no friction before t_on";
  EXPECT_EQ(dem->particles().wy[0], 0.0) << "no torque before t_on";
  const long n_slide = static_cast<long>(0.5 * 2.0 * v0 / (7.0 * mu * 9.81) / 2e-7);  // half the sliding phase
  dem->run(n_slide + 1);
  const double decel = (v0 - dem->particles().vx[0]) / (dem->time() - t_on);
  EXPECT_NEAR(decel / (mu * 9.81), 1.0, 0.02) << "sliding at mu g once the friction is on";
  auto resumed = make();
  resumed->restore(saved);
  resumed->run(static_cast<long>(0.5 * t_on / 2e-7) - 1 + n_slide + 1);
  EXPECT_EQ(resumed->particles().vx, dem->particles().vx) << "a restored state switches at the same step";
  EXPECT_EQ(resumed->particles().wy, dem->particles().wy);
  // Rewound: the system that ran past t_on takes the early state back, so its friction must go off again.
  const auto after = dem->particles().vx;
  dem->restore(saved);
  dem->run(static_cast<long>(0.5 * t_on / 2e-7) - 1 + n_slide + 1);
  EXPECT_EQ(dem->particles().vx, after) << "a state from before t_on, restored after it, is frictionless again";
}

// Rolling friction is off too: a sphere rolling without slip keeps its speed until t_on (no sliding to
// resist, so only the rolling resistance could slow it), then slows at 5/7 mu_r g as in the epsd2 test.
TEST(DemFriction, ARollingSphereKeepsItsSpeedUntilTheFrictionlessFillEndsThenSlowsAtFiveSeventhsMuRG) {
  const double mur = 0.05, v0 = 0.2, t_on = 0.004;
  auto owned = rolling_sphere(v0, mur, t_on);
  DemSystem& dem = *owned;
  dem.run(static_cast<long>(t_on / 2e-7) - 1);
  EXPECT_NEAR(dem.particles().vx[0], v0, 1e-12) << "no rolling resistance before t_on";
  dem.run(20000);  // the rolling spring reaches its plastic limit
  const double t1 = dem.time(), v1 = dem.particles().vx[0];
  EXPECT_LT(v1, v0 - 1e-6) << "rolling resistance once the friction is on";
  dem.run(200000);
  const double decel = (v1 - dem.particles().vx[0]) / (dem.time() - t1);
  EXPECT_NEAR(decel / (5.0 / 7.0 * mur * 9.81), 1.0, 0.02);
}

// Frictionless spheres settle to random close packing (0.64, O'Hern et al. 2002, cited by the paper for its
// 0.6); a fill that is frictionless until it has settled and then gets its friction packs like them. The same
// pour with mu = 0.3 throughout packs at 0.603 (CohesionMakesASettledPackingLooser asserts it below 0.64).
TEST(DemFriction, AFrictionlessFillPacksAtRandomClosePacking) {
  const double dense = settled_packing(0.0, true, 0.2);  // frictionless while pouring and settling (0.21 s)
  std::printf("settled packing, frictionless fill: %.4f\n", dense);
  EXPECT_NEAR(dense, 0.64, 0.02);  // above the frictional 0.603 by more than this pour's seed scatter (~0.007)
}

TEST(DemWalls, FiniteDiscPlaneHoldsOnlyWhatIsAboveIt) {
  // A sphere beside a finite disc (outside its radius) falls past it; one above it rests on it.
  ParticleStore s;
  s.push_back(0.0, 0.0, 1.2e-3, kR, 1);
  s.push_back(8e-3, 0.0, 1.2e-3, kR, 1);
  DemSettings set;
  set.dt = 2e-7;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
  dem.set_pair(1, 1, material(0.3, false, 0.5));
  PlaneWall disc;
  disc.extent = 5e-3;
  dem.add_plane(disc);
  dem.set_gravity(0, 0, -9.81);
  dem.run(100000);  // 20 ms
  EXPECT_NEAR(dem.particles().z[0], kR, 0.01 * kR);                       // resting on the disc
  EXPECT_NEAR(dem.particles().z[1], 1.2e-3 - 0.5 * 9.81 * 0.02 * 0.02, 1e-6);  // free fall past it
  // The load on the disc is the resting sphere's weight.
  EXPECT_NEAR(dem.plane_load(0)[2], -mass() * 9.81, 1e-3 * mass() * 9.81);
}

TEST(DemWalls, RotatingCylinderDragsAParticleLikeABelt) {
  // A sphere pressed (by g along +x) against the wall of a cylinder turning at omega: the wall's
  // surface velocity V enters the contact; a sphere starting at rest ends rolling without slip at
  // 2/7 V (angular momentum about the contact point is conserved), the belt result for a short arc.
  const double Rc = 0.05, omega = 2.0, V = omega * Rc;
  ParticleStore s;
  const double K = 4.0 / 3.0 * y_eff() * std::sqrt(kR);
  const double d0 = std::pow(mass() * 9.81 / K, 2.0 / 3.0);
  s.push_back(Rc - kR + d0, 0.0, 0.0, kR, 1);
  DemSettings set;
  set.dt = 2e-7;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
  dem.set_pair(1, 1, material(0.5, false, 0.5));
  CylinderWall c;
  c.radius = Rc;
  c.omega_z = omega;
  dem.add_cylinder(c);
  dem.set_gravity(9.81, 0, 0);
  dem.run(50000);  // 10 ms: the slip phase lasts 2 V / (7 mu g) = 5.8 ms
  const auto& q = dem.particles();
  const double vt = (-q.vx[0] * q.y[0] + q.vy[0] * q.x[0]) / std::hypot(q.x[0], q.y[0]);
  EXPECT_NEAR(vt / (2.0 / 7.0 * V), 1.0, 0.02);
}

TEST(DemContactForces, RecordedNormalForceOfAStackIsTheUpperWeight) {
  // Two spheres stacked on a plane under gravity, at rest: the pair carries the upper sphere's weight.
  ParticleStore s;
  s.push_back(0, 0, kR, kR, 1);
  s.push_back(0, 0, 3 * kR, kR, 1);
  DemSettings set;
  set.dt = 2e-7;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
  dem.set_pair(1, 1, material(0.3, false));
  dem.add_plane(PlaneWall{});
  dem.set_gravity(0, 0, -9.81);
  dem.run(100000);  // settle
  dem.record_contact_forces(true);
  dem.step();
  const auto fn = dem.contact_normal_forces();
  ASSERT_EQ(fn.size(), 1u);
  EXPECT_NEAR(fn[0] / (mass() * 9.81), 1.0, 1e-3);
  EXPECT_NEAR(-dem.plane_load(0)[2] / (2 * mass() * 9.81), 1.0, 1e-3);
}

namespace {
// A poured bed in a box with moving spheres and all contact terms (history,
// epsd2, SJKR), built from randomly ordered insertion, so the Morton reordering
// really permutes the storage; skin small so that the neighbours are rebuilt often.
// start: these particles instead of the seeded insertion.
std::unique_ptr<DemSystem> reorder_bed(int reorder_interval, int threads = 1, const ParticleStore* start = nullptr) {
  InsertionRequest r;
  r.region = BoxRegion{{0, 0, 0}, {10e-3, 10e-3, 30e-3}};
  r.radius = 1e-3;
  r.radius_spread = 0.2;
  r.count = 150;
  r.seed = 9;
  DemSettings set;
  set.dt = 2e-6;
  set.skin = 0.05e-3;
  set.reorder_interval = reorder_interval;
  set.threads = threads;
  auto d = std::make_unique<DemSystem>(start ? *start : insert_random(r),
                                       std::vector<MaterialType>{MaterialType{kRho, 5e6, kNu}}, set);
  PairParameters p = material(0.5, false, 0.3);
  p.rolling = RollingModel::EPSD2;
  p.rolling_friction = 0.1;
  p.cohesion_energy_density = 1e3;
  d->set_pair(1, 1, p);
  add_box(*d, 10e-3, 10e-3, 30e-3);
  d->set_gravity(0, 0, -9.81);
  return d;
}
}  // namespace

// A dense lattice bed (every sphere touching its neighbours, so each force is
// a sum of several contacts and the summation order matters) stored in a
// shuffled order, settling on a floor with all contact terms.
std::unique_ptr<DemSystem> shuffled_lattice(int reorder_interval) {
  std::vector<std::array<double, 3>> sites;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 8; ++k)
        sites.push_back({1e-3 + 1.998e-3 * i + 1e-7 * u(rng), 1e-3 + 1.998e-3 * j, 1e-3 + 1.998e-3 * k});
  std::shuffle(sites.begin(), sites.end(), rng);
  ParticleStore s;
  for (const auto& c : sites) s.push_back(c[0], c[1], c[2], 1e-3, 1);
  DemSettings set;
  set.dt = 2e-7;
  set.skin = 0.02e-3;  // rebuilt every few hundred steps
  set.reorder_interval = reorder_interval;
  auto d = std::make_unique<DemSystem>(s, std::vector<MaterialType>{MaterialType{kRho, kY, kNu}}, set);
  PairParameters p = material(0.5, false, 0.5);
  p.rolling = RollingModel::EPSD2;
  p.rolling_friction = 0.1;
  p.cohesion_energy_density = 1e3;
  d->set_pair(1, 1, p);
  d->add_plane(PlaneWall{});
  d->set_gravity(0, 0, -9.81);
  return d;
}

TEST(DemReorder, ReorderingEveryBuildChangesOnlyTheRoundOff) {
  auto never = shuffled_lattice(0), every = shuffled_lattice(1);
  const ParticleStore given = never->particles();
  never->run(20000);
  every->run(20000);
  ASSERT_GE(every->neighbour_builds(), 10);
  EXPECT_GT(every->reorders(), 0);
  EXPECT_EQ(never->reorders(), 0);
  // Storage is permuted, ids are preserved and outputs come back in id order.
  const auto& ids = every->storage_ids();
  std::vector<std::int32_t> sorted(ids.begin(), ids.end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], static_cast<std::int32_t>(k));
  EXPECT_FALSE(std::is_sorted(ids.begin(), ids.end()));
  const ParticleStore& a = never->particles();
  const ParticleStore& b = every->particles();
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(b.id[k], static_cast<std::int32_t>(k));
    EXPECT_EQ(b.radius[k], given.radius[k]);
    EXPECT_EQ(b.type[k], given.type[k]);
  }
  // The same physics: forces are summed in another order, so the runs differ
  // by round-off (1e-16 relative per step) grown by the contact dynamics:
  // observed 2e-17 m and 1e-14 m/s. The bound, 1e-12 m (1e-9 of the radius),
  // leaves room for that growth on other compilers, and is far below what a
  // lost history or a wrong partner does to this bed (it compacts by ~1e-6 m).
  double dmax = 0.0, vmax = 0.0, fmax = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    dmax = std::max({dmax, std::abs(a.x[k] - b.x[k]), std::abs(a.y[k] - b.y[k]), std::abs(a.z[k] - b.z[k])});
    vmax = std::max({vmax, std::abs(a.vx[k] - b.vx[k]), std::abs(a.vy[k] - b.vy[k]), std::abs(a.vz[k] - b.vz[k])});
    fmax = std::max(fmax, std::abs(never->force_z()[k] - every->force_z()[k]));
    EXPECT_EQ(never->contacts_per_particle()[k], every->contacts_per_particle()[k]);
  }
  std::printf("reorder every build vs never: max |dx| %.3g m, |dv| %.3g m/s, |dfz| %.3g N over %ld builds, %ld reorders\n",
              dmax, vmax, fmax, every->neighbour_builds(), every->reorders());
  EXPECT_LT(dmax, 1e-12);
  EXPECT_LT(vmax, 1e-9);
  EXPECT_EQ(never->contact_count(), every->contact_count());
}

// The threaded step cuts the rows into the same 32 blocks for 2 to 8 threads
// and lets any free thread run any block: which thread ran which block (on 2
// cores, 8 threads are descheduled all the time) must not change a bit. One
// thread sums in another order: round-off only (the bound of the reorder test).
TEST(DemThreads, TwoToEightThreadsGiveBitwiseTheSameResult) {
  auto one = reorder_bed(2, 1);
  one->run(2000);
  auto two = reorder_bed(2, 2);
  two->run(2000);
  for (int threads : {3, 4, 8}) {
    auto other = reorder_bed(2, threads);
    other->run(2000);
    EXPECT_EQ(two->particles().x, other->particles().x) << threads;
    EXPECT_EQ(two->particles().vz, other->particles().vz) << threads;
    EXPECT_EQ(two->particles().wx, other->particles().wx) << threads;
    EXPECT_EQ(two->force_x(), other->force_x()) << threads;
    EXPECT_EQ(two->contacts_per_particle(), other->contacts_per_particle()) << threads;
  }
  double dmax = 0.0;
  for (std::size_t k = 0; k < one->particles().size(); ++k)
    dmax = std::max({dmax, std::abs(one->particles().x[k] - two->particles().x[k]),
                     std::abs(one->particles().z[k] - two->particles().z[k])});
  std::printf("1 thread vs 2 threads: max |dx| %.3g m\n", dmax);
  EXPECT_LT(dmax, 1e-12);
  EXPECT_EQ(one->contact_count(), two->contact_count());
}

// With threads the rebuild searches particle ranges on the team and joins them
// in order: from the same positions, the neighbour list of 1, 3 and 8 threads
// (1, 12 and 32 ranges) must be the serial one, slot for slot.
TEST(DemThreads, ThreadedRebuildGivesTheSerialNeighbourList) {
  auto settling = reorder_bed(2, 1);
  settling->run(40000);  // 0.08 s: poured and landed, several pairs per row
  const ParticleStore settled = settling->particles();
  auto serial = reorder_bed(2, 1, &settled);
  serial->step();  // the first build, from the settled positions
  const DemState a = serial->state();
  ASSERT_GT(a.nbr.size(), 300u);
  for (int threads : {3, 8}) {
    auto threaded = reorder_bed(2, threads, &settled);
    threaded->step();
    const DemState b = threaded->state();
    EXPECT_EQ(a.nbr_offset, b.nbr_offset) << threads;
    EXPECT_EQ(a.nbr, b.nbr) << threads;
    EXPECT_EQ(a.particles.id, b.particles.id) << threads;  // the same storage order
  }
}

// run(k) leaves each step's closing half kick to the next step's drift (one
// sweep fewer); what comes out must be k step() calls bit for bit, across a
// gravity change, health checks (every 100 steps) and neighbour rebuilds.
TEST(DemRun, FusedKicksGiveBitwiseTheStepByStepResult) {
  for (int threads : {1, 2}) {
    auto fused = reorder_bed(2, threads), stepped = reorder_bed(2, threads);
    for (auto* d : {fused.get(), stepped.get()}) d->schedule_gravity({4e-3, {0.0, 0.0, 9.81}});
    fused->run(4321);
    for (int k = 0; k < 4321; ++k) stepped->step();
    ASSERT_GE(fused->neighbour_builds(), 2);
    EXPECT_EQ(fused->particles().x, stepped->particles().x) << threads;
    EXPECT_EQ(fused->particles().vz, stepped->particles().vz) << threads;
    EXPECT_EQ(fused->particles().wy, stepped->particles().wy) << threads;
    EXPECT_EQ(fused->force_z(), stepped->force_z()) << threads;
    EXPECT_EQ(fused->translational_energy(), stepped->translational_energy()) << threads;
    EXPECT_EQ(fused->time(), stepped->time());
  }
}

TEST(DemReorder, SameThreadCountBitwiseAndResumeBitwiseWithReordering) {
  for (int threads : {1, 2}) {
    auto full = reorder_bed(2, threads), twin = reorder_bed(2, threads);
    full->run(2000);
    twin->run(2000);
    EXPECT_EQ(full->particles().x, twin->particles().x);
    EXPECT_EQ(full->particles().wy, twin->particles().wy);
    auto first = reorder_bed(2, threads);
    first->run(800);
    const DemState saved = first->state();
    auto second = reorder_bed(2, threads);
    second->restore(saved);
    EXPECT_EQ(second->particles().x, first->particles().x);  // id order survives the restore
    const long reorders_before = second->reorders();
    second->run(1200);
    EXPECT_GT(second->reorders(), reorders_before) << "a reorder happened after the restore";
    EXPECT_EQ(full->particles().x, second->particles().x) << threads;
    EXPECT_EQ(full->particles().vz, second->particles().vz) << threads;
    EXPECT_EQ(full->particles().wx, second->particles().wx) << threads;
    EXPECT_EQ(full->storage_ids(), second->storage_ids()) << threads;
    EXPECT_EQ(full->force_x(), second->force_x()) << threads;
    EXPECT_EQ(full->time(), second->time());
  }
}

// A kinematic sphere (MaterialType::kinematic, a piece of a driven rigid body) keeps the velocity it is given
// under gravity and a contact load, to rounding; a free sphere resting on it under gravity settles at the Hertz
// overlap of its own weight, 4/3 Y* sqrt(R/2) d^1.5 = m g, as on a fixed sphere of infinite mass.
TEST(DemKinematic, AKinematicSphereKeepsItsVelocityAndCarriesAFreeOneAtTheHertzOverlap) {
  const double g = 9.81, v = 1e-3;
  const double d_eq = std::pow(mass() * g / (4.0 / 3.0 * y_eff() * std::sqrt(0.5 * kR)), 2.0 / 3.0);
  ParticleStore s;
  s.push_back(0, 0, 0, kR, 2);
  s.push_back(0, 0, 2 * kR - d_eq, kR, 1);
  s.vz[0] = s.vz[1] = v;
  DemSettings set;
  set.dt = 2e-7;
  MaterialType part{kRho, kY, kNu};
  part.kinematic = true;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}, part}, set);
  const PairParameters p = material(0.3, false);
  dem.set_pair(1, 1, p);
  dem.set_pair(1, 2, p);
  dem.set_pair(2, 2, p);
  dem.set_gravity(0, 0, -g);
  dem.run(100000);
  const auto& q = dem.particles();
  EXPECT_NEAR(q.z[0], v * dem.time(), 1e-15);
  EXPECT_EQ(q.vz[0], v);
  EXPECT_NEAR((2 * kR - (q.z[1] - q.z[0])) / d_eq, 1.0, 0.01);
  EXPECT_THROW(dem.set_type_velocity(1, 0, 0, 0), std::invalid_argument);
  dem.set_type_velocity(2, 0, 0, -v);
  EXPECT_EQ(dem.particles().vz[0], -v);
}
