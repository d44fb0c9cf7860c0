// Sintering at every neck (neck_contact_law.hpp, neck_network.hpp) against theory: the contact law's closed
// forms against Pokluda's geometry and ODE, two spheres against the project's Pokluda model, a load against
// the energy balance's (1 + F / F_s), and the step's bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "sinter/sintering/neck_contact_law.hpp"
#include "sinter/sintering/neck_growth.hpp"
#include "sinter/sintering/neck_network.hpp"

using namespace sinter::sintering;

namespace {
constexpr double kA0 = 40e-6;     // m, the 80 um PS powder
constexpr double kT = 473.15;     // K: WLF's reference, eta = 1.1e4 Pa s
constexpr double kRho = 1050.0;   // kg/m^3

std::shared_ptr<const ViscosityModel> ps_wlf() { return std::make_shared<WLFViscosity>(WLFParameters{}); }
double clock_rate() { return SurfaceTension{}(kT) / (WLFViscosity(WLFParameters{}).viscosity(kT) * kA0); }

// Pokluda's geometry written out independently: r = a/a0, centre distance / a0, surface / a0^2.
double geometry_r(double th) {
  const double c = std::cos(th);
  return std::cbrt(4.0 / ((1.0 + c) * (1.0 + c) * (2.0 - c)));
}
double distance_of(double th) { return 2.0 * geometry_r(th) * std::cos(th); }
double surface_of(double th) {
  const double r = geometry_r(th);
  return 4.0 * std::numbers::pi * r * r * (1.0 + std::cos(th));
}

// Two touching spheres along x; the first fixed, or free too (then the network pins one of the pair).
NeckNetwork two_spheres(bool both_free) {
  NeckNetworkParticles p;
  p.push_back(0.0, 0.0, 0.0, kA0, kT, both_free ? ParticleMotion::Free : ParticleMotion::Fixed);
  p.push_back(2.0 * kA0, 0.0, 0.0, kA0, kT, ParticleMotion::Free);
  NeckNetworkSettings s;
  s.solid_density = kRho;
  s.max_approach_step = 1e-3;
  return NeckNetwork(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
}
}  // namespace

// The law's closed forms: its neck and approach are Pokluda's geometry, its force is the release of surface
// per approach (a finite difference of the surface and distance written out above), and its free rate is
// Pokluda's ODE (dtheta/dtau times dD/dtheta). All to 1e-7 over the whole coalescence.
TEST(NeckContactLaw, PokludaLawIsTheModelsGeometryAndEnergyBalance) {
  const PokludaNeckContact law;
  for (double th : {0.01, 0.05, 0.2, 0.5, 0.9, 1.2, 1.5}) {
    const double u = 2.0 - distance_of(th);
    const NeckContactState st = law.at_approach(u);
    EXPECT_NEAR(st.angle, th, 1e-7 * std::max(1.0, 1.0 / th)) << th;
    EXPECT_NEAR(st.neck_ratio, geometry_r(th) * std::sin(th), 1e-9) << th;
    const double h = 1e-4 * th;
    const double dS = surface_of(th + h) - surface_of(th - h), dD = distance_of(th + h) - distance_of(th - h);
    EXPECT_NEAR(st.force, dS / dD, 1e-7 * st.force) << th;
    const double c = std::cos(th), s = std::sin(th);
    const double dtheta_dtau =
        std::pow(2.0, -5.0 / 3.0) * c * s * std::cbrt(2.0 - c) / ((1.0 - c) * std::cbrt(1.0 + c));
    EXPECT_NEAR(st.free_rate, -dD / (2.0 * h) * dtheta_dtau, 1e-7 * st.free_rate) << th;
  }
  // At contact both coefficients are 2 pi (sintering force 2 pi gamma a0, drag 2 pi eta a0: u = tau).
  const NeckContactState touch = law.at_approach(0.0);
  EXPECT_NEAR(touch.force, 2.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(touch.resistance, 2.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(touch.free_rate, 1.0, 1e-12);
  EXPECT_EQ(make_neck_contact_law("pokluda")->name(), "pokluda");
  EXPECT_THROW(make_neck_contact_law("nope"), std::invalid_argument);
}

// Two spheres at constant temperature, one fixed: the neck radius and the approach follow the project's
// Pokluda model (state(tau)) within 2 % over the early stage (tau <= 0.3, x/a0 up to 0.53), the issue's
// bound; forward Euler with du <= 1e-3 per step is first order, so the error measured is ~1e-3.
TEST(NeckNetwork, TwoSpheresFollowPokludasModel) {
  for (bool both_free : {false, true}) {
    NeckNetwork net = two_spheres(both_free);
    ASSERT_EQ(net.contacts().size(), 1u);
    const PokludaNeckGrowth model;
    double worst_neck = 0.0, worst_approach = 0.0;
    for (double tau : {0.01, 0.03, 0.1, 0.2, 0.3}) {
      net.advance(tau / clock_rate() - net.time());
      const NeckState want = model.state(tau, 0.6);
      const NeckContact& k = net.contacts()[0];
      const double neck = k.neck_radius / kA0, approach = k.approach;
      const auto& p = net.particles();
      const double d = std::hypot(p.x[1] - p.x[0], p.y[1] - p.y[0], p.z[1] - p.z[0]);
      worst_neck = std::max(worst_neck, std::abs(neck / want.neck_ratio - 1.0));
      worst_approach = std::max(worst_approach, std::abs(approach / (2.0 * want.shrinkage) - 1.0));
      // The centres moved by exactly the contact's approach.
      EXPECT_NEAR((2.0 * kA0 - d) / kA0, approach, 1e-9) << tau;
    }
    RecordProperty("worst_neck_error", std::to_string(worst_neck));
    RecordProperty("worst_approach_error", std::to_string(worst_approach));
    EXPECT_LT(worst_neck, 0.02);
    EXPECT_LT(worst_approach, 0.02);
    // First order: a tenth of the step bound gives a tenth of the error (checked loosely, to a factor 3).
    EXPECT_LT(worst_approach, 3e-3);
  }
}

// A load F pressing the free sphere onto the fixed one: the approach rate is (1 + F / (gamma a0 S)) times the
// free one (the energy balance), here with F = S gamma a0 (twice as fast) and F = -S gamma a0 / 2 (half).
TEST(NeckNetwork, ALoadChangesTheApproachRateAsTheViscousLawPredicts) {
  const double mass = kRho * 4.0 / 3.0 * std::numbers::pi * kA0 * kA0 * kA0;
  const double Fs = SurfaceTension{}(kT) * kA0 * 2.0 * std::numbers::pi;  // at contact
  for (double load : {1.0, -0.5}) {
    NeckNetworkParticles p;
    p.push_back(0.0, 0.0, 0.0, kA0, kT, ParticleMotion::Fixed);
    p.push_back(2.0 * kA0, 0.0, 0.0, kA0, kT, ParticleMotion::Free);
    NeckNetworkSettings s;
    s.solid_density = kRho;
    s.gravity = {-load * Fs / mass, 0.0, 0.0};  // toward the fixed sphere
    NeckNetwork net(std::move(p), s, std::make_shared<PokludaNeckContact>(), ps_wlf(), SurfaceTension{});
    const NeckStepReport r = net.step(1e-3);
    EXPECT_NEAR(r.max_rate / clock_rate(), 1.0 + load, 1e-8) << load;
  }
}

// Below the glass transition nothing flows: the step takes the whole interval and moves nothing.
TEST(NeckNetwork, NothingMovesBelowTheGlassTransition) {
  NeckNetworkParticles p;
  p.push_back(0.0, 0.0, 0.0, kA0, 300.0, ParticleMotion::Fixed);
  p.push_back(2.0 * kA0, 0.0, 0.0, kA0, 300.0, ParticleMotion::Free);
  NeckNetwork net(std::move(p), NeckNetworkSettings{}, std::make_shared<PokludaNeckContact>(), ps_wlf(),
                  SurfaceTension{});
  const NeckStepReport r = net.step(10.0);
  EXPECT_EQ(r.dt, 10.0);
  EXPECT_EQ(net.particles().x[1], 2.0 * kA0);
  EXPECT_EQ(net.contacts()[0].approach, 0.0);
}
