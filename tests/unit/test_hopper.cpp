// Hopper's exact solution for two coalescing viscous cylinders (physics.md 2.3): our
// HopperNeckGrowth (tabulated, inverted by Newton) against the closed-form time integral
// evaluated independently here with the standard library's elliptic integral.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sinter/sintering/neck_growth.hpp"

using namespace sinter::sintering;

namespace {
// (pi/4) Integral_{nu^2}^{1} dk / (k sqrt(1+k) K(k)), by composite Simpson in two pieces: on
// [nu^2, 1/2] in u = ln k (removes the 1/k), on [1/2, 1] in w with k = 1 - w^2 (removes the
// square-root behaviour of K near k = 1; what is left is a 1/ln(1/w) factor).
template <class F>
double simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}
double exact_tauf(double nu) {
  const double k0 = nu * nu;
  double sum = 0.0;
  if (k0 < 0.5)
    sum += simpson([](double u) { const double k = std::exp(u); return 1.0 / (std::sqrt(1.0 + k) * std::comp_ellint_1(k)); },
                   std::log(k0), std::log(0.5), 20000);
  const double w_max = std::sqrt(1.0 - std::max(k0, 0.5));
  sum += simpson(
      [](double w) {
        if (w == 0.0) return 0.0;
        const double k = 1.0 - w * w;
        return 2.0 * w / (k * std::sqrt(1.0 + k) * std::comp_ellint_1(k));
      },
      0.0, w_max, 200000);
  return std::numbers::pi / 4.0 * sum;
}
}  // namespace

TEST(Hopper, NeckFollowsTheExactSolutionOverTheWholeCoalescence) {
  // The issue asks for 2 %; the independent quadrature above is good to ~1e-6, so assert 1e-5.
  const HopperNeckGrowth h;
  for (double nu : {0.9999, 0.999, 0.99, 0.95, 0.9, 0.8, 0.6, 0.4, 0.2, 0.1, 0.01, 1e-3}) {
    const double tauf = exact_tauf(nu);
    const double tau = std::numbers::sqrt2 * tauf;  // tau = gamma t/(eta a0), R_f = sqrt(2) a0
    const double x_over_rf = (1.0 - nu) / std::sqrt(1.0 + nu * nu);
    const NeckState s = h.state(tau, 1e-3);
    EXPECT_NEAR(s.neck_ratio / (std::numbers::sqrt2 * x_over_rf), 1.0, 1e-5) << "nu " << nu;
    EXPECT_NEAR(HopperNeckGrowth::clock_at_nu(nu) / tau, 1.0, 1e-5) << "nu " << nu;
    const double dl = 1.0 - (1.0 + nu) / std::sqrt(2.0 * (1.0 + nu * nu));
    EXPECT_NEAR(s.shrinkage / dl, 1.0, 1e-5) << "nu " << nu;
  }
}

TEST(Hopper, EarlyNecksGrowAsTauLogTauNotAsSqrtTau) {
  // Near contact K(nu^2) = (1/2) ln(4/v), v = -ln nu ~ sqrt(2) x/R_f, so the time integral is
  // tau_f = 2 sqrt(2) pi E1(L), L = ln(2 sqrt(2) R_f/x), whose expansion
  //   tau_f = pi (x/R_f)/L (1 - 1/L + 2/L^2) + O(6/L^3)
  // gives Eggers, Lister & Stone's (1999) leading order x/R_f ~ (tau_f/pi)|ln tau_f|.
  const HopperNeckGrowth h;
  for (double tauf : {1e-6, 1e-8, 1e-16, 1e-32, 1e-64}) {
    const double x = h.state(std::numbers::sqrt2 * tauf, 1e-3).neck_ratio / std::numbers::sqrt2;  // x/R_f
    const double L = std::log(2.0 * std::numbers::sqrt2 / x);
    const double predicted = std::numbers::pi * x / L * (1.0 - 1.0 / L + 2.0 / (L * L));
    EXPECT_NEAR(predicted / tauf, 1.0, 10.0 / (L * L * L)) << "tau_f " << tauf;
    const double lead = std::abs(std::log(tauf));
    EXPECT_NEAR(x / (tauf / std::numbers::pi * lead), 1.0, 1.5 * std::log(lead) / lead) << "tau_f " << tauf;
  }
}

TEST(Hopper, EndsAsOneCylinderApproachedExponentially) {
  // nu -> 0: d tau_f/d(-ln nu) -> (pi/2)/K(0) = 1, so nu ~ C exp(-tau_f); the pair becomes one
  // cylinder of radius sqrt(2) a0 (area conserved).
  const HopperNeckGrowth h;
  const double t1 = std::numbers::sqrt2 * 10.0, t2 = std::numbers::sqrt2 * 12.0;
  EXPECT_NEAR(std::log(h.nu(t2) / h.nu(t1)) / (-2.0), 1.0, 1e-6);
  const NeckState s = h.state(std::numbers::sqrt2 * 40.0, 1e-3);
  EXPECT_NEAR(s.neck_ratio, std::numbers::sqrt2, 1e-12);
  EXPECT_NEAR(s.shrinkage, 1.0 - 1.0 / std::numbers::sqrt2, 1e-12);
}

TEST(Hopper, DensityRateAndClockInvertTheTauMapping) {
  const HopperNeckGrowth h;
  for (double tau : {1e-3, 0.01, 0.05, 0.1, 0.3}) {
    const double rho = h.state(tau, 0.64).density;
    ASSERT_LT(rho, 1.0);
    EXPECT_NEAR(h.clock_at_density(rho, 0.64) / tau, 1.0, 1e-9) << "tau " << tau;
    const double d = 1e-5 * tau;
    const double fd = (h.state(tau + d, 0.64).density - h.state(tau - d, 0.64).density) / (2.0 * d);
    EXPECT_NEAR(h.density_rate_at(rho, 0.64) / fd, 1.0, 1e-5) << "tau " << tau;
  }
  EXPECT_EQ(h.density_rate_at(0.64, 0.64), 0.0);  // cylinders start without centre approach
  EXPECT_EQ(h.state(1e3, 0.64).density, 1.0);     // bounded at 1
}

TEST(NeckGrowthRegistry, KnowsHopper) { EXPECT_EQ(make_neck_growth_model("hopper")->name(), "hopper"); }
