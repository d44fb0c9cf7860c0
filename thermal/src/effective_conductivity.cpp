// Effective conductivity models of a packed bed of spheres in a stagnant gas,
// and the name -> factory registry. Adding a model = one class + one row in
// kRegistry below. Formulas: docs physics.md sections 4.1 and 4.2.
#include "sinter/thermal/effective_conductivity.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string_view>

namespace sinter::thermal {
namespace {

void check_arguments(std::string_view model, double k_solid, double k_gas, double packing) {
  if (!(k_solid > 0.0) || !(k_gas > 0.0) || !std::isfinite(k_solid) || !std::isfinite(k_gas)) {
    throw std::invalid_argument(std::string(model) +
                                ": conductivities must be positive and finite");
  }
  if (!(packing >= 0.0 && packing <= 1.0)) {
    throw std::invalid_argument(std::string(model) + ": packing must lie in [0, 1]");
  }
}

// Zehner-Schluender (1970) core conductivity k_c / k_f of the unit cell, without
// radiation, flattening or Knudsen reduction:
//   N   = 1 - B/kp
//   k_c = 2/N [ B (kp - 1)/(N^2 kp) ln(kp/B) - (B + 1)/2 - (B - 1)/N ]
// The bracket loses its 1/N terms by cancellation as N -> 0 (B -> kp). With
// u = 1 - N = B/kp and -ln(u) = sum N^m/m the bracket expands to
//   N (2 kp + 1)/6 - (kp - 1) sum_{m>=2} N^m / ((m+1)(m+2)),
// so k_c = (2 kp + 1)/3 - 2 (kp - 1) sum_{m>=2} N^(m-1) / ((m+1)(m+2)),
// used for |N| < 0.05 (30 terms: truncation < 1e-38).
double zs_core(double kp, double B) {
  const double N = 1.0 - B / kp;
  if (std::abs(N) < 0.05) {
    double sum = 0.0;
    double Np = 1.0;  // N^(m-1)
    for (int m = 2; m < 32; ++m) {
      Np *= N;
      const double md = static_cast<double>(m);
      sum += Np / ((md + 1.0) * (md + 2.0));
    }
    return (2.0 * kp + 1.0) / 3.0 - 2.0 * (kp - 1.0) * sum;
  }
  const double log_term = B * (kp - 1.0) / (N * N * kp) * std::log(kp / B);
  return 2.0 / N * (log_term - 0.5 * (B + 1.0) - (B - 1.0) / N);
}

class ZehnerSchlunder final : public EffectiveConductivityModel {
public:
  static constexpr double kShapeFactor = 1.25;   // spheres
  static constexpr double kBlendStart = 0.95;    // packing above which we blend to k_solid

  double conductivity(double k_solid, double k_gas, double packing) const override {
    check_arguments("zehner_schlunder", k_solid, k_gas, packing);
    if (packing <= 0.0) return k_gas;
    if (packing > kBlendStart) {
      const double k_blend = bed(k_solid, k_gas, kBlendStart);
      const double w = (packing - kBlendStart) / (1.0 - kBlendStart);
      return k_blend + w * (k_solid - k_blend);
    }
    return bed(k_solid, k_gas, packing);
  }
  std::string name() const override { return "zehner_schlunder"; }

private:
  // k_bed / k_f = 1 - sqrt(1 - psi) + sqrt(1 - psi) k_c, psi = porosity = 1 - packing.
  static double bed(double k_solid, double k_gas, double packing) {
    const double psi = 1.0 - packing;
    const double kp = k_solid / k_gas;
    const double B = kShapeFactor * std::pow(packing / psi, 10.0 / 9.0);
    if (!(B > 0.0)) return k_gas;  // packing so small that B underflows
    const double s = std::sqrt(packing);
    return k_gas * (1.0 - s + s * zs_core(kp, B));
  }
};

// Maxwell-Eucken lower bound: gas continuous, solid spheres dispersed.
//   k = k_f [2 k_f + k_s + 2 phi (k_s - k_f)] / [2 k_f + k_s - phi (k_s - k_f)]
class MaxwellLower final : public EffectiveConductivityModel {
public:
  double conductivity(double k_solid, double k_gas, double packing) const override {
    check_arguments("maxwell_lower", k_solid, k_gas, packing);
    const double d = k_solid - k_gas;
    return k_gas * (2.0 * k_gas + k_solid + 2.0 * packing * d) /
           (2.0 * k_gas + k_solid - packing * d);
  }
  std::string name() const override { return "maxwell_lower"; }
};

// Maxwell-Eucken upper bound: solid continuous, gas pores dispersed (psi = 1 - phi).
//   k = k_s [2 k_s + k_f - 2 psi (k_s - k_f)] / [2 k_s + k_f + psi (k_s - k_f)]
class MaxwellUpper final : public EffectiveConductivityModel {
public:
  double conductivity(double k_solid, double k_gas, double packing) const override {
    check_arguments("maxwell_upper", k_solid, k_gas, packing);
    const double psi = 1.0 - packing;
    const double d = k_solid - k_gas;
    return k_solid * (2.0 * k_solid + k_gas - 2.0 * psi * d) /
           (2.0 * k_solid + k_gas + psi * d);
  }
  std::string name() const override { return "maxwell_upper"; }
};

template <class Model>
std::unique_ptr<EffectiveConductivityModel> make() {
  return std::make_unique<Model>();
}

struct RegistryRow {
  std::string_view name;
  std::unique_ptr<EffectiveConductivityModel> (*factory)();
};

constexpr std::array kRegistry{
    RegistryRow{"zehner_schlunder", &make<ZehnerSchlunder>},
    RegistryRow{"maxwell_lower", &make<MaxwellLower>},
    RegistryRow{"maxwell_upper", &make<MaxwellUpper>},
};

}  // namespace

std::unique_ptr<EffectiveConductivityModel> make_effective_conductivity(const std::string& name) {
  for (const auto& row : kRegistry) {
    if (row.name == name) return row.factory();
  }
  std::string known;
  for (const auto& row : kRegistry) {
    if (!known.empty()) known += ", ";
    known += row.name;
  }
  throw std::invalid_argument("unknown effective conductivity model '" + name +
                              "' (known: " + known + ")");
}

std::vector<std::string> effective_conductivity_models() {
  std::vector<std::string> names;
  names.reserve(kRegistry.size());
  for (const auto& row : kRegistry) names.emplace_back(row.name);
  return names;
}

}  // namespace sinter::thermal
