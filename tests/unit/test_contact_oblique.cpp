// The tangential contact on its own (issue 26, part 3): oblique impacts of a sphere on a plane and of two
// equal spheres over the whole range of impact angles, against the theory of the contact law, against
// LIGGGHTS 3.8.0 on the same impacts, and every constant of the contact law held by a test.
//
// THEORY. The law (contact_law.hpp) is LIGGGHTS' `hertz tangential history`: F_n = K x^1.5 (+ dashpot),
// K = 4/3 Y* sqrt(R*); F_t = -k_t s, k_t = 8 G* sqrt(R* x), ds/dt = u (the contact point's tangential
// velocity), |F_t| capped at mu |F_n| (the spring rescaled to the cap). Scaling the overlap by
// x0 = (m* vn^2 / K)^0.4, time by x0 / vn, forces by m* vn^2 / x0 and velocities by vn (Maw, Barber &
// Fawcett 1976; Thornton & Yin 1991) leaves, for solid spheres (I = 2/5 m R^2):
//   X'' = -X^1.5                     (normal, elastic; X(0) = 0, X'(0) = 1; damped: - cn X^0.25 X')
//   V'  = f_t,  Om' = -5/2 rho f_t,  U = V - rho Om,   f_t = -lam X^0.5 S,  S' = U,  |lam X^0.5 S| <= mu |f_n|
// V: the centres' relative tangential velocity, Om = R (w_i [+ w_j]) / vn, rho = c_r / R the lever arm of the
// contact point (this code: c_r = R - x for a wall, R - x/2 for each of two spheres), and the one material
// number lam = k_t / (K x^0.5) = 8 G* / (4/3 Y*) = 3 (1 - nu) / (2 - nu) = 1.2353 (nu = 0.3), the ratio of the
// tangential stiffness to the secant normal stiffness (= 3/2 kappa, MBF's kappa = 2 (1 - nu) / (2 - nu) being
// its ratio to the tangent normal stiffness 2 Y* a). m* / m_t = 1 + 5/2 rho^2 (-> 7/2) for the wall and for the
// pair alike, so both are the same problem. From it:
//  (a) Gross sliding: |f_t| = mu f_n throughout, so the tangential impulse is mu times the normal one:
//      dV = -mu (1 + e) (e = 1: -2 mu), spin R w / vn = 5/2 mu ((1 + e) - lev int X f_n dT) (wall;
//      rho = 1 - lev X, lev = x0 / R), i.e. 5 mu (1 + e) vn / (2R) to O(x0/R). Damped (LIGGGHTS has no
//      limitForce), f_n turns attractive before separation and the cap mu |f_n| acts on it too (int |f_n| dT
//      = 1 + e + 0.10 at e = 0.5), and the tangential dashpot is not capped at all while the spring is below
//      the cap, which it is at the start of the contact: the impulse is 1.755 mu m vn at e = 0.5, not 1.5.
//  (b) No slip (mu -> inf): S'' = -c(X) X^0.5 S, c = 7/2 lam: linear, so u_out / u_in is a number of the
//      material alone, r = 0.95485 for nu = 0.3 (rho = 1; 0.94746 with this code's lever arm at
//      vn = 0.1 m/s). Mindlin's incremental no-slip law dF_t = 8 G* a ds gives the same r to 3e-8; with
//      lam replaced by kappa it would be 0.072. So the contact point's tangential velocity does not
//      reverse at small angles for solid spheres (it does between u0/(mu vn) ~ 1.7 and 7, below). dr/dlam
//      = 1.0: a 2 % change of 8 G* moves r by 0.025, a 5 % change by 0.055.
//  (c) Onset of gross sliding (e = 1): the spring stays at the cap while its trial rate lam U / mu
//      exceeds the cap's rate X'; U falls as 7/2 mu (1 - X'), so the binding moment is separation (X' = -1):
//      gross sliding throughout iff u0 / (mu vn) >= 7 - 1/lam = 6.19 (-2.5 lev int X^2.5 dT for the lever
//      arm). This is MBF's psi1 >= 4 chi - 1 (psi1 = kappa u0 / (mu vn), chi = kappa (1 + 1/K) / 2, K = 2/5)
//      with lam in place of kappa: Mindlin's microslip reaches full slip at 3/2 the displacement of a linear
//      spring of the same initial stiffness, MBF's onset is at 7 - 1/kappa = 5.79. This code, like
//      LIGGGHTS, follows the linear spring (Di Renzo & Di Maio 2004's "no-slip" Hertz-Mindlin model).
// The reference below integrates that system (leapfrog with the cap as a projection, h = 5e-5, 30 times
// finer than the DEM step; h and 2h agree to 1.5e-7); the linear no-slip r and the normal impact alone are
// integrated by RK4.
//
// TOLERANCES. e = 1 is undamped (beta = 0), so the DEM step (velocity Verlet, the spring advanced with
// the half-step velocity like the positions) is second order except where the contact starts and ends;
// the spheres start touching, so the contact starts on a step. The sphere-plane runs (vn = 0.1 m/s,
// dt = tc/2000) meet the reference to 5e-6 vn (3.4e-6 at most over dt = tc/1800 ... tc/2200): asserted to
// 2e-5 vn. Gross sliding is exact in the scheme too (every step's tangential force is mu times the normal
// one, so dV = mu dV_n with the measured restitution): 1e-9. Two spheres:
// the line of centres turns while they are in contact, which the fixed-normal theory leaves out: the
// centrifugal term vt^2 / (2R) against the contact's ~vn / tc changes the normal impulse by ~0.74
// tan^2(theta) x_max / R and the turning frame the slip by ~x_max / (2R); at vn = 0.001 m/s (x_max / R =
// 1e-4) the runs meet the theory within (0.5 + tan^2 theta) x_max / R, asserted so. Damped (e = 0.5): the
// dashpots use the half-step velocity (first order) and the cap passes through F_n = 0 inside a step:
// see the tests.
//
// CONSTANTS -> THE TESTS THAT HOLD THEM. Each constant was moved by 2 % (the literal times 1.02) in a copy of
// the tree, rebuilt, and test_dem's Dem*, Oblique* and Contact* run (2026-12-23). Listed: the new tests that
// fail, with the miss against the tolerance for the clearest; then the tests of test_dem.cpp that fail.
//   Y* = 1/((1-nu_i^2)/E_i + (1-nu_j^2)/E_j),  EffectiveModuli (unlike materials), OneContact, NoSlip (0.014-0.028
//     each literal                            vs 2e-5), Cohesion (0.022-0.039 vs 1e-6), Epsd2Rolling, RollingTorque,
//                                             Rebound, Pair, Peer | existing: AFrictionlessFill (a packing, indirect)
//   G* = 1/(2(2-nu_i)(1+nu_i)/E_i + ...),     EffectiveModuli, OneContact, NoSlip (0.010-0.025 vs 2e-5), Epsd2Rolling
//     each 1, 2, (2-nu), (1+nu)               (0.004-0.010 vs 1e-4), Rebound, Pair, Peer | existing: none
//   a_kn = 4/3 Y*                             NoSlip (0.028), Cohesion (0.039 vs 1e-6), Restitution (0.013 vs 3e-4),
//                                             OneContact and 10 more | DemImpact x2, DemCohesion.TwoSpheres
//   a_kt = 8 G*                               NoSlip (0.025 vs 2e-5; +-5 %: 0.055, 0.077), Epsd2Rolling (0.0099 vs
//                                             1e-4), Rebound, Onset, DampedRebound, Pair, Peer, OneContact | existing:
//                                             CohesionMakesASettledPackingLooser (indirect; at -5 % none, at +5 % only
//                                             DemThreads.ThreadedRebuild's neighbour count)
//   a_gn = -2 sqrt(5/6) beta sqrt(2 Y*)       Restitution (0.028, 0.014 vs 3e-4), DampedRebound (0.007 vs 1e-4 on e),
//     the -2 sqrt(5/6) and the 2              DampedGrossSliding, Peer, OneContact | DemImpact x2
//   a_gt = -2 sqrt(5/6) beta sqrt(8 G*)       DampedRebound (1.7e-3, 0.9e-3 vs 5e-4), Peer (pair 8e-8, 4e-8 vs 1e-12;
//     the -2 sqrt(5/6) and the 8              plane 4.7e-4, 2.3e-4 vs 1e-4), OneContact | none
//   beta = ln e / sqrt(ln^2 e + pi^2)         EffectiveModuli, Restitution (0.0036 vs 1e-6), DampedRebound,
//                                             DampedGrossSliding, Peer, OneContact | DemImpact.LiggghtsMapping
//   hertz_restitution's -2 sqrt(5/4)          Restitution (0.0082 vs 1e-6) | DemImpact x2
//   hertz_contact_time's 2.9432, 5/4, 4/3     HertzContactTime (0.020, 0.008, 0.008 vs 1e-4), Peer (its dt)
//                                             | DemImpact.RestitutionAndHertzDuration (2.9432 only)
//   hertz_max_overlap's 5, 4/3                HertzContactTime (0.008 vs 1e-7) | none
//   Coulomb cap mu |F_n| (kernel)             GrossSliding (0.02 vs 1e-9), Onset (0.019 vs 1e-9), Rebound, Damped*,
//                                             Pair, Peer, OneContact | CohesionMakesASettledPackingLooser (indirect)
//   SJKR -kappa A (kernel)                    Cohesion (0.040 vs 1e-6), RollingTorque (0.058 vs 1e-6), Epsd2Rolling,
//                                             OneContact | DemCohesion.TwoSpheres, DemStability.TangentialDashpot
//   epsd2 k_r = k_t R*^2                      Epsd2Rolling (0.0099 vs 1e-4), OneContact | none
//   epsd2 cap mu_r |F_n| R*                   RollingTorque (0.02 vs 1e-6), OneContact | DemRolling.Epsd2,
//                                             DemFriction.ARollingSphere (their 2 % tolerances, just)
//   cdt torque mu_r |F_n| R*                  RollingTorque (0.02 vs 1e-6), OneContact | none
//   hertz/stiffness g = gn m* sqrt(R* d)      OneContact | DemStability.ChainDashpots
//   hertz/paper k = kn sqrt(d)                OneContact | none
//   (dem_system.cpp) plane's A = pi(2rd-d^2)  Cohesion (0.040 vs 1e-6) | none
//   (dem_system.cpp) pair's intersection A    Cohesion (0.040), RollingTorque (0.058), Epsd2Rolling | DemCohesion,
//                                             DemStability.TangentialDashpot
//   (dem_system.cpp) lever arms R - d/2       Pair (6e-7 vs 1e-12), Peer pair (1.5e-10 vs 1e-12 vn), RollingTorque
//     (sphere i's, 0.5 -> 0.51)               | DemStability.TangentialDashpot, DemReorder (round-off bound)
//   (dem_system.cpp) plane's lever arm R - d  GrossSliding spin (7.7e-5 vs 1e-7), NoSlip (1.5e-4 vs 2e-5), Rebound,
//     (-> R - 1.02 d)                         Peer plane (1.5e-5 vs 5e-6) | none
//   (dem_system.cpp) inertia 2/5 m R^2        GrossSliding (0.020 vs 1e-7), NoSlip (0.019), RollingTorque (0.02) and
//                                             more | DemStability.TangentialDashpot
// (Test names shortened: NoSlip = ObliqueWall.NoSlipRebound..., Cohesion = ContactConstants.CohesionHolds...,
// Restitution = ContactConstants.TheKernelsDashpot..., Onset = ObliqueWall.GrossSlidingBegins..., Peer =
// ObliquePeer.*, Pair = ObliquePair.*, OneContact = ContactConstants.OneContactGives... (to 1e-12).)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "sinter/granular/dem_system.hpp"

using namespace sinter::granular;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kR = 1e-3, kRho = 1050.0, kY = 5e7, kNu = 0.3, kMu = 0.3;

double mass() { return kRho * 4.0 / 3.0 * kPi * kR * kR * kR; }
// Effective moduli of two like spheres, by hand: Y* = E / (2 (1 - nu^2)), G* = E / (4 (2 - nu) (1 + nu)).
double y_star() { return kY / (2.0 * (1.0 - kNu * kNu)); }
double g_star() { return kY / (4.0 * (2.0 - kNu) * (1.0 + kNu)); }
// k_t / (K x^0.5) = 8 G* / (4/3 Y*) = 3 (1 - nu) / (2 - nu).
double lam() { return 3.0 * (1.0 - kNu) / (2.0 - kNu); }
// LIGGGHTS' damping ratio, by hand.
double beta_of(double e) { return std::log(e) / std::sqrt(std::log(e) * std::log(e) + kPi * kPi); }
// Dimensionless dashpots: g_n = -2 sqrt(5/6) beta sqrt(S_n m*), S_n = 2 Y* sqrt(R* x) = 3/2 K x^0.5, so
// cn = -2 sqrt(5/6) beta sqrt(3/2); S_t = 8 G* sqrt(R* x) = lam K x^0.5, ct = -2 sqrt(5/6) beta sqrt(lam).
double cn_of(double e) { return -2.0 * std::sqrt(5.0 / 6.0) * beta_of(e) * std::sqrt(1.5); }
double ct_of(double e) { return -2.0 * std::sqrt(5.0 / 6.0) * beta_of(e) * std::sqrt(lam()); }

// x0 = (m* vn^2 / K)^0.4 of a sphere on the plane (pair = false) or of two spheres.
double x0_of(double vn, bool pair) {
  const double m = pair ? 0.5 * mass() : mass(), r = pair ? 0.5 * kR : kR;
  return std::pow(m * vn * vn / (4.0 / 3.0 * y_star() * std::sqrt(r)), 0.4);
}

// ---- The dimensionless contact (the THEORY block above) -------------------------------------------------
struct Model {
  double lam, mu;
  double cn = 0.0, ct = 0.0;  // dashpots
  double lev = 0.0;           // rho = 1 - lev X
};
struct Rebound {
  double dv;    // V_out - V_in
  double spin;  // Om_out (Om_in = 0)
  double u;     // U_out
  double e;     // -X'_out
};
Rebound reference(const Model& p, double u0, double h = 5e-5) {
  double X = 0.0, P = 1.0, V = u0, Om = 0.0, S = 0.0, fn = 0.0, ft = 0.0, rho = 1.0;
  for (long k = 0; k < 10000000; ++k) {
    P -= 0.5 * h * fn;
    V += 0.5 * h * ft;
    Om -= 0.5 * h * 2.5 * rho * ft;
    X += h * P;
    if (X <= 0.0 && k > 0) break;
    rho = 1.0 - p.lev * X;
    const double U = V - rho * Om, sx = std::sqrt(X), qx = std::sqrt(sx);
    fn = X * sx + p.cn * qx * P;
    S += h * U;
    const double spring = p.lam * sx * std::abs(S), cap = p.mu * std::abs(fn);
    if (spring > cap) {
      S *= cap / spring;
      ft = -p.lam * sx * S;
    } else {
      ft = -p.lam * sx * S - p.ct * qx * U;
    }
    P -= 0.5 * h * fn;
    V += 0.5 * h * ft;
    Om -= 0.5 * h * 2.5 * rho * ft;
  }
  return {V - u0, Om, V - Om, -P};
}

// One classical RK4 step of a 5-component system y' = f(y), from y to yn.
template <class F>
void rk4_step(const F& f, const double* y, double h, double* yn) {
  double k1[5], k2[5], k3[5], k4[5], t[5];
  f(y, k1);
  for (int i = 0; i < 5; ++i) t[i] = y[i] + 0.5 * h * k1[i];
  f(t, k2);
  for (int i = 0; i < 5; ++i) t[i] = y[i] + 0.5 * h * k2[i];
  f(t, k3);
  for (int i = 0; i < 5; ++i) t[i] = y[i] + h * k3[i];
  f(t, k4);
  for (int i = 0; i < 5; ++i) yn[i] = y[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

// The normal impact alone, RK4 (h = 1e-5): int |f_n| dT, int X |f_n| dT, the restitution, and the onset of
// gross sliding max_T [X'/lam + int_0^T f_n + rho Om / mu] (Om the spin of a sphere sliding throughout).
struct NormalImpact {
  double impulse_abs, lever, e, onset;
};
NormalImpact normal_impact(double cn, double lev) {
  const double h = 1e-5;
  // y = X, P, int |f|, int X |f|, Om / mu
  auto f = [&](const double* y, double* d) {
    const double X = std::max(y[0], 0.0);
    const double fn = std::pow(X, 1.5) + cn * std::pow(X, 0.25) * y[1];
    d[0] = y[1];
    d[1] = -fn;
    d[2] = std::abs(fn);
    d[3] = X * std::abs(fn);
    d[4] = 2.5 * (1.0 - lev * X) * std::abs(fn);
  };
  double y[5] = {0.0, 1.0, 0.0, 0.0, 0.0}, onset = -1e300;
  for (long n = 0; n < 10000000; ++n) {
    double yn[5];
    rk4_step(f, y, h, yn);
    if (yn[0] <= 0.0 && n > 0) {
      const double s = y[0] / (y[0] - yn[0]);
      for (int i = 0; i < 5; ++i) y[i] += s * (yn[i] - y[i]);
      onset = std::max(onset, y[1] / lam() + y[2] + y[4]);
      return {y[2], y[3], -y[1], onset};
    }
    for (int i = 0; i < 5; ++i) y[i] = yn[i];
    onset = std::max(onset, y[1] / lam() + y[2] + (1.0 - lev * y[0]) * y[4]);
  }
  return {0, 0, 0, 0};
}

// No slip, RK4 (h = 1e-4): U_out / U_in of S'' = -(1 + 5/2 rho^2) lam X^0.5 S + (the lever arm's d rho/dT Om).
double no_slip_ratio(double lev) {
  const double h = 1e-4;
  // y = X, P, V, Om, S; U = V - rho Om
  auto f = [&](const double* y, double* d) {
    const double X = std::max(y[0], 0.0), rho = 1.0 - lev * X;
    const double ft = -lam() * std::sqrt(X) * y[4];
    d[0] = y[1];
    d[1] = -std::pow(X, 1.5);
    d[2] = ft;
    d[3] = -2.5 * rho * ft;
    d[4] = y[2] - rho * y[3];
  };
  double y[5] = {0.0, 1.0, 1.0, 0.0, 0.0};
  for (long n = 0; n < 10000000; ++n) {
    double yn[5];
    rk4_step(f, y, h, yn);
    if (yn[0] <= 0.0 && n > 0) {
      const double s = y[0] / (y[0] - yn[0]);
      return (y[2] + s * (yn[2] - y[2])) - (y[3] + s * (yn[3] - y[3]));
    }
    for (int i = 0; i < 5; ++i) y[i] = yn[i];
  }
  return 0.0;
}

// ---- The DEM runs ---------------------------------------------------------------------------------------
PairParameters material(double e, double mu) {
  PairParameters p;
  p.normal = NormalModel::HertzMaterial;
  p.restitution = e;
  p.friction = mu;
  return p;
}

double contact_time(double vn, bool pair) {
  return pair ? hertz_contact_time(0.5 * mass(), 0.5 * kR, y_star(), vn) : hertz_contact_time(mass(), kR, y_star(), vn);
}

// Runs `steps` steps, or (steps = 0) until the contact that touching() reports has begun and ended.
template <class Touching>
void run_impact(DemSystem& dem, long steps, const Touching& touching) {
  if (steps > 0) {
    dem.run(steps);
    return;
  }
  bool touched = false;
  for (long k = 0; k < 100000; ++k) {
    dem.step();
    const bool c = touching();
    if (touched && !c) break;
    touched = touched || c;
  }
}

struct WallRun {
  double vx, vz, wy;
};
// A sphere touching the plane z = 0 (centre at z = R), moving at (vt, 0, -vn), no spin, no gravity: run
// until the contact ends (steps = 0) or for steps steps; dt = tc / 2000 unless given.
WallRun wall_impact(double vn, double vt, double e, double mu, double dt = 0.0, long steps = 0) {
  ParticleStore s;
  s.push_back(0, 0, kR, kR, 1);
  s.vx[0] = vt;
  s.vz[0] = -vn;
  DemSettings set;
  set.dt = dt > 0.0 ? dt : contact_time(vn, false) / 2000.0;
  set.check_interval = 0;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
  dem.set_pair(1, 1, material(e, mu));
  dem.add_plane(PlaneWall{});
  run_impact(dem, steps, [&] { return dem.contacts_per_particle()[0] > 0; });
  const auto& q = dem.particles();
  return {q.vx[0], q.vz[0], q.wy[0]};
}

struct PairRun {
  double vx[2], vy[2], wz[2];
  double vn, vt;  // relative velocity of sphere 0 to 1 along the final line of centres (0 -> 1) and across it
  double u;       // contact point's relative tangential velocity, same frame
  double spin;    // R (w_0 + w_1)
};
// Two spheres touching at the origin (centres at -R and +R on x), relative velocity (vn, vt) of sphere 0
// to sphere 1, each moving half of it, no spin: run until the contact ends (steps = 0) or for steps steps.
PairRun pair_impact(double vn, double vt, double e, double mu, double dt = 0.0, long steps = 0) {
  ParticleStore s;
  s.push_back(-kR, 0, 0, kR, 1);
  s.push_back(kR, 0, 0, kR, 1);
  s.vx[0] = 0.5 * vn;
  s.vx[1] = -0.5 * vn;
  s.vy[0] = 0.5 * vt;
  s.vy[1] = -0.5 * vt;
  DemSettings set;
  set.dt = dt > 0.0 ? dt : contact_time(vn, true) / 2000.0;
  set.check_interval = 0;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
  dem.set_pair(1, 1, material(e, mu));
  run_impact(dem, steps, [&] { return dem.contact_count() > 0; });
  const auto& q = dem.particles();
  PairRun r{};
  for (int i = 0; i < 2; ++i) {
    r.vx[i] = q.vx[static_cast<std::size_t>(i)];
    r.vy[i] = q.vy[static_cast<std::size_t>(i)];
    r.wz[i] = q.wz[static_cast<std::size_t>(i)];
  }
  const double dx = q.x[1] - q.x[0], dy = q.y[1] - q.y[0], d = std::hypot(dx, dy);
  const double n[2] = {dx / d, dy / d}, t[2] = {-n[1], n[0]};  // t = z x n
  const double rvx = r.vx[0] - r.vx[1], rvy = r.vy[0] - r.vy[1];
  r.vn = rvx * n[0] + rvy * n[1];
  r.vt = rvx * t[0] + rvy * t[1];
  // Contact points: x0 + R n and x1 - R n; their relative velocity across n is vt + R (w0 + w1) (z x n) . t.
  r.spin = kR * (r.wz[0] + r.wz[1]);
  r.u = r.vt + r.spin;
  return r;
}
}  // namespace

// ---- (a) Gross sliding -----------------------------------------------------------------------------------
// Beyond the onset (u0/(mu vn) >= 6.19) the tangential impulse is the Coulomb one, mu (1 + e) m vn with e from
// the normal law, exactly, and the spin is 5 mu (1 + e) vn / (2R) less the lever arm's share
// 5/2 mu lev int X f_n dT (0.38 % at vn = 0.1 m/s: rho = 1 - x/R).
TEST(ObliqueWall, GrossSlidingTakesTheCoulombImpulseAndItsSpinExactly) {
  const double vn = 0.1, lev = x0_of(vn, false) / kR;
  const NormalImpact ni = normal_impact(0.0, lev);
  EXPECT_NEAR(ni.impulse_abs, 2.0, 1e-9);
  for (double tn : {2.0, 3.0, 5.0, 10.0}) {
    const WallRun w = wall_impact(vn, tn * vn, 1.0, kMu);
    const double e = w.vz / vn;
    EXPECT_NEAR(e, 1.0, 1e-8) << tn;
    EXPECT_NEAR((w.vx - tn * vn) / (-kMu * (1.0 + e) * vn), 1.0, 1e-9) << "tan " << tn;
    const double spin = 2.5 * kMu * ((1.0 + e) - lev * ni.lever);
    EXPECT_NEAR(w.wy * kR / vn / spin, 1.0, 1e-7) << "tan " << tn;
    EXPECT_GT(std::abs(w.wy * kR / vn - 2.5 * kMu * (1.0 + e)), 1e3 * 1e-7 * spin);  // the lever arm is seen
  }
}

// Damped (e = 0.5, LIGGGHTS' beta): the normal force turns attractive before the spheres part, and the cap
// mu |F_n| holds there too, so mu (1 + e) m vn is not the impulse: mu int |F_n| dt is 7 % more. And LIGGGHTS'
// law caps only the spring: while the spring is below the cap the tangential dashpot g_t u acts in full. At
// the start of the contact the normal dashpot dominates F_n (cn X^0.25), the spring is still short, and
// g_t u ~ ct X^0.25 u0 is (ct / cn) u0 / (mu vn) = 30 times mu F_n at tan 10: for the first ~1 % of the
// contact the tangential force is far past Coulomb's limit. The impulse it adds, int (ct U - mu cn) X^0.25 dT
// up to T* where the spring reaches the cap (lam U T*^1.5 = mu cn T*^0.25), is ~ 0.15 mu vn whatever u0 (T*
// ~ u0^-0.8). The reference has both. The DEM resolves that start with ~17 steps (T* = 0.028 in units of
// x0/vn at tan 10), so it scatters about the reference by up to 2.5e-3 vn in dv and 6e-3 vn in R w over
// dt = tc/1800 ... tc/2200 (6e-5 vn at tc/2000): asserted to 5e-3 and 1.2e-2 vn, against an effect of 0.05 vn.
TEST(ObliqueWall, DampedGrossSlidingTakesMoreThanMuTimesTheNormalImpulse) {
  const double vn = 0.1, lev = x0_of(vn, false) / kR, e = 0.5;
  const NormalImpact ni = normal_impact(cn_of(e), lev);
  EXPECT_NEAR(ni.e, e, 1e-6);                 // LIGGGHTS' beta gives the restitution it is asked for
  EXPECT_NEAR(ni.impulse_abs, 1.6006, 1e-4);  // int |f_n| dT: 1 + e and the attractive part twice
  const Model m{lam(), kMu, cn_of(e), ct_of(e), lev};
  for (double tn : {5.0, 10.0}) {
    const Rebound ref = reference(m, tn);
    const WallRun w = wall_impact(vn, tn * vn, e, kMu);
    EXPECT_NEAR(w.vz / vn, e, 1e-4);
    EXPECT_NEAR(w.vx / vn - tn, ref.dv, 5e-3) << tn;
    EXPECT_NEAR(w.wy * kR / vn, ref.spin, 1.2e-2) << tn;
    const double excess = (tn - w.vx / vn) / kMu - ni.impulse_abs;  // in mu vn
    EXPECT_GT(excess, 0.1) << tn;
    EXPECT_LT(excess, 0.2) << tn;
    std::printf("damped, tan %.0f: tangential impulse %.4f mu m vn = mu (1 + e) + %.4f + %.4f (attractive, dashpot)\n", tn,
                (tn - w.vx / vn) / kMu, ni.impulse_abs - 1.0 - e, excess);
  }
}

// ---- (b) No slip -----------------------------------------------------------------------------------------
// mu = 1e3: the spring never reaches the cap but in the last instant of the contact (X -> 0). u_out / u_in is
// the material's r, independent of the angle; the lever arm (x0/R = 4.3e-3) lowers it from 0.95485 to 0.94746.
// A 2 % change of the tangential stiffness moves it by 0.025: 1,000 times the tolerance.
TEST(ObliqueWall, NoSlipReboundRatioIsTheHertzMindlinNumberOfTheStiffnessRatio) {
  EXPECT_NEAR(no_slip_ratio(0.0), 0.954847, 1e-6);  // the small-deformation number (nu = 0.3, solid spheres)
  for (double vn : {0.1, 0.001}) {
    const double r = no_slip_ratio(x0_of(vn, false) / kR);
    for (double tn : {0.05, 0.5, 2.0}) {
      const WallRun w = wall_impact(vn, tn * vn, 1.0, 1e3);
      const double u = (w.vx - kR * w.wy) / vn;
      EXPECT_NEAR(u / tn, r, 2e-5) << "vn " << vn << " tan " << tn;
    }
  }
}

// ---- The whole range of angles ---------------------------------------------------------------------------
// mu = 0.3, e = 1, tan(theta) from 0.05 to 5: the contact point's rebound velocity, the tangential velocity
// change of the centre and the spin, against the reference, to 2e-5 vn (observed <= 5e-6 vn). The rebound
// reverses (u_out < 0) between u0/(mu vn) ~ 1.7 and 7 (u_out = u0 - 7 mu vn under gross sliding).
TEST(ObliqueWall, ReboundAndSpinOverTheWholeRangeOfAngles) {
  const double vn = 0.1;
  const Model m{lam(), kMu, 0.0, 0.0, x0_of(vn, false) / kR};
  int reversed = 0;
  for (double tn : {0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 1.85, 2.0, 2.5, 3.0, 5.0}) {
    const Rebound ref = reference(m, tn);
    const WallRun w = wall_impact(vn, tn * vn, 1.0, kMu);
    const double u = (w.vx - kR * w.wy) / vn, dv = w.vx / vn - tn, spin = w.wy * kR / vn;
    EXPECT_NEAR(u, ref.u, 2e-5) << "tan " << tn;
    EXPECT_NEAR(dv, ref.dv, 2e-5) << "tan " << tn;
    EXPECT_NEAR(spin, ref.spin, 2e-5) << "tan " << tn;
    reversed += u < 0.0;
    std::printf("tan %.2f  u0/(mu vn) %.3f  psi2/psi1 = u_out/u_in %+.6f (ref %+.6f)  dv/(mu vn) %.6f  R w/vn %.6f\n", tn,
                tn / kMu, u / tn, ref.u / tn, -dv / kMu, spin);
  }
  EXPECT_EQ(reversed, 7);  // tan 0.75 ... 2.0
}

// ---- (c) The onset of gross sliding ----------------------------------------------------------------------
// Just above the onset u0/(mu vn) = 7 - 1/lam - (lever arm) the impulse is the Coulomb one exactly; 2 % below
// it the contact sticks before it ends and takes less, as the reference does.
TEST(ObliqueWall, GrossSlidingBeginsWhereTheStiffnessRatioSaysAndNotBefore) {
  const double vn = 0.1, lev = x0_of(vn, false) / kR;
  const NormalImpact ni = normal_impact(0.0, lev);
  EXPECT_NEAR(ni.onset, 7.0 - 1.0 / lam() - 2.5 * lev * ni.lever, 1e-6);
  EXPECT_NEAR(normal_impact(0.0, 0.0).onset, 7.0 - 1.0 / lam(), 1e-6);  // 6.1905 (MBF, Mindlin microslip: 5.786)
  const Model m{lam(), kMu, 0.0, 0.0, lev};
  {
    const double tn = kMu * ni.onset * 1.002;
    const WallRun w = wall_impact(vn, tn * vn, 1.0, kMu);
    EXPECT_NEAR((w.vx - tn * vn) / (-kMu * (1.0 + w.vz / vn) * vn), 1.0, 1e-9);
  }
  for (double below : {0.98, 0.95}) {
    const double tn = kMu * ni.onset * below;
    const Rebound ref = reference(m, tn);
    const WallRun w = wall_impact(vn, tn * vn, 1.0, kMu);
    const double deficit = 2.0 * kMu - (tn - w.vx / vn);
    EXPECT_NEAR(deficit, 2.0 * kMu + ref.dv, 2e-5) << below;
    EXPECT_GT(deficit, 1e-4) << below;
    std::printf("%.2f x onset: Coulomb impulse less the taken one %.3g mu vn (reference %.3g)\n", below, deficit / kMu,
                (2.0 * kMu + ref.dv) / kMu);
  }
}

// ---- Damped, over the angles -----------------------------------------------------------------------------
// e = 0.5 (LIGGGHTS' beta), mu = 0.3: the same reference with the dashpots cn and ct of the THEORY block.
// First order in dt (the dashpots see the half-step velocity): 1.6e-4 vn at most over dt = tc/1800 ... tc/2200,
// asserted to 5e-4 vn; a 2 % change of the tangential dashpot moves u by 1.6e-3 vn at tan 1.
TEST(ObliqueWall, DampedReboundOverTheAngles) {
  const double vn = 0.1, e = 0.5;
  const Model m{lam(), kMu, cn_of(e), ct_of(e), x0_of(vn, false) / kR};
  for (double tn : {0.1, 0.5, 1.0}) {
    const Rebound ref = reference(m, tn);
    const WallRun w = wall_impact(vn, tn * vn, e, kMu);
    EXPECT_NEAR(w.vz / vn, ref.e, 1e-4) << tn;
    EXPECT_NEAR((w.vx - kR * w.wy) / vn, ref.u, 5e-4) << "tan " << tn;
    EXPECT_NEAR(w.vx / vn - tn, ref.dv, 5e-4) << "tan " << tn;
    EXPECT_NEAR(w.wy * kR / vn, ref.spin, 5e-4) << "tan " << tn;
  }
}

// ---- Two equal spheres -----------------------------------------------------------------------------------
// The same dimensionless problem (m* = m/2, R* = R/2, m*/m_t = 7/2, lever arms R - x/2: lev = x0 / (2R)),
// at vn = 0.001 m/s so that the turning of the line of centres (left out by the theory) stays within
// (0.5 + tan^2 theta) x_max / R of the quantities' scale (THEORY, TOLERANCES).
TEST(ObliquePair, TwoSpheresReboundAsTheTheorySaysOverTheAngles) {
  const double vn = 0.001, x0 = x0_of(vn, true), lev = x0 / (2.0 * kR);
  const double xmax = std::pow(1.25, 0.4) * x0;  // Hertz: x_max = (5/4)^(2/5) x0
  const Model m{lam(), kMu, 0.0, 0.0, lev};
  for (double tn : {0.05, 0.2, 0.5, 1.0, 1.5, 1.8, 2.5, 3.0}) {
    const double tol = (0.5 + tn * tn) * xmax / kR;
    const Rebound ref = reference(m, tn);
    const PairRun p = pair_impact(vn, tn * vn, 1.0, kMu);
    EXPECT_NEAR(-p.vn / vn, 1.0, tol) << tn;
    EXPECT_NEAR(p.u / vn, ref.u, tol * std::max(tn, 1.0)) << "tan " << tn;
    EXPECT_NEAR(p.vt / vn - tn, ref.dv, tol * std::max(tn, 2.0 * kMu)) << "tan " << tn;
    EXPECT_NEAR(-p.spin / vn, ref.spin, tol * std::max(tn, 5.0 * kMu)) << "tan " << tn;
  }
  // No slip: the same r as the sphere on the plane, with the pair's lever arm.
  const double r = no_slip_ratio(lev);
  for (double tn : {0.05, 1.0}) {
    const PairRun p = pair_impact(vn, tn * vn, 1.0, 1e3);
    EXPECT_NEAR(p.u / vn / tn, r, (0.5 + tn * tn) * xmax / kR) << tn;
  }
  // Gross sliding: each sphere spins at 5 mu (1 + e) vn / (4R), the relative tangential velocity drops by 2 mu vn.
  const NormalImpact ni = normal_impact(0.0, lev);
  for (double tn : {2.5, 3.0}) {
    const PairRun p = pair_impact(vn, tn * vn, 1.0, kMu);
    const double tol = (0.5 + tn * tn) * xmax / kR;
    EXPECT_NEAR(-p.wz[0] * kR / vn / (1.25 * kMu * (2.0 - lev * ni.lever)), 1.0, tol) << tn;
    EXPECT_NEAR(p.wz[0], p.wz[1], 1e-12 * std::abs(p.wz[0]));
    EXPECT_NEAR((tn - p.vt / vn) / (2.0 * kMu), 1.0, tol) << tn;
  }
}

// ---- LIGGGHTS 3.8.0 on the same impacts ------------------------------------------------------------------
// Recorded 2026-12-23 with bench/impact_peer/oblique.sh (deck bench/impact_peer/in.oblique): vn = 0.1 m/s,
// vt = tan(theta) vn, mu = 0.3, the test's material, dt = tc/2000, 2,500 steps from touching, no gravity;
// LIGGGHTS prints 15 digits.
namespace {
struct PeerWall {
  double tn, e, vx, vz, wy;
};
constexpr double kPeerWallDt = 6.891757801279341e-08, kPeerPairDt = 5.999623636004188e-08;
constexpr long kPeerSteps = 2500;
constexpr PeerWall kPeerWall[] = {
    {0.2, 1.0, 0.0196108141230909, 0.0999999999394452, 0.969247606678301},
    {1.0, 1.0, 0.0612316537521633, 0.0999999999394452, 96.7124766393238},
    {3.0, 1.0, 0.240000000018167, 0.0999999999394452, 149.712836012743},
    {1.0, 0.5, 0.0702842062097456, 0.0499971931059642, 74.1912667275623},
    {3.0, 0.5, 0.247291699606565, 0.0499971931059642, 131.598529809495},
};
struct PeerPair {
  double tn, e, vx1, vy1, wz1, vx2, vy2, wz2;
};
constexpr PeerPair kPeerPair[] = {
    {0.2, 1.0, -0.0499914611973571, 0.0098468741760793, -0.488828687410551, 0.0499914611973571, -0.0098468741760793,
     -0.488828687410551},
    {1.0, 1.0, -0.0498051313907497, 0.03084012118885, -48.4626167705929, 0.0498051313907497, -0.03084012118885,
     -48.4626167705929},
    {3.0, 1.0, -0.0477751706014634, 0.121579609075871, -73.0259246854272, 0.0477751706014634, -0.121579609075871,
     -73.0259246854272},
    {1.0, 0.5, -0.0248469414387541, 0.0352673157213971, -37.1342430022686, 0.0248469414387541, -0.0352673157213971,
     -37.1342430022686},
    {3.0, 0.5, -0.0232184459124292, 0.12472147258994, -64.2499553779789, 0.0232184459124292, -0.12472147258994,
     -64.2499553779789},
};
}  // namespace

// Two spheres: the same algorithm step for step (lever arms R - x/2 both, the spring advanced with the
// half-step slip and projected, Verlet): the same numbers to the 15 digits LIGGGHTS prints (5e-15 vn
// observed), asserted to 1e-12 vn.
TEST(ObliquePeer, TwoSpheresAgreeWithLiggghtsToItsPrintedDigits) {
  const double vn = 0.1;
  EXPECT_NEAR(kPeerPairDt, contact_time(vn, true) / 2000.0, 1e-15 * kPeerPairDt);
  for (const PeerPair& l : kPeerPair) {
    const PairRun p = pair_impact(vn, l.tn * vn, l.e, kMu, kPeerPairDt, kPeerSteps);
    const double got[6] = {p.vx[0], p.vy[0], p.wz[0] * kR, p.vx[1], p.vy[1], p.wz[1] * kR};
    const double lig[6] = {l.vx1, l.vy1, l.wz1 * kR, l.vx2, l.vy2, l.wz2 * kR};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(got[k], lig[k], 1e-12 * vn) << "tan " << l.tn << " e " << l.e << " [" << k << "]";
  }
}

// A sphere on a plane: LIGGGHTS puts the plane's contact point at R - x/2 from the centre (surface_model_default.h:
// cr = radi - 0.5 deltan, for the torque and the slip alike), this code at R - x, the point on the plane. The
// normal law is the same (vz to 1e-15), and so is the Coulomb impulse under gross sliding (vx at tan 3, e = 1,
// to 1e-15); the rest differs by 1e-3 to 1e-2 of vn, and the reference with either lever arm (lev = x0/R or
// x0/(2R)) predicts the difference, 4e-4 to 3e-3 vn, to 1.1e-6 vn undamped (the discretisation errors of the
// two runs, 5e-6 vn each, mostly cancel) and 3.3e-5 vn damped (observed; the dashpots' first-order error
// cancels less), asserted to 5e-6 and 1e-4 vn.
TEST(ObliquePeer, SphereOnPlaneAgreesWithLiggghtsButForItsLeverArm) {
  const double vn = 0.1, x0 = x0_of(vn, false);
  EXPECT_NEAR(kPeerWallDt, contact_time(vn, false) / 2000.0, 1e-15 * kPeerWallDt);
  for (const PeerWall& l : kPeerWall) {
    const WallRun w = wall_impact(vn, l.tn * vn, l.e, kMu, kPeerWallDt, kPeerSteps);
    const double cn = l.e < 1.0 ? cn_of(l.e) : 0.0, ct = l.e < 1.0 ? ct_of(l.e) : 0.0;
    const Rebound ours = reference({lam(), kMu, cn, ct, x0 / kR}, l.tn);
    const Rebound theirs = reference({lam(), kMu, cn, ct, 0.5 * x0 / kR}, l.tn);
    const double tol = l.e < 1.0 ? 1e-4 : 5e-6;
    EXPECT_NEAR(w.vz, l.vz, 1e-14) << l.tn << " " << l.e;
    EXPECT_NEAR((w.vx - l.vx) / vn, ours.dv - theirs.dv, tol) << "tan " << l.tn << " e " << l.e;
    EXPECT_NEAR((w.wy - l.wy) * kR / vn, ours.spin - theirs.spin, tol) << "tan " << l.tn << " e " << l.e;
    if (l.tn == 3.0 && l.e == 1.0) {
      EXPECT_NEAR(w.vx, l.vx, 1e-15);  // gross sliding: the lever arm does not enter the impulse
    }
    std::printf("wall tan %.1f e %.1f: vx ours %.15g LIGGGHTS %.15g; R wy / vn ours %.12g LIGGGHTS %.12g; "
                "ours - LIGGGHTS: %+.3e, %+.3e vn, lever arm (reference): %+.3e, %+.3e vn\n",
                l.tn, l.e, w.vx, l.vx, w.wy * kR / vn, l.wy * kR / vn, (w.vx - l.vx) / vn, (w.wy - l.wy) * kR / vn,
                ours.dv - theirs.dv, ours.spin - theirs.spin);
  }
}

// ---- Every constant of the contact law -------------------------------------------------------------------
namespace {
// Two unlike materials, so that each material's term of the effective moduli is seen.
constexpr double kE1 = 5e7, kNu1 = 0.3, kE2 = 2e8, kNu2 = 0.45;
double y_star12() { return 1.0 / ((1.0 - kNu1 * kNu1) / kE1 + (1.0 - kNu2 * kNu2) / kE2); }
double g_star12() { return 1.0 / (2.0 * (2.0 - kNu1) * (1.0 + kNu1) / kE1 + 2.0 * (2.0 - kNu2) * (1.0 + kNu2) / kE2); }

void cross3(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm3(const double a[3]) { return std::sqrt(dot3(a, a)); }

// One contact by hand from the formulas of contact_law.hpp's header comment and docs/dem.md, given the
// stiffness and dashpot coefficients at this overlap (kn, kt, gn, gt) and the law's friction, rolling, cohesion.
struct Hand {
  double force[3], ti[3], tj[3], fn, shear[3], roll[3];
  bool slid, rolled_to_cap;
};
Hand by_hand(const ContactKinematics& k, const double shear0[3], const double roll0[3], double dt, double kn, double kt,
             double gn, double gt, double mu, RollingModel rolling, double mur, double kappa) {
  Hand h{};
  const double* n = k.en;
  const double vn = dot3(k.vrel, n);
  const double fn_contact = kn * k.overlap - gn * vn;
  h.fn = fn_contact - kappa * k.contact_area;
  const double load = std::abs(fn_contact);  // the caps see the contact force (tangential_reduce off, LIGGGHTS' default)
  double om[3], oxn[3], vt[3], s[3];
  for (int a = 0; a < 3; ++a) om[a] = k.cr_i * k.wi[a] + k.cr_j * k.wj[a];
  cross3(om, n, oxn);
  for (int a = 0; a < 3; ++a) vt[a] = k.vrel[a] - vn * n[a] - oxn[a];
  for (int a = 0; a < 3; ++a) s[a] = shear0[a] + vt[a] * dt;
  const double sn = dot3(s, n);
  for (int a = 0; a < 3; ++a) s[a] -= sn * n[a];
  const double fmax = mu * load, fs = kt * norm3(s);
  h.slid = fs > fmax;
  double ft[3];
  for (int a = 0; a < 3; ++a) {
    if (h.slid) {
      s[a] *= fmax / fs;
      ft[a] = -kt * s[a];
    } else {
      ft[a] = -kt * s[a] - gt * vt[a];
    }
    h.shear[a] = s[a];
    h.force[a] = h.fn * n[a] + ft[a];
  }
  double nxf[3];
  cross3(n, ft, nxf);
  for (int a = 0; a < 3; ++a) {
    h.ti[a] = -k.cr_i * nxf[a];
    h.tj[a] = -k.cr_j * nxf[a];
  }
  double wr[3];
  for (int a = 0; a < 3; ++a) wr[a] = k.wi[a] - k.wj[a];
  const double wn = dot3(wr, n);
  for (int a = 0; a < 3; ++a) wr[a] -= wn * n[a];
  const double mmax = mur * load * k.r_eff;
  double m[3] = {0, 0, 0};
  if (rolling == RollingModel::EPSD2) {
    const double kr = kt * k.r_eff * k.r_eff;  // k_r = k_t R*^2
    for (int a = 0; a < 3; ++a) m[a] = roll0[a] + kr * wr[a] * dt;
    const double mag = norm3(m);
    h.rolled_to_cap = mag > mmax;
    if (h.rolled_to_cap)
      for (double& x : m) x *= mmax / mag;
  } else if (rolling == RollingModel::CDT) {
    const double mag = norm3(wr);
    for (int a = 0; a < 3; ++a) m[a] = mmax * wr[a] / mag;
  }
  for (int a = 0; a < 3; ++a) {
    h.roll[a] = rolling == RollingModel::EPSD2 ? m[a] : roll0[a];
    h.ti[a] -= m[a];
    h.tj[a] += m[a];
  }
  return h;
}

void expect_same(const char* what, const double* got, const double* want, int n, double scale) {
  for (int a = 0; a < n; ++a) EXPECT_NEAR(got[a], want[a], 1e-12 * scale) << what << "[" << a << "]";
}

void check_contact(const PairCoefficients& c, const ContactKinematics& k, double kn, double kt, double gn, double gt,
                   double mu, RollingModel rolling, double mur, double kappa, bool slides, bool capped, const char* name) {
  const double dt = 1e-7;
  const double shear0[3] = {1e-8, -2e-8, 3e-8}, roll0[3] = {1e-11, 2e-11, -1e-11};
  double shear[3] = {shear0[0], shear0[1], shear0[2]}, roll[3] = {roll0[0], roll0[1], roll0[2]};
  const ContactResult r = evaluate_one(c, k, shear, roll, dt);
  const Hand h = by_hand(k, shear0, roll0, dt, kn, kt, gn, gt, mu, rolling, mur, kappa);
  SCOPED_TRACE(name);
  EXPECT_EQ(h.slid, slides);
  if (rolling == RollingModel::EPSD2) {
    EXPECT_EQ(h.rolled_to_cap, capped);
  }
  const double fscale = norm3(h.force), tscale = std::max(norm3(h.ti), norm3(h.tj));
  expect_same("force", r.force, h.force, 3, fscale);
  EXPECT_NEAR(r.normal_force, h.fn, 1e-12 * fscale);
  expect_same("torque_i", r.torque_i, h.ti, 3, tscale);
  expect_same("torque_j", r.torque_j, h.tj, 3, tscale);
  expect_same("shear", shear, h.shear, 3, norm3(h.shear));
  expect_same("roll", roll, h.roll, 3, norm3(h.roll));
}

ContactKinematics kinematics() {
  ContactKinematics k{};
  k.en[0] = 0.6; k.en[1] = 0.0; k.en[2] = 0.8;
  k.overlap = 3e-6;
  k.r_eff = 0.6e-3;
  k.m_eff = 2.5e-6;
  k.cr_i = 0.9985e-3;
  k.cr_j = 1.4985e-3;
  k.vrel[0] = 0.02; k.vrel[1] = -0.03; k.vrel[2] = 0.01;
  k.wi[0] = 3.0; k.wi[1] = -5.0; k.wi[2] = 2.0;
  k.wj[0] = -1.0; k.wj[1] = 4.0; k.wj[2] = 6.0;
  k.contact_area = 2e-9;
  return k;
}
}  // namespace

TEST(ContactConstants, EffectiveModuliAreHertzsAndMindlinsOfTheTwoMaterials) {
  EXPECT_NEAR(effective_youngs(kE1, kNu1, kE2, kNu2), y_star12(), 1e-12 * y_star12());
  EXPECT_NEAR(effective_shear(kE1, kNu1, kE2, kNu2), g_star12(), 1e-12 * g_star12());
  EXPECT_NEAR(effective_youngs(kY, kNu, kY, kNu), y_star(), 1e-12 * y_star());
  EXPECT_NEAR(effective_shear(kY, kNu, kY, kNu), g_star(), 1e-12 * g_star());
  EXPECT_NEAR(liggghts_beta(0.6), std::log(0.6) / std::sqrt(std::log(0.6) * std::log(0.6) + kPi * kPi), 1e-15);
}

// Every force, torque and history of one contact, from evaluate_one, against the formulas computed here:
// k_n = 4/3 Y* sqrt(R* d), k_t = 8 G* sqrt(R* d), g = -2 sqrt(5/6) beta sqrt(S m*) with S_n = 2 Y* sqrt(R* d),
// S_t = 8 G* sqrt(R* d), beta = ln e / sqrt(ln^2 e + pi^2); F_n = k_n d - g_n v_n - kappa A; the spring capped at
// mu |F_n,contact|; epsd2 k_r = k_t R*^2 capped at mu_r |F_n| R*; cdt mu_r |F_n| R*; and the stiffness and
// paper forms. To 1e-12: any constant moved by 2 % moves an output by >= 0.5 %.
TEST(ContactConstants, OneContactGivesTheDocumentedForcesTorquesAndHistory) {
  const ContactKinematics k = kinematics();
  const double p = std::sqrt(k.r_eff * k.overlap), e = 0.6, kappa = 1e5;
  const double beta = std::log(e) / std::sqrt(std::log(e) * std::log(e) + kPi * kPi);
  const double kn = 4.0 / 3.0 * y_star12() * p, kt = 8.0 * g_star12() * p;
  const double gn = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * y_star12() * p * k.m_eff);
  const double gt = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(8.0 * g_star12() * p * k.m_eff);
  auto material_pair = [&](double mu, RollingModel rolling, double mur) {
    PairParameters q;
    q.normal = NormalModel::HertzMaterial;
    q.youngs_modulus_i = kE1; q.poisson_i = kNu1;
    q.youngs_modulus_j = kE2; q.poisson_j = kNu2;
    q.restitution = e;
    q.friction = mu;
    q.rolling = rolling;
    q.rolling_friction = mur;
    q.cohesion_energy_density = kappa;
    return make_coefficients(q);
  };
  check_contact(material_pair(10.0, RollingModel::EPSD2, 10.0), k, kn, kt, gn, gt, 10.0, RollingModel::EPSD2, 10.0, kappa,
                false, false, "sticking, epsd2 elastic");
  check_contact(material_pair(0.01, RollingModel::EPSD2, 1e-4), k, kn, kt, gn, gt, 0.01, RollingModel::EPSD2, 1e-4, kappa,
                true, true, "sliding, epsd2 at its cap");
  check_contact(material_pair(10.0, RollingModel::CDT, 0.05), k, kn, kt, gn, gt, 10.0, RollingModel::CDT, 0.05, kappa, false,
                false, "sticking, cdt");
  {  // LIGGGHTS' hertz/stiffness: k = kn sqrt(R* d), g = gn m* sqrt(R* d)
    PairParameters q;
    q.normal = NormalModel::HertzStiffness;
    q.kn = 1.5e6; q.kt = 4e5; q.gn = 3e8; q.gt = 2e8;
    q.friction = 10.0;
    q.cohesion_energy_density = kappa;
    check_contact(make_coefficients(q), k, q.kn * p, q.kt * p, q.gn * k.m_eff * p, q.gt * k.m_eff * p, 10.0,
                  RollingModel::None, 0.0, kappa, false, false, "hertz/stiffness");
  }
  {  // the paper's printed form: F = (kn d^1.5 - gn v_n d^0.25) n + (kt xi d^0.5 - gt v_t d^0.25) t
    PairParameters q;
    q.normal = NormalModel::HertzPaper;
    q.kn = 1.52e6; q.kt = 2.04e5; q.gn = 4.56e2; q.gt = 4.10e2;
    q.friction = 10.0;
    const double sd = std::sqrt(k.overlap), qd = std::sqrt(sd);
    check_contact(make_coefficients(q), k, q.kn * sd, q.kt * sd, q.gn * qd, q.gt * qd, 10.0, RollingModel::None, 0.0, 0.0,
                  false, false, "hertz/paper");
  }
}

// The Hertz helpers against the Hertz solution integrated here (RK4, X'' = -X^1.5): contact time
// T_c = 3.2180655 x0 / v (hertz_contact_time's 2.9432 (5/4)^0.4 is it to 2.6e-5) and maximum overlap
// (5/4)^0.4 x0 (energy, exact).
TEST(ContactConstants, HertzContactTimeAndMaximumOverlapAreHertzs) {
  double X = 0.0, P = 1.0, T = 0.0, xmax = 0.0;
  const double h = 1e-5;
  auto acc = [](double x) { return x > 0.0 ? -std::pow(x, 1.5) : 0.0; };
  for (long n = 0; n < 10000000; ++n) {
    const double k1x = P, k1v = acc(X);
    const double k2x = P + 0.5 * h * k1v, k2v = acc(X + 0.5 * h * k1x);
    const double k3x = P + 0.5 * h * k2v, k3v = acc(X + 0.5 * h * k2x);
    const double k4x = P + h * k3v, k4v = acc(X + h * k3x);
    const double Xn = X + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x), Pn = P + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (Xn <= 0.0 && n > 0) {
      T += h * X / (X - Xn);
      break;
    }
    X = Xn;
    P = Pn;
    T += h;
    xmax = std::max(xmax, X);
  }
  EXPECT_NEAR(T, 3.2180655, 1e-6);
  EXPECT_NEAR(xmax, std::pow(1.25, 0.4), 1e-8);
  for (double v : {0.01, 0.1, 1.0}) {
    const double x0 = x0_of(v, false);
    EXPECT_NEAR(hertz_contact_time(mass(), kR, y_star(), v) / (T * x0 / v), 1.0, 1e-4) << v;
    EXPECT_NEAR(hertz_max_overlap(mass(), kR, y_star(), v) / (xmax * x0), 1.0, 1e-7) << v;
  }
}

// The restitution the kernel's dashpot gives (head-on on the plane, tc/2000) against hertz_restitution of
// LIGGGHTS' beta and, exact_beta, against e itself: both to 3e-4 (5.6e-5 observed at e = 0.5: the dashpot's
// first-order step error). A 2 % change of the kernel's -2 sqrt(5/6) or of hertz_restitution's sqrt(5/4)
// moves e by ~1 %.
TEST(ContactConstants, TheKernelsDashpotGivesTheRestitutionOfTheHertzDashpotEquation) {
  for (double e : {0.3, 0.5, 0.8}) {
    const double predicted = hertz_restitution(liggghts_beta(e));
    EXPECT_NEAR(predicted, e, 1e-6) << e;
    const WallRun lig = wall_impact(0.1, 0.0, e, kMu);
    EXPECT_NEAR(lig.vz / 0.1 / predicted, 1.0, 3e-4) << e;
    PairParameters q = material(e, kMu);
    q.restitution_exact = true;
    ParticleStore s;
    s.push_back(0, 0, kR, kR, 1);
    s.vz[0] = -0.1;
    DemSettings set;
    set.dt = contact_time(0.1, false) / 2000.0;
    set.check_interval = 0;
    DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
    dem.set_pair(1, 1, q);
    dem.add_plane(PlaneWall{});
    dem.run(2500);
    EXPECT_NEAR(dem.particles().vz[0] / 0.1 / e, 1.0, 3e-4) << e;
  }
}

namespace {
constexpr double kKappa = 3e5;  // J/m^3
// The SJKR equilibrium overlap: 4/3 Y* sqrt(R*) d^1.5 = kappa A(d), A = pi (2 R d - d^2) for a sphere on a plane,
// pi (R d - d^2 / 4) for two equal spheres (the circle where they intersect), by bisection.
double sjkr_overlap(bool pair) {
  const double K = 4.0 / 3.0 * y_star() * std::sqrt(pair ? 0.5 * kR : kR);
  auto area = [&](double d) { return pair ? kPi * (kR * d - 0.25 * d * d) : kPi * (2.0 * kR * d - d * d); };
  double lo = 1e-12, hi = 0.5 * kR;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (K * std::pow(m, 1.5) > kKappa * area(m) ? hi : lo) = m;
  }
  return 0.5 * (lo + hi);
}

// Two equal spheres held together by SJKR cohesion at their equilibrium overlap, counter-rotating about y
// (w_0 = w, w_1 = -w): the contact points do not slip (u = v - R (w_0 + w_1) x n = 0), so only the rolling
// law acts on the relative rolling w_0 - w_1 = 2 w. Returns w_0 sampled every step.
std::vector<double> counter_rotating_pair(RollingModel rolling, double mur, double w, double dt, long steps) {
  const double d = sjkr_overlap(true);
  ParticleStore s;
  s.push_back(-kR + 0.5 * d, 0, 0, kR, 1);
  s.push_back(kR - 0.5 * d, 0, 0, kR, 1);
  s.wy[0] = w;
  s.wy[1] = -w;
  DemSettings set;
  set.dt = dt;
  set.check_interval = 0;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
  PairParameters p = material(0.3, 0.5);
  p.cohesion_energy_density = kKappa;
  p.rolling = rolling;
  p.rolling_friction = mur;
  dem.set_pair(1, 1, p);
  std::vector<double> w0;
  w0.reserve(static_cast<std::size_t>(steps));
  for (long k = 0; k < steps; ++k) {
    dem.step();
    w0.push_back(dem.particles().wy[0]);
  }
  return w0;
}
}  // namespace

// epsd2 below its cap is a torsion spring k_r = k_t R*^2 = 8 G* sqrt(R* d) R*^2 on the relative rolling:
// I dw_0/dt = -M, dM/dt = k_r (w_0 - w_1), so w_0 = w cos(sqrt(2 k_r / I) t). The period, measured from ten
// zero crossings, to 1e-4 (the step's frequency error is (omega dt)^2 / 24 = 4e-7); a 2 % change of k_r moves
// it by 1 %.
TEST(ContactConstants, Epsd2RollingSpringOscillatesWithKtTimesRSquared) {
  const double d = sjkr_overlap(true), rs = 0.5 * kR;
  const double kr = 8.0 * g_star() * std::sqrt(rs * d) * rs * rs, inertia = 0.4 * mass() * kR * kR;
  const double omega = std::sqrt(2.0 * kr / inertia), period = 2.0 * kPi / omega;
  const double dt = period / 2000.0;
  // Amplitude M = 2 k_r w / omega: a quarter of the cap mu_r kappa A R* (mu_r = 0.1).
  const double cap = 0.1 * kKappa * kPi * (kR * d - 0.25 * d * d) * rs, w = 0.25 * cap * omega / (2.0 * kr);
  const std::vector<double> w0 = counter_rotating_pair(RollingModel::EPSD2, 0.1, w, dt, 5 * 2000 + 100);
  std::vector<double> zeros;
  for (std::size_t k = 1; k < w0.size(); ++k)
    if ((w0[k - 1] > 0.0) != (w0[k] > 0.0)) zeros.push_back((static_cast<double>(k) - w0[k] / (w0[k] - w0[k - 1])) * dt);
  ASSERT_GE(zeros.size(), 10u);
  const double measured = 2.0 * (zeros[9] - zeros[0]) / 9.0;
  EXPECT_NEAR(measured / period, 1.0, 1e-4);
  EXPECT_NEAR(*std::max_element(w0.begin(), w0.end()) / w, 1.0, 1e-3);  // elastic: no loss
}

// At its cap the rolling torque is mu_r |F_n| R* (epsd2 once the spring has reached it, cdt at once), with
// |F_n| = k_n d = kappa A at the SJKR equilibrium: w_0 falls at mu_r kappa A R* / I, exactly in the scheme;
// measured over 40 % of the deceleration, to 1e-6.
TEST(ContactConstants, RollingTorqueAtItsCapIsMuRTimesTheNormalForceTimesRStar) {
  const double d = sjkr_overlap(true), rs = 0.5 * kR, mur = 0.05;
  const double fn = kKappa * kPi * (kR * d - 0.25 * d * d), inertia = 0.4 * mass() * kR * kR;
  const double decel = mur * fn * rs / inertia, w = 10.0;
  const double t_stop = w / decel, dt = t_stop / 20000.0;
  for (RollingModel model : {RollingModel::EPSD2, RollingModel::CDT}) {
    const std::vector<double> w0 = counter_rotating_pair(model, mur, w, dt, 12000);
    const double slope = (w0[2000] - w0[10000]) / (8000.0 * dt);
    EXPECT_NEAR(slope / decel, 1.0, 1e-6) << (model == RollingModel::CDT ? "cdt" : "epsd2");
  }
}

// SJKR holds a sphere on a plane at K d^1.5 = kappa pi (2 R d - d^2) and two spheres at K d^1.5 = kappa pi (R d -
// d^2/4): released from half that overlap, they settle there (e = 0.3), to 1e-6. A 2 % change of kappa, of the
// area or of 4/3 Y* moves it by 4 %.
TEST(ContactConstants, CohesionHoldsASphereOnAPlaneAndTwoSpheresAtTheSJKROverlap) {
  for (bool pair : {false, true}) {
    const double deq = sjkr_overlap(pair);
    ParticleStore s;
    if (pair) {
      s.push_back(-kR + 0.25 * deq, 0, 0, kR, 1);
      s.push_back(kR - 0.25 * deq, 0, 0, kR, 1);
    } else {
      s.push_back(0, 0, kR - 0.5 * deq, kR, 1);
    }
    DemSettings set;
    set.dt = 1e-6;  // the oscillation about the equilibrium has a period of ~4e-4 s
    set.check_interval = 0;
    DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, set);
    PairParameters p = material(0.3, 0.5);
    p.cohesion_energy_density = kKappa;
    dem.set_pair(1, 1, p);
    if (!pair) dem.add_plane(PlaneWall{});
    dem.run(20000);
    const auto& q = dem.particles();
    const double overlap = pair ? 2.0 * kR - (q.x[1] - q.x[0]) : kR - q.z[0];
    EXPECT_NEAR(overlap / deq, 1.0, 1e-6) << (pair ? "two spheres" : "sphere on a plane");
  }
}
