// LampIrradianceMap: normalisation to the radiated power, exact cell means, hot
// zones that do not stack, and CSV rasters with their diagnostics.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sinter/thermal/lamp_irradiance_map.hpp"

using sinter::thermal::LampHotZone;
using sinter::thermal::LampIrradianceMap;

TEST(LampIrradianceMap, UniformIsPowerOverArea) {
  const auto m = LampIrradianceMap::uniform(0.08, 0.05, 400.0);
  EXPECT_NEAR(m.integral(), 400.0, 1e-12 * 400.0);
  EXPECT_NEAR(m.mean_over(-0.01, 0.01, -0.02, 0.0), 400.0 / (0.08 * 0.05), 1e-9);
  // Half of a cell outside the map receives nothing there.
  EXPECT_NEAR(m.mean_over(0.03, 0.05, 0.0, 0.01), 0.5 * 400.0 / (0.08 * 0.05), 1e-9);
}

// Background b and two zones of area a at ratio r inside a map of area A:
// power = b (A + (r - 1) n a) => b = P / (A + (r - 1) n a). Overlapping zones do
// not stack: two identical zones count once.
TEST(LampIrradianceMap, HotZonesNormaliseAndDoNotStack) {
  const double W = 0.0775, P = 425.0, r = 2.0, a = 0.010 * 0.030;
  const auto two = LampIrradianceMap::analytic(W, W, {{0.0, 0.0, 0.010, 0.030}, {0.020, 0.0, 0.010, 0.030}}, r, P);
  const double b2 = P / (W * W + (r - 1.0) * 2.0 * a);
  EXPECT_NEAR(two.integral(), P, 1e-12 * P);
  EXPECT_NEAR(two.at(0.03, 0.03), b2, 1e-9 * b2);
  EXPECT_NEAR(two.at(0.0, 0.0), r * b2, 1e-9 * b2);
  EXPECT_NEAR(two.peak(), r * b2, 1e-9 * b2);
  const auto same = LampIrradianceMap::analytic(W, W, {{0.0, 0.0, 0.010, 0.030}, {0.0, 0.0, 0.010, 0.030}}, r, P);
  const double b1 = P / (W * W + (r - 1.0) * a);
  EXPECT_NEAR(same.at(0.0, 0.0), r * b1, 1e-9 * b1);
  // Half-overlapping zones: the union is 1.5 zone areas.
  const auto half = LampIrradianceMap::analytic(W, W, {{0.0, 0.0, 0.010, 0.030}, {0.005, 0.0, 0.010, 0.030}}, r, P);
  const double bh = P / (W * W + (r - 1.0) * 1.5 * a);
  EXPECT_NEAR(half.at(0.004, 0.0), r * bh, 1e-9 * bh);
  EXPECT_NEAR(half.integral(), P, 1e-12 * P);
  const auto mild = LampIrradianceMap::analytic(W, W, {{0.0, 0.0, 0.010, 0.030}}, 1.5, P);
  EXPECT_NEAR(mild.peak(), mild.at(0.0, 0.0), 1e-9 * mild.peak());
  EXPECT_NEAR(mild.peak(), 1.5 * mild.at(0.03, 0.03), 1e-9 * mild.peak());
  // A cell straddling a zone edge gets the exact area-weighted mean.
  EXPECT_NEAR(two.mean_over(0.004, 0.006, -0.001, 0.001), 0.5 * (r * b2 + b2), 1e-9 * b2);
}

TEST(LampIrradianceMap, CsvRaster) {
  const auto dir = std::filesystem::temp_directory_path() / "sinter_lamp_map_test";
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.csv";
  std::ofstream(good) << "# 3 x 2 raster, row 0 at the lowest y\n1, 1, 2\n1 1 4   # whitespace works too\n";
  const auto m = LampIrradianceMap::from_csv(good, 0.03, 0.02, 100.0);
  // Pixels 10 x 10 mm; raw sum 10 -> each unit carries 10 W per 1e-4 m^2 = 1e5 W/m^2.
  EXPECT_NEAR(m.integral(), 100.0, 1e-12 * 100.0);
  EXPECT_NEAR(m.at(-0.01, -0.005), 1e5, 1e-6);
  EXPECT_NEAR(m.at(0.01, 0.005), 4e5, 1e-6);
  EXPECT_NEAR(m.mean_over(0.005, 0.015, -0.01, 0.01), 3e5, 1e-6);  // the last column, both rows
  auto message = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    try {
      (void)LampIrradianceMap::from_csv(dir / name, 0.03, 0.02, 100.0);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message("ragged.csv", "1,2,3\n1,2\n").find(":2 has 2 values"), std::string::npos);
  EXPECT_NE(message("bad.csv", "1,x,3\n").find("'x' is not a non-negative number"), std::string::npos);
  EXPECT_NE(message("neg.csv", "1,-2\n").find("'-2'"), std::string::npos);
  EXPECT_NE(message("empty.csv", "# nothing\n").find("has no values"), std::string::npos);
  EXPECT_NE(message("zero.csv", "0,0\n").find("zero everywhere"), std::string::npos);
  EXPECT_THROW((void)LampIrradianceMap::from_csv(dir / "missing.csv", 0.03, 0.02, 1.0), std::runtime_error);
  std::filesystem::remove_all(dir);
}
