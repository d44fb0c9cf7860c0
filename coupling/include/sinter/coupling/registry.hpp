#pragma once
// Models are registered by name with their parameter schema and a factory.
// Adding a model: write its class, add one row to builtin_models.cpp.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sinter/coupling/parameters.hpp"
#include "sinter/coupling/schema.hpp"

namespace sinter::coupling {

struct BuildContext;

template <class Model>
class Registry {
public:
  using Factory = std::function<std::unique_ptr<Model>(const ParameterView&, const BuildContext&)>;
  struct Entry {
    ModelDescription description;
    Factory make;
  };

  void add(ModelDescription d, Factory f) { entries_.push_back({std::move(d), std::move(f)}); }

  const Entry& get(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.description.name == name) return e;
    throw std::invalid_argument("no model named '" + name + "'");
  }

  std::vector<ModelDescription> describe() const {
    std::vector<ModelDescription> out;
    for (const auto& e : entries_) out.push_back(e.description);
    return out;
  }

private:
  std::vector<Entry> entries_;
};

class DepositionModel;
class CompressionModel;
class ThermalModel;
class SinteringModel;
class RiseModel;

const Registry<DepositionModel>& deposition_registry();
const Registry<CompressionModel>& compression_registry();
const Registry<ThermalModel>& thermal_registry();
const Registry<SinteringModel>& sintering_registry();
const Registry<RiseModel>& rise_registry();

}  // namespace sinter::coupling
