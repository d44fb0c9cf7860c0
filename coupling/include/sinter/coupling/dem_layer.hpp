#pragma once
// A DEM deposition turned into a layer: run a DEM scene (the same scenes
// `sinter dem` runs) to its end and coarse-grain the packed bed in the
// printing region (a disc about the axis) onto z-bins with the Voronoi volumes
// (granular/packing_field.hpp). The bins map onto the fresh layer's cells by
// relative height (docs/dem_handoff.md).
//
// coupling/ reads no files: the DEM scene's TOML and the deposition library's
// HDF5 come through the DepositionInput the application hands each build (BuildInputs).
#include <map>
#include <mutex>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sinter/coupling/parameters.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/granular/particle_store.hpp"

namespace sinter::coupling {

struct DemLayerRegion {
  double axis_x = 0.0, axis_y = 0.0;  // m
  double z_bottom = 0.0;              // m
  double radius = 0.03;               // m (the paper: 15 d, d = 2 mm)
  double height = 0.01;               // m (the paper: 5 d)
  double container_radius = 0.0;      // m, a z-cylinder wall about the axis given to voro++; 0 = none
  std::size_t bins = 1;
};

// One coarse-grained DEM layer: what the `dem` model hands over and what a
// library entry stores. Per-bin vectors run from the region's bottom up.
struct DemLayer {
  std::vector<double> packing;            // phi_b
  std::vector<std::int64_t> particles;    // centres per bin
  std::vector<std::int64_t> used;         // of those, cells off the walls
  std::vector<double> local_mean;         // <V_i / vol(C_i)> per bin
  std::vector<double> local_std;
  std::vector<double> coverage;           // tessellated volume / bin volume
  double solid_volume = 0.0;              // m^3 handed over: sum_b phi_b vol(B_b)
  double region_volume = 0.0;             // m^3
  std::int64_t region_particles = 0;      // centres in the region
  double region_local_mean = 0.0, region_local_std = 0.0;
  std::int64_t dem_particles = 0;         // in the whole DEM run
  double dem_time = 0.0;                  // s simulated
  double mean_diameter = 0.0;             // m
  DemLayerRegion region;
  double mean() const;                    // solid_volume / region_volume (bins of equal height: their mean)
};

// Runs the DEM scene (validated values; `scene_dir` for its relative files) to
// its end as `sinter dem` does, then coarse-grains. Throws std::invalid_argument
// for a scene make_dem_scene refuses (or whose insertion
// cannot succeed), std::runtime_error when the DEM blows up.
// `final_particles`, when given, receives the bed the layer was coarse-grained from.
DemLayer run_dem_layer(const ParameterValues& dem_scene, const std::filesystem::path& scene_dir,
                       const DemLayerRegion& region, granular::ParticleStore* final_particles = nullptr);
// What run_dem_layer checks before it steps: the scene builds (walls, insertion, time-step check). Throws
// as run_dem_layer does for bad input; runs nothing (`sinter check`).
void check_dem_layer_scene(const ParameterValues& dem_scene, const std::filesystem::path& scene_dir);

// One stored layer of a deposition library, keyed by powder kind, SJKR
// cohesion energy density kappa and g-level.
// The printing region's keys (region_radius, region_height, region_bottom, axis_x, axis_y,
// container_radius), shared by deposition.model = "dem" and the library scene, and the region they give.
std::vector<ParameterSpec> dem_region_parameters();
DemLayerRegion dem_region(const ParameterView& p, std::size_t bins);

// The library scene of `sinter deposition-library` ([library]): which DEM scene, which cohesion energy
// densities and g-levels, and the region each layer is coarse-grained over.
const FileSchema& library_schema();
// The region of a validated library scene.
DemLayerRegion library_region(const ParameterValues& library_scene);

struct DemLibraryEntry {
  std::string powder_kind;
  double kappa = 0.0;    // J/m^3
  double g_level = 1.0;  // gravity in units of the DEM scene's own (+1 g)
  int layer = 1;         // 1-based: layers of one key are DEM runs with the seed offset by layer - 1
  DemLayer layer_data;
};

struct DemLibrary {
  std::string source;    // the file it was read from
  std::vector<DemLibraryEntry> entries;
  // "SS kappa=0 J/m^3 g=1 (2 layers), ..." for error messages.
  std::string describe() const;
};

class DepositionInput {
public:
  virtual ~DepositionInput() = default;
  // A DEM scene file validated against dem_schema(), `overrides` applied as by
  // `--set key=value`. Throws std::invalid_argument naming file, line and key.
  virtual ParameterValues load_dem_scene(const std::filesystem::path& path,
                                         const std::vector<std::string>& overrides) const = 0;
  // A deposition library (HDF5). Throws std::invalid_argument naming the file.
  virtual DemLibrary load_library(const std::filesystem::path& path) const = 0;
  // The DEM layers of a run survive its stop: the `dem` model keeps each layer it computes under a key
  // (its DEM scene, printing region and layer), and a resumed run gets it back instead of rerunning the
  // DEM. The defaults keep nothing (a sweep, a library build).
  virtual std::optional<DemLayer> stored_dem_layer(const std::string& key) const {
    (void)key;
    return std::nullopt;
  }
  virtual void keep_dem_layer(const std::string& key, const DemLayer& layer) const {
    (void)key;
    (void)layer;
  }
};

// DEM layers by key (DEM scene, printing region), for the builds that share the cache: a sweep builds each
// point twice (to validate all points, then to run it), and a lamp or pressure sweep's points share their DEM
// scene; the run is deterministic (same scene, seed and thread count), so one serves them all. Thread-safe.
class DemLayerCache {
public:
  std::optional<DemLayer> find(const std::string& key) const;
  void keep(const std::string& key, const DemLayer& layer);
  // DEM runs made for the builds using this cache (what they cost; tested).
  long runs() const;
  void count_run();

private:
  mutable std::mutex mutex_;
  std::map<std::string, DemLayer> layers_;
  long runs_ = 0;
};

// Scene keys that name files relative to the scene (the application makes them
// absolute before the scene is resolved, so a resumed run finds them).
const std::vector<std::string>& deposition_file_keys();

}  // namespace sinter::coupling
