// Sequential random insertion into an annulus and around walls (the printer's fill, issue 5).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sinter/granular/insertion.hpp"

using namespace sinter::granular;

TEST(Insertion, AnnulusHoldsEveryCentreAndItsVolumeSetsThePackingTarget) {
  InsertionRequest r;
  r.region = {{-0.06, -0.06, 0.0}, {0.06, 0.06, 0.02}};
  r.annulus = AnnulusRegion{0.0, 0.0, 0.0325, 0.06};
  r.radius = 2e-3;
  r.packing_fraction = 0.25;
  r.seed = 3;
  const ParticleStore p = insert_random(r);
  double v = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rr = std::hypot(p.x[i], p.y[i]);
    EXPECT_GE(rr, 0.0325 + 2e-3);
    EXPECT_LE(rr, 0.06 - 2e-3);
    v += 4.0 / 3.0 * std::numbers::pi * 8e-9;
  }
  const double annulus = std::numbers::pi * (0.06 * 0.06 - 0.0325 * 0.0325) * 0.02;
  EXPECT_GE(v / annulus, 0.25);
  EXPECT_LT(v / annulus, 0.25 + 4.0 / 3.0 * std::numbers::pi * 8e-9 / annulus * 1.0001);  // stops at the first sphere past it
}

TEST(Insertion, BlockedCandidatesAreNeverPlaced) {
  InsertionRequest r;
  r.region = {{0.0, 0.0, 0.0}, {0.02, 0.02, 0.02}};
  r.radius = 1e-3;
  r.count = 200;
  r.blocked = [](double x, double, double, double rad) { return x - rad < 0.01; };  // a wall at x = 0.01
  const ParticleStore p = insert_random(r);
  ASSERT_EQ(p.size(), 200u);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_GE(p.x[i] - p.radius[i], 0.01);
}

TEST(Insertion, AnnulusOutsideTheBoxIsRefused) {
  InsertionRequest r;
  r.region = {{-0.01, -0.01, 0.0}, {0.01, 0.01, 0.02}};
  r.annulus = AnnulusRegion{0.0, 0.0, 0.005, 0.02};
  r.count = 10;
  EXPECT_THROW(insert_random(r), std::invalid_argument);
}
