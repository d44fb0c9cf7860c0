#pragma once
// A DEM scene (`sinter dem SCENE`): particles, material types, pair contact
// models, walls, gravity and its schedule, built into a granular::DemSystem.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sinter/coupling/parameters.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/granular/dem_system.hpp"
#include "sinter/granular/move_schedule.hpp"
#include "sinter/granular/packing_analysis.hpp"

namespace sinter::coupling {

struct DemWallInfo {
  enum class Kind { Plane, Cylinder, Mesh };
  std::string name;
  Kind kind = Kind::Plane;
  std::size_t index = 0;  // among planes, cylinders or mesh walls
};

// [granular.analysis]: the packing analysis at move ends and at an interval.
struct DemAnalysis {
  granular::PackingAnalysisSpec spec;  // container z top: taken from the particles each time
  double interval = 0.0;               // s, 0 = move ends only
  // Mesh index of the inner cylinder whose platform is a voro++ wall; the
  // platform's height in spec is its initial one, the part's offset is added.
  std::optional<std::size_t> platform_mesh;
};

struct DemScene {
  std::unique_ptr<granular::DemSystem> system;
  double end_time = 0.0;           // s
  double output_interval = 0.0;    // s, timeseries
  double snapshot_interval = 0.0;  // s, HDF5 snapshots (0: final only)
  double checkpoint_interval = 0.0;// s (0: none)
  std::vector<DemWallInfo> walls;
  granular::MoveSchedule schedule;  // moves of the mesh parts ([granular.moves.*]); empty without
  std::vector<std::string> type_names;  // index = type id - 1
  std::optional<DemAnalysis> analysis;
};

const FileSchema& dem_schema();
std::vector<ModelDescription> dem_registry_models(const std::string& registry);

// Throws std::invalid_argument naming the key for inconsistent input (a pair
// naming an unknown type, a missing pair, an unstable time step...).
DemScene make_dem_scene(const ParameterValues& values, const std::filesystem::path& scene_dir);

}  // namespace sinter::coupling
