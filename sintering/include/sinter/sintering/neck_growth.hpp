#pragma once
// Neck-growth models: map the sintering clock tau of a packed cell to its neck
// ratio x/a, linear shrinkage and relative density. Each model is one class
// and one row in neck_growth_registry.cpp.
#include <memory>
#include <string>
#include <vector>

namespace sinter::sintering {

struct NeckState {
  double neck_ratio = 0.0;  // x/a
  double shrinkage = 0.0;   // dL/L0, linear, isotropic
  double density = 0.0;     // relative density (solid fraction), <= 1
};

class NeckGrowthModel {
public:
  virtual ~NeckGrowthModel() = default;
  // tau >= 0; initial_density = packing fraction of the cell before sintering.
  virtual NeckState state(double tau, double initial_density) const = 0;
  virtual std::string name() const = 0;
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
};

std::unique_ptr<NeckGrowthModel> make_neck_growth_model(const std::string& name);
std::vector<std::string> neck_growth_models();

}  // namespace sinter::sintering
