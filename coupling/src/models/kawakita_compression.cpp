#include "kawakita_compression.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace sinter::coupling {

ModelDescription KawakitaCompression::description() {
  return {"kawakita",
          "The powder's compaction law (Kawakita: phi = phi_d/(1 - a s), s = P/(P + P_half)): the "
          "platform's descent sets the bed's pressure, up to the escape pressure past which powder flows out "
          "laterally (reported); or a weight presses a confined bed.",
          {text("mode", "descent",
                "descent: the platform descends by `descent` (the printer); load: `pressure` presses a confined bed "
                "(a weight on a part in its holder)")
               .one_of({"descent", "load"}),
           number("descent", 500e-6, "m", "platform descent onto the fresh layer (mode = descent)").at_least(0.0),
           number("escape_pressure", 8870.0, "Pa",
                  "bed pressure at which the pressed powder flows out from under the platform (mode = descent)")
               .above(0.0)
               .at_most(1e9),
           number("pressure", 0.0, "Pa", "the weight's pressure on the confined bed (mode = load)").range(0.0, 1e9),
           number("compressibility", 0.0, "",
                  "the law's a, the volume strain under an unbounded load; 0: the powder's "
                  "(powders.<kind>.compaction_compressibility)")
               .range(0.0, 0.5),
           number("half_pressure", 0.0, "Pa",
                  "pressure of half the rearrangement, 1/b of Kawakita; 0: the powder's "
                  "(powders.<kind>.compaction_half_pressure)")
               .range(0.0, 1e9)}};
}

KawakitaCompression::KawakitaCompression(const ParameterView& p, const BuildContext& ctx)
    : load_(p.text("mode") == "load"),
      descent_(p.number("descent")),
      escape_pressure_(p.number("escape_pressure")),
      pressure_(p.number("pressure")) {
  law_.compressibility =
      p.number("compressibility") > 0.0 ? p.number("compressibility") : ctx.powder.compaction_compressibility;
  law_.half_pressure = p.number("half_pressure") > 0.0 ? p.number("half_pressure") : ctx.powder.compaction_half_pressure;
  law_.loose_packing = ctx.powder.loose_packing;
  const std::string powder = "powders." + ctx.powder.name;
  if (!(law_.compressibility > 0.0))
    throw std::invalid_argument(fmt::format("{}.compaction_compressibility: {} = \"kawakita\" needs the powder's "
                                            "compressibility (set it in the materials file or as {}.compressibility)",
                                            powder, p.prefix() + ".model", p.prefix()));
  if (!(law_.half_pressure > 0.0))
    throw std::invalid_argument(fmt::format("{}.compaction_half_pressure: {} = \"kawakita\" needs the powder's half "
                                            "pressure (set it in the materials file or as {}.half_pressure)",
                                            powder, p.prefix() + ".model", p.prefix()));
}

CompressedLayer KawakitaCompression::compress(const FreshLayer& layer) {
  if (!load_ && descent_ >= layer.thickness)
    throw std::invalid_argument(fmt::format("compression.descent ({} m) must be smaller than the deposited thickness "
                                            "({} m)", descent_, layer.thickness));
  if (layer.packing_profile.empty() && std::isnan(layer.packing)) {  // a validating dry run: the geometry only
    CompressedLayer c;
    c.thickness = load_ ? layer.thickness : layer.thickness - descent_;
    c.packing = layer.packing;
    c.temperature = layer.temperature;
    return c;
  }
  const std::vector<double> deposited =
      layer.packing_profile.empty() ? std::vector<double>{layer.packing} : layer.packing_profile;
  const granular::LayerCompaction r =
      load_ ? granular::compact_under_pressure(law_, deposited, layer.thickness, pressure_)
            : granular::compact_to_thickness(law_, deposited, layer.thickness, layer.thickness - descent_,
                                             escape_pressure_);
  CompressedLayer c;
  c.thickness = r.thickness;
  c.temperature = layer.temperature;
  c.escaped_solid_fraction = r.escaped_fraction;
  c.compaction_pressure = r.pressure;
  double sum = 0.0;
  for (double phi : r.packing) sum += phi;
  c.packing = sum / static_cast<double>(r.packing.size());
  if (!layer.packing_profile.empty()) c.packing_profile = r.packing;
  return c;
}

}  // namespace sinter::coupling
