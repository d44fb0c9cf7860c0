#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sinter/thermal/effective_conductivity.hpp"

using namespace sinter::thermal;

TEST(EffectiveConductivity, RegistryListsAndBuildsEveryModel) {
  const auto names = effective_conductivity_models();
  ASSERT_EQ(names.size(), 3u);
  for (const char* expected : {"zehner_schlunder", "maxwell_lower", "maxwell_upper"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const auto& n : names) {
    const auto m = make_effective_conductivity(n);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->name(), n);
  }
  EXPECT_THROW(make_effective_conductivity("no_such_model"), std::invalid_argument);
}

TEST(EffectiveConductivity, LimitsAreGasAndSolid) {
  const double pairs[][2] = {{0.15, 0.026}, {1.38, 0.03}, {0.02, 0.1}, {50.0, 0.026}};
  for (const auto& n : effective_conductivity_models()) {
    const auto m = make_effective_conductivity(n);
    for (const auto& p : pairs) {
      const double ks = p[0], kg = p[1];
      EXPECT_NEAR(m->conductivity(ks, kg, 0.0), kg, 1e-9 * kg) << n;
      EXPECT_NEAR(m->conductivity(ks, kg, 1.0), ks, 1e-9 * ks) << n;
    }
  }
}

TEST(EffectiveConductivity, EqualPhasesGiveThatConductivity) {
  // k_s = k_f: every mixing rule must return it at any packing (ZS: k_c = 1).
  for (const auto& n : effective_conductivity_models()) {
    const auto m = make_effective_conductivity(n);
    for (double phi : {0.1, 0.3, 0.5, 0.64, 0.8, 0.97}) {
      EXPECT_NEAR(m->conductivity(0.05, 0.05, phi), 0.05, 1e-12) << n << " phi " << phi;
    }
  }
}

TEST(EffectiveConductivity, ZehnerSchlunderMatchesReferenceTable) {
  // physics.md section 4.3, PS (k_s = 0.15) in air (k_f = 0.026) at 25 C,
  // ZBS column without radiation or flattening (phi_flat = 0).
  const auto zs = make_effective_conductivity("zehner_schlunder");
  EXPECT_NEAR(zs->conductivity(0.15, 0.026, 1.0 - 0.40), 0.072, 0.03 * 0.072);
  EXPECT_NEAR(zs->conductivity(0.15, 0.026, 1.0 - 0.50), 0.061, 0.03 * 0.061);
}

TEST(EffectiveConductivity, ZehnerSchlunderBetweenMaxwellBounds) {
  // ZS is a unit-cell model, not a rigorous bound-respecting one: for
  // k_s/k_f = 5.8 it runs within a few percent of the Maxwell-Eucken lower bound
  // and dips slightly below it (by 1.4 % at phi = 0.3, 0.3 % at phi = 0.4 and 0.7;
  // physics.md 4.3 lists both as 0.072 at psi = 0.4). Allow 2 % below the lower bound.
  const auto zs = make_effective_conductivity("zehner_schlunder");
  const auto lo = make_effective_conductivity("maxwell_lower");
  const auto up = make_effective_conductivity("maxwell_upper");
  for (double phi = 0.3; phi <= 0.7 + 1e-12; phi += 0.05) {
    const double k = zs->conductivity(0.15, 0.026, phi);
    const double kl = lo->conductivity(0.15, 0.026, phi);
    const double ku = up->conductivity(0.15, 0.026, phi);
    EXPECT_LT(kl, ku);
    EXPECT_GE(k, 0.98 * kl) << "phi " << phi;
    EXPECT_LE(k, ku) << "phi " << phi;
  }
  // Strictly inside the bounds at the packings of the reference table.
  for (double phi : {0.5, 0.6}) {
    EXPECT_GT(zs->conductivity(0.15, 0.026, phi), lo->conductivity(0.15, 0.026, phi));
    EXPECT_LT(zs->conductivity(0.15, 0.026, phi), up->conductivity(0.15, 0.026, phi));
  }
}

TEST(EffectiveConductivity, ZehnerSchlunderSmoothAcrossRemovableSingularity) {
  // The closed form has 0/0 at B = k_s/k_f (N = 0); with C = 1.25 and
  // k_s/k_f = 0.15/0.026 this happens at phi/(1-phi) = (kp/1.25)^0.9.
  const double kp = 0.15 / 0.026;
  const double ratio = std::pow(kp / 1.25, 0.9);
  const double phi_star = ratio / (1.0 + ratio);
  const auto zs = make_effective_conductivity("zehner_schlunder");
  const double h = 2e-3;  // spans the series branch |N| < 0.05 and beyond
  double prev = zs->conductivity(0.15, 0.026, phi_star - 20 * h);
  double prev_diff = 0.0;
  for (int i = -19; i <= 20; ++i) {
    const double k = zs->conductivity(0.15, 0.026, phi_star + i * h);
    ASSERT_TRUE(std::isfinite(k));
    const double diff = k - prev;
    EXPECT_GT(diff, 0.0) << i;  // monotone in packing
    if (i > -19) {
      EXPECT_NEAR(diff, prev_diff, 0.02 * std::abs(prev_diff)) << i;  // smooth
    }
    prev = k;
    prev_diff = diff;
  }
  // Also monotone over the whole range, including the blend above 0.95.
  double last = zs->conductivity(0.15, 0.026, 0.0);
  for (int i = 1; i <= 1000; ++i) {
    const double k = zs->conductivity(0.15, 0.026, i / 1000.0);
    EXPECT_GT(k, last) << i;
    last = k;
  }
}

TEST(EffectiveConductivity, RejectsInvalidArguments) {
  for (const auto& n : effective_conductivity_models()) {
    const auto m = make_effective_conductivity(n);
    EXPECT_THROW((void)m->conductivity(0.15, 0.026, -0.1), std::invalid_argument) << n;
    EXPECT_THROW((void)m->conductivity(0.15, 0.026, 1.1), std::invalid_argument) << n;
    EXPECT_THROW((void)m->conductivity(0.0, 0.026, 0.5), std::invalid_argument) << n;
    EXPECT_THROW((void)m->conductivity(0.15, -1.0, 0.5), std::invalid_argument) << n;
    EXPECT_THROW((void)m->conductivity(0.15, 0.026, std::nan("")), std::invalid_argument) << n;
  }
}
