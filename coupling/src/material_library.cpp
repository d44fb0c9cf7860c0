// Resolves a validated materials file into the libraries' property structs.
#include <algorithm>
#include <stdexcept>

#include "sinter/coupling/context.hpp"
#include "sinter/coupling/registry.hpp"
#include "sinter/thermal/piecewise_linear.hpp"

namespace sinter::coupling {

const Registry<sintering::ViscosityModel>& viscosity_registry();

namespace {
thermal::PiecewiseLinear to_curve(const Table2& t, const std::string& key) {
  try {
    if (t.size() == 1) return thermal::PiecewiseLinear(t.front().second);
    return thermal::PiecewiseLinear(t);
  } catch (const std::exception& e) {
    throw std::invalid_argument(key + ": " + e.what());
  }
}

}  // namespace

MaterialLibrary make_material_library(const ParameterValues& values) {
  MaterialLibrary lib;
  for (const auto& name : values.children("solids")) {
    const ParameterView p(values, "solids." + name);
    thermal::SolidProperties s;
    s.name = name;
    s.density = p.number("density");
    s.conductivity = to_curve(p.curve("conductivity"), p.prefix() + ".conductivity");
    s.specific_heat = to_curve(p.curve("specific_heat"), p.prefix() + ".specific_heat");
    s.emissivity = p.number("emissivity");
    lib.solids[name] = s;
    if (p.has("sintering.viscosity.model")) {
      const ParameterView q = p.sub("sintering");
      PolymerSintering ps;
      const auto& entry = viscosity_registry().get(q.text("viscosity.model"));
      ps.viscosity = entry.make(q.sub("viscosity"), BuildContext{});
      ps.surface_tension = {q.number("surface_tension"), q.number("surface_tension_T_ref"),
                            q.number("surface_tension_slope")};
      ps.degradation_temperature = q.number("degradation_temperature");
      ps.sintering_temperature = q.number("sintering_temperature");
      ps.degradation.pre_exponential = q.number("degradation_pre_exponential");
      ps.degradation.activation_energy = q.number("degradation_activation_energy");
      ps.degradation.order = q.number("degradation_order");
      lib.sintering[name] = std::move(ps);
    }
  }
  for (const auto& name : values.children("gases")) {
    const ParameterView p(values, "gases." + name);
    thermal::GasProperties g;
    g.name = name;
    g.density = p.number("density");
    g.conductivity = to_curve(p.curve("conductivity"), p.prefix() + ".conductivity");
    g.specific_heat = p.number("specific_heat");
    lib.gases[name] = g;
  }
  for (const auto& name : values.children("powders")) {
    const ParameterView p(values, "powders." + name);
    PowderKind k;
    k.name = name;
    k.material = p.text("material");
    k.diameter = p.number("diameter");
    k.compaction_compressibility = p.number("compaction_compressibility");
    k.compaction_half_pressure = p.number("compaction_half_pressure");
    k.loose_packing = p.number("loose_packing");
    if (!lib.solids.count(k.material))
      throw std::invalid_argument("powders." + name + ".material: '" + k.material + "' is not a solid in this file");
    lib.powders[name] = k;
  }
  return lib;
}

}  // namespace sinter::coupling
