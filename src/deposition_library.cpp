#include "deposition_library.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "sinter/coupling/atomic_file.hpp"
#include "dem_layer_store.hpp"
#include "sinter/coupling/hdf5_file.hpp"
#include "scene_loader.hpp"

namespace sinter::app {
using coupling::H5File;
using coupling::write_h5_atomic;
using coupling::write_atomic;
namespace fs = std::filesystem;
using coupling::DemLayer;
using coupling::DemLibrary;
using coupling::DemLibraryEntry;

namespace {
constexpr const char* kFormat = "sinter-deposition-library-1";

void attr(H5File& f, const std::string& obj, const std::string& name, double v, const std::string& units) {
  f.attribute(obj, name, v);
  f.attribute(obj, name + "_units", units);
}
}  // namespace

void write_dem_layer(H5File& f, const std::string& g, const DemLayer& d) {
  attr(f, g, "region_radius", d.region.radius, "m");
  attr(f, g, "region_height", d.region.height, "m");
  attr(f, g, "region_bottom", d.region.z_bottom, "m");
  attr(f, g, "axis_x", d.region.axis_x, "m");
  attr(f, g, "axis_y", d.region.axis_y, "m");
  attr(f, g, "container_radius", d.region.container_radius, "m");
  attr(f, g, "solid_volume", d.solid_volume, "m^3");
  attr(f, g, "region_volume", d.region_volume, "m^3");
  attr(f, g, "region_local_mean", d.region_local_mean, "1");
  attr(f, g, "region_local_std", d.region_local_std, "1");
  attr(f, g, "dem_time", d.dem_time, "s");
  attr(f, g, "mean_diameter", d.mean_diameter, "m");
  f.attribute(g, "region_particles", d.region_particles);
  f.attribute(g, "dem_particles", d.dem_particles);
  f.write(g + "/packing", d.packing, "1");
  f.write(g + "/particles", d.particles, "1");
  f.write(g + "/used", d.used, "1");
  f.write(g + "/local_mean", d.local_mean, "1");
  f.write(g + "/local_std", d.local_std, "1");
  f.write(g + "/coverage", d.coverage, "1");
}

DemLayer read_dem_layer(const H5File& f, const std::string& g) {
  DemLayer d;
  d.region.radius = f.attribute_double(g, "region_radius");
  d.region.height = f.attribute_double(g, "region_height");
  d.region.z_bottom = f.attribute_double(g, "region_bottom");
  d.region.axis_x = f.attribute_double(g, "axis_x");
  d.region.axis_y = f.attribute_double(g, "axis_y");
  d.region.container_radius = f.attribute_double(g, "container_radius");
  d.solid_volume = f.attribute_double(g, "solid_volume");
  d.region_volume = f.attribute_double(g, "region_volume");
  d.region_local_mean = f.attribute_double(g, "region_local_mean");
  d.region_local_std = f.attribute_double(g, "region_local_std");
  d.dem_time = f.attribute_double(g, "dem_time");
  d.mean_diameter = f.attribute_double(g, "mean_diameter");
  d.region_particles = f.attribute_int(g, "region_particles");
  d.dem_particles = f.attribute_int(g, "dem_particles");
  d.packing = f.read_doubles(g + "/packing");
  d.particles = f.read_int64(g + "/particles");
  d.used = f.read_int64(g + "/used");
  d.local_mean = f.read_doubles(g + "/local_mean");
  d.local_std = f.read_doubles(g + "/local_std");
  d.coverage = f.read_doubles(g + "/coverage");
  d.region.bins = d.packing.size();
  if (d.packing.empty() || d.particles.size() != d.packing.size() || d.used.size() != d.packing.size() ||
      d.local_mean.size() != d.packing.size() || d.local_std.size() != d.packing.size() ||
      d.coverage.size() != d.packing.size())
    throw std::invalid_argument(g + ": inconsistent bin counts");
  return d;
}

void write_deposition_library(const fs::path& path, const DemLibrary& lib, const std::string& dem_scene,
                              const std::string& library_scene) {
  write_h5_atomic(path, [&](H5File& f) {
    f.attribute("/", "format", std::string(kFormat));
    f.attribute("/", "dem_scene", dem_scene);
    f.attribute("/", "library_scene", library_scene);
    f.attribute("/", "entries", static_cast<std::int64_t>(lib.entries.size()));
    f.create_group("/entries");
    for (std::size_t k = 0; k < lib.entries.size(); ++k) {
      const DemLibraryEntry& e = lib.entries[k];
      const DemLayer& d = e.layer_data;
      const std::string g = fmt::format("/entries/{:04d}", k);
      f.create_group(g);
      f.attribute(g, "powder_kind", e.powder_kind);
      attr(f, g, "kappa", e.kappa, "J/m^3");
      attr(f, g, "g_level", e.g_level, "g (the DEM scene's gravity = +1)");
      f.attribute(g, "layer", static_cast<std::int64_t>(e.layer));
      write_dem_layer(f, g, d);
    }
  });
}

DemLibrary read_deposition_library(const fs::path& path) {
  DemLibrary lib;
  lib.source = path.string();
  try {
    auto f = H5File::open_read(path);
    if (!f.exists("/entries") || f.attribute_string("/", "format") != kFormat)
      throw std::invalid_argument("not a sinter deposition library (format " + std::string(kFormat) + ")");
    const auto n = f.attribute_int("/", "entries");
    for (std::int64_t k = 0; k < n; ++k) {
      const std::string g = fmt::format("/entries/{:04d}", k);
      DemLibraryEntry e;
      DemLayer& d = e.layer_data;
      e.powder_kind = f.attribute_string(g, "powder_kind");
      e.kappa = f.attribute_double(g, "kappa");
      e.g_level = f.attribute_double(g, "g_level");
      e.layer = static_cast<int>(f.attribute_int(g, "layer"));
      d = read_dem_layer(f, g);
      lib.entries.push_back(std::move(e));
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path.string() + ": " + e.what());
  } catch (const std::exception& e) {
    throw std::invalid_argument(path.string() + ": cannot read the deposition library: " + e.what());
  }
  return lib;
}

coupling::ParameterValues AppDepositionInput::load_dem_scene(const fs::path& path,
                                                             const std::vector<std::string>& overrides) const {
  try {
    return app::load_dem_scene(path, overrides).values;
  } catch (const InputError& e) {
    throw std::invalid_argument(e.what());
  }
}

DemLibrary AppDepositionInput::load_library(const fs::path& path) const { return read_deposition_library(path); }

std::optional<DemLayer> AppDepositionInput::stored_dem_layer(const std::string& key) const {
  return store_ ? store_->find(key) : std::nullopt;
}

void AppDepositionInput::keep_dem_layer(const std::string& key, const DemLayer& layer) const {
  if (store_) store_->keep(key, layer);
}

std::vector<std::string> with_absolute_deposition_paths(const fs::path& scene, std::vector<std::string> overrides) {
  const LoadedScene s = load_scene(scene, overrides);
  for (const auto& key : coupling::deposition_file_keys()) {
    const auto* v = s.scene.find(key);
    if (!v) continue;
    const auto& name = std::get<std::string>(*v);
    if (name.empty() || fs::path(name).is_absolute()) continue;
    const std::string abs = fs::absolute(scene.parent_path() / name).lexically_normal().string();
    // A TOML literal string unless the path holds a quote; then a basic string with escapes.
    std::string quoted;
    if (abs.find('\'') == std::string::npos) {
      quoted = "'" + abs + "'";
    } else {
      quoted = "\"";
      for (char ch : abs) {
        if (ch == '"' || ch == '\\') quoted += '\\';
        quoted += ch;
      }
      quoted += "\"";
    }
    overrides.push_back(key + "=" + quoted);
  }
  return overrides;
}

}  // namespace sinter::app
