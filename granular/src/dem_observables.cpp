// What the DEM system reports of its state: the energies (translational, rotational, potential, the elastic
// energy of the normal springs) and the recorded contact normal forces.
#include "sinter/granular/dem_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sinter::granular {

double DemSystem::translational_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (inv_mass_[i] > 0.0)  // kinematic particles are a driven body, as walls are: not counted
      e += 0.5 * mass_[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
  return e;
}

double DemSystem::rotational_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (inv_inertia_[i] > 0.0)
      e += 0.5 * inertia_[i] * (p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i]);
  return e;
}

double DemSystem::potential_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (inv_mass_[i] > 0.0) e -= mass_[i] * (g_[0] * p_.x[i] + g_[1] * p_.y[i] + g_[2] * p_.z[i]);
  return e;
}

double DemSystem::elastic_energy() const {
  double e = 0.0;
  auto hertz = [&](const PairCoefficients& c, double reff, double d) {
    const double K = c.normal == NormalModel::HertzPaper ? c.a_kn : c.a_kn * std::sqrt(reff);
    return 0.4 * K * std::pow(d, 2.5);
  };
  const std::size_t n = p_.size();
  if (nl_.offset.empty()) return 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t s = nl_.offset[i]; s < nl_.offset[i + 1]; ++s) {
      const auto j = static_cast<std::size_t>(nl_.partner[static_cast<std::size_t>(s)]);
      const auto k = static_cast<std::size_t>(s);
      double dx = p_.x[i] - p_.x[j], dy = p_.y[i] - p_.y[j], dz = p_.z[i] - p_.z[j];
      if (!nl_.image.empty()) {
        dx += nl_.image[3 * k];
        dy += nl_.image[3 * k + 1];
        dz += nl_.image[3 * k + 2];
      }
      const double d = p_.radius[i] + p_.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (d > 0.0) e += hertz(coeff(p_.type[i], p_.type[j]), p_.radius[i] * p_.radius[j] / (p_.radius[i] + p_.radius[j]), d);
    }
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& w : planes_) {
      const double dist = w.contact(p_.x[i], p_.y[i], p_.z[i]).distance;
      if (dist < p_.radius[i]) e += hertz(coeff(p_.type[i], w.type), p_.radius[i], p_.radius[i] - dist);
    }
    for (const auto& w : cylinders_) {
      const double dist = w.contact(p_.x[i], p_.y[i], p_.z[i]).distance;
      if (dist < p_.radius[i]) e += hertz(coeff(p_.type[i], w.type), p_.radius[i], p_.radius[i] - dist);
    }
  }
  return e;
}

std::vector<double> DemSystem::contact_normal_forces() const {
  std::vector<double> out;
  if (slot_fn_.size() != nl_.partner.size()) return out;
  for (std::size_t s = 0; s < slot_fn_.size(); ++s)
    if (slot_fn_[s] != 0.0) out.push_back(slot_fn_[s]);
  return out;
}
}  // namespace sinter::granular
