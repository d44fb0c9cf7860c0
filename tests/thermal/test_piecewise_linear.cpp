#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sinter/thermal/piecewise_linear.hpp"

using sinter::thermal::PiecewiseLinear;

namespace {
// y: 1 at x=0, 3 at x=1, 3 at x=3, 0 at x=4; constant beyond the ends.
PiecewiseLinear trapezoid() { return PiecewiseLinear({{0.0, 1.0}, {1.0, 3.0}, {3.0, 3.0}, {4.0, 0.0}}); }
}  // namespace

TEST(PiecewiseLinear, ConstantTable) {
  const PiecewiseLinear c(2.5);
  EXPECT_FALSE(c.empty());
  EXPECT_DOUBLE_EQ(c(-1e3), 2.5);
  EXPECT_DOUBLE_EQ(c(0.0), 2.5);
  EXPECT_DOUBLE_EQ(c(1e6), 2.5);
  EXPECT_NEAR(c.integral(280.0, 350.0), 2.5 * 70.0, 1e-12);
  EXPECT_NEAR(c.integral(350.0, 280.0), -2.5 * 70.0, 1e-12);
}

TEST(PiecewiseLinear, ValuesAndClamping) {
  const auto f = trapezoid();
  EXPECT_DOUBLE_EQ(f(0.0), 1.0);
  EXPECT_DOUBLE_EQ(f(0.5), 2.0);
  EXPECT_DOUBLE_EQ(f(1.0), 3.0);
  EXPECT_DOUBLE_EQ(f(2.0), 3.0);
  EXPECT_DOUBLE_EQ(f(3.5), 1.5);
  EXPECT_DOUBLE_EQ(f(4.0), 0.0);
  EXPECT_DOUBLE_EQ(f(-7.0), 1.0);  // clamped to the first value
  EXPECT_DOUBLE_EQ(f(42.0), 0.0);  // clamped to the last value
  EXPECT_TRUE(std::isnan(f(std::numeric_limits<double>::quiet_NaN())));
}

TEST(PiecewiseLinear, ExactIntegralAgainstHandAreas) {
  const auto f = trapezoid();
  // Trapezoids: [0,1] (1+3)/2 = 2, [1,3] 3*2 = 6, [3,4] (3+0)/2 = 1.5.
  EXPECT_NEAR(f.integral(0.0, 4.0), 9.5, 1e-12);
  // Beyond the ends the table is constant: 1 * 2 below, 0 * 1 above.
  EXPECT_NEAR(f.integral(-2.0, 5.0), 11.5, 1e-12);
  // Partial segments: [0.5,1] (2+3)/2*0.5 = 1.25, [1,3] 6, [3,3.5] (3+1.5)/2*0.5 = 1.125.
  EXPECT_NEAR(f.integral(0.5, 3.5), 8.375, 1e-12);
  EXPECT_NEAR(f.integral(3.5, 0.5), -8.375, 1e-12);
  // Inside one segment: y(0.25) = 1.5, y(0.75) = 2.5 -> 2 * 0.5.
  EXPECT_NEAR(f.integral(0.25, 0.75), 1.0, 1e-12);
  EXPECT_NEAR(f.integral(1.7, 1.7), 0.0, 1e-12);
  // Below the table only: 1 * 3.
  EXPECT_NEAR(f.integral(-4.0, -1.0), 3.0, 1e-12);
}

TEST(PiecewiseLinear, SteepStepIntegral) {
  // c_p-like step 1600 -> 1900 over 4 K: area from 360 to 380 =
  // 1600*10.15 + (1600+1900)/2*4 + 1900*5.85.
  const PiecewiseLinear cp({{370.15, 1600.0}, {374.15, 1900.0}});
  EXPECT_NEAR(cp.integral(360.0, 380.0), 1600.0 * 10.15 + 1750.0 * 4.0 + 1900.0 * 5.85, 1e-8);
  EXPECT_NEAR(cp(372.15), 1750.0, 1e-9);
}

TEST(PiecewiseLinear, RejectsInvalidTables) {
  using Points = std::vector<std::pair<double, double>>;
  EXPECT_THROW(PiecewiseLinear(Points{}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear(Points{{1.0, 0.0}, {1.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear(Points{{2.0, 0.0}, {1.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear(Points{{0.0, std::nan("")}}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(PiecewiseLinear, EmptyTableCannotBeEvaluated) {
  const PiecewiseLinear e;
  EXPECT_TRUE(e.empty());
  EXPECT_THROW((void)e(1.0), std::logic_error);
  EXPECT_THROW((void)e.integral(0.0, 1.0), std::logic_error);
}
