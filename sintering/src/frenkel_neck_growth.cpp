#include <algorithm>
#include <cmath>

#include "sinter/sintering/neck_growth.hpp"

namespace sinter::sintering {

NeckState FrenkelNeckGrowth::state(double tau, double initial_density) const {
  NeckState s;
  const double t = std::max(0.0, tau);
  s.neck_ratio = std::sqrt(1.5 * t);
  s.shrinkage = 0.75 * t;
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

}  // namespace sinter::sintering
