#pragma once
// Loads a scene file and the material file it names, applies --set overrides,
// and validates both against the schema: unknown keys, wrong types, missing
// required keys, out-of-range values and dangling material references are
// reported with file, line, key and what was expected.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sinter/coupling/parameters.hpp"

namespace sinter::app {

// Bad user input. The CLI prints what() and exits with status 2.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct LoadedScene {
  std::filesystem::path path;
  std::filesystem::path materials_path;
  coupling::ParameterValues scene;
  coupling::ParameterValues materials;
  std::string resolved_scene_toml;      // every key, defaults filled in
  std::string resolved_materials_toml;
  std::string hash;                     // of the two resolved texts: identifies the computation
};

// overrides: "a.b.c=value", value parsed as TOML (bare words become strings).
LoadedScene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

// A DEM scene (no material file): validated against coupling::dem_schema().
struct LoadedDemScene {
  std::filesystem::path path;
  coupling::ParameterValues values;
  std::string resolved_toml;
  std::string hash;
};
LoadedDemScene load_dem_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

}  // namespace sinter::app
