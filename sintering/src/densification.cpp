#include "sinter/sintering/densification.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sinter::sintering {
namespace {
// Dormand-Prince 5(4) (Hairer, Norsett & Wanner, Solving ODEs I, table 5.2).
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
// b - b*, the embedded 4th-order error estimate.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
constexpr double kRtol = 1e-10, kAtol = 1e-13;  // on u = (1 - rho)^(1/3), which is O(0.1-0.7)
constexpr int kMaxSteps = 100000;               // never reached: see the header
constexpr double kAtArrest = 1e-9;               // 1 - e/e_max below which a network counts as arrested
}  // namespace

DensificationModel::DensificationModel(std::shared_ptr<const NeckGrowthModel> neck,
                                       std::shared_ptr<const ViscosityModel> viscosity, SurfaceTension gamma,
                                       double particle_radius, DensificationParameters p)
    : neck_(std::move(neck)), viscosity_(std::move(viscosity)), gamma_(gamma), a0_(particle_radius), p_(p) {
  if (!neck_ || !viscosity_) throw std::invalid_argument("DensificationModel: no neck-growth or viscosity model");
  if (!(a0_ > 0.0)) throw std::invalid_argument("DensificationModel: particle radius must be positive");
  if (!(p_.switch_density > 0.0 && p_.switch_density < 1.0))
    throw std::invalid_argument("DensificationModel: switch density must be in (0, 1)");
  if (!(p_.switch_width >= 0.0)) throw std::invalid_argument("DensificationModel: switch width must be >= 0");
  if (!(p_.pores_per_particle > 0.0))
    throw std::invalid_argument("DensificationModel: pores per particle must be positive");
  if (!(p_.network_strain_limit >= 0.0))
    throw std::invalid_argument("DensificationModel: network strain limit must be >= 0");
  if (!(p_.network_modulus >= 0.0)) throw std::invalid_argument("DensificationModel: network modulus must be >= 0");
  if (p_.network_modulus > 0.0 && p_.network_strain_limit > 0.0)
    throw std::invalid_argument("DensificationModel: a network has a strain limit or a modulus, not both");
  cbrt_n_ = std::cbrt(p_.pores_per_particle);
}

double DensificationModel::arrest_strain(double density, double T, double P) const {
  if (p_.network_modulus > 0.0) {
    const double rho = std::clamp(density, 0.0, 1.0);
    return (3.0 * gamma_(T) * rho * rho / a0_ + loading_factor(rho) * P) / p_.network_modulus;
  }
  return p_.network_strain_limit;
}

double DensificationModel::network_factor(double density, double initial_density, double T, double P) const {
  const double e_max = arrest_strain(density, T, P);
  if (e_max <= 0.0) return p_.network_modulus > 0.0 ? 0.0 : 1.0;
  const double e = 1.0 - std::cbrt(initial_density / std::max(density, initial_density));
  return std::max(0.0, 1.0 - e / e_max);
}

double DensificationModel::network_factor(double density, double initial_density) const {
  return network_factor(density, initial_density, gamma_.T_ref, 0.0);
}

double DensificationModel::network_density_limit(double initial_density) const {
  if (p_.network_strain_limit <= 0.0) return 1.0;
  const double f = 1.0 - p_.network_strain_limit;
  return std::min(1.0, initial_density / (f * f * f));
}

double DensificationModel::loading_factor(double density) const {
  switch (p_.loading) {
    case Loading::Die: return density;
    case Loading::FreeSides: return 1.0 / 3.0;
    case Loading::Hydrostatic: break;
  }
  return 1.0;
}

double DensificationModel::closed_pore_weight(double density) const {
  if (p_.switch_width <= 0.0) return density >= p_.switch_density ? 1.0 : 0.0;
  const double x = std::clamp((density - (p_.switch_density - p_.switch_width)) / p_.switch_width, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double DensificationModel::reduced_rate(double density, double initial_density, double p_hat) const {
  const double rho = std::max(density, initial_density);
  return unarrested_rate(density, initial_density, p_hat) *
         network_factor(rho, initial_density, gamma_.T_ref, p_hat * gamma_.gamma_ref / a0_);
}

double DensificationModel::unarrested_rate(double density, double initial_density, double p_hat) const {
  if (density >= 1.0) return 0.0;
  const double rho = std::max(density, initial_density);
  p_hat *= loading_factor(rho);
  const double w = closed_pore_weight(rho);
  double r = 0.0;
  if (w < 1.0) r += (1.0 - w) * neck_->density_rate_at(rho, initial_density) * (1.0 + p_hat / (3.0 * rho * rho));
  if (w > 0.0) {
    const double phi = 1.0 - rho;  // porosity
    r += w * (1.5 * cbrt_n_ * std::cbrt(phi * phi * rho) + 0.75 * p_hat * phi);
  }
  return r;
}

double DensificationModel::rate(double density, double initial_density, double T, double P) const {
  const double eta = viscosity_->viscosity(T);
  if (!std::isfinite(eta)) return 0.0;
  const double g = gamma_(T);
  const double rho = std::max(density, initial_density);
  return g / (eta * a0_) * unarrested_rate(density, initial_density, P * a0_ / g) *
         network_factor(rho, initial_density, T, P);
}

// du/dt with u = (1 - rho)^(1/3): du = -d rho / (3 u^2). The closed-pore term
// is written out so it stays regular at u = 0:
//   MS free:      -(gamma/(eta a0)) 1/2 N^(1/3) rho^(1/3),    MS pressure: -(P/eta) u/4.
double DensificationModel::du_dt(double u, double initial_density, double T, double P) const {
  const double eta = viscosity_->viscosity(T);
  if (!std::isfinite(eta)) return 0.0;
  // Trial stages of a rejected step may leave [rho0, 1]; the rates are evaluated inside it.
  const double rho = std::clamp(1.0 - u * u * u, initial_density, 1.0);
  const double kg = gamma_(T) / (eta * a0_), kp = P * loading_factor(rho) / eta;
  const double w = closed_pore_weight(rho);
  double r = 0.0;
  if (w < 1.0)  // here rho < switch density < 1, so u > 0
    r += (1.0 - w) * neck_->density_rate_at(rho, initial_density) * (kg + kp / (3.0 * rho * rho)) / (3.0 * u * u);
  if (w > 0.0) r += w * (kg * 0.5 * cbrt_n_ * std::cbrt(rho) + kp * 0.25 * u);
  return -r * network_factor(rho, initial_density, T, P);
}

template <class Env>
bool DensificationModel::integrate(double& u, double initial_density, double duration, const Env& env,
                                   int& steps) const {
  const auto f = [&](double t, double x) {
    double T = 0.0, P = 0.0;
    env(t, T, P);
    return du_dt(x, initial_density, T, P);
  };
  // The network's arrest factor at (t, x): the rate is exactly zero where it is 0 (past the strain limit). A
  // strain-limit network's limit does not depend on T or P: past it is x <= u_limit, no lookup of the history.
  const double u_limit = p_.network_strain_limit > 0.0 ? std::cbrt(1.0 - network_density_limit(initial_density)) : 0.0;
  const auto arrest = [&](double t, double x) {
    if (p_.network_strain_limit > 0.0)
      return network_factor(std::clamp(1.0 - x * x * x, initial_density, 1.0), initial_density);
    double T = 0.0, P = 0.0;
    env(t, T, P);
    return network_factor(std::clamp(1.0 - x * x * x, initial_density, 1.0), initial_density, T, P);
  };
  const auto past_arrest = [&](double t, double x) {
    return p_.network_strain_limit > 0.0 ? x <= u_limit : arrest(t, x) == 0.0;
  };
  double t = 0.0, h = duration;
  double k1 = f(0.0, u);
  for (;;) {
    if (++steps > kMaxSteps) throw std::runtime_error("DensificationModel: step limit reached");
    bool last = false;
    if (t + h >= duration * (1.0 - 1e-14)) {
      h = duration - t;
      last = true;
    }
    const double x2 = u + h * a21 * k1;
    const double k2 = f(t + c2 * h, x2);
    const double x3 = u + h * (a31 * k1 + a32 * k2);
    const double k3 = f(t + c3 * h, x3);
    const double x4 = u + h * (a41 * k1 + a42 * k2 + a43 * k3);
    const double k4 = f(t + c4 * h, x4);
    const double x5 = u + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4);
    const double k5 = f(t + c5 * h, x5);
    const double x6 = u + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5);
    const double k6 = f(t + h, x6);
    const double u5 = u + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const double k7 = f(t + h, u5);
    // A step whose stages overshoot the network's arrest sees zero rates there and can be accepted with zero
    // error while the state has not moved: one step over a fast exposure would then leave the cell as it
    // was. Such a step is retried shorter, unless the state is already at the arrest (to 1e-9 of its strain).
    if (p_.network_strain_limit > 0.0 || p_.network_modulus > 0.0) {
      const bool moving = arrest(t, u) > kAtArrest;
      if (moving && (past_arrest(t + c2 * h, x2) || past_arrest(t + c3 * h, x3) || past_arrest(t + c4 * h, x4) ||
                     past_arrest(t + c5 * h, x5) || past_arrest(t + h, x6) || past_arrest(t + h, u5))) {
        h *= 0.25;
        continue;
      }
    }
    const double err = std::abs(h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7)) /
                       (kAtol + kRtol * std::max(std::abs(u), std::abs(u5)));
    if (err <= 1.0) {
      t = last ? duration : t + h;
      if (u5 < u) {  // u never increases: density never decreases
        u = u5;
        k1 = k7;  // first-same-as-last
      } else if (!last) {
        k1 = f(t, u);
      }
      if (u <= 0.0 || 1.0 - u * u * u >= 1.0) return true;  // pores closed (or rounded shut)
      if (last) return false;
    }
    h *= err == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
  }
}

namespace {
void check_pressure(double P) {
  if (!(P >= 0.0)) throw std::invalid_argument("DensificationModel: the external pressure must be >= 0");
}
}  // namespace

int DensificationModel::advance(DensificationState& s, double T0, double T1, double P0, double P1,
                                double dt) const {
  check_pressure(P0);
  check_pressure(P1);
  if (!(dt > 0.0) || s.density >= 1.0) return 0;
  // No flow at either end of a linear ramp: no flow anywhere on it (eta is infinite exactly below Tg).
  if (!std::isfinite(viscosity_->viscosity(T0)) && !std::isfinite(viscosity_->viscosity(T1))) return 0;
  const double rho0 = std::min(s.initial_density, s.density);
  const auto env = [&](double t, double& T, double& P) {
    const double x = t / dt;
    T = T0 + (T1 - T0) * x;
    P = P0 + (P1 - P0) * x;
  };
  double u = std::cbrt(1.0 - s.density);
  int steps = 0;
  const bool dense = integrate(u, rho0, dt, env, steps);
  s.density = dense ? 1.0 : std::max(s.density, std::min(1.0, 1.0 - u * u * u));
  s.density = std::min(s.density, network_density_limit(rho0));  // an integrator step may overshoot it by ~rtol
  return steps;
}

int DensificationModel::advance(DensificationState& s, std::span<const double> times,
                                std::span<const double> temperatures, std::span<const double> pressures) const {
  if (temperatures.size() != times.size() || pressures.size() != times.size())
    throw std::invalid_argument("DensificationModel: times, temperatures and pressures differ in length");
  for (double P : pressures) check_pressure(P);
  if (times.size() < 2 || s.density >= 1.0) return 0;
  const double duration = times.back() - times.front();
  if (!(duration > 0.0)) return 0;
  if (std::none_of(temperatures.begin(), temperatures.end(),
                   [&](double T) { return std::isfinite(viscosity_->viscosity(T)); }))
    return 0;  // no flow at any sample: none between them either
  const double rho0 = std::min(s.initial_density, s.density);
  double u = std::cbrt(1.0 - s.density);
  int steps = 0;
  bool dense = false;
  // Only the runs of sample intervals in which the melt flows at an end are integrated, each from its start.
  // Across a stretch below Tg the rate is exactly zero; an adaptive step spanning one can land every stage
  // there (Dormand-Prince's second stage does not enter the solution or its error) and be accepted with
  // err = 0, stepping over the whole exposure: a window-side cell that heats and cools within the first step
  // would not densify at all.
  const auto flows = [&](std::size_t k) { return std::isfinite(viscosity_->viscosity(temperatures[k])); };
  const std::size_t n = times.size();
  std::size_t first = 0;
  bool flows_first = flows(0);  // each sample's viscosity is evaluated once (twice at a run's end)
  while (first + 1 < n && !dense) {
    const bool flows_next = flows(first + 1);
    if (!flows_first && !flows_next) {
      ++first;
      flows_first = flows_next;
      continue;
    }
    std::size_t last = first + 1;
    bool flows_last = flows_next;
    while (last + 1 < n) {
      const bool flows_after = flows(last + 1);
      if (!flows_last && !flows_after) break;
      ++last;
      flows_last = flows_after;
    }
    const double t0 = times[first], run = times[last] - t0;
    const auto env = [&](double t, double& T, double& P) {
      const double at = t0 + t;
      // the sample interval [times[k], times[k+1]] holding `at`, within the run
      const auto it = std::upper_bound(times.begin() + static_cast<std::ptrdiff_t>(first),
                                       times.begin() + static_cast<std::ptrdiff_t>(last) + 1, at);
      const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - times.begin()), first + 1, last) - 1;
      const double span = times[k + 1] - times[k];
      const double x = span > 0.0 ? std::clamp((at - times[k]) / span, 0.0, 1.0) : 1.0;
      T = temperatures[k] + (temperatures[k + 1] - temperatures[k]) * x;
      P = pressures[k] + (pressures[k + 1] - pressures[k]) * x;
    };
    if (run > 0.0) dense = integrate(u, rho0, run, env, steps);
    first = last;
    flows_first = flows_last;
  }
  s.density = dense ? 1.0 : std::max(s.density, std::min(1.0, 1.0 - u * u * u));
  s.density = std::min(s.density, network_density_limit(rho0));  // an integrator step may overshoot it by ~rtol
  return steps;
}

double DensificationModel::neck_ratio(const DensificationState& s) const {
  const double rho0 = std::min(s.initial_density, s.density);
  return neck_->state(neck_->clock_at_density(s.density, rho0), rho0).neck_ratio;
}

}  // namespace sinter::sintering
