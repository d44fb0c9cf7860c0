#include "sinter/sintering/viscosity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sinter::sintering {

WLFViscosity::WLFViscosity(WLFParameters p) : p_(p) {
  if (!(p_.eta_ref > 0.0) || !(p_.C1 > 0.0) || !(p_.C2 > 0.0))
    throw std::invalid_argument("WLF viscosity: C1, C2 and eta_ref must be positive");
  // The WLF denominator C2 + T - T_ref must stay positive over the flow range.
  if (p_.C2 + p_.T_glass - p_.T_ref <= 0.0)
    throw std::invalid_argument("WLF viscosity: C2 + T_glass - T_ref must be positive");
  if (!(p_.eta_plateau >= 0.0)) throw std::invalid_argument("WLF viscosity: eta_plateau must be >= 0");
}

double WLFViscosity::viscosity(double T) const {
  if (T < p_.T_glass) return std::numeric_limits<double>::infinity();
  const double dT = T - p_.T_ref;
  return std::max(p_.eta_plateau, p_.eta_ref * std::pow(10.0, -p_.C1 * dT / (p_.C2 + dT)));
}

ArrheniusViscosity::ArrheniusViscosity(ArrheniusParameters p) : p_(p) {
  if (!(p_.eta_ref > 0.0) || !(p_.activation_energy > 0.0) || !(p_.T_ref > 0.0))
    throw std::invalid_argument("Arrhenius viscosity: parameters must be positive");
}

double ArrheniusViscosity::viscosity(double T) const {
  if (T < p_.T_glass) return std::numeric_limits<double>::infinity();
  constexpr double R = 8.314462618;
  return p_.eta_ref * std::exp(p_.activation_energy / R * (1.0 / T - 1.0 / p_.T_ref));
}

}  // namespace sinter::sintering
