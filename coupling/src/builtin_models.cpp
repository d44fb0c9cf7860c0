// The registry of every stage model. Adding a model: write its class (with a
// static description()), then add one row below.
#include "sinter/coupling/registry.hpp"

#include "models/column1d_thermal.hpp"
#include "models/dem_deposition.hpp"
#include "models/fv3d_thermal.hpp"
#include "models/kawakita_compression.hpp"
#include "models/library_deposition.hpp"
#include "models/oven_thermal.hpp"
#include "models/platform_compression.hpp"
#include "models/platform_rise.hpp"
#include "models/uniform_deposition.hpp"
#include "models/viscous_sintering.hpp"
#include "sinter/coupling/context.hpp"

namespace sinter::coupling {
namespace {
template <class Model, class Base>
std::unique_ptr<Base> make(const ParameterView& p, const BuildContext& ctx) {
  return std::make_unique<Model>(p, ctx);
}
}  // namespace

const Registry<DepositionModel>& deposition_registry() {
  static const auto r = [] {
    Registry<DepositionModel> reg;
    reg.add(UniformDeposition::description(), make<UniformDeposition, DepositionModel>);
    reg.add(DemDeposition::description(), make<DemDeposition, DepositionModel>);
    reg.add(LibraryDeposition::description(), make<LibraryDeposition, DepositionModel>);
    return reg;
  }();
  return r;
}

const Registry<CompressionModel>& compression_registry() {
  static const auto r = [] {
    Registry<CompressionModel> reg;
    reg.add(PlatformCompression::description(), make<PlatformCompression, CompressionModel>);
    reg.add(KawakitaCompression::description(), make<KawakitaCompression, CompressionModel>);
    return reg;
  }();
  return r;
}

const Registry<ThermalModel>& thermal_registry() {
  static const auto r = [] {
    Registry<ThermalModel> reg;
    reg.add(Column1DThermal::description(), make<Column1DThermal, ThermalModel>);
    reg.add(Fv3dThermal::description(), make<Fv3dThermal, ThermalModel>);
    reg.add(OvenThermal::description(), make<OvenThermal, ThermalModel>);
    return reg;
  }();
  return r;
}

const Registry<SinteringModel>& sintering_registry() {
  static const auto r = [] {
    Registry<SinteringModel> reg;
    reg.add(frenkel_sintering_description(), [](const ParameterView&, const BuildContext& ctx) {
      return std::unique_ptr<SinteringModel>(
          std::make_unique<ViscousSintering>(sintering::make_neck_growth_model("frenkel"), ctx));
    });
    reg.add(pokluda_sintering_description(), [](const ParameterView& p, const BuildContext& ctx) {
      return std::unique_ptr<SinteringModel>(std::make_unique<ViscousSintering>(
          sintering::make_neck_growth_model("pokluda"), densification_parameters(p), pressure_program(p), ctx));
    });
    reg.add(hopper_sintering_description(), [](const ParameterView&, const BuildContext& ctx) {
      return std::unique_ptr<SinteringModel>(
          std::make_unique<ViscousSintering>(sintering::make_neck_growth_model("hopper"), ctx));
    });
    return reg;
  }();
  return r;
}

const Registry<RiseModel>& rise_registry() {
  static const auto r = [] {
    Registry<RiseModel> reg;
    reg.add(PlatformRise::description(), make<PlatformRise, RiseModel>);
    return reg;
  }();
  return r;
}

}  // namespace sinter::coupling
