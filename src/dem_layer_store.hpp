#pragma once
// The DEM layers a build computed, kept in its output directory (dem_layers.h5) so that `sinter run --resume`
// reuses them instead of rerunning the DEM: a DEM deposition can cost hours (the full-scale case), and a
// build killed after it must not lose that work. Keyed by the `dem` model's key (DEM scene, printing region,
// layer); read only on resume, where the checkpoint has already refused a changed DEM scene.
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "sinter/coupling/dem_layer.hpp"

namespace sinter::app {

class DemLayerStore {
public:
  // The layers kept in `file` by the run being resumed. Throws InputError naming the file if it is not a
  // store (a missing file is an empty store: the run was stopped before its first DEM layer).
  void load(const std::filesystem::path& file);
  // From now on every kept layer rewrites `file` (atomically), starting with those kept before.
  void attach(const std::filesystem::path& file);
  std::optional<coupling::DemLayer> find(const std::string& key);
  void keep(const std::string& key, const coupling::DemLayer& layer);
  long computed() const { return computed_; }
  long reused() const { return reused_; }

private:
  void write() const;
  mutable std::mutex mutex_;
  std::filesystem::path file_;  // empty: not attached yet
  std::map<std::string, coupling::DemLayer> layers_;
  long computed_ = 0, reused_ = 0;
};

}  // namespace sinter::app
