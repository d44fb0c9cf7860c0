#pragma once
// Neck-growth models: map the sintering clock tau of a packed cell to its neck
// ratio x/a0, linear shrinkage and relative density. Each model is one class
// and one row in neck_growth_registry.cpp.
#include <memory>
#include <string>
#include <vector>

namespace sinter::sintering {

struct NeckState {
  double neck_ratio = 0.0;  // x/a0, neck radius over the initial particle radius
  double shrinkage = 0.0;   // dL/L0, linear, isotropic
  double density = 0.0;     // relative density (solid fraction), <= 1
};

// The state of a cell of equal spheres whose centres approached by dL/L0 = shrinkage (isotropically):
// rho = rho0 / (1 - dL/L0)^3, and once that reaches 1 the cell is dense (shrinkage capped there).
NeckState isotropic_centre_approach(double neck_ratio, double shrinkage, double initial_density);

class NeckGrowthModel {
public:
  virtual ~NeckGrowthModel() = default;
  // tau >= 0; initial_density = packing fraction of the cell before sintering.
  virtual NeckState state(double tau, double initial_density) const = 0;
  virtual std::string name() const = 0;

  // The model as an ODE in density, for the densification stage
  // (densification.hpp), which advances density itself once pressure or the
  // closed-pore stage break the one-clock reduction. Both continue the
  // model's geometry past the point where state() caps the density at 1.
  // d(density)/d(tau) of free sintering when the cell is at `density`
  // (clamped below at initial_density).
  virtual double density_rate_at(double density, double initial_density) const = 0;
  // The clock at which free sintering reaches `density` (clamped to
  // [initial_density, 1]): the inverse of state().density.
  virtual double clock_at_density(double density, double initial_density) const = 0;
};

// Frenkel (1945) with Eshelby's (1949) correction, equal spheres:
//   (x/a)^2 = 3/2 tau,   dL/L0 = (x/a)^2 / 2 = 3/4 tau,
//   rho = rho0 / (1 - dL/L0)^3  (isotropic centre approach), bounded by 1.
// Valid in the early stage (x/a < ~0.3-0.5), which is where the paper's
// printed parts (rho ~0.70 from ~0.64) sit.
class FrenkelNeckGrowth final : public NeckGrowthModel {
public:
  NeckState state(double tau, double initial_density) const override;
  std::string name() const override { return "frenkel"; }
  double density_rate_at(double density, double initial_density) const override;
  double clock_at_density(double density, double initial_density) const override;
};

// Pokluda, Bellehumeur & Vlachopoulos (1997) modified Frenkel model: two
// spheres of initial radius a0 coalesce as truncated spheres of radius a(t)
// and half-angle theta (physics.md 2.2),
//   dtheta/dtau = 2^(-5/3) cos(theta) sin(theta) (2 - cos theta)^(1/3)
//                 / ((1 - cos theta) (1 + cos theta)^(1/3)),
//   a/a0 = [4 / ((1 + cos theta)^2 (2 - cos theta))]^(1/3)   (volume conservation),
//   x/a0 = (a/a0) sin(theta),  dL/L0 = 1 - (a/a0) cos(theta),
//   rho = rho0 / (1 - dL/L0)^3, bounded by 1,
// from theta = 0 (contact) to pi/2 (one sphere of radius 2^(1/3) a0). The ODE
// is separable: tau(theta) = integral dtheta / rate is tabulated once (in
// v = ln tan theta, where its integrand is smooth and bounded) by 8-point
// Gauss-Legendre to machine precision, and theta(tau) is found by Newton on
// that integral. Small-angle limit theta^2 = tau (2/3 of Frenkel's 1.5 tau).
class PokludaNeckGrowth final : public NeckGrowthModel {
public:
  NeckState state(double tau, double initial_density) const override;
  std::string name() const override { return "pokluda"; }
  double density_rate_at(double density, double initial_density) const override;
  double clock_at_density(double density, double initial_density) const override;
  // The neck half-angle theta(tau) [rad].
  double angle(double tau) const;
};

// Hopper (1990) exact solution for two equal viscous cylinders of radius a0
// coalescing under surface tension (plane Stokes flow; physics.md 2.3). The
// shape is the conformal image of the unit circle with parameter nu from 1
// (contact) to 0 (one cylinder of radius R_f = sqrt(2) a0):
//   x/R_f = (1 - nu)/sqrt(1 + nu^2),   centre approach 1 - dL/L0 = (1 + nu)/sqrt(2 (1 + nu^2)),
//   gamma t/(eta R_f) = (pi/4) Integral_{nu^2}^{1} dk / (k sqrt(1 + k) K(k)),
// K the complete elliptic integral of the first kind (modulus k). Early necks
// grow as (tau/pi)|ln tau| (Eggers, Lister & Stone 1999), not as sqrt(tau).
// Used as a 3-D proxy (physics.md 2.3: it fits PE/PP doublets better than
// Frenkel): rho = rho0/(1 - dL/L0)^3, bounded by 1. Its density rate vanishes
// at contact, so it is a one-clock model: the densification stage, which
// integrates the density ODE from contact, does not use it.
class HopperNeckGrowth final : public NeckGrowthModel {
public:
  NeckState state(double tau, double initial_density) const override;
  std::string name() const override { return "hopper"; }
  double density_rate_at(double density, double initial_density) const override;
  double clock_at_density(double density, double initial_density) const override;
  // The map parameter nu(tau), tau = gamma t/(eta a0), and its inverse.
  double nu(double tau) const;
  static double clock_at_nu(double nu);
};

std::unique_ptr<NeckGrowthModel> make_neck_growth_model(const std::string& name);
std::vector<std::string> neck_growth_models();

}  // namespace sinter::sintering
