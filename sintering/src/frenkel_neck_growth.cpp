#include <algorithm>
#include <cmath>

#include "sinter/sintering/neck_growth.hpp"

namespace sinter::sintering {

NeckState isotropic_centre_approach(double neck_ratio, double shrinkage, double initial_density) {
  NeckState s;
  s.neck_ratio = neck_ratio;
  s.shrinkage = shrinkage;
  // Full density is reached when rho0/(1 - dL)^3 = 1; beyond it the early-stage
  // geometry no longer applies and the cell is dense.
  const double dense_shrinkage = 1.0 - std::cbrt(initial_density);
  if (s.shrinkage >= dense_shrinkage) {
    s.shrinkage = dense_shrinkage;
    s.density = 1.0;
  } else {
    const double f = 1.0 - s.shrinkage;
    s.density = std::min(1.0, initial_density / (f * f * f));
  }
  return s;
}

NeckState FrenkelNeckGrowth::state(double tau, double initial_density) const {
  const double t = std::max(0.0, tau);
  return isotropic_centre_approach(std::sqrt(1.5 * t), 0.75 * t, initial_density);
}

// rho = rho0 (1 - 3/4 tau)^-3, so d rho / d tau = 9/4 rho0 (1 - 3/4 tau)^-4 = 9/4 rho0 (rho/rho0)^(4/3).
double FrenkelNeckGrowth::density_rate_at(double density, double initial_density) const {
  const double r = std::max(density, initial_density) / initial_density;
  return 2.25 * initial_density * r * std::cbrt(r);
}

double FrenkelNeckGrowth::clock_at_density(double density, double initial_density) const {
  const double rho = std::min(std::max(density, initial_density), 1.0);
  return std::max(0.0, 1.0 - std::cbrt(initial_density / rho)) / 0.75;
}

}  // namespace sinter::sintering
