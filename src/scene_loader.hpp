#pragma once
// Loads a scene file and the material file it names, applies --set overrides,
// and validates both against the schema: unknown keys, wrong types, missing
// required keys, out-of-range values and dangling material references are
// reported with file, line, key and what was expected.
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "sinter/coupling/dem_scene.hpp"
#include "sinter/coupling/parameters.hpp"

namespace sinter::app {

// Bad user input. The CLI prints what() and exits with status 2.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// A file the scene names whose bytes determine the computation (the DEM scene of
// deposition.scene, the library of deposition.file): hashed into the scene hash,
// and kept per file in the checkpoint so a resume names the file that changed.
struct InputFile {
  std::string key;   // the scene key naming it
  std::string path;  // absolute
  std::string hash;  // FNV-1a 64 of the file's bytes, "missing" when it cannot be read
};

struct LoadedScene {
  std::filesystem::path path;
  std::filesystem::path materials_path;
  coupling::ParameterValues scene;
  coupling::ParameterValues materials;
  std::string resolved_scene_toml;      // every key, defaults filled in
  std::string resolved_materials_toml;
  std::vector<InputFile> input_files;   // deposition.scene / deposition.file, when the model has them
  std::string hash;                     // of the two resolved texts and the input files' bytes: identifies the computation
};

// overrides: "a.b.c=value", value parsed as TOML (bare words become strings).
// The deposition file keys (coupling::deposition_file_keys()) are made absolute,
// relative to the scene file, so the resolved scene names them from anywhere.
LoadedScene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

// The unit of a build-scene key as the schema gives it ("W" for thermal.lamp.power; "" if unknown or
// dimensionless), for output headers.
std::string scene_key_unit(const std::string& key);

// A DEM scene (no material file): validated against coupling::dem_schema().
struct LoadedDemScene {
  std::filesystem::path path;
  coupling::ParameterValues values;
  std::string resolved_toml;
  std::string hash;
  std::map<std::string, std::string> set_keys;  // key -> the --set that gave it
};
LoadedDemScene load_dem_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
// True for a DEM scene (`sinter dem`): a top-level [granular] table, which no build scene has.
// Whether the scene's top level has this table (parses the file; a TOML error names file and line).
bool scene_has_table(const std::filesystem::path& path, const std::string& table);
bool is_dem_scene(const std::filesystem::path& path);
// The hash of a resolved DEM scene's text and the files its values name (what a DEM checkpoint records).
// Of a run's own scene.resolved.toml it is the hash the run computed, as long as its files are unchanged,
// even when a later sinter resolves that text differently (a new key with its default).
std::string dem_scene_hash(const std::string& resolved_toml, const coupling::ParameterValues& values);
// A message from building the scene ("granular.moves.6.ramp_up: ...") located like a schema error:
// "file:line:col: message", or "file (from --set k=v): message"; the file alone when the key is not found.
std::string locate_scene_error(const LoadedDemScene& scene, const std::string& message);
// Builds the DEM scene (insertion, walls, moves, the time-step check); its errors become InputErrors located
// in the scene file (sinter dem, sinter check).
coupling::DemScene build_dem_scene(const LoadedDemScene& scene);

// A deposition library scene: validated against coupling::library_schema(); library.dem_scene made absolute.
coupling::ParameterValues load_library_scene(const std::filesystem::path& path);

}  // namespace sinter::app
