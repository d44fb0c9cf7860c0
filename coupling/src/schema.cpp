#include "sinter/coupling/schema.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sinter/coupling/context.hpp"
#include "sinter/coupling/dem_layer.hpp"
#include "sinter/coupling/dem_scene.hpp"
#include "sinter/coupling/registry.hpp"
#include "sinter/coupling/stages.hpp"

namespace sinter::coupling {

const Registry<sintering::ViscosityModel>& viscosity_registry();

std::vector<ModelDescription> registry_models(const std::string& registry) {
  if (registry == "deposition") return deposition_registry().describe();
  if (registry == "compression") return compression_registry().describe();
  if (registry == "thermal") return thermal_registry().describe();
  if (registry == "sintering") return sintering_registry().describe();
  if (registry == "rise") return rise_registry().describe();
  if (registry == "viscosity") return viscosity_registry().describe();
  if (registry == "contact" || registry == "wall") return dem_registry_models(registry);
  throw std::invalid_argument("unknown registry '" + registry + "'");
}

const FileSchema& scene_schema() {
  static const FileSchema s = [] {
    FileSchema f;
    f.name = "scene";
    f.tables = {
        {"scene", "What the scene is and where its material data lives.",
         {text("name", "", "free-form name, copied to summary.json"),
          text("description", "", "free-form description"),
          text("hypothesis", "", "the model class the scene's fitted numbers belong to (docs/calibration.md), copied "
                                 "to summary.json"),
          text("fitted", "", "which of the scene's numbers are fitted, and to what; copied to summary.json"),
          text("materials", "materials.toml", "material data file, relative to the scene file")}},
        {"build", "The layer-by-layer build.",
         {integer("layers", std::nullopt, "number of layers to print").range(1, 10000),
          integer("cells_per_layer", 10, "finite-volume cells across each layer's thickness").range(1, 1000),
          number("initial_temperature", 298.15, "K", "temperature of the apparatus and substrate at the start").above(0.0)}},
        {"apparatus", "The printer's geometry that the pipeline needs.",
         {number("printing_diameter", 0.065, "m", "diameter of the printing platform (inner cylinder)").above(0.0)}},
        {"apparatus.window", "The solidification window in the vibrating disc (two fused-silica plates).",
         {text("material", "fused_silica", "window material ([solids.*] in the materials file)").refers_to("solids"),
          number("thickness", 10e-3, "m", "total window thickness").above(0.0),
          integer("cells", 24, "finite-volume cells across the window").range(1, 10000),
          number("grading", 1.2, "", "size ratio of neighbouring window cells, finest at the powder").range(1.0, 3.0)}},
        {"apparatus.substrate", "The oven-sintered substrate on the platform that the first layer sinters onto.",
         {number("thickness", 2e-3, "m", "substrate thickness").above(0.0),
          number("density", 0.70, "", "substrate relative density").range(0.0, 1.0).above(0.0),
          integer("cells", 8, "finite-volume cells across the substrate").range(1, 10000)}},
        {"powder", "The feedstock.",
         {text("kind", std::nullopt, "powder kind ([powders.*] in the materials file), e.g. SS or RS")
              .refers_to("powders")}},
        {"deposition", "Stage 1: a fresh layer is deposited under the part.", {}, "deposition", "uniform"},
        {"compression", "Stage 2: the platform compresses the fresh layer.", {}, "compression", "kawakita"},
        {"thermal", "Stage 3: the lamp heats the layer through the window, then it cools.", {}, "thermal", "column1d"},
        {"sintering", "Stage 4: temperature history to neck growth and density.", {}, "sintering", "frenkel"},
        {"rise", "Stage 5: the part rises for the next layer.", {}, "rise", "platform"},
        {"column", "The particle-scale build (docs/column.md): a periodic column of the real powder, layer by layer.",
         {text("fidelity", "continuum", "continuum: the layer cells only; particles: the column of spheres too")
              .one_of({"continuum", "particles"}),
          text("coupling", "two_way",
               "two_way: the heat solver sees the column's density; one_way: the cells' continuum density")
              .one_of({"two_way", "one_way"}),
          number("width", 1.6e-3, "m", "periodic side along x and y (20 diameters of 80 um)").above(0.0),
          number("position_x", 0.0, "m",
                 "the column's place in the printing area, from its centre (fv3d: the lateral cell it samples)"),
          number("position_y", 0.0, "m", "the same along y"),
          number("fill_packing", 0.29, "", "solid fraction of each layer's random fill of the gap").range(0.0, 0.35).above(0.0),
          number("g_level", 1.0, "", "gravity toward the window in units of 9.81 m/s^2 (-1: toward the part)")
              .range(-10.0, 10.0),
          number("youngs_modulus", 5e6, "Pa", "DEM modulus of the spheres (softened: docs/column.md)").above(0.0),
          number("poisson", 0.35, "", "DEM Poisson ratio").at_least(0.0).below(0.5),
          number("restitution", 0.5, "", "DEM restitution coefficient").range(0.0, 1.0).above(0.0),
          number("friction", 0.5, "", "DEM sliding friction coefficient").at_least(0.0),
          number("rolling_friction", 0.0, "", "DEM rolling friction coefficient (EPSD2)").at_least(0.0),
          number("cohesion_energy_density", 0.0, "J/m^3", "DEM SJKR cohesion").at_least(0.0),
          number("dt", 0.0, "s", "DEM time step; 0: the engine's stable step").at_least(0.0),
          number("settle_time", 0.02, "s", "DEM time the fill settles under gravity").at_least(0.0),
          number("compression_speed", 0.05, "m/s", "platform speed of the descent").above(0.0),
          number("relax_time", 0.005, "s", "DEM time after the descent").at_least(0.0),
          integer("threads", 1, "DEM threads").range(1, 64),
          integer("seed", 1, "seed of the random fill (layer k uses seed + 7919 k)").range(0, 1000000000),
          text("contact_law", "pokluda", "neck contact law (sintering/neck_contact_law.hpp)").one_of({"pokluda"}),
          number("tangential_ratio", 1.0, "", "tangential / normal viscous coefficient of a neck").above(0.0),
          number("max_approach_step", 2e-3, "", "largest change of a neck's approach h/a0 in one sintering step")
              .range(0.0, 0.1).above(0.0),
          number("viscosity_contrast", 1e4, "", "bound on the ratio of the stiffest to the most fluid neck").at_least(1.0),
          number("hold_pressure", 0.0, "Pa", "platform pressure while sintering; 0: the platform is held")
              .at_least(0.0),
          number("network_strain_limit", 0.0, "",
                 "a neck stops flowing at this linear shrinkage (2x it in h/a0), as a crosslinked network; 0: none")
              .range(0.0, 0.5),
          number("sinter_interval", 0.0, "s",
                 "the column's sampling of the temperature history while sintering; 0: the thermal stage's samples")
              .at_least(0.0),
          integer("snapshot_every", 0,
                  "write column_snapshots/layer_NNNN.h5 after every this many layers and the last; 0: none")
              .range(0, 1000000),
          number("max_degraded_fraction", 0.05, "",
                 "a sphere that loses more of its solid to thermal degradation stops the build (the melt foams)")
              .range(0.0, 1.0).above(0.0)}},
        {"output", "What is written.",
         {number("interval", 1.0, "s", "timeseries sampling interval").above(0.0)}},
    };
    return f;
  }();
  return s;
}

const FileSchema& materials_schema() {
  static const FileSchema s = [] {
    FileSchema f;
    f.name = "materials";
    f.tables = {
        {"solids.*", "A dense solid: thermal properties (and, for polymers, sintering data).",
         {number("density", std::nullopt, "kg/m^3", "density of the dense material").above(0.0),
          curve("conductivity", std::nullopt, "W/(m K)", "k(T): a number or [[T, k], ...] with T in K").above(0.0),
          curve("specific_heat", std::nullopt, "J/(kg K)", "c_p(T): a number or [[T, c_p], ...] with T in K").above(0.0),
          number("emissivity", 0.9, "", "long-wave emissivity").range(0.0, 1.0),
          text("source", "", "where the numbers come from")},
         "", "", true},
        {"solids.*.sintering", "Viscous sintering data of a polymer.",
         {number("surface_tension", std::nullopt, "N/m", "melt surface tension at surface_tension_T_ref").above(0.0),
          number("surface_tension_T_ref", std::nullopt, "K", "reference temperature of the surface tension").above(0.0),
          number("surface_tension_slope", 0.0, "N/(m K)", "d gamma / d T"),
          number("sintering_temperature", 473.15, "K",
                 "the powder's sintering temperature: a layer's heated_depth is the powder heated past it")
              .above(0.0),
          number("degradation_temperature", 573.15, "K",
                 "cells whose peak temperature exceeds it are flagged as over-heated").above(0.0),
          number("degradation_pre_exponential", 0.0, "1/s",
                 "A of the Arrhenius mass-loss law dw/dt = A exp(-E/(R T)) (1 - w)^n of the solid; 0 = no mass loss")
              .at_least(0.0),
          number("degradation_activation_energy", 0.0, "J/mol", "E of the mass-loss law").at_least(0.0),
          number("degradation_order", 1.0, "", "reaction order n of the mass-loss law").range(0.0, 5.0),
          text("source", "", "where the numbers come from")},
         "", "", true},
        {"solids.*.sintering.viscosity", "Zero-shear melt viscosity eta(T).", {text("source", "", "where the numbers come from")},
         "viscosity", "", true},
        {"gases.*", "The gas in the pores.",
         {number("density", std::nullopt, "kg/m^3", "density").at_least(0.0),
          curve("conductivity", std::nullopt, "W/(m K)", "k(T): a number or [[T, k], ...]").above(0.0),
          number("specific_heat", std::nullopt, "J/(kg K)", "specific heat").at_least(0.0),
          text("source", "", "where the numbers come from")},
         "", "", true},
        {"powders.*", "A powder kind: which solid, what particle size.",
         {text("material", std::nullopt, "the solid the particles are made of").refers_to("solids"),
          number("diameter", std::nullopt, "m", "particle diameter").above(0.0),
          number("compaction_compressibility", 0.0, "",
                 "compaction law (compression.model = kawakita): Kawakita's a, the volume strain an unbounded "
                 "uniaxial load reaches; 0: unknown")
              .range(0.0, 0.5),
          number("compaction_half_pressure", 0.0, "Pa",
                 "compaction law: pressure of half that strain (1/b of Kawakita)")
              .range(0.0, 1e9),
          number("loose_packing", 0.0, "",
                 "compaction law: the powder's loosest bed; a looser deposit packs to it without a load; 0: none")
              .range(0.0, 0.9),
          text("compaction_source", "", "where the compaction law's numbers come from"),
          text("description", "", "free-form"),
          text("source", "", "where the numbers come from")},
         "", "", true},
    };
    return f;
  }();
  return s;
}

namespace {
std::string format_value(const Value& v) {
  std::ostringstream o;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) o << (x ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::string>) o << '"' << x << '"';
        else if constexpr (std::is_same_v<T, Table2>) o << "(curve, " << x.size() << " points)";
        else if constexpr (std::is_same_v<T, Rows>) o << (x.empty() ? "none" : "(" + std::to_string(x.size()) + " rows)");
        else if constexpr (std::is_same_v<T, Numbers>) {
          o << '[';
          for (std::size_t i = 0; i < x.size(); ++i) o << (i ? ", " : "") << x[i];
          o << ']';
        } else if constexpr (std::is_same_v<T, Texts>) {
          o << '[';
          for (std::size_t i = 0; i < x.size(); ++i) o << (i ? ", " : "") << '"' << x[i] << '"';
          o << ']';
        }
        else o << x;
      },
      v);
  return o.str();
}

std::string format_range(const ParameterSpec& p) {
  std::ostringstream o;
  if (p.min_items > 0) o << "at least " << p.min_items << (p.min_items == 1 ? " entry" : " entries")
                         << (p.choices.empty() && !std::isfinite(p.min) && !std::isfinite(p.max) ? "" : "; each ");
  if (!p.choices.empty()) {
    for (std::size_t i = 0; i < p.choices.size(); ++i) o << (i ? ", " : "one of ") << '`' << p.choices[i] << '`';
    return o.str();
  }
  if (!p.reference.empty()) return "an entry of `[" + p.reference + ".*]`";
  const bool lo = std::isfinite(p.min), hi = std::isfinite(p.max);
  if (lo) o << (p.min_exclusive ? "> " : ">= ") << p.min;
  if (lo && hi) o << ", ";
  if (hi) o << (p.max_exclusive ? "< " : "<= ") << p.max;
  return o.str();
}

void table_rows(std::ostringstream& o, const std::vector<ParameterSpec>& params) {
  o << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& p : params)
    o << "| `" << p.key << "` | " << type_name(p.type) << " | " << (p.unit.empty() ? "1" : p.unit) << " | "
      << (p.default_value ? format_value(*p.default_value) : "**required**") << " | " << format_range(p) << " | "
      << p.doc << " |\n";
}

void file_markdown(std::ostringstream& o, const FileSchema& f) {
  for (const auto& t : f.tables) {
    o << "### `[" << t.path << "]`\n\n" << t.doc << (t.optional ? " (optional table)" : "") << "\n\n";
    if (!t.parameters.empty()) table_rows(o, t.parameters);
    if (!t.model_registry.empty()) {
      o << "\n`model` selects the " << t.model_registry << " model"
        << (t.default_model.empty() ? " (required)" : " (default `" + t.default_model + "`)") << ":\n\n";
      for (const auto& m : registry_models(t.model_registry)) {
        o << "#### `" << t.path << ".model = \"" << m.name << "\"`\n\n" << m.doc << "\n\n";
        if (m.parameters.empty()) o << "No parameters.\n\n";
        else { table_rows(o, m.parameters); o << "\n"; }
      }
    }
    o << "\n";
  }
}
}  // namespace

std::string schema_markdown() {
  std::ostringstream o;
  o << "# Scene and material file reference\n\n"
       "Generated by `sinter schema` from the schema the program validates against; do not edit by hand.\n"
       "All quantities are SI. A curve is either a number (constant) or a list of `[x, y]` points, linear between\n"
       "them and constant beyond. Keys of a model's table are allowed only when that model is selected.\n\n"
       "## Scene files (`cases/*.toml`)\n\n";
  file_markdown(o, scene_schema());
  o << "## Material files (`cases/materials.toml`)\n\nA `*` stands for any name, e.g. `[solids.PS]`.\n\n";
  file_markdown(o, materials_schema());
  o << "## DEM scenes (`sinter dem SCENE`)\n\nA `*` stands for any name, e.g. `[granular.types.PS]`.\n\n";
  file_markdown(o, dem_schema());
  o << "## Deposition library scenes (`sinter deposition-library SCENE --out LIB.h5`)\n\n";
  file_markdown(o, library_schema());
  return o.str();
}

}  // namespace sinter::coupling
