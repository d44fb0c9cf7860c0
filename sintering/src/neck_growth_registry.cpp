#include <functional>
#include <stdexcept>

#include "sinter/sintering/neck_growth.hpp"

namespace sinter::sintering {
namespace {
struct Entry {
  const char* name;
  std::function<std::unique_ptr<NeckGrowthModel>()> make;
};
// Adding a neck-growth model: write its class, add one row here.
const Entry kModels[] = {
    {"frenkel", [] { return std::make_unique<FrenkelNeckGrowth>(); }},
    {"pokluda", [] { return std::make_unique<PokludaNeckGrowth>(); }},
    {"hopper", [] { return std::make_unique<HopperNeckGrowth>(); }},
};
}  // namespace

std::unique_ptr<NeckGrowthModel> make_neck_growth_model(const std::string& name) {
  for (const auto& e : kModels)
    if (name == e.name) return e.make();
  throw std::invalid_argument("unknown neck-growth model '" + name + "'");
}

std::vector<std::string> neck_growth_models() {
  std::vector<std::string> names;
  for (const auto& e : kModels) names.emplace_back(e.name);
  return names;
}

}  // namespace sinter::sintering
