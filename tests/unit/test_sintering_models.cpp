// Sintering models of issue 7 against theory: Pokluda's modified Frenkel ODE
// (the table of physics.md 2.2, its small-angle limit, the ODE itself),
// Mackenzie-Shuttleworth with and without applied pressure against its closed
// form, the continuity of the neck/closed-pore switch, and the extremes (far
// below Tg, far above, a huge pressure, zero time, a single cell).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "scene_loader.hpp"
#include "sinter/coupling/build.hpp"
#include "sinter/coupling/registry.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/sintering/densification.hpp"
#include "sinter/sintering/neck_growth.hpp"
#include "sinter/sintering/sintering_clock.hpp"

using namespace sinter::sintering;

namespace {
constexpr double kA0 = 40e-6;  // particle radius of the 80 um PS powder [m]

std::shared_ptr<const ViscosityModel> ps_wlf() { return std::make_shared<WLFViscosity>(WLFParameters{}); }
double eta(double T) { return WLFViscosity(WLFParameters{}).viscosity(T); }
double gamma_at(double T) { return SurfaceTension{}(T); }

DensificationModel pokluda_ms(DensificationParameters p = {}) {
  return DensificationModel(std::make_shared<PokludaNeckGrowth>(), ps_wlf(), SurfaceTension{}, kA0, p);
}

// The right-hand side of physics.md 2.2, written out independently of the model.
double pokluda_rhs(double th) {
  const double c = std::cos(th), s = std::sin(th);
  return std::pow(2.0, -5.0 / 3.0) * c * s * std::cbrt(2.0 - c) / ((1.0 - c) * std::cbrt(1.0 + c));
}

// ---- Mackenzie-Shuttleworth closed form --------------------------------------------------------
// drho/dt = 3/(4 eta) (1 - rho) (P + 2 gamma/r),  r = [3 (1 - rho)/(4 pi n rho)]^(1/3),  n = 1/(4/3 pi a0^3)
// (one pore per particle), so r = a0 s with s = ((1 - rho)/rho)^(1/3). In tau = gamma t/(eta a0) and
// p = P a0/gamma:  drho/dtau = 3/2 (1 - rho)^(2/3) rho^(1/3) + 3/4 p (1 - rho).
// Free sintering, x = (1 - rho)^(1/3):  dx/dtau = -(1/2) rho^(1/3) = -(1/2) (1 - x^3)^(1/3), so
//   tau = 2 integral_x^x0 dx' / (1 - x'^3)^(1/3);
// the substitution s = x / (1 - x^3)^(1/3) (i.e. s = r/a0) gives dx = (1 + s^3)^(-4/3) ds and
// (1 - x^3)^(-1/3) = (1 + s^3)^(1/3), hence tau = 2 integral_s^s0 ds'/(1 + s'^3) = 2 [I0(s0) - I0(s)] with
//   I0(s) = 1/6 ln((1 + s)^2/(1 - s + s^2)) + 1/sqrt(3) atan((2 s - 1)/sqrt(3)).
// The pores close (s = 0) at the finite tau = 2 [I0(s0) - I0(0)], I0(0) = -pi/(6 sqrt 3).
// With pressure, rho = 1/(1 + s^3) turns the ODE into ds/dtau = -(1 + s^3)(2 + p s)/4, so
//   tau = 4 integral_s^s0 ds'/((1 + s'^3)(2 + p s')) = 4 [J(s0) - J(s)],
// and partial fractions (p != 2) 1/((1 + s^3)(2 + p s)) = A/(2 + p s) + (B s^2 + C s + D)/(1 + s^3),
// A = p^3/(p^3 - 8), B = -A/p, C = 2A/p^2, D = -4A/p^3, give
//   J(s) = A [ln(2 + p s)/p - ln(1 + s^3)/(3p) + 2/p^2 I1(s) - 4/p^3 I0(s)],
//   I1(s) = integral s ds/(1 + s^3) = -1/6 ln((1 + s)^2/(1 - s + s^2)) + 1/sqrt(3) atan((2 s - 1)/sqrt(3)).
double ms_I0(double s) {
  return std::log((1 + s) * (1 + s) / (1 - s + s * s)) / 6.0 + std::atan((2 * s - 1) / std::sqrt(3.0)) / std::sqrt(3.0);
}
double ms_I1(double s) {
  return -std::log((1 + s) * (1 + s) / (1 - s + s * s)) / 6.0 + std::atan((2 * s - 1) / std::sqrt(3.0)) / std::sqrt(3.0);
}
double ms_J(double s, double p) {
  const double A = p * p * p / (p * p * p - 8.0);
  return A * (std::log(2 + p * s) / p - std::log(1 + s * s * s) / (3 * p) + 2 / (p * p) * ms_I1(s) -
              4 / (p * p * p) * ms_I0(s));
}
double ms_s(double rho) { return std::cbrt((1.0 - rho) / rho); }
// Dimensionless time for MS to take a cell from rho0 to rho1 at reduced pressure p.
double ms_tau(double rho0, double rho1, double p) {
  const double s0 = ms_s(rho0), s1 = ms_s(rho1);
  return p == 0.0 ? 2.0 * (ms_I0(s0) - ms_I0(s1)) : 4.0 * (ms_J(s0, p) - ms_J(s1, p));
}

// Advance a state over [0, t] at constant T and P in n equal steps.
DensificationState advanced(const DensificationModel& m, DensificationState s, double T, double P, double t,
                            int n = 1) {
  for (int k = 0; k < n; ++k) m.advance(s, T, T, P, P, t / n);
  return s;
}
}  // namespace

// ---- Pokluda ----------------------------------------------------------------------------------

TEST(Pokluda, MatchesTheIntegrationTabulatedInPhysicsMd) {
  // physics.md 2.2 (RK4 from theta^2 = tau at tau = 1e-6): tau, theta, x/a0, dL/L0, rho/rho0 (0: not given).
  struct Row { double tau, theta, x, dl, rho_ratio; };
  const Row table[] = {{0.01, 0.100, 0.100, 0.005, 1.015}, {0.05, 0.223, 0.221, 0.025, 1.077},
                       {0.10, 0.314, 0.309, 0.048, 1.160}, {0.20, 0.440, 0.427, 0.093, 1.34},
                       {0.30, 0.534, 0.511, 0.135, 1.55},  {0.50, 0.677, 0.633, 0.211, 2.04},
                       {1.0, 0.914, 0.820, 0.368, 0.0},    {2.0, 1.180, 1.008, 0.584, 0.0},
                       {5.0, 1.467, 1.194, 0.875, 0.0}};
  // Within 1 %, or within half a unit of the table's last printed digit where that is larger: dL/L0 at
  // tau = 0.01 and 0.05 is printed as 0.005 and 0.025, i.e. +-0.0005 = 10 % and 2 %.
  const auto tol = [](double v, double half_unit) { return std::max(0.01 * std::abs(v), half_unit); };
  const PokludaNeckGrowth p;
  const double rho0 = 1e-3;  // far from the density cap, so rho/rho0 is the geometric ratio
  for (const Row& r : table) {
    const NeckState s = p.state(r.tau, rho0);
    EXPECT_NEAR(p.angle(r.tau), r.theta, tol(r.theta, 5e-4)) << "tau " << r.tau;
    EXPECT_NEAR(s.neck_ratio, r.x, tol(r.x, 5e-4)) << "tau " << r.tau;
    EXPECT_NEAR(s.shrinkage, r.dl, tol(r.dl, 5e-4)) << "tau " << r.tau;
    if (r.rho_ratio > 0.0) {
      EXPECT_NEAR(s.density / rho0, r.rho_ratio, tol(r.rho_ratio, 5e-4)) << "tau " << r.tau;
    }
  }
}

TEST(Pokluda, SmallAngleLimitIsThetaSquaredEqualsTau) {
  // Near contact 1/(dtheta/dtau) = 2 theta (1 + theta^2/3 + ...), so tau = theta^2 + theta^4/6 + ... and
  // theta^2/tau = 1 - tau/6 + c tau^2 with |c| ~ 0.0097 (next term of the series): bound it by tau^2/50.
  const PokludaNeckGrowth p;
  for (double tau : {1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 3e-2}) {
    const double th = p.angle(tau);
    EXPECT_NEAR(th * th / tau, 1.0 - tau / 6.0, tau * tau / 50.0 + 1e-13) << "tau " << tau;
    // The neck x/a0 = (a/a0) sin(theta) -> theta: (x/a0)^2 -> tau, 2/3 of Frenkel's 3/2 tau.
    const double x = p.state(tau, 0.64).neck_ratio;
    EXPECT_NEAR(x * x / tau, 1.0, tau) << "tau " << tau;
    // dL/L0 = 1 - (a/a0) cos(theta) -> theta^2/2 = tau/2.
    EXPECT_NEAR(p.state(tau, 0.64).shrinkage / (tau / 2.0), 1.0, tau) << "tau " << tau;
  }
}

TEST(Pokluda, AngleSolvesItsOdeOverTheWholeCoalescence) {
  // Central difference of theta(tau) against the right-hand side of physics.md 2.2; the difference error is
  // (h^2/6) theta'''/theta' ~ 1e-8 at h = 1e-4 tau.
  const PokludaNeckGrowth p;
  for (double tau : {1e-3, 0.01, 0.1, 0.3, 1.0, 2.0, 5.0, 10.0, 20.0}) {
    const double h = 1e-4 * tau;
    const double fd = (p.angle(tau + h) - p.angle(tau - h)) / (2.0 * h);
    EXPECT_NEAR(fd / pokluda_rhs(p.angle(tau)), 1.0, 1e-6) << "tau " << tau;
  }
}

TEST(Pokluda, EndsAsOneSphereAndDensityIsBoundedAndMonotone) {
  const PokludaNeckGrowth p;
  // theta -> pi/2 with pi/2 - theta ~ exp(-2^(-4/3) tau); the pair becomes one sphere of radius 2^(1/3) a0.
  EXPECT_NEAR(p.angle(80.0), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(p.state(80.0, 0.64).neck_ratio, std::cbrt(2.0), 1e-12);
  EXPECT_EQ(p.state(80.0, 0.64).density, 1.0);
  EXPECT_NEAR(p.state(80.0, 0.64).shrinkage, 1.0 - std::cbrt(0.64), 1e-15);
  EXPECT_EQ(p.state(0.0, 0.64).density, 0.64);
  EXPECT_EQ(p.state(0.0, 0.64).neck_ratio, 0.0);
  double last = 0.0, last_x = -1.0;
  for (double tau = 0.0; tau < 3.0; tau += 0.005) {
    const NeckState s = p.state(tau, 0.55);
    EXPECT_GE(s.density, last);
    EXPECT_LE(s.density, 1.0);
    EXPECT_GT(s.neck_ratio, last_x);
    last = s.density;
    last_x = s.neck_ratio;
  }
}

TEST(NeckGrowthModels, DensityRateAndClockInvertTheTauMapping) {
  const FrenkelNeckGrowth frenkel;
  const PokludaNeckGrowth pokluda;
  for (const NeckGrowthModel* m : {static_cast<const NeckGrowthModel*>(&frenkel),
                                   static_cast<const NeckGrowthModel*>(&pokluda)}) {
    for (double rho : {0.641, 0.66, 0.70, 0.80, 0.90, 0.99}) {
      const double tau = m->clock_at_density(rho, 0.64);
      EXPECT_NEAR(m->state(tau, 0.64).density, rho, 1e-12) << m->name() << " rho " << rho;
      // d rho/d tau by a central difference (error ~h^2 rho''' / 6 < 1e-9 relative at h = 1e-5 tau)
      const double h = 1e-5 * tau;
      const double fd = (m->state(tau + h, 0.64).density - m->state(tau - h, 0.64).density) / (2.0 * h);
      EXPECT_NEAR(m->density_rate_at(rho, 0.64) / fd, 1.0, 1e-6) << m->name() << " rho " << rho;
    }
    // At contact both are the centre-approach law rho = rho0 (1 + 3 dL/L0): Frenkel dL/L0 = 3/4 tau gives
    // 9/4 rho0, Pokluda dL/L0 = tau/2 gives 3/2 rho0.
    EXPECT_NEAR(m->density_rate_at(0.64, 0.64), (m == &frenkel ? 2.25 : 1.5) * 0.64, 1e-12) << m->name();
    EXPECT_EQ(m->clock_at_density(0.64, 0.64), 0.0);
  }
  // Frenkel's inverse in closed form: tau = (1 - (rho0/rho)^(1/3)) / (3/4).
  EXPECT_NEAR(frenkel.clock_at_density(0.70, 0.64), (1.0 - std::cbrt(0.64 / 0.70)) / 0.75, 1e-15);
}

TEST(NeckGrowthRegistry, KnowsPokluda) {
  EXPECT_EQ(make_neck_growth_model("pokluda")->name(), "pokluda");
  const auto names = neck_growth_models();
  EXPECT_NE(std::find(names.begin(), names.end(), "frenkel"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "pokluda"), names.end());
}

// ---- Mackenzie-Shuttleworth -------------------------------------------------------------------

TEST(MackenzieShuttleworth, RateIsTheHollowSphereLawAboveTheSwitch) {
  const DensificationModel m = pokluda_ms();
  const double T = 463.15;
  for (double rho : {0.90, 0.95, 0.99})
    for (double P : {0.0, 1e3, 1e5}) {
      const double n = 1.0 / (4.0 / 3.0 * std::numbers::pi * kA0 * kA0 * kA0);
      const double r = std::cbrt(3.0 * (1.0 - rho) / (4.0 * std::numbers::pi * n * rho));
      const double expected = 3.0 / (4.0 * eta(T)) * (1.0 - rho) * (P + 2.0 * gamma_at(T) / r);
      EXPECT_NEAR(m.rate(rho, 0.64, T, P) / expected, 1.0, 1e-12) << rho << " " << P;
    }
  EXPECT_EQ(m.rate(1.0, 0.64, T, 1e5), 0.0);
}

TEST(MackenzieShuttleworth, FreeSinteringAtConstantTemperatureMatchesTheClosedForm) {
  const DensificationModel m = pokluda_ms();
  const double T = 453.15, t_scale = eta(T) * kA0 / gamma_at(T);  // t = tau eta a0 / gamma
  const DensificationState start{0.90, 0.64};                      // at the switch: MS alone from here
  for (double target : {0.95, 0.99, 0.999}) {
    const double t = ms_tau(0.90, target, 0.0) * t_scale;
    for (int n : {1, 100}) {
      const DensificationState s = advanced(m, start, T, 0.0, t, n);
      EXPECT_NEAR((1.0 - s.density) / (1.0 - target), 1.0, 0.01) << target << " in " << n << " steps";
    }
  }
  // The pores close in the finite time 2 [I0(s0) - I0(0)]: just before it the cell is porous, after it dense.
  const double t_close = ms_tau(0.90, 1.0, 0.0) * t_scale;
  EXPECT_NEAR(2.0 * (ms_I0(ms_s(0.90)) - (-std::numbers::pi / (6.0 * std::sqrt(3.0)))) * t_scale, t_close, 1e-12);
  EXPECT_LT(advanced(m, start, T, 0.0, 0.99 * t_close).density, 1.0);
  EXPECT_EQ(advanced(m, start, T, 0.0, 1.01 * t_close).density, 1.0);
}

TEST(MackenzieShuttleworth, WithAppliedPressureAtConstantTemperatureMatchesTheClosedForm) {
  const DensificationModel m = pokluda_ms();
  const double T = 453.15, t_scale = eta(T) * kA0 / gamma_at(T);
  const DensificationState start{0.92, 0.92};
  // P = 1, 10, 100 kPa and 10 MPa: reduced pressures p = P a0 / gamma = 1.4 ... 1.4e4 (the closed form needs p != 2).
  for (double P : {1e3, 1e4, 1e5, 1e7}) {
    const double p = P * kA0 / gamma_at(T);
    for (double target : {0.95, 0.99, 0.9999}) {
      const double t = ms_tau(0.92, target, p) * t_scale;
      for (int n : {1, 100}) {
        const DensificationState s = advanced(m, start, T, P, t, n);
        EXPECT_NEAR((1.0 - s.density) / (1.0 - target), 1.0, 0.01) << P << " Pa to " << target << ", " << n;
      }
    }
  }
}

// ---- The switch and the neck stage ------------------------------------------------------------

TEST(Densification, SwitchToClosedPoresIsContinuousInDensityRate) {
  const DensificationModel m = pokluda_ms();  // blend over [0.88, 0.90]
  const double T = 473.15, eps = 1e-9;
  for (double P : {0.0, 8.9e3})
    for (double edge : {0.88, 0.90}) {
      const double below = m.rate(edge - eps, 0.64, T, P), above = m.rate(edge + eps, 0.64, T, P);
      // continuous: the jump over 2 eps is of order eps times the slope (the slope is O(10) rate per unit rho)
      EXPECT_NEAR(above / below, 1.0, 1e-6) << "P " << P << " at " << edge;
    }
  EXPECT_EQ(m.closed_pore_weight(0.88), 0.0);
  EXPECT_EQ(m.closed_pore_weight(0.90), 1.0);
  EXPECT_NEAR(m.closed_pore_weight(0.89), 0.5, 1e-12);
  // A hard switch (width 0) keeps density continuous but the rate jumps: Pokluda's free rate at 0.90 (from
  // 0.64) is about 4 times Mackenzie-Shuttleworth's 3/2 (0.1)^(2/3) 0.9^(1/3) = 0.312.
  const DensificationModel hard = pokluda_ms({0.90, 0.0, 1.0});
  EXPECT_NEAR(hard.reduced_rate(0.90 + eps, 0.64, 0.0), 1.5 * std::cbrt(0.01 * 0.9), 1e-6);
  EXPECT_GT(hard.reduced_rate(0.90 - eps, 0.64, 0.0), 3.0 * hard.reduced_rate(0.90 + eps, 0.64, 0.0));
}

TEST(Densification, NeckStageWithoutPressureIsTheOneClockLawOverAnyRamp) {
  // Without pressure the ODE is autonomous in tau: over any temperature history the density must be the
  // neck model's rho(tau) at tau = integral gamma/(eta a0) dt (the single-clock reduction).
  const SinteringClock clock(ps_wlf(), SurfaceTension{}, kA0);
  for (const char* name : {"frenkel", "pokluda"}) {
    const std::shared_ptr<const NeckGrowthModel> neck = make_neck_growth_model(name);
    const DensificationModel m(neck, ps_wlf(), SurfaceTension{}, kA0);
    DensificationState s{0.64, 0.64};
    double tau = 0.0;
    // heat 400 -> 455 K in 8 s, cool back in 12 s, in steps of 0.5 s
    const auto T = [](double t) { return t < 8.0 ? 400.0 + 55.0 * t / 8.0 : 455.0 - 55.0 * (t - 8.0) / 12.0; };
    for (double t = 0.0; t < 20.0 - 1e-9; t += 0.5) {
      tau += clock.increment(T(t), T(t + 0.5), 0.5);
      m.advance(s, T(t), T(t + 0.5), 0.0, 0.0, 0.5);
    }
    const double expected = neck->state(tau, 0.64).density;
    ASSERT_GT(expected, 0.66) << name;
    ASSERT_LT(expected, 0.88) << name;  // below the blend
    EXPECT_NEAR(s.density / expected, 1.0, 1e-9) << name;
    EXPECT_NEAR(m.neck_ratio(s) / neck->state(tau, 0.64).neck_ratio, 1.0, 1e-6) << name;
  }
}

TEST(Densification, PressureAddsToTheSinteringStressInTheNeckStage) {
  // Skorohod-Olevsky (physics.md 3.2): drho/dt ~ P + sigma_s with sigma_s = 3 gamma rho^2 / a0.
  const DensificationModel m = pokluda_ms();
  const double T = 463.15;
  for (double rho : {0.64, 0.70, 0.80})
    for (double P : {1e3, 8.87e3, 5e4}) {
      const double sigma_s = 3.0 * gamma_at(T) * rho * rho / kA0;
      EXPECT_NEAR(m.rate(rho, 0.64, T, P) / m.rate(rho, 0.64, T, 0.0), 1.0 + P / sigma_s, 1e-12);
    }
}

TEST(Densification, AnyStepGivesTheSameResult) {
  // A 30 s ramp 430 -> 470 K under 2 kPa from 0.64 through the switch to near full density, in 1 step and in
  // 3000: the local error is controlled to 1e-10 (relative, in (1 - rho)^(1/3)), so the two agree far below 1e-8.
  const DensificationModel m = pokluda_ms();
  DensificationState one{0.64, 0.64}, many{0.64, 0.64};
  m.advance(one, 430.0, 470.0, 2e3, 2e3, 30.0);
  for (int k = 0; k < 3000; ++k) {
    const double T0 = 430.0 + 40.0 * k / 3000.0, T1 = 430.0 + 40.0 * (k + 1) / 3000.0;
    const double before = many.density;
    m.advance(many, T0, T1, 2e3, 2e3, 0.01);
    EXPECT_GE(many.density, before);
  }
  EXPECT_GT(one.density, 0.95);
  EXPECT_LT(one.density, 1.0);
  EXPECT_NEAR(one.density, many.density, 1e-8);
}

TEST(Densification, HistoryAdvanceEqualsIntervalByInterval) {
  // A lamp cycle sampled every 0.05 s (heat 400 -> 470 K in 20 s, cool to 420 K in 20 s) under a pressure
  // rising 0 -> 4 kPa: one call over the samples and 800 calls, one per interval, agree to the integrator's
  // tolerance.
  const DensificationModel m = pokluda_ms();
  std::vector<double> t, T, P;
  for (int k = 0; k <= 800; ++k) {
    t.push_back(0.05 * k);
    T.push_back(k <= 400 ? 400.0 + 70.0 * k / 400.0 : 470.0 - 50.0 * (k - 400) / 400.0);
    P.push_back(4e3 * k / 800.0);
  }
  DensificationState whole{0.64, 0.64}, parts{0.64, 0.64};
  const int steps = m.advance(whole, t, T, P);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) m.advance(parts, T[k], T[k + 1], P[k], P[k + 1], t[k + 1] - t[k]);
  EXPECT_GT(whole.density, 0.9);
  EXPECT_LT(whole.density, 1.0);
  EXPECT_NEAR(whole.density, parts.density, 1e-8);
  EXPECT_LT(steps, 800);
  // Below Tg throughout: nothing changes, at no cost.
  DensificationState cold{0.64, 0.64};
  EXPECT_EQ(m.advance(cold, t, std::vector<double>(t.size(), 350.0), P), 0);
  EXPECT_EQ(cold.density, 0.64);
  EXPECT_THROW(m.advance(cold, t, T, std::vector<double>(3, 0.0)), std::invalid_argument);
}

TEST(Densification, AHistoryThatStartsAndEndsColdIsNotSteppedOver) {
  // A window-side cell: deposited cold (298 K), heated to 440 K for 11.5 s, back below Tg long before the
  // 80 s history ends. Dormand-Prince's first trial step over the whole history puts its stages at 0, 16, 24,
  // 64, 71 and 80 s, all below Tg, where the rate is exactly zero: unless only the flowing runs are integrated,
  // the step is accepted with zero error and the exposure is skipped. The whole-history advance must equal the
  // interval-by-interval one (each ramp its own integration) to the integrator's tolerance, and densify.
  const DensificationModel m = pokluda_ms();
  // The integrator holds each step to 1e-10 relative in u = (1 - rho)^(1/3); a step temperature puts kinks in
  // the interpolated history that its error estimate sees only in part, so the two ways of integrating may
  // differ by up to ~1,000 steps of it: 1e-7 in density (the old code missed by the whole exposure, 0.036).
  constexpr double kAcrossKinks = 1e-7;
  std::vector<double> t, T, P;
  for (int k = 0; k <= 800; ++k) {
    t.push_back(0.1 * k);
    T.push_back(k >= 5 && k <= 120 ? 440.0 : 298.15);
    P.push_back(0.0);
  }
  DensificationState whole{0.5653, 0.5653}, parts{0.5653, 0.5653};
  m.advance(whole, t, T, P);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) m.advance(parts, T[k], T[k + 1], 0.0, 0.0, t[k + 1] - t[k]);
  EXPECT_GT(parts.density, 0.5653 + 0.02);
  EXPECT_NEAR(whole.density, parts.density, kAcrossKinks);
  // Two exposures in one history (a cell heated again, as by the next layer's lamp): both count.
  std::vector<double> T2 = T;
  for (int k = 500; k <= 615; ++k) T2[static_cast<std::size_t>(k)] = 440.0;
  DensificationState twice{0.5653, 0.5653}, twice_parts{0.5653, 0.5653};
  m.advance(twice, t, T2, P);
  for (std::size_t k = 0; k + 1 < t.size(); ++k)
    m.advance(twice_parts, T2[k], T2[k + 1], 0.0, 0.0, t[k + 1] - t[k]);
  EXPECT_GT(twice_parts.density, parts.density + 0.01);
  EXPECT_LT(twice_parts.density, 0.95);  // still in the neck stage: the two exposures are told apart
  EXPECT_NEAR(twice.density, twice_parts.density, kAcrossKinks);
}

TEST(Densification, AFastExposureIsNotSteppedPastTheNetworksArrest) {
  // A crosslinked window-side cell of the layer-count regression (tests/regression/layers_20.toml, layer 2):
  // deposited at 298 K, 516 K at the lamp's end, above Tg to the end; the knots are its history's samples.
  // It reaches its arrest within seconds. The first trial step, over the whole 80 s, puts its stages either
  // past the arrest or, undershooting, at the initial packing, where the rate is zero either way: the step is
  // accepted with zero error and no change. The whole-history advance must reach the network's density limit
  // as the interval-by-interval one does.
  DensificationParameters np;
  np.network_strain_limit = 0.0743;
  const DensificationModel m = pokluda_ms(np);
  const std::vector<double> kt = {0, 0.1, 0.3, 5, 10, 15, 20, 25, 30, 40, 50, 60, 70, 80};
  const std::vector<double> kT = {298.15, 355.3, 371.5, 437.2, 469.4, 494.6, 516.0,
                                  452.9,  437.3, 418.2, 404.5, 393.3, 383.4, 374.4};
  std::vector<double> t, T, P;
  for (int k = 0; k <= 800; ++k) {
    const double at = 0.1 * k;
    std::size_t j = 0;
    while (j + 2 < kt.size() && kt[j + 1] < at) ++j;
    t.push_back(at);
    T.push_back(kT[j] + (kT[j + 1] - kT[j]) * (at - kt[j]) / (kt[j + 1] - kt[j]));
    P.push_back(0.0);
  }
  DensificationState whole{0.5653, 0.5653}, parts{0.5653, 0.5653};
  m.advance(whole, t, T, P);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) m.advance(parts, T[k], T[k + 1], 0.0, 0.0, t[k + 1] - t[k]);
  const double limit = m.network_density_limit(0.5653);
  EXPECT_NEAR(parts.density, limit, 1e-6);
  EXPECT_NEAR(whole.density, limit, 1e-6);  // the arrest counts from 1e-9 of its strain
}

// ---- Extremes ---------------------------------------------------------------------------------

TEST(DensificationExtremes, FarBelowTgNothingChanges) {
  const DensificationModel m = pokluda_ms();
  for (double P : {0.0, 1e6, 1e9}) {
    DensificationState s{0.64, 0.64};
    EXPECT_EQ(m.advance(s, 298.15, 360.0, P, P, 1e6), 0);
    EXPECT_EQ(s.density, 0.64);
    EXPECT_EQ(m.rate(0.64, 0.64, 300.0, P), 0.0);
  }
}

TEST(DensificationExtremes, FarAboveTgFastButBoundedAtOne) {
  // 300 C: eta ~ 180 Pa s, gamma/(eta a0) ~ 3 /s. MS closes pores in finite time, so the cell becomes dense.
  const DensificationModel m = pokluda_ms();
  DensificationState s{0.64, 0.64};
  m.advance(s, 573.15, 573.15, 0.0, 0.0, 3600.0);
  EXPECT_EQ(s.density, 1.0);
  DensificationState t{0.64, 0.64};
  double last = t.density;
  for (int k = 0; k < 400; ++k) {
    m.advance(t, 573.15, 573.15, 0.0, 0.0, 0.01);
    EXPECT_GE(t.density, last);
    EXPECT_LE(t.density, 1.0);
    last = t.density;
  }
  EXPECT_EQ(t.density, 1.0);
  // Once dense, nothing more happens.
  EXPECT_EQ(m.advance(t, 573.15, 573.15, 1e5, 1e5, 10.0), 0);
  EXPECT_EQ(t.density, 1.0);
}

TEST(DensificationExtremes, HugePressureClosesPoresInFewSteps) {
  // 1 GPa at 200 C: in MS the porosity decays as exp(-3/4 P t / eta) = exp(-6.8e4 t/s), so after 1 s the
  // cell is dense to rounding. The integrator must get there in a bounded number of steps (the stiff
  // transient ends at rho = 1), from one step of any length.
  const DensificationModel m = pokluda_ms();
  for (double dt : {1e-6, 1.0, 1e4}) {
    DensificationState s{0.64, 0.64};
    const int steps = m.advance(s, 473.15, 473.15, 1e9, 1e9, dt);
    EXPECT_LE(s.density, 1.0);
    EXPECT_GT(s.density, 0.64);
    EXPECT_LT(steps, 1000) << dt;
    if (dt >= 1.0) {
      EXPECT_EQ(s.density, 1.0) << dt;
    }
  }
  DensificationState s{0.64, 0.64};
  EXPECT_THROW(m.advance(s, 473.15, 473.15, -1.0, 0.0, 1.0), std::invalid_argument);
}

TEST(DensificationExtremes, ZeroTimeChangesNothing) {
  const DensificationModel m = pokluda_ms();
  DensificationState s{0.71, 0.64};
  EXPECT_EQ(m.advance(s, 573.15, 573.15, 1e9, 1e9, 0.0), 0);
  EXPECT_EQ(s.density, 0.71);
  EXPECT_EQ(s.initial_density, 0.64);
}

// ---- In the pipeline ----------------------------------------------------------------------------

namespace {
const std::string kScene = std::string(SINTER_SOURCE_DIR) + "/cases/paper_ss_ground.toml";

sinter::coupling::BuildState run(std::vector<std::string> extra) {
  std::vector<std::string> o = {"build.layers=1",          "build.cells_per_layer=6",   "apparatus.window.cells=12",
                                "apparatus.substrate.cells=4", "thermal.history_interval=0.1",
                                "build.initial_temperature=400", "sintering.model=\"pokluda\""};
  o.insert(o.end(), extra.begin(), extra.end());
  const auto scene = sinter::app::load_scene(kScene, o);
  sinter::coupling::Build build(scene.scene, scene.materials);
  auto state = build.initial_state();
  sinter::coupling::BuildObserver none;
  build.run(state, none);
  return state;
}

void expect_conserved_and_bounded(const sinter::coupling::BuildState& s) {
  const auto& c = s.cells;
  for (const auto& l : s.layers) {
    // The solid kept plus the solid thermal degradation took (which leaves as gas) is the compressed solid.
    double solid = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c.layer[i] == l.index) {
        solid += c.packing[i] * c.thickness[i] / (1.0 - c.degraded[i]);
        EXPECT_GE(c.packing[i] / (1.0 - c.degraded[i]), c.initial_packing[i]);  // the skeleton densifies
        EXPECT_LE(c.packing[i], 1.0);
      }
    EXPECT_NEAR(solid / (l.packing_compressed * 500e-6), 1.0, 1e-12) << "layer " << l.index;
  }
}
}  // namespace

TEST(PokludaPipeline, RegisteredBesideFrenkelWhichStaysTheDefault) {
  const auto models = sinter::coupling::registry_models("sintering");
  ASSERT_GE(models.size(), 3u);
  EXPECT_EQ(models[0].name, "frenkel");
  EXPECT_EQ(models[1].name, "pokluda");
  EXPECT_EQ(models[2].name, "hopper");
  for (const auto& t : sinter::coupling::scene_schema().tables)
    if (t.path == "sintering") {
      EXPECT_EQ(t.default_model, "frenkel");
    }
}

TEST(PokludaPipeline, ConservesSolidVolumeAndDensifiesMoreUnderPressure) {
  double last = 0.0;
  for (double P : {0.0, 2e3, 2e4}) {
    const auto s = run({"build.layers=2", "sintering.pressure.mode=\"load\"",
                        "sintering.pressure.value=" + std::to_string(P)});
    expect_conserved_and_bounded(s);
    const double rho = sinter::coupling::density_stats(s.cells, 1, 2).mean;
    EXPECT_GT(rho, last) << P << " Pa";
    last = rho;
  }
  EXPECT_GT(last, 0.64);
}

TEST(PokludaPipeline, SingleCellLayerAndHugePressureBehave) {
  const auto s = run({"build.cells_per_layer=1", "sintering.pressure.mode=\"load\"", "sintering.pressure.value=1e9"});
  expect_conserved_and_bounded(s);
  ASSERT_EQ(s.layers.size(), 1u);
  EXPECT_GT(s.layers[0].density_mean, s.layers[0].packing_compressed);
}

// ---- Pressure programs and loading modes ---------------------------------------------------------

TEST(DensificationLoading, DieAndFreeSidesScaleTheLoadTermOnly) {
  // Skorohod-Olevsky closed forms (physics.md 3.2): the load term of a uniaxial P is rho (die) or 1/3
  // (free sides) of the hydrostatic one; without load all three are the same.
  DensificationParameters die, free_sides;
  die.loading = Loading::Die;
  free_sides.loading = Loading::FreeSides;
  const DensificationModel h = pokluda_ms(), d = pokluda_ms(die), f = pokluda_ms(free_sides);
  for (double rho : {0.66, 0.80, 0.95}) {
    const double free_rate = h.reduced_rate(rho, 0.64, 0.0);
    EXPECT_EQ(d.reduced_rate(rho, 0.64, 0.0), free_rate);
    EXPECT_EQ(f.reduced_rate(rho, 0.64, 0.0), free_rate);
    const double p = 5.0;
    const double load_h = h.reduced_rate(rho, 0.64, p) - free_rate;
    EXPECT_NEAR((d.reduced_rate(rho, 0.64, p) - free_rate) / load_h, rho, 1e-12) << rho;
    EXPECT_NEAR((f.reduced_rate(rho, 0.64, p) - free_rate) / load_h, 1.0 / 3.0, 1e-12) << rho;
  }
}

TEST(DensificationNetwork, CrosslinkedNetworkArrestsShrinkageAtItsStrainLimit) {
  // With e_max = 3 %, rho can approach but never pass rho0/(1 - e_max)^3 = 0.7035 (from 0.64), however
  // hot, long or pressed; the approach is exponential: the remaining strain decays like exp(-k t).
  DensificationParameters p;
  p.network_strain_limit = 0.03;
  const DensificationModel m = pokluda_ms(p);
  const double limit = 0.64 / std::pow(1.0 - 0.03, 3);
  for (double P : {0.0, 1e4, 1e7}) {
    DensificationState s{0.64, 0.64};
    m.advance(s, 523.15, 523.15, P, P, 3600.0);
    EXPECT_LE(s.density, limit) << P;
    EXPECT_NEAR(s.density, limit, 1e-6) << P;
  }
  // Early on it is the linear melt (factor 1 - e/e_max ~ 1).
  EXPECT_NEAR(m.reduced_rate(0.6401, 0.64, 0.0) / pokluda_ms().reduced_rate(0.6401, 0.64, 0.0), 1.0, 2e-3);
  EXPECT_EQ(m.reduced_rate(limit, 0.64, 1e3), 0.0);
}

TEST(DensificationNetwork, ARubberyNetworkArrestsWhereItsStressBalancesTheDrivingStress) {
  // Kelvin-Voigt: e_max = (3 gamma rho^2/a0 + rho P)/G (die loading). The arrest is the fixed point
  // e = e_max(rho(e)), rho(e) = rho0/(1 - e)^3, solved here by iteration; a long hold ends there to 1e-6,
  // and a held pressure moves it by the law (8.87 kPa strains it (sigma_s + rho P)/sigma_s times further).
  DensificationParameters p;
  p.network_modulus = 1e6;  // e_max from 0.06 % (free) to 3 % (50 kPa)
  p.loading = Loading::Die;
  const DensificationModel m = pokluda_ms(p);
  const SurfaceTension gamma;
  const double T = 523.15, a0 = m.particle_radius(), rho0 = 0.58;
  double last = 0.0;
  for (double P : {0.0, 8870.0, 5e4}) {
    double e = 0.0;
    for (int it = 0; it < 200; ++it) {
      const double rho = rho0 / std::pow(1.0 - e, 3);
      e = (3.0 * gamma(T) * rho * rho / a0 + rho * P) / p.network_modulus;
    }
    const double arrest = rho0 / std::pow(1.0 - e, 3);
    EXPECT_NEAR(m.arrest_strain(arrest, T, P), e, 1e-12) << P;
    DensificationState s{rho0, rho0};
    m.advance(s, T, T, P, P, 3600.0);
    EXPECT_NEAR(s.density, arrest, 1e-6) << P;
    EXPECT_GT(s.density, last + 0.005) << P;  // pressure moves the arrest
    last = s.density;
  }
  // A strain limit and a modulus together are refused.
  p.network_strain_limit = 0.03;
  EXPECT_THROW(pokluda_ms(p), std::invalid_argument);
}

TEST(PokludaPipeline, PressureProgramsOrderTheDensityAndAreReported) {
  // Fixed height (the paper's procedure) < a pressure for half the exposure < the pressure held throughout;
  // hydrostatic > die > free sides at the same platform pressure.
  const auto density = [](const sinter::coupling::BuildState& s) { return s.layers[0].density_mean; };
  const auto fixed = run({});
  const auto half = run({"sintering.pressure.mode=\"load\"", "sintering.pressure.value=[[0, 2e4], [10, 2e4], [10.05, 0]]"});
  const auto full = run({"sintering.pressure.mode=\"load\"", "sintering.pressure.value=2e4"});
  const auto hip = run({"sintering.pressure.mode=\"load\"", "sintering.pressure.value=2e4",
                        "sintering.pressure.loading=\"hydrostatic\""});
  const auto sides = run({"sintering.pressure.mode=\"load\"", "sintering.pressure.value=2e4",
                          "sintering.pressure.loading=\"free_sides\""});
  for (const auto* s : {&fixed, &half, &full, &hip, &sides}) expect_conserved_and_bounded(*s);
  EXPECT_LT(density(fixed), density(half));
  EXPECT_LT(density(half), density(full));
  EXPECT_LT(density(sides), density(full));
  EXPECT_LT(density(full), density(hip));
  EXPECT_EQ(fixed.layers[0].applied_pressure, 0.0);
  EXPECT_EQ(full.layers[0].applied_pressure, 2e4);
  // The stack's shrinkage is what sintering took off the layer thickness (solid volume conserved, but for the
  // fraction thermal degradation took, which leaves the thickness alone).
  for (const auto* s : {&fixed, &full}) {
    const auto& l = s->layers[0];
    const double h = 500e-6 * (1.0 - l.packing_compressed * (1.0 - l.degraded_mass_fraction) / l.density_mean);
    EXPECT_NEAR(l.sintering_shrinkage / h, 1.0, 1e-9);
  }
}

// ---- The oven reference ---------------------------------------------------------------------------

namespace {
// The oven case with the linear (textbook) melt: the shipped case carries the calibrated network arrest.
// degrade = false: without PS's mass-loss law, so the densification law is compared alone.
sinter::coupling::BuildState run_oven(std::vector<std::string> o, bool degrade = false) {
  o.insert(o.begin(), "sintering.network_strain_limit=0");
  auto scene = sinter::app::load_scene(std::string(SINTER_SOURCE_DIR) + "/cases/oven_known_good.toml", o);
  if (!degrade) scene.materials.set("solids.PS.sintering.degradation_pre_exponential", 0.0);
  sinter::coupling::Build build(scene.scene, scene.materials);
  auto state = build.initial_state();
  sinter::coupling::BuildObserver none;
  build.run(state, none);
  return state;
}
}  // namespace

TEST(OvenPipeline, IsothermalHoldUnderLoadIsTheDensificationLawAtConstantTandP) {
  // 420 K for 600 s, no lag, no cooling, 8.87 kPa in a die: the pipeline must give what the law gives
  // when advanced directly at constant T and P (one step; the result does not depend on the step).
  const auto s = run_oven({"thermal.temperature=420", "thermal.hold_time=600", "thermal.cooling_time=0",
                           "build.initial_temperature=420"});
  DensificationParameters die;
  die.loading = Loading::Die;
  // The bed starts at what the weight packed it to (the compaction law, before the hold).
  const double packed = s.layers[0].packing_compressed;
  const DensificationState direct = advanced(pokluda_ms(die), {packed, packed}, 420.0, 8870.0, 600.0);
  ASSERT_GT(direct.density, 0.65);
  ASSERT_LT(direct.density, 0.999);  // (0.97: even 147 C densifies the textbook melt in 10 min)
  EXPECT_NEAR(s.layers[0].density_mean / direct.density, 1.0, 1e-9);
  EXPECT_EQ(s.layers[0].applied_pressure, 8870.0);
}

TEST(OvenPipeline, LaggedPartFollowsTheOvenExponentially) {
  // lag 600 s from 298.15 K towards 473.15 K: after the 1 h hold T = 473.15 - 175 exp(-6).
  const auto s = run_oven({"thermal.lag=600", "thermal.cooling_time=0"});
  EXPECT_NEAR(s.layers[0].max_temperature, 473.15 - 175.0 * std::exp(-6.0), 1e-9);
  // The textbook linear-PS melt densifies the unlagged oven part to full density (physics.md sec. 0)...
  EXPECT_EQ(run_oven({}).layers[0].density_mean, 1.0);
  // ...less what 1 h at 200 C decomposes (Kysel's rate: k = 2.4e-8 1/s, 8.6e-5 of the solid).
  const auto degraded = run_oven({}, true);
  EXPECT_NEAR(degraded.layers[0].degraded_mass_fraction, 8.6e-5, 0.3e-5);
  EXPECT_NEAR(degraded.layers[0].density_mean, 1.0 - degraded.layers[0].degraded_mass_fraction, 1e-12);
}

// ---- Validation: the calibrated cases against the paper's XCT densities ---------------------------

namespace {
sinter::coupling::BuildState run_case(const std::string& name) {
  const auto scene = sinter::app::load_scene(std::string(SINTER_SOURCE_DIR) + "/cases/" + name, {});
  sinter::coupling::Build build(scene.scene, scene.materials);
  auto state = build.initial_state();
  sinter::coupling::BuildObserver none;
  build.run(state, none);
  return state;
}
}  // namespace

TEST(Calibration, ShippedCasesReproduceThePapersDensities) {
  // paper-data.toml [experiment.density]: SS 0.70 (std over slices <= 0.01), RS 0.65 (std 0.007-0.009),
  // oven "known good" 0.70. The crosslinked-network class (cases/paper_{ss,rs}_ground.toml,
  // oven_known_good.toml) was fitted on the oven and SS (scripts/calibrate_sintering.py); RS is its
  // prediction, from RS's deposit (its DEM settling with the flow-energy test's rolling friction) and RS's
  // compaction law. Its residuals are -0.016 (SS: the lamp is at its energy bound), +0.019 (RS) and +0.013
  // (oven): asserted within 0.02, two times the paper's slice-to-slice spread of 0.01.
  const auto ss = run_case("paper_ss_ground.toml");
  const auto rs = run_case("paper_rs_ground.toml");
  const auto oven = run_case("oven_known_good.toml");
  const auto mean = [](const sinter::coupling::BuildState& s) {
    return sinter::coupling::density_stats(s.cells, 1, s.layers_done).mean;
  };
  EXPECT_NEAR(mean(ss), 0.70, 0.02);
  EXPECT_NEAR(mean(rs), 0.65, 0.02);
  // At the network's arrest a layer is its compressed packing over (1 - e_max)^3 whatever the powder, so RS's
  // part is SS's times the ratio of their compressed layers (the first, cold layers aside: within 2e-3).
  EXPECT_NEAR(mean(rs) / mean(ss), rs.layers.front().packing_compressed / ss.layers.front().packing_compressed, 2e-3);
  EXPECT_NEAR(mean(oven), 0.70, 0.02);
  // From the sixth layer on every SS layer is at the network's arrest, the compressed packing over
  // (1 - e_max)^3, to 1e-3 (the arrest is approached exponentially).
  const double arrest = ss.layers.front().packing_compressed / std::pow(1.0 - 0.0743, 3);
  for (const auto& l : ss.layers)
    if (l.index > 5) {
      EXPECT_NEAR(l.density_mean, arrest, 1e-3) << "layer " << l.index;
    }
  // The linear melt with the oven's lag (cases/paper_ss_linear_melt.toml, oven_linear_melt.toml): SS and
  // the oven fitted within 0.005; RS predicted 0.043 too dense (the class's stated miss), within 0.05.
  EXPECT_NEAR(mean(run_case("paper_ss_linear_melt.toml")), 0.70, 0.005);
  EXPECT_NEAR(mean(run_case("oven_linear_melt.toml")), 0.70, 0.005);
  EXPECT_NEAR(mean(run_case("paper_rs_linear_melt.toml")), 0.65, 0.05);
}
