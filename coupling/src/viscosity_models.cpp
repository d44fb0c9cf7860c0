// Registry of melt-viscosity models for a solid's [sintering.viscosity] table.
#include "sinter/coupling/context.hpp"
#include "sinter/coupling/registry.hpp"

namespace sinter::coupling {

const Registry<sintering::ViscosityModel>& viscosity_registry() {
  static const auto r = [] {
    Registry<sintering::ViscosityModel> reg;
    reg.add({"wlf",
             "Williams-Landel-Ferry: log10(eta/eta_ref) = -C1 (T - T_ref)/(C2 + T - T_ref), floored at eta_plateau; "
             "no flow below T_glass.",
             {number("C1", std::nullopt, "", "WLF constant C1 at T_ref").above(0.0),
              number("C2", std::nullopt, "K", "WLF constant C2 at T_ref").above(0.0),
              number("T_ref", std::nullopt, "K", "reference temperature").above(0.0),
              number("eta_ref", std::nullopt, "Pa s", "zero-shear viscosity at T_ref").above(0.0),
              number("T_glass", std::nullopt, "K", "glass transition; no viscous flow below it").above(0.0),
              number("eta_plateau", 0.0, "Pa s",
                     "effective viscosity plateau: eta never falls below it (crosslinked or filled melt); 0 = none")
                  .at_least(0.0)}},
            [](const ParameterView& p, const BuildContext&) {
              return std::unique_ptr<sintering::ViscosityModel>(std::make_unique<sintering::WLFViscosity>(
                  sintering::WLFParameters{p.number("C1"), p.number("C2"), p.number("T_ref"), p.number("eta_ref"),
                                           p.number("T_glass"), p.number("eta_plateau")}));
            });
    reg.add({"arrhenius",
             "Arrhenius: eta = eta_ref exp(E/R (1/T - 1/T_ref)); no flow below T_glass.",
             {number("activation_energy", std::nullopt, "J/mol", "activation energy of flow").above(0.0),
              number("T_ref", std::nullopt, "K", "reference temperature").above(0.0),
              number("eta_ref", std::nullopt, "Pa s", "zero-shear viscosity at T_ref").above(0.0),
              number("T_glass", std::nullopt, "K", "glass transition; no viscous flow below it").above(0.0)}},
            [](const ParameterView& p, const BuildContext&) {
              return std::unique_ptr<sintering::ViscosityModel>(
                  std::make_unique<sintering::ArrheniusViscosity>(sintering::ArrheniusParameters{
                      p.number("activation_energy"), p.number("T_ref"), p.number("eta_ref"), p.number("T_glass")}));
            });
    return reg;
  }();
  return r;
}

}  // namespace sinter::coupling
