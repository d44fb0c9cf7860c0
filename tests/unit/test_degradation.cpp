// Thermal degradation (issue 28, item 2): the Arrhenius mass-loss law dw/dt = A exp(-E/(R T)) (1 - w)^n, its
// integration over a temperature history, and its effect in the build: the lost solid leaves as gas, the cell
// keeps its thickness, its packing falls, and sintering never gives the lost solid back.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <vector>

#include "build_runs.hpp"
#include "scene_loader.hpp"
#include "sinter/coupling/build.hpp"
#include "sinter/sintering/neck_growth.hpp"
#include "sinter/sintering/thermal_degradation.hpp"

using namespace sinter;
using sintering::DegradationParameters;
using sintering::ThermalDegradation;

namespace {
// The shipped PS constants (cases/materials.toml: Kysel 1965).
DegradationParameters ps(double order = 1.0) { return {2.5e16, 217568.0, order}; }
constexpr double kR = ThermalDegradation::kGasConstant;

// w after time t at constant T from w0, the law's closed form written independently of the class.
double closed_form(double k, double t, double n, double w0 = 0.0) {
  const double u0 = 1.0 - w0;
  if (n == 1.0) return 1.0 - u0 * std::exp(-k * t);
  const double v = std::pow(u0, 1.0 - n) - (1.0 - n) * k * t;
  if (v <= 0.0) return 1.0;
  return 1.0 - std::pow(v, 1.0 / (1.0 - n));
}

// The law integrated over a linear ramp by classical RK4 on w itself, many small steps (the fine reference).
double rk4_ramp(const ThermalDegradation& d, double T0, double T1, double dt, double w0, int steps) {
  const double n = d.parameters().order, h = dt / steps;
  const auto f = [&](double t, double w) {
    const double T = T0 + (T1 - T0) * t / dt;
    return d.rate_constant(T) * std::pow(std::max(0.0, 1.0 - w), n);
  };
  double w = w0;
  for (int s = 0; s < steps; ++s) {
    const double t = s * h;
    const double k1 = f(t, w), k2 = f(t + 0.5 * h, w + 0.5 * h * k1), k3 = f(t + 0.5 * h, w + 0.5 * h * k2),
                 k4 = f(t + h, w + h * k3);
    w += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return w;
}
}  // namespace

TEST(ThermalDegradation, RateConstantIsKyselsArrhenius) {
  const ThermalDegradation d(ps());
  // Kysel (1965): k = 2.5e16 exp(-52,000 cal/mol / (R T)) 1/s, R = 1.98720 cal/(mol K).
  for (double T : {573.15, 613.15, 633.15, 700.0})
    EXPECT_NEAR(d.rate_constant(T) / (2.5e16 * std::exp(-52000.0 / (1.98720 * T))), 1.0, 1e-4) << T;
  EXPECT_EQ(ThermalDegradation({0.0, 217568.0, 1.0}).rate_constant(700.0), 0.0);
}

TEST(ThermalDegradation, ConstantTemperatureMatchesTheClosedForm) {
  for (double n : {1.0, 0.0, 0.5, 1.5, 2.0}) {
    const ThermalDegradation d(ps(n));
    for (double T : {560.0, 600.0, 640.0, 680.0}) {
      const double k = d.rate_constant(T);
      for (double t : {0.1, 1.0, 20.0, 200.0})
        for (double w0 : {0.0, 0.3}) {
          // The history in 7 equal isothermal intervals, as the build hands it over.
          double K = 0.0;
          for (int i = 0; i < 7; ++i) K += d.integral(T, T, t / 7.0);
          EXPECT_NEAR(d.degraded(w0, K), closed_form(k, t, n, w0), 1e-9)
              << "n " << n << " T " << T << " t " << t << " w0 " << w0;
          EXPECT_NEAR(K, k * t, 1e-12 * k * t);
        }
    }
  }
  // First order, small loss: digits kept (1 - exp(-k t) by expm1).
  const ThermalDegradation d(ps());
  const double k = d.rate_constant(520.0);
  EXPECT_NEAR(d.degraded(0.0, d.integral(520.0, 520.0, 1.0)) / (-std::expm1(-k)), 1.0, 1e-12);
  // n < 1 is consumed in finite time: exactly 1 after it.
  const ThermalDegradation half(ps(0.5));
  EXPECT_EQ(half.degraded(0.0, 10.0), 1.0);
}

TEST(ThermalDegradation, LinearRampMatchesAFineNumericalReference) {
  for (double n : {1.0, 2.0, 0.5}) {
    const ThermalDegradation d(ps(n));
    // Heating 550 -> 680 K and cooling 680 -> 560 K over a few seconds: the print's hot exposure and far past it.
    for (const auto& [T0, T1, dt] : std::vector<std::tuple<double, double, double>>{
             {550.0, 650.0, 5.0}, {680.0, 560.0, 2.0}, {600.0, 620.0, 20.0}, {400.0, 700.0, 1.0}}) {
      const double w = d.degraded(0.0, d.integral(T0, T1, dt));
      const double ref = rk4_ramp(d, T0, T1, dt, 0.0, 200000);
      EXPECT_NEAR(w, ref, 1e-9) << "n " << n << " " << T0 << " -> " << T1 << " in " << dt << " s";
      EXPECT_GT(w, 0.0);
    }
  }
  // Cold intervals are skipped exactly: below ~330 K the rate is < 1e-30 1/s.
  const ThermalDegradation d(ps());
  EXPECT_EQ(d.integral(300.0, 320.0, 40.0), 0.0);
  EXPECT_EQ(d.integral(360.0, 360.0, 1.0), 0.0);  // k dt ~ 7e-16 < 1e-15
}

// The ramp's integral in closed form: with a = E/R, the antiderivative of exp(-a/T) in T is
// T exp(-a/T) - a E1(a/T), E1(x) = -Ei(-x) (std::expint is Ei), so K = A dt/(T1 - T0) [F(T1) - F(T0)].
TEST(ThermalDegradation, LinearRampMatchesTheExponentialIntegral) {
  const ThermalDegradation d(ps());
  const long double a = 217568.0L / kR, A = 2.5e16L;
  const auto F = [&](long double T) { return T * std::exp(-a / T) + a * std::expint(-a / T); };
  for (const auto& [T0, T1, dt] : std::vector<std::tuple<double, double, double>>{
           {300.0, 573.0, 0.1},  // a lamp step at the surface: k rises 17 decades
           {573.0, 300.0, 0.1},  // the same step cooling
           {560.0, 575.0, 0.1},  // a short step near the peak
           {500.0, 700.0, 3.0},  // far past the print
           {572.0, 572.001, 1.0}}) {  // nearly isothermal
    const long double ref = A * dt / (T1 - T0) * (F(T1) - F(T0));
    EXPECT_NEAR(d.integral(T0, T1, dt) / static_cast<double>(ref), 1.0, 1e-9) << T0 << " -> " << T1;
  }
  // Low activation energies (1 and 10 kJ/mol, A = 1e10 1/s): k changes little, the factor T^2 of the
  // integrand in ln k does, and the parts are narrowed for it.
  for (const double E : {1e3, 1e4}) {
    const ThermalDegradation low({1e10, E, 1.0});
    const long double a_low = E / kR;
    const auto G = [&](long double T) { return T * std::exp(-a_low / T) + a_low * std::expint(-a_low / T); };
    for (const auto& [T0, T1] : std::vector<std::pair<double, double>>{{300.0, 1500.0}, {300.0, 700.0}, {900.0, 310.0}}) {
      const long double ref = 1e10L / (T1 - T0) * (G(T1) - G(T0));
      EXPECT_NEAR(low.integral(T0, T1, 1.0) / static_cast<double>(ref), 1.0, 1e-9) << E << ": " << T0 << " -> " << T1;
    }
  }
  // A step from -100 K to 600 K counts its 6/7 above 0 K: the same as the step 0 -> 600 K over 6/7 of the time.
  EXPECT_NEAR(d.integral(-100.0, 600.0, 7.0) / d.integral(1e-3, 600.0, 6.0), 1.0, 1e-6);
}

// With the rates at the ends given (a history's shared samples), small steps take the log-mean (with its
// curvature correction where T moves by up to about a kelvin): within 1e-9 of the closed form, and the same
// as integral() on steps too large for it.
TEST(ThermalDegradation, SharedRatesMatchTheExponentialIntegral) {
  const ThermalDegradation d(ps());
  const long double a = 217568.0L / kR, A = 2.5e16L;
  const auto F = [&](long double T) { return T * std::exp(-a / T) + a * std::expint(-a / T); };
  for (const auto& [T0, T1, dt] : std::vector<std::tuple<double, double, double>>{
           {440.0, 440.01, 0.1}, {440.01, 440.0, 0.1}, {572.0, 572.3, 0.1}, {600.0, 600.000001, 1.0},
           {300.0, 573.0, 0.1}, {560.0, 575.0, 0.1}, {450.0, 450.3, 0.1}, {520.0, 519.2, 0.1},
           {480.0, 481.5, 0.1}, {575.0, 574.9, 1.0}}) {
    const long double ref = A * dt / (T1 - T0) * (F(T1) - F(T0));
    const double K = d.integral(T0, T1, dt, d.rate_constant(T0), d.rate_constant(T1));
    // The reference's own difference F(T1) - F(T0) keeps about 1e-10 at a micro-kelvin step.
    EXPECT_NEAR(K / static_cast<double>(ref), 1.0, std::abs(T1 - T0) > 0.05 ? 1e-11 : 1e-9) << T0 << " -> " << T1;
  }
  EXPECT_EQ(d.integral(300.0, 573.0, 0.1, d.rate_constant(300.0), d.rate_constant(573.0)),
            d.integral(300.0, 573.0, 0.1));
}

TEST(ThermalDegradation, RateFromTheSampleBeforeIsTheRate) {
  const ThermalDegradation d(ps());
  // Close samples (series) and far ones (an exp): the rate of T1 either way, to rounding.
  for (const auto& [T0, T1] : std::vector<std::pair<double, double>>{
           {440.0, 440.001}, {440.0, 439.99}, {572.0, 572.002}, {300.0, 573.0}, {573.0, 560.0}}) {
    double k = d.rate_constant(T0);
    EXPECT_NEAR(d.rate_constant_after(k, T0, T1) / d.rate_constant(T1), 1.0, 1e-14) << T0 << " -> " << T1;
  }
  // 400 consecutive close samples (a layer's history of a deep cell): no drift beyond 1e-13.
  double k = d.rate_constant(440.0), T = 440.0;
  for (int i = 0; i < 400; ++i) {
    const double next = 440.0 + 0.5 * std::sin(0.05 * i);
    k = d.rate_constant_after(k, T, next);
    T = next;
  }
  EXPECT_NEAR(k / d.rate_constant(T), 1.0, 1e-13);
}

TEST(ThermalDegradation, ACookedColumnIsNegligibleExactlyWhenEveryStepIs) {
  const ThermalDegradation d(ps());
  // 20 s of history peaking at T: negligible() says so exactly when each 0.1 s step at T would be skipped
  // over the whole duration, and no step of a negligible column counts.
  for (double T : {300.0, 340.0, 350.0, 360.0, 400.0}) {
    const bool cold = d.negligible(T, 20.0);
    EXPECT_EQ(cold, d.rate_constant(T) * 20.0 < 1e-15) << T;
    if (cold) EXPECT_EQ(d.integral(T - 30.0, T, 0.1), 0.0) << T;
  }
  EXPECT_TRUE(d.negligible(300.0, 20.0));
  EXPECT_FALSE(d.negligible(400.0, 20.0));
}

TEST(ThermalDegradation, ConservesSolidPerCell) {
  // Four printed cells in three history columns (the last two grouped), 600-660 K for 10 s.
  coupling::ColumnCells c;
  c.resize(5);
  for (std::size_t i = 0; i < c.size(); ++i) {
    c.body[i] = i == 0 ? 0 : 2;  // a window cell, then the layer
    c.layer[i] = i == 0 ? 0 : 1;
    c.thickness[i] = 100e-6 * (1.0 + 0.1 * static_cast<double>(i));
    c.initial_packing[i] = 0.64;
    c.packing[i] = 0.66 + 0.01 * static_cast<double>(i);
    c.degraded[i] = i == 2 ? 0.2 : 0.0;
    c.temperature[i] = c.peak_temperature[i] = 600.0;
  }
  coupling::TemperatureHistory h;
  h.clear_grouped(c.size(), {0, 1, 2, 3, 5});
  for (int s = 0; s <= 10; ++s) {
    const double t = s;
    h.append(t, std::vector<double>{600.0, 600.0 + 6.0 * t, 610.0 + 5.0 * t, 620.0 - 2.0 * t});
  }
  const coupling::ColumnCells before = c;
  const ThermalDegradation d(ps());
  std::vector<double> scratch;
  const double lost = coupling::apply_thermal_degradation(c, h, d, scratch);
  double sum = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c.thickness[i], before.thickness[i]) << i;  // the gas leaves; the skeleton does not shrink
    const double solid_before = before.thickness[i] * before.packing[i], kept = c.thickness[i] * c.packing[i];
    const double lost_i = solid_before * (c.degraded[i] - before.degraded[i]) / (1.0 - before.degraded[i]);
    EXPECT_NEAR(lost_i + kept, solid_before, 1e-15 * solid_before) << i;
    // The skeleton (packing / (1 - w)) is what it was.
    EXPECT_NEAR(c.packing[i] / (1.0 - c.degraded[i]), before.packing[i] / (1.0 - before.degraded[i]), 1e-14) << i;
    sum += solid_before - kept;
    if (i == 0) EXPECT_EQ(c.degraded[i], 0.0);  // the window does not degrade
    else EXPECT_GT(c.degraded[i], before.degraded[i]) << i;
  }
  EXPECT_NEAR(lost, sum, 1e-18);
  // The grouped cells share their column's exposure: the same fractional loss.
  EXPECT_NEAR((1.0 - c.degraded[3]) / (1.0 - before.degraded[3]), (1.0 - c.degraded[4]) / (1.0 - before.degraded[4]),
              1e-15);
}

namespace {
const std::string kScene = std::string(SINTER_SOURCE_DIR) + "/cases/paper_ss_ground.toml";

// sintering_model: another model on the validated scene (frenkel takes none of the case's pokluda keys).
coupling::BuildState run(const std::vector<std::string>& overrides, bool degrade = true,
                         const std::string& sintering_model = "") {
  return test_support::run_build(kScene, overrides, degrade, sintering_model);
}
double part_density(const coupling::BuildState& s) { return coupling::density_stats(s.cells, 1, s.layers_done).mean; }
double max_degraded(const coupling::BuildState& s) {
  double w = 0.0;
  for (const auto& l : s.layers) w = std::max(w, l.degraded_mass_fraction);
  return w;
}
std::string power(double P) { return "thermal.lamp.power=" + std::to_string(P); }
}  // namespace

// The shipped case (5 layers, as the sweep of docs/models.md): at the paper's 500 W it loses nothing that
// matters; above the degradation onset density falls with lamp power, and the over-heated layers lose mass.
TEST(ThermalDegradation, DensityFallsAboveAnOptimumLampPower) {
  const auto at = [](double P) { return run({"build.layers=5", power(P)}); };
  const auto p500 = at(500.0), p800 = at(800.0), p900 = at(900.0), p1000 = at(1000.0), p1100 = at(1100.0),
             p1200 = at(1200.0), p1500 = at(1500.0);
  // 500 W: peak 468.5 K, a negligible loss (measured 2026-12-24).
  EXPECT_LT(p500.max_temperature, 573.15);
  EXPECT_LT(max_degraded(p500), 1e-6);
  EXPECT_GT(max_degraded(p500), 0.0);
  // 800 W: below the onset (peak 555.7 K), 1500 W far above it (757 K).
  EXPECT_LT(p800.max_temperature, 573.15);
  EXPECT_GT(p1500.max_temperature, 700.0);
  EXPECT_GT(max_degraded(p1500), 0.5);  // its last layer is gone
  EXPECT_LT(part_density(p1500), part_density(p800) - 0.1);
  // The optimum lies above the onset's power here (1000 W: the first layers reach the network's arrest, the
  // last loses a few per cent); beyond it density falls monotonically.
  EXPECT_GT(part_density(p900), part_density(p800));
  EXPECT_GT(part_density(p1000), part_density(p900));
  EXPECT_LT(part_density(p1100), part_density(p1000));
  EXPECT_LT(part_density(p1200), part_density(p1100));
  EXPECT_LT(part_density(p1500), part_density(p1200));
  // In every run the over-heated layers (peak above 573.15 K) do not get the best density of the run, and each
  // loses more solid than any layer that stayed below the onset.
  for (const auto* s : {&p900, &p1000, &p1100, &p1200, &p1500}) {
    double best = 0.0, best_cool_loss = 0.0;
    for (const auto& l : s->layers) best = std::max(best, l.density_mean);
    for (const auto& l : s->layers)
      if (l.overheated_thickness == 0.0) best_cool_loss = std::max(best_cool_loss, l.degraded_mass_fraction);
    for (const auto& l : s->layers)
      if (l.overheated_thickness > 0.0) {
        EXPECT_LT(l.density_mean, best - 1e-3) << "layer " << l.index;
        EXPECT_GT(l.degraded_mass_fraction, best_cool_loss) << "layer " << l.index;
      }
  }
  // Without the mass-loss law the same over-heated print keeps the network's arrest density in every hot layer.
  const auto no_loss = run({"build.layers=5", power(1500.0)}, false);
  EXPECT_EQ(max_degraded(no_loss), 0.0);
  EXPECT_GT(part_density(no_loss), 0.70);
}

// Sintering never gives the lost solid back: a cell's packing is its skeleton's density times (1 - w) after
// every later exposure. With Frenkel the skeleton's density is the neck model's rho(tau) itself, so every printed
// cell that sintered must sit at exactly rho(tau, rho0) (1 - w), also the layers that degraded in an earlier
// exposure and sintered again in a later one. (The former max(packing, rho(tau)) put them back at rho(tau).)
TEST(ThermalDegradation, SinteringDoesNotUndoTheLoss) {
  const auto s = run({"build.layers=4", power(1400.0)}, true, "frenkel");
  const auto frenkel = sintering::make_neck_growth_model("frenkel");
  int degraded_and_sintered = 0;
  const auto& c = s.cells;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.body[i] != 2 || !(c.tau[i] > 0.0)) continue;
    const double rho = std::max(c.initial_packing[i], frenkel->state(c.tau[i], c.initial_packing[i]).density);
    EXPECT_NEAR(c.packing[i], rho * (1.0 - c.degraded[i]), 1e-12) << "cell " << i;
    if (c.degraded[i] > 0.01 && c.layer[i] < s.layers_done) ++degraded_and_sintered;
  }
  EXPECT_GT(degraded_and_sintered, 0);
  for (const auto& l : s.layers) EXPECT_LE(l.density_mean, 1.0);
}

// A checkpoint keeps the degraded fractions (the resume test of test_outputs covers the file); the layer's
// reported fraction is the solid-weighted mean of its cells' w.
TEST(ThermalDegradation, LayerFractionIsTheSolidWeightedMeanOfItsCells) {
  const auto s = run({"build.layers=3", power(1200.0)});
  const auto& c = s.cells;
  for (const auto& l : s.layers) {
    double lost = 0.0, solid = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c.body[i] == 2 && c.layer[i] == l.index) {
        const double compressed = c.thickness[i] * c.packing[i] / (1.0 - c.degraded[i]);
        solid += compressed;
        lost += compressed * c.degraded[i];
      }
    EXPECT_NEAR(l.degraded_mass_fraction, lost / solid, 1e-15) << l.index;
  }
  EXPECT_GT(s.layers.back().degraded_mass_fraction, 1e-3);
}
