// Pokluda's two-sphere geometry as a viscous contact law; see neck_contact_law.hpp for the equations.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "sinter/sintering/neck_contact_law.hpp"

namespace sinter::sintering {

NeckContactState PokludaNeckContact::at_approach(double u) const {
  const double m = pokluda_one_minus_cos_at_shrinkage(0.5 * std::clamp(u, 0.0, max_approach()));
  const double c = 1.0 - m, s = std::sqrt(m * (2.0 - m));
  const double r = std::cbrt(4.0 / ((1.0 + c) * (1.0 + c) * (2.0 - c)));
  const double one_plus_c_13 = std::cbrt(1.0 + c), two_minus_c_13 = std::cbrt(2.0 - c);
  NeckContactState st;
  st.angle = std::atan2(s, c);
  st.neck_ratio = r * s;
  st.force = std::numbers::pi * r * c * (1.0 + c);
  st.resistance = std::numbers::pi / std::cbrt(2.0) * one_plus_c_13 * (1.0 + c) * two_minus_c_13 * two_minus_c_13;
  st.free_rate = st.force / st.resistance;
  return st;
}

namespace {
struct Entry {
  const char* name;
  std::function<std::unique_ptr<NeckContactLaw>()> make;
};
// Adding a contact law: write its class, add one row here.
const Entry kLaws[] = {
    {"pokluda", [] { return std::make_unique<PokludaNeckContact>(); }},
};
}  // namespace

std::unique_ptr<NeckContactLaw> make_neck_contact_law(const std::string& name) {
  for (const auto& e : kLaws)
    if (name == e.name) return e.make();
  throw std::invalid_argument("unknown neck contact law '" + name + "'");
}

std::vector<std::string> neck_contact_laws() {
  std::vector<std::string> names;
  for (const auto& e : kLaws) names.emplace_back(e.name);
  return names;
}

}  // namespace sinter::sintering
