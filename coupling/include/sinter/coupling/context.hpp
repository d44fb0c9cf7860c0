#pragma once
// What models are built from: the validated scene, and the materials it
// references resolved into the libraries' property structs.
#include <map>
#include <memory>
#include <string>

#include "sinter/coupling/parameters.hpp"
#include "sinter/sintering/surface_tension.hpp"
#include "sinter/sintering/thermal_degradation.hpp"
#include "sinter/sintering/viscosity.hpp"
#include "sinter/thermal/materials.hpp"

namespace sinter::coupling {

class DepositionInput;
class DemLayerCache;

// What a build reads from outside the scene, handed in by the application: no model finds it through a
// process-wide global, so two builds (or two tests) never see each other's.
struct BuildInputs {
  // The files the deposition models read (DEM scenes, deposition libraries) and the DEM layers a resumed run
  // kept. Null: a scene whose deposition reads none (uniform).
  const DepositionInput* deposition = nullptr;
  // DEM layers already computed, shared by the builds that pass the same cache (a sweep's points share their
  // DEM scene). Null: the build keeps its own.
  std::shared_ptr<DemLayerCache> dem_layers;
};

struct PolymerSintering {
  std::shared_ptr<const sintering::ViscosityModel> viscosity;
  sintering::SurfaceTension surface_tension;
  // Above this peak temperature a cell is flagged as over-heated (degradation,
  // melt flow with trapped pores: the paper's "known bad" part).
  double degradation_temperature = 573.15;  // K
  // The temperature the powder sinters at (the paper's lamp was set to heat 1000 um past it per layer).
  double sintering_temperature = 473.15;  // K
  // The Arrhenius mass-loss law of the polymer (A = 0: none); docs/degradation.md.
  sintering::DegradationParameters degradation;
};

struct PowderKind {
  std::string name;
  std::string material;
  double diameter = 0.0;  // m
  // The compaction law (granular/compaction_law.hpp), fitted to DEM compactions of this powder; 0: unknown.
  double compaction_compressibility = 0.0;  // Kawakita's a
  double compaction_half_pressure = 0.0;    // Pa
  double loose_packing = 0.0;               // a looser deposit packs to it without a load
};

struct MaterialLibrary {
  std::map<std::string, thermal::SolidProperties> solids;
  std::map<std::string, PolymerSintering> sintering;  // solids that sinter viscously
  std::map<std::string, thermal::GasProperties> gases;
  std::map<std::string, PowderKind> powders;
};

// Builds the library from a validated materials file. Throws
// std::invalid_argument naming the key for inconsistent entries (a powder
// whose material is not a solid, a non-increasing curve).
MaterialLibrary make_material_library(const ParameterValues& materials);

struct BuildContext {
  ParameterValues scene;
  MaterialLibrary materials;
  PowderKind powder;                     // scene's powder.kind, resolved
  const thermal::SolidProperties* powder_solid = nullptr;
  const PolymerSintering* powder_sintering = nullptr;  // null: the powder does not sinter
  // `sinter check`: models validate all their input but run nothing expensive at construction (a DEM
  // deposition builds its DEM scene, walls, insertion and time-step check included, and does not step it).
  bool validate_only = false;
  BuildInputs inputs;
};

}  // namespace sinter::coupling
