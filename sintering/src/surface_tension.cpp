#include "sinter/sintering/surface_tension.hpp"

#include <algorithm>

namespace sinter::sintering {

double SurfaceTension::operator()(double T) const {
  return std::max(0.1 * gamma_ref, gamma_ref + slope * (T - T_ref));
}

}  // namespace sinter::sintering
