#pragma once
// Densification of a packed cell, neck growth through to closed pores, with an
// external pressure. A cell's state is its density (and the packing it started
// from); it is advanced over a time step with T and P linear in time.
//
// Rate, with tau the sintering clock (d tau = gamma/(eta a0) dt) and the
// reduced pressure p = P a0 / gamma:
//   d rho/d tau = (1 - w) R1(rho) (1 + p / (3 rho^2))                   neck stage
//               + w [ 3/2 N^(1/3) (1 - rho)^(2/3) rho^(1/3) + 3/4 p (1 - rho) ]   closed pores
// - R1: the neck-growth model's own free rate at this density (Frenkel or
//   Pokluda, neck_growth.hpp). Pressure adds to the sintering stress
//   sigma_s = 3 gamma rho^2 / a0 of the Skorohod-Olevsky law (physics.md 3.1,
//   3.2: every loading mode there has d rho/dt proportional to p + sigma_s), so
//   it multiplies the free rate by 1 + P / sigma_s.
// - The closed-pore term is Mackenzie-Shuttleworth with applied pressure
//   (physics.md 2.4): d rho/dt = 3/(4 eta) (1 - rho) (P + 2 gamma / r),
//   r = [3 (1 - rho) / (4 pi n rho)]^(1/3), n = N / (4/3 pi a0^3) pores per unit
//   solid volume (N pores per particle, about 1).
// - w(rho): 0 below switch_density - switch_width, 1 above switch_density,
//   smoothstep 3x^2 - 2x^3 between, so the rate (hence d rho/dt) is continuous
//   in rho and in time; switch_width = 0 gives a hard switch (rho continuous,
//   d rho/dt jumps).
// Without pressure, below the blend and without a network strain limit the
// state is exactly the neck model's rho(tau): the ODE is autonomous in tau.
//
// Numerics: the ODE is integrated in u = (1 - rho)^(1/3), in which the
// closed-pore term is smooth up to and through rho = 1 (free MS closes pores in
// finite time), by adaptive Dormand-Prince 5(4) in time with T(t), P(t) linear
// over the step, local error 1e-10 relative, over each run of the history in which
// the melt flows (a step across a stretch below Tg could land every stage where the
// rate is zero), retrying a step whose stages overshoot a network's arrest (zero
// rate there too). The only equilibrium is rho = 1,
// reached (or rounded to) within a bounded number of steps however large the
// step or the pressure, so any step is stable. Density never decreases and
// never exceeds 1.
#include <memory>
#include <span>

#include "sinter/sintering/neck_growth.hpp"
#include "sinter/sintering/surface_tension.hpp"
#include "sinter/sintering/viscosity.hpp"

namespace sinter::sintering {

// How an applied pressure P loads the cell (physics.md 3.2, Skorohod-Olevsky
// closed forms): the load term of d rho/dt relative to hydrostatic (HIP) loading
// is rho for a uniaxial P in a rigid die (the printer's layer, confined
// laterally by the container and the surrounding bed), 1/3 for a uniaxial P
// with free sides (sinter-forging). The free-sintering term is not changed.
enum class Loading { Hydrostatic, Die, FreeSides };

struct DensificationParameters {
  double switch_density = 0.90;    // closed-pore (MS) stage alone above it
  double switch_width = 0.02;      // blending window below switch_density; 0 = hard switch
  double pores_per_particle = 1.0; // N: n = N / (4/3 pi a0^3)
  // Crosslinked (network) polymer: the linear shrinkage e = 1 - (rho0/rho)^(1/3) cannot exceed the
  // network's strain limit e_max; both stage rates are multiplied by (1 - e/e_max), so e approaches
  // e_max exponentially (a Kelvin-Voigt-like elastic arrest of viscous flow) whatever the pressure.
  // 0 = linear (uncrosslinked) melt, no limit.
  double network_strain_limit = 0.0;
  // Rubbery network (Kelvin-Voigt: an elastic network of modulus G beside the viscous flow): the arrest strain
  // follows the stress that drives the flow, e_max = (sigma_s + L(rho) P) / G with sigma_s = 3 gamma rho^2 / a0
  // and L the loading factor, so a pressure held while sintering strains it further. 0 = none. Exclusive with
  // network_strain_limit.
  double network_modulus = 0.0;  // Pa
  Loading loading = Loading::Hydrostatic;
};

struct DensificationState {
  double density = 0.0;          // relative density, in [initial_density, 1]
  double initial_density = 0.0;  // packing when the cell started sintering (neck-stage geometry)
};

class DensificationModel {
public:
  // `viscosity` must be +infinity exactly where the melt does not flow (below Tg).
  DensificationModel(std::shared_ptr<const NeckGrowthModel> neck, std::shared_ptr<const ViscosityModel> viscosity,
                     SurfaceTension gamma, double particle_radius, DensificationParameters p = {});

  // Factor (1 - e/e_max) of a crosslinked network's strain limit (1 without one; 0 at the limit). A rubbery
  // network's e_max depends on T and P (network_modulus); the overload without them takes P = 0 and
  // gamma at its reference temperature.
  double network_factor(double density, double initial_density) const;
  double network_factor(double density, double initial_density, double T, double P) const;
  // The arrest strain e_max at this state (0: no network).
  double arrest_strain(double density, double T, double P) const;
  // The density at the network's strain limit, rho0/(1 - e_max)^3 (1 without a limit, or for a rubbery
  // network, whose limit moves with T and P).
  double network_density_limit(double initial_density) const;
  // Hydrostatic equivalent of a unit applied pressure at this density (Loading).
  double loading_factor(double density) const;
  // Weight w of the closed-pore stage at this density.
  double closed_pore_weight(double density) const;
  // d rho / d tau at reduced applied pressure p_hat = P a0 / gamma; 0 at rho >= 1.
  double reduced_rate(double density, double initial_density, double p_hat) const;
  // d rho / dt [1/s] at temperature T [K] and external pressure P [Pa].
  double rate(double density, double initial_density, double T, double P) const;
  // Advance over a step of length dt [s], T from T0 to T1 and P from P0 to P1
  // linearly (P >= 0: the hydrostatic part of the applied stress, Pa). Returns
  // the number of integrator steps taken (0 when nothing changes).
  int advance(DensificationState& s, double T0, double T1, double P0, double P1, double dt) const;
  // Advance over a sampled history, T and P linear between the samples at
  // `times` (non-decreasing; all three spans the same length): the same as
  // advancing interval by interval, with steps free to span many samples.
  int advance(DensificationState& s, std::span<const double> times, std::span<const double> temperatures,
              std::span<const double> pressures) const;
  // Neck ratio x/a0 of the neck model's geometry at the cell's density (a
  // diagnostic once pores have closed).
  double neck_ratio(const DensificationState& s) const;

  const DensificationParameters& parameters() const { return p_; }
  double particle_radius() const { return a0_; }

private:
  // reduced_rate without the network's factor.
  double unarrested_rate(double density, double initial_density, double p_hat) const;
  double du_dt(double u, double initial_density, double T, double P) const;
  // Integrates u over [0, duration] with T, P = env(t); true when the pores closed.
  template <class Env>
  bool integrate(double& u, double initial_density, double duration, const Env& env, int& steps) const;

  std::shared_ptr<const NeckGrowthModel> neck_;
  std::shared_ptr<const ViscosityModel> viscosity_;
  SurfaceTension gamma_;
  double a0_;
  DensificationParameters p_;
  double cbrt_n_;  // N^(1/3)
};

}  // namespace sinter::sintering
