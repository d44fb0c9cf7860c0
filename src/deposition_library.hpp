#pragma once
// The deposition library file (HDF5) and the application's DepositionInput:
// coupling/ reads no files, the app reads DEM scenes (scene_loader) and
// libraries (here) for the `dem` and `library` deposition models.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sinter/coupling/dem_layer.hpp"

namespace sinter::coupling {
class H5File;
}

namespace sinter::app {
using coupling::H5File;

// One coarse-grained DEM layer as a group of `f` (attributes with units, per-bin datasets): the library's
// entries and the run's DEM layer store (dem_layer_store.hpp) share it. read throws std::invalid_argument
// for inconsistent bin counts.
void write_dem_layer(H5File& f, const std::string& group, const coupling::DemLayer& layer);
coupling::DemLayer read_dem_layer(const H5File& f, const std::string& group);

// Writes every entry, units as HDF5 attributes, atomically (temporary name, renamed into place).
void write_deposition_library(const std::filesystem::path& path, const coupling::DemLibrary& lib,
                              const std::string& dem_scene, const std::string& library_scene);
// Throws std::invalid_argument naming the file (not a library, unreadable).
coupling::DemLibrary read_deposition_library(const std::filesystem::path& path);

class DemLayerStore;

// The files a build's deposition models read, from disk, and the DEM layers of `store` (a run's
// dem_layers.h5; null: nothing kept). Handed to each Build through coupling::BuildInputs.
class AppDepositionInput final : public coupling::DepositionInput {
public:
  explicit AppDepositionInput(DemLayerStore* store = nullptr) : store_(store) {}
  coupling::ParameterValues load_dem_scene(const std::filesystem::path& path,
                                           const std::vector<std::string>& overrides) const override;
  coupling::DemLibrary load_library(const std::filesystem::path& path) const override;
  std::optional<coupling::DemLayer> stored_dem_layer(const std::string& key) const override;
  void keep_dem_layer(const std::string& key, const coupling::DemLayer& layer) const override;

private:
  DemLayerStore* store_;
};

// overrides + `key=<absolute path>` for every deposition file key the scene
// sets to a relative path (relative to the scene file), so the resolved scene
// (and a resumed run) names the file wherever it is read from.
std::vector<std::string> with_absolute_deposition_paths(const std::filesystem::path& scene,
                                                        std::vector<std::string> overrides);

}  // namespace sinter::app
