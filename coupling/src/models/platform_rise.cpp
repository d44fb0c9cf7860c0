#include "platform_rise.hpp"

namespace sinter::coupling {

ModelDescription PlatformRise::description() {
  return {"platform", "The part moves up with the platform by the compressed layer thickness.", {}};
}

PlatformRise::PlatformRise(const ParameterView&, const BuildContext&) {}

void PlatformRise::rise(BuildState& state, const CompressedLayer& layer) {
  state.platform_position += layer.thickness;
}

}  // namespace sinter::coupling
