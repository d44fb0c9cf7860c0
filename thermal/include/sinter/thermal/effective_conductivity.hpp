#pragma once
// Effective conductivity of a packed bed of solid spheres in a stagnant gas.
// Each model is one class plus one registry row (effective_conductivity.cpp).
#include <memory>
#include <string>
#include <vector>

namespace sinter::thermal {

class EffectiveConductivityModel {
public:
  virtual ~EffectiveConductivityModel() = default;
  // k_solid, k_gas in W/(m K); packing = solid volume fraction in [0, 1].
  // Must return k_gas at packing 0 and k_solid at packing 1.
  virtual double conductivity(double k_solid, double k_gas, double packing) const = 0;
  virtual std::string name() const = 0;
};

// "zehner_schlunder": Zehner-Schluender (1970) for spheres, shape factor C = 1.25,
//                     blended linearly to the dense solid above packing 0.95.
// "maxwell_lower":    Maxwell-Eucken lower bound (gas continuous).
// "maxwell_upper":    Maxwell-Eucken upper bound (solid continuous).
std::unique_ptr<EffectiveConductivityModel> make_effective_conductivity(const std::string& name);
std::vector<std::string> effective_conductivity_models();

}  // namespace sinter::thermal
