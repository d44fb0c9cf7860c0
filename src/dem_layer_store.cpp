#include "dem_layer_store.hpp"

#include <fmt/format.h>


#include "sinter/coupling/atomic_file.hpp"
#include "deposition_library.hpp"
#include "sinter/coupling/hdf5_file.hpp"
#include "scene_loader.hpp"

namespace sinter::app {
using coupling::H5File;
using coupling::write_h5_atomic;
using coupling::write_atomic;
namespace fs = std::filesystem;

namespace {
constexpr const char* kFormat = "sinter-dem-layer-store-1";
}  // namespace

void DemLayerStore::load(const fs::path& file) {
  const std::lock_guard lock(mutex_);
  layers_.clear();
  if (!fs::exists(file)) return;
  try {
    const auto f = H5File::open_read(file);
    if (!f.exists("/layers") || f.attribute_string("/", "format") != kFormat)
      throw std::invalid_argument(std::string("not a sinter DEM layer store (format ") + kFormat + ")");
    const auto n = f.attribute_int("/", "layers");
    for (std::int64_t k = 0; k < n; ++k) {
      const std::string g = fmt::format("/layers/{:04d}", k);
      layers_[f.attribute_string(g, "key")] = read_dem_layer(f, g);
    }
  } catch (const std::exception& e) {
    throw InputError(file.string() + ": cannot resume from the DEM layers this run kept: " + e.what() +
                     " (remove the file to rerun the DEM)");
  }
}

void DemLayerStore::attach(const fs::path& file) {
  const std::lock_guard lock(mutex_);
  file_ = file;
  if (!layers_.empty()) write();
}

std::optional<coupling::DemLayer> DemLayerStore::find(const std::string& key) {
  const std::lock_guard lock(mutex_);
  const auto it = layers_.find(key);
  if (it == layers_.end()) return std::nullopt;
  ++reused_;
  return it->second;
}

void DemLayerStore::keep(const std::string& key, const coupling::DemLayer& layer) {
  const std::lock_guard lock(mutex_);
  layers_[key] = layer;
  ++computed_;
  if (!file_.empty()) write();
}

// The whole store, every time: a few layers of a few dozen bins each.
void DemLayerStore::write() const {
  write_h5_atomic(file_, [&](H5File& f) {
    f.attribute("/", "format", std::string(kFormat));
    f.attribute("/", "layers", static_cast<std::int64_t>(layers_.size()));
    f.create_group("/layers");
    std::size_t k = 0;
    for (const auto& [key, layer] : layers_) {
      const std::string g = fmt::format("/layers/{:04d}", k++);
      f.create_group(g);
      f.attribute(g, "key", key);
      write_dem_layer(f, g, layer);
    }
  });
}


}  // namespace sinter::app
