// The powder's compaction law (granular/compaction_law.hpp) against its closed forms: Kawakita's volume strain,
// its inverse, solid conservation through the platform's descent, the lateral escape past the escape pressure,
// a confined bed under a weight; and the build's "kawakita" compression model, whose compressed layer moves
// with the deposited packing (the packing cap it replaces made deposits 0.35-0.55 print identically).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "sinter/coupling/context.hpp"
#include "sinter/coupling/registry.hpp"
#include "sinter/coupling/stages.hpp"
#include "sinter/granular/compaction_law.hpp"

using namespace sinter;

namespace {
const granular::CompactionLaw kLaw{0.03, 900.0};  // a, P_half (Pa)

double solid(const std::vector<double>& phi, double h) {
  return std::accumulate(phi.begin(), phi.end(), 0.0) * h / static_cast<double>(phi.size());
}
}  // namespace

TEST(CompactionLaw, IsKawakitasVolumeStrain) {
  for (double phi_d : {0.35, 0.45, 0.55}) {
    const double a = kLaw.compressibility, b = 1.0 / kLaw.half_pressure;
    for (double P : {1.0, 100.0, 900.0, 8870.0, 1e6}) {
      const double C = a * b * P / (1.0 + b * P);  // (V_d - V) / V_d
      EXPECT_NEAR(kLaw.packing(phi_d, P), phi_d / (1.0 - C), 1e-14) << phi_d << " at " << P << " Pa";
      EXPECT_NEAR(kLaw.pressure_for(phi_d, kLaw.packing(phi_d, P)), P, 1e-9 * P) << phi_d << " at " << P << " Pa";
    }
    // Half the strain at P_half; the whole of it, phi_d/(1 - a), only in the limit.
    EXPECT_NEAR(1.0 - phi_d / kLaw.packing(phi_d, 900.0), 0.5 * kLaw.compressibility, 1e-15);
    EXPECT_LT(kLaw.packing(phi_d, 1e9), phi_d / (1.0 - kLaw.compressibility));
    EXPECT_NEAR(kLaw.packing(phi_d, 1e9), phi_d / (1.0 - kLaw.compressibility), 1e-6);
    EXPECT_TRUE(std::isinf(kLaw.pressure_for(phi_d, phi_d / (1.0 - kLaw.compressibility))));
  }
}

TEST(CompactionLaw, TheDescentConservesSolidBelowTheEscapePressure) {
  // 1000 um at 0.50 pressed to 990 um needs a strain of 1 %, within the law's 3 %: nothing escapes and the
  // bed's pressure is the law's inverse.
  const auto r = granular::compact_to_thickness(kLaw, {0.50}, 1000e-6, 990e-6, 8870.0);
  EXPECT_EQ(r.escaped_fraction, 0.0);
  EXPECT_NEAR(r.packing[0], 0.50 / 0.99, 1e-14);
  EXPECT_NEAR(r.pressure, kLaw.pressure_for(0.50, 0.50 / 0.99), 1e-9 * r.pressure);
  EXPECT_LT(r.pressure, 8870.0);
}

TEST(CompactionLaw, PastTheEscapePressureThePowderEscapesAndTheDepositStillCounts) {
  // The printer's compression ratio 1/2 on deposits 0.35-0.55: every one passes the escape pressure, keeps
  // the law's packing there and loses the rest. Looser deposits print looser layers.
  const double P_e = 8870.0;
  double last = 0.0;
  for (double phi_d : {0.35, 0.45, 0.55}) {
    const auto r = granular::compact_to_thickness(kLaw, {phi_d}, 1000e-6, 500e-6, P_e);
    const double expected = kLaw.packing(phi_d, P_e);
    EXPECT_NEAR(r.packing[0], expected, 1e-14) << phi_d;
    EXPECT_EQ(r.pressure, P_e);
    EXPECT_NEAR(r.escaped_fraction, 1.0 - expected * 500e-6 / (phi_d * 1000e-6), 1e-14) << phi_d;
    EXPECT_GT(r.packing[0], last + 0.09) << phi_d;  // the deposit's 0.1 steps, times 1/(1 - a s)
    last = r.packing[0];
  }
  // A higher escape pressure keeps more of the rearrangement: 0.55 at 1 kPa and 100 kPa.
  const double lo = granular::compact_to_thickness(kLaw, {0.55}, 1e-3, 5e-4, 1e3).packing[0];
  const double hi = granular::compact_to_thickness(kLaw, {0.55}, 1e-3, 5e-4, 1e5).packing[0];
  EXPECT_NEAR(lo, kLaw.packing(0.55, 1e3), 1e-14);
  EXPECT_NEAR(hi, kLaw.packing(0.55, 1e5), 1e-14);
  EXPECT_GT(hi - lo, 0.005);
}

TEST(CompactionLaw, AProfileIsPressedAtOnePressureAndKeepsItsSolid) {
  // A uniform profile of 10 slices is the one-slice layer.
  const auto one = granular::compact_to_thickness(kLaw, {0.40}, 1e-3, 9.8e-4, 1e5);
  const auto ten = granular::compact_to_thickness(kLaw, std::vector<double>(10, 0.40), 1e-3, 9.8e-4, 1e5);
  EXPECT_NEAR(ten.pressure, one.pressure, 1e-9 * one.pressure);
  for (double phi : ten.packing) EXPECT_NEAR(phi, one.packing[0], 1e-9);
  // A graded deposit (looser on top, as a DEM bed is): one pressure packs every slice by the law, their
  // heights fill the gap, and the solid is conserved to round-off when nothing escapes ...
  const std::vector<double> graded = {0.50, 0.48, 0.46, 0.44, 0.42, 0.40, 0.38, 0.36, 0.34, 0.30};
  const double h_d = 1e-3, h_c = 9.8e-4;
  const auto r = granular::compact_to_thickness(kLaw, graded, h_d, h_c, 1e5);
  EXPECT_EQ(r.escaped_fraction, 0.0);
  EXPECT_NEAR(solid(r.packing, h_c), solid(graded, h_d), 1e-15);
  double height = 0.0;
  for (double phi_d : graded) height += phi_d * h_d / 10.0 / kLaw.packing(phi_d, r.pressure);
  EXPECT_NEAR(height, h_c, 1e-12 * h_c);
  // ... every slice by the same strain, so the profile keeps its shape ...
  for (std::size_t i = 0; i < graded.size(); ++i)
    EXPECT_NEAR(r.packing[i] / graded[i], r.packing[0] / graded[0], 1e-9) << "slice " << i;
  // ... and past the escape pressure, kept + escaped = deposited.
  const auto e = granular::compact_to_thickness(kLaw, graded, h_d, 5e-4, 8870.0);
  EXPECT_GT(e.escaped_fraction, 0.0);
  EXPECT_NEAR(solid(e.packing, 5e-4) + e.escaped_fraction * solid(graded, h_d), solid(graded, h_d), 1e-16);
}

TEST(CompactionLaw, AWeightOnAConfinedBedSetsItsThickness) {
  // The oven reference: a poured bed under 8.87 kPa in its holder; no escape, the thickness follows.
  const auto r = granular::compact_under_pressure(kLaw, {0.55}, 2e-3, 8870.0);
  EXPECT_NEAR(r.packing[0], kLaw.packing(0.55, 8870.0), 1e-14);
  EXPECT_NEAR(r.thickness, 0.55 * 2e-3 / r.packing[0], 1e-18);
  EXPECT_EQ(r.escaped_fraction, 0.0);
}

TEST(CompactionLaw, BadInputIsRefused) {
  EXPECT_THROW(granular::compact_to_thickness({0.0, 900.0}, {0.5}, 1e-3, 5e-4, 1e4), std::invalid_argument);
  EXPECT_THROW(granular::compact_to_thickness({0.03, 0.0}, {0.5}, 1e-3, 5e-4, 1e4), std::invalid_argument);
  EXPECT_THROW(granular::compact_to_thickness(kLaw, {0.99}, 1e-3, 5e-4, 1e4), std::invalid_argument);
  EXPECT_THROW(granular::compact_to_thickness(kLaw, {}, 1e-3, 5e-4, 1e4), std::invalid_argument);
  EXPECT_THROW(granular::compact_to_thickness(kLaw, {0.5}, 1e-3, 2e-3, 1e4), std::invalid_argument);
  EXPECT_THROW(granular::compact_under_pressure(kLaw, {0.5}, 1e-3, -1.0), std::invalid_argument);
}

TEST(Compression, TheKawakitaModelReadsThePowdersLawAndReportsPressureAndEscape) {
  coupling::ParameterValues v;
  v.set("c.mode", std::string("descent"));
  v.set("c.descent", 500e-6);
  v.set("c.escape_pressure", 8870.0);
  v.set("c.pressure", 0.0);
  v.set("c.compressibility", 0.0);
  v.set("c.half_pressure", 0.0);
  coupling::BuildContext ctx;
  ctx.powder.name = "SS";
  ctx.powder.compaction_compressibility = kLaw.compressibility;
  ctx.powder.compaction_half_pressure = kLaw.half_pressure;
  auto model = coupling::compression_registry().get("kawakita").make(coupling::ParameterView(v, "c"), ctx);
  const auto c = model->compress({1000e-6, 0.55, 300.0, "SS"});
  EXPECT_NEAR(c.packing, kLaw.packing(0.55, 8870.0), 1e-14);
  EXPECT_EQ(c.compaction_pressure, 8870.0);
  EXPECT_NEAR(c.packing * c.thickness + c.escaped_solid_fraction * 0.55e-3, 0.55e-3, 1e-18);
  // A powder without a law is refused, naming the key to set.
  ctx.powder.compaction_compressibility = 0.0;
  try {
    coupling::compression_registry().get("kawakita").make(coupling::ParameterView(v, "c"), ctx);
    FAIL() << "a powder without a compaction law was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("powders.SS.compaction_compressibility"), std::string::npos) << e.what();
  }
}
