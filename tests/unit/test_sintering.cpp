// Sintering kinetics against closed forms: Frenkel's law at constant
// temperature, the WLF form of the PS data, exact clock integration.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "sinter/sintering/neck_growth.hpp"
#include "sinter/sintering/sintering_clock.hpp"

using namespace sinter::sintering;

namespace {
std::shared_ptr<const ViscosityModel> ps_wlf() { return std::make_shared<WLFViscosity>(WLFParameters{}); }
}  // namespace

TEST(Viscosity, WLFMatchesTheReferenceIndependentFormOfThePSData) {
  // physics.md 1.2: log10 aT = -B1 (T - Tr) / ((B2 + Tr)(B2 + T)), T in C, B1 = 651.8653, B2 = -52.237.
  // Our C1 = 4.41, C2 = 147.8 K are that form at Tr = 200 C rounded to 3 digits: agree within 1 %.
  const WLFViscosity eta(WLFParameters{});
  for (double Tc : {130.0, 150.0, 170.0, 200.0, 250.0}) {
    const double B1 = 651.8653, B2 = -52.237, Tr = 200.0;
    const double expected = 1.1e4 * std::pow(10.0, -B1 * (Tc - Tr) / ((B2 + Tr) * (B2 + Tc)));
    EXPECT_NEAR(eta.viscosity(Tc + 273.15) / expected, 1.0, 0.01) << Tc;
  }
}

TEST(Viscosity, NoFlowBelowTheGlassTransition) {
  const WLFViscosity eta(WLFParameters{});
  EXPECT_TRUE(std::isinf(eta.viscosity(373.0)));
  const SinteringClock clock(ps_wlf(), SurfaceTension{}, 40e-6);
  EXPECT_EQ(clock.rate(298.15), 0.0);
  EXPECT_EQ(clock.increment(298.15, 372.0, 100.0), 0.0);
}

TEST(Viscosity, PlateauFloorsTheWLFCurve) {
  // With eta_plateau = 1e5 Pa s the WLF curve (1.1e4 at 200 C) is cut where it falls below 1e5: solve
  // log10(1e5/1.1e4) = -C1 dT/(C2 + dT) for dT = -C2 L/(C1 + L), L = log10(1e5/1.1e4).
  WLFParameters p;
  p.eta_plateau = 1e5;
  const WLFViscosity plain(WLFParameters{}), floored(p);
  const double L = std::log10(1e5 / 1.1e4), T_cross = 473.15 - 147.8 * L / (4.41 + L);
  EXPECT_NEAR(plain.viscosity(T_cross), 1e5, 1e-6);
  EXPECT_EQ(floored.viscosity(T_cross - 5.0), plain.viscosity(T_cross - 5.0));
  EXPECT_EQ(floored.viscosity(T_cross + 5.0), 1e5);
  EXPECT_EQ(floored.viscosity(600.0), 1e5);
  EXPECT_TRUE(std::isinf(floored.viscosity(370.0)));
}

TEST(Viscosity, ArrheniusReferencePoint) {
  const ArrheniusViscosity eta(ArrheniusParameters{});
  EXPECT_DOUBLE_EQ(eta.viscosity(473.15), 1.1e4);
  // E = 128 kJ/mol: a 10 K drop from 200 C raises eta by exp(E/R (1/463.15 - 1/473.15)) = 2.02.
  EXPECT_NEAR(eta.viscosity(463.15) / 1.1e4, std::exp(1.28e5 / 8.314462618 * (1 / 463.15 - 1 / 473.15)), 1e-9);
}

TEST(SinteringClock, IsothermalIncrementIsRateTimesTime) {
  const SinteringClock clock(ps_wlf(), SurfaceTension{}, 40e-6);
  const double T = 453.15, dt = 3.7;
  EXPECT_NEAR(clock.increment(T, T, dt), clock.rate(T) * dt, 1e-14 * clock.rate(T) * dt);
}

TEST(SinteringClock, RampIncrementMatchesFineQuadrature) {
  const SinteringClock clock(ps_wlf(), SurfaceTension{}, 40e-6);
  const double T0 = 420.0, T1 = 480.0, dt = 6.0;
  // Composite Simpson with 20000 intervals as the reference.
  const int n = 20000;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w * clock.rate(T0 + (T1 - T0) * k / n);
  }
  const double reference = sum * dt / n / 3.0;
  EXPECT_NEAR(clock.increment(T0, T1, dt) / reference, 1.0, 1e-9);
}

TEST(Frenkel, ShortTimeLawAtConstantTemperature) {
  // (x/a)^2 = 3 gamma t / (2 eta a), exactly, at constant T.
  const SurfaceTension gamma{};
  const SinteringClock clock(ps_wlf(), gamma, 40e-6);
  const FrenkelNeckGrowth frenkel;
  const double T = 443.15, t = 5.0;
  const double eta = WLFViscosity(WLFParameters{}).viscosity(T);
  const auto s = frenkel.state(clock.increment(T, T, t), 0.64);
  const double expected = 3.0 * gamma(T) * t / (2.0 * eta * 40e-6);
  EXPECT_NEAR(s.neck_ratio * s.neck_ratio / expected, 1.0, 1e-12);
  EXPECT_NEAR(s.shrinkage, 0.5 * s.neck_ratio * s.neck_ratio, 1e-15);
}

TEST(Frenkel, DensityFromIsotropicShrinkageIsBoundedAndMonotone) {
  const FrenkelNeckGrowth f;
  // 0.64 -> 0.70 needs dL/L = 1 - (0.64/0.70)^(1/3) = 2.94 %, i.e. tau = dL/0.75 (physics.md sec. 0).
  const double dl = 1.0 - std::cbrt(0.64 / 0.70);
  EXPECT_NEAR(f.state(dl / 0.75, 0.64).density, 0.70, 1e-12);
  double last = 0.0;
  for (double tau = 0.0; tau < 2.0; tau += 0.01) {
    const double rho = f.state(tau, 0.64).density;
    EXPECT_GE(rho, last);
    EXPECT_LE(rho, 1.0);
    last = rho;
  }
  EXPECT_EQ(f.state(10.0, 0.64).density, 1.0);
  EXPECT_EQ(f.state(0.0, 0.64).density, 0.64);
}

TEST(NeckGrowthRegistry, KnowsFrenkelAndRejectsUnknownNames) {
  EXPECT_EQ(make_neck_growth_model("frenkel")->name(), "frenkel");
  EXPECT_THROW(make_neck_growth_model("nope"), std::invalid_argument);
}
