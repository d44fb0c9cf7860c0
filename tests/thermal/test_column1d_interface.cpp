// Column1D: validation, source profile, observer contract, accounting helpers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "column_test_support.hpp"

using namespace thermal_test;

namespace {

std::vector<ColumnCell> small_column() {
  std::vector<ColumnCell> c;
  append(c, {1e-3, 1e-3}, ColumnBody::Window, 1.0);
  append(c, {50e-6, 50e-6, 100e-6}, ColumnBody::Powder, 0.55);
  return c;
}

LampSplit typical_lamp() {
  LampSplit l;
  l.window_reflectance = 0.07;
  l.window_absorbed_fraction = 0.12;
  l.powder_absorptivity = 0.25;
  l.particle_diameter = 80e-6;
  l.extinction_scale = 1.0;
  return l;
}

const FaceExchange kAir{10.0, 0.9, 293.15};

Column1D make(std::vector<ColumnCell> cells, LampSplit lamp = typical_lamp(),
              ColumnMaterials mat = constant_materials(), Column1DOptions opt = {}) {
  return Column1D(std::move(cells), std::move(mat), kAir, kAir, lamp, opt);
}

// A bed model that refuses k_solid above a threshold (to test error propagation
// out of the right-hand side).
class Fragile final : public EffectiveConductivityModel {
public:
  double conductivity(double k_solid, double k_gas, double packing) const override {
    if (k_solid > 0.2) throw std::domain_error("fragile model: k_solid too high");
    return (1.0 - packing) * k_gas + packing * k_solid;
  }
  std::string name() const override { return "fragile"; }
};

}  // namespace

TEST(Column1DInterface, RejectsInvalidCells) {
  const LampSplit powder_lamp;  // no window absorption: valid for powder-only columns
  const auto make_powder = [&](std::vector<ColumnCell> cells) { return make(cells, powder_lamp); };
  EXPECT_THROW(make_powder({}), std::invalid_argument);
  EXPECT_THROW(make_powder({{0.0, ColumnBody::Powder, 0.6}}), std::invalid_argument);
  EXPECT_THROW(make_powder({{-1e-3, ColumnBody::Powder, 0.6}}), std::invalid_argument);
  EXPECT_THROW(make_powder({{std::nan(""), ColumnBody::Powder, 0.6}}), std::invalid_argument);
  EXPECT_THROW(make_powder({{std::numeric_limits<double>::infinity(), ColumnBody::Powder, 0.6}}),
               std::invalid_argument);
  EXPECT_THROW(make_powder({{1e-4, ColumnBody::Powder, 0.0}}), std::invalid_argument);
  EXPECT_THROW(make_powder({{1e-4, ColumnBody::Powder, -0.2}}), std::invalid_argument);
  EXPECT_THROW(make_powder({{1e-4, ColumnBody::Powder, 1.01}}), std::invalid_argument);
  EXPECT_THROW(make_powder({{1e-4, ColumnBody::Powder, std::nan("")}}), std::invalid_argument);
  EXPECT_NO_THROW(make_powder({{1e-4, ColumnBody::Powder, 1.0}}));
  EXPECT_NO_THROW(make_powder({{1e-3, ColumnBody::Window, 1.0}}));  // window only
  // The lamp is below: window cells must come first.
  EXPECT_THROW(make_powder({{1e-4, ColumnBody::Powder, 0.6}, {1e-3, ColumnBody::Window, 1.0}}),
               std::invalid_argument);
  // Window absorption needs window cells.
  EXPECT_THROW(make({{1e-4, ColumnBody::Powder, 0.6}}, typical_lamp()), std::invalid_argument);
}

TEST(Column1DInterface, RejectsInvalidSettings) {
  LampSplit bad = typical_lamp();
  bad.window_reflectance = 0.9;  // 0.9 + 0.12 > 1
  EXPECT_THROW(make(small_column(), bad), std::invalid_argument);
  bad = typical_lamp();
  bad.particle_diameter = 0.0;
  EXPECT_THROW(make(small_column(), bad), std::invalid_argument);

  auto mat = constant_materials();
  mat.bed_conductivity.reset();
  EXPECT_THROW(make(small_column(), typical_lamp(), mat), std::invalid_argument);
  mat = constant_materials();
  mat.window.specific_heat = PiecewiseLinear();
  EXPECT_THROW(make(small_column(), typical_lamp(), mat), std::invalid_argument);

  Column1DOptions opt;
  opt.rtol = 0.0;
  EXPECT_THROW(make(small_column(), typical_lamp(), constant_materials(), opt),
               std::invalid_argument);

  EXPECT_THROW(Column1D(small_column(), constant_materials(), FaceExchange{-1.0, 0.0, 293.15},
                        kAir, typical_lamp()),
               std::invalid_argument);
  EXPECT_THROW(Column1D(small_column(), constant_materials(), kAir,
                        FaceExchange{1.0, 1.5, 293.15}, typical_lamp()),
               std::invalid_argument);
}

TEST(Column1DInterface, RejectsInvalidAdvance) {
  auto col = make(small_column());
  std::vector<double> T(5, 300.0), wrong(4, 300.0);
  EXPECT_THROW(col.advance(wrong, 0.0, 1.0, 1e3, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(col.advance(T, 1.0, 0.5, 1e3, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(col.advance(T, 0.0, 1.0, -1.0, 0.0, {}), std::invalid_argument);
  T[2] = std::nan("");
  EXPECT_THROW(col.advance(T, 0.0, 1.0, 1e3, 0.0, {}), std::invalid_argument);
  EXPECT_THROW((void)col.stored_heat(wrong), std::invalid_argument);
  EXPECT_THROW((void)col.conductivity(5, 300.0), std::out_of_range);
}

TEST(Column1DInterface, SourceProfileIsBeerLambert) {
  // Window 2 x 1 mm; powder 50, 50, 100 um at phi = 0.55 plus an opaque cell.
  auto cells = small_column();
  cells.push_back({20e-6, ColumnBody::Powder, 1.0});
  const auto lamp = typical_lamp();
  const auto col = make(cells, lamp);
  const auto s = col.source_profile();
  ASSERT_EQ(s.size(), cells.size());
  // Window: 0.12 spread over 2 mm.
  EXPECT_NEAR(s[0], 0.12 / 2e-3, 1e-12 * s[0]);
  EXPECT_NEAR(s[1], 0.12 / 2e-3, 1e-12 * s[1]);
  // Powder: 0.25 * (1 - 0.07 - 0.12) * (exp(-beta z_in) - exp(-beta z_out)) / dz,
  // beta = 1.5 * 0.55 / (0.45 * 80e-6) = 22916.67 1/m.
  const double beta = 1.5 * 0.55 / (0.45 * 80e-6);
  const double at = 0.25 * 0.81;
  const double zf[] = {0.0, 50e-6, 100e-6, 200e-6};
  for (int j = 0; j < 3; ++j) {
    const auto i = static_cast<std::size_t>(2 + j);
    const double want = at * (std::exp(-beta * zf[j]) - std::exp(-beta * zf[j + 1])) /
                        cells[i].thickness;
    EXPECT_NEAR(s[i], want, 1e-12 * want) << i;
  }
  // The opaque cell takes everything that is left.
  EXPECT_NEAR(s[5] * 20e-6, at * std::exp(-beta * 200e-6), 1e-12);

  std::vector<double> T(cells.size(), 300.0);
  Column1D c2(cells, constant_materials(), kAir, kAir, lamp);
  c2.advance(T, 0.0, 0.5, 1e4, 0.0, {});
  const auto& e = c2.energy();
  EXPECT_NEAR(e.incident, 5e3, 1e-9);
  EXPECT_NEAR(e.reflected, 5e3 * (0.07 + 0.75 * 0.81), 1e-9);
  EXPECT_NEAR(e.absorbed_window, 5e3 * 0.12, 1e-9);
  EXPECT_NEAR(e.absorbed_powder, 5e3 * 0.25 * 0.81, 1e-9);
  EXPECT_EQ(e.transmitted, 0.0);
}

TEST(Column1DInterface, TransmissionThroughThinBed) {
  // Thin bed, no window: what the bed does not absorb leaves through the top.
  std::vector<ColumnCell> cells;
  append(cells, {20e-6, 20e-6}, ColumnBody::Powder, 0.5);
  LampSplit lamp;
  lamp.powder_absorptivity = 0.8;
  auto col = make(cells, lamp);
  const double beta = 1.5 * 0.5 / (0.5 * 80e-6);
  std::vector<double> T(2, 300.0);
  col.advance(T, 0.0, 1.0, 1e3, 0.0, {});
  const auto& e = col.energy();
  EXPECT_NEAR(e.transmitted, 1e3 * 0.8 * std::exp(-beta * 40e-6), 1e-9);
  EXPECT_NEAR(e.reflected, 1e3 * 0.2, 1e-9);
  EXPECT_NEAR(e.incident, e.reflected + e.absorbed_powder + e.transmitted, 1e-12 * e.incident);
}

TEST(Column1DInterface, ObserverTimesAndStats) {
  auto col = make(small_column());
  std::vector<double> T(5, 300.0);
  std::vector<double> times;
  const auto obs = [&](double t, std::span<const double> Ts) {
    EXPECT_EQ(Ts.size(), 5u);
    times.push_back(t);
  };
  col.advance(T, 0.0, 1.0, 2e4, 0.25, obs);
  ASSERT_EQ(times.size(), 4u);
  for (std::size_t j = 0; j < 4; ++j) EXPECT_NEAR(times[j], 0.25 * double(j + 1), 1e-12);
  EXPECT_EQ(times.back(), 1.0);  // segment end is exact
  const long steps1 = col.stats().steps;
  EXPECT_GT(steps1, 0);
  EXPECT_GT(col.stats().rhs_evals, steps1);
  EXPECT_GT(col.stats().newton_iters, 0);
  EXPECT_GT(col.stats().jacobian_evals, 0);

  // sample_dt <= 0: only t1. Non-multiple sample spacing: no duplicate of t1.
  times.clear();
  col.advance(T, 1.0, 2.0, 0.0, 0.0, obs);
  ASSERT_EQ(times.size(), 1u);
  EXPECT_EQ(times[0], 2.0);
  times.clear();
  col.advance(T, 2.0, 3.0, 0.0, 0.3, obs);
  ASSERT_EQ(times.size(), 4u);  // 2.3, 2.6, 2.9, 3.0
  EXPECT_NEAR(times[2], 2.9, 1e-12);
  EXPECT_EQ(times[3], 3.0);
  EXPECT_GT(col.stats().steps, steps1);  // accumulated over calls
  EXPECT_NEAR(col.energy().incident, 2e4, 1e-9);

  // Empty segment: observer once, nothing changes.
  times.clear();
  const auto before = T;
  col.advance(T, 3.0, 3.0, 1e4, 0.1, obs);
  EXPECT_EQ(times.size(), 1u);
  EXPECT_EQ(T, before);
}

TEST(Column1DInterface, StoredHeatIsExactIntegral) {
  const auto cells = small_column();
  const auto col = make(cells);
  // Constant properties: dz * rho c (T - T_ref) per cell.
  const std::vector<double> T = {310.0, 320.0, 330.0, 340.0, 350.0};
  const double rc_w = 2200.0 * 700.0;
  const double rc_p = 0.55 * 1050.0 * 1300.0 + 0.45 * 1.2 * 1005.0;
  const double want = 1e-3 * rc_w * (10.0 + 20.0) +
                      rc_p * (50e-6 * 30.0 + 50e-6 * 40.0 + 100e-6 * 50.0);
  EXPECT_NEAR(col.stored_heat(T, 300.0), want, 1e-12 * want);
  EXPECT_NEAR(col.heat_capacity(0, 500.0), rc_w, 1e-9);
  EXPECT_NEAR(col.heat_capacity(3, 500.0), rc_p, 1e-9);
  const auto zs = make_effective_conductivity("zehner_schlunder");
  EXPECT_NEAR(col.conductivity(4, 400.0), zs->conductivity(0.15, 0.026, 0.55), 1e-15);
  EXPECT_NEAR(col.conductivity(1, 400.0), 1.4, 1e-15);

  // T-dependent c_p across the glass step (powder cell only, 300 -> 380 K).
  std::vector<ColumnCell> one = {{1e-4, ColumnBody::Powder, 0.6}};
  LampSplit lamp;
  const Column1D c2(one, temperature_dependent_materials(), kAir, kAir, lamp);
  const double cs_area = (1200.0 + 1600.0) / 2.0 * 72.0 + (1600.0 + 1900.0) / 2.0 * 4.0 +
                         (1900.0 + (1900.0 + 200.0 * 5.85 / 99.0)) / 2.0 * 5.85 -
                         (1200.0 + (1200.0 + 400.0 * 1.85 / 72.0)) / 2.0 * 1.85;  // 298.15 -> 300
  const double want2 = 1e-4 * (0.6 * 1050.0 * cs_area + 0.4 * 1.1 * 1007.0 * 80.0);
  EXPECT_NEAR(c2.stored_heat(std::vector<double>{380.0}, 300.0), want2, 1e-9 * want2);
}

TEST(Column1DInterface, SolverFailureThrowsRuntimeError) {
  Column1DOptions opt;
  opt.max_steps = 3;
  auto col = make(small_column(), typical_lamp(), constant_materials(), opt);
  std::vector<double> T(5, 300.0);
  try {
    col.advance(T, 0.0, 100.0, 4e4, 0.0, {});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CV_TOO_MUCH_WORK"), std::string::npos) << e.what();
  }
  EXPECT_EQ(T, std::vector<double>(5, 300.0));  // state untouched on failure
}

TEST(Column1DInterface, ExceptionInsideRhsPropagates) {
  auto mat = constant_materials();
  mat.powder_solid.conductivity = PiecewiseLinear({{300.0, 0.15}, {400.0, 0.25}});
  mat.bed_conductivity = std::make_shared<Fragile>();
  auto col = make(small_column(), typical_lamp(), mat);
  std::vector<double> T(5, 300.0);
  EXPECT_THROW(col.advance(T, 0.0, 200.0, 4e4, 0.0, {}), std::domain_error);
  // The column is still usable after a failed segment.
  std::vector<double> T2(5, 300.0);
  EXPECT_NO_THROW(col.advance(T2, 0.0, 1.0, 1e3, 0.0, {}));
}
