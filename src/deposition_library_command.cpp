// sinter deposition-library LIBRARY_SCENE --out lib.h5: runs the DEM scene the
// library scene names for every (kappa, g-level, layer) combination, with the
// corresponding overrides of the DEM scene (as --set would apply them), and
// stores each coarse-grained layer (packing profile and statistics) in one
// HDF5 file, written atomically once every run has finished.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <fstream>

#include "commands.hpp"
#include "deposition_library.hpp"
#include "scene_loader.hpp"

namespace sinter::app {
namespace fs = std::filesystem;

namespace {
struct LibraryScene {
  fs::path dem_scene;
  std::string powder_kind;
  std::vector<double> kappa, g_levels;
  std::vector<std::string> kappa_pairs;  // empty: every pair
  std::int64_t layers = 1;
  std::int64_t bins = 10;
  coupling::DemLayerRegion region;
};

LibraryScene read_library_scene(const fs::path& path) {
  const coupling::ParameterValues values = load_library_scene(path);
  const coupling::ParameterView v(values, "library");
  LibraryScene s;
  s.dem_scene = v.text("dem_scene");
  if (!fs::is_regular_file(s.dem_scene))
    throw InputError(fmt::format("{}: key 'library.dem_scene': DEM scene file '{}' does not exist", path.string(),
                                 s.dem_scene.string()));
  s.powder_kind = v.text("powder_kind");
  s.kappa = v.number_list("kappa");
  s.g_levels = v.number_list("g_levels");
  s.kappa_pairs = v.text_list("kappa_pairs");
  s.layers = v.integer("layers");
  s.bins = v.integer("bins");
  s.region = coupling::library_region(values);
  return s;
}

std::string number_text(double v) { return fmt::format("{:.17g}", v); }

// Everything a library scene asks for, validated: its keys, its DEM scene, and that scene with the overrides of
// every (kappa, g-level, layer), before any DEM run. `sinter check` stops here.
struct LibraryJob {
  double kappa, g;
  int layer;
  std::vector<std::string> overrides;
  LoadedDemScene dem;  // the DEM scene with this job's overrides, validated
};
struct LibraryPlan {
  LibraryScene scene;
  std::vector<LibraryJob> jobs;
};

LibraryPlan plan_library(const fs::path& scene_path) {
  LibraryPlan plan;
  const LibraryScene& ls = plan.scene = read_library_scene(scene_path);
  const LoadedDemScene base = load_dem_scene(ls.dem_scene);
  const auto& v = base.values;

  // The pairs whose cohesion kappa sets.
  std::vector<std::string> pairs = v.children("granular.pairs");
  if (!ls.kappa_pairs.empty()) {
    for (const auto& p : ls.kappa_pairs)
      if (std::find(pairs.begin(), pairs.end(), p) == pairs.end())
        throw InputError(fmt::format("{}: key 'library.kappa_pairs': '{}' is not a [granular.pairs.*] of {} (it has: {})",
                                     scene_path.string(), p, ls.dem_scene.string(), fmt::join(pairs, ", ")));
    pairs = ls.kappa_pairs;
  }
  if (pairs.empty())
    throw InputError(fmt::format("{}: {} has no [granular.pairs.*] for kappa", scene_path.string(), ls.dem_scene.string()));
  const double gz = std::get<double>(*v.find("granular.gravity.z"));
  const auto& gz_changes = std::get<coupling::Table2>(*v.find("granular.gravity.z_changes"));
  const bool has_insert = v.find("granular.insert.radius") != nullptr;
  if (ls.layers > 1 && !has_insert)
    throw InputError(fmt::format("{}: key 'library.layers': more than one layer offsets granular.insert.seed, but {} "
                                 "has no [granular.insert]",
                                 scene_path.string(), ls.dem_scene.string()));
  const std::int64_t seed0 = has_insert ? std::get<std::int64_t>(*v.find("granular.insert.seed")) : 0;

  for (double kappa : ls.kappa)
    for (double g : ls.g_levels)
      for (int layer = 1; layer <= ls.layers; ++layer) {
        LibraryJob j{kappa, g, layer, {}, {}};
        for (const auto& p : pairs) j.overrides.push_back("granular.pairs." + p + ".cohesion_energy_density=" + number_text(kappa));
        j.overrides.push_back("granular.gravity.z=" + number_text(g * gz));
        if (!gz_changes.empty()) {
          std::string c = "granular.gravity.z_changes=[";
          for (std::size_t k = 0; k < gz_changes.size(); ++k)
            c += fmt::format("{}[{}, {}]", k ? ", " : "", number_text(gz_changes[k].first), number_text(g * gz_changes[k].second));
          j.overrides.push_back(c + "]");
        }
        if (layer > 1) j.overrides.push_back("granular.insert.seed=" + std::to_string(seed0 + layer - 1));
        j.dem = load_dem_scene(ls.dem_scene, j.overrides);  // every combination validated before any run
        plan.jobs.push_back(std::move(j));
      }
  return plan;
}
}  // namespace

bool is_library_scene(const fs::path& path) { return scene_has_table(path, "library"); }

// A library scene is checked as `sinter deposition-library` plans it, and each of its DEM runs' scenes is built
// as `sinter dem` builds it (insertion, walls, the time-step check), so that no run would stop on its input.
int check_library_scene(const fs::path& scene) {
  const LibraryPlan plan = plan_library(scene);
  for (const auto& j : plan.jobs) build_dem_scene(j.dem);
  fmt::print("{}: valid deposition library scene, DEM runs: {} ({} kappa x {} g-levels x {} layers of {})\n",
             scene.string(), plan.jobs.size(), plan.scene.kappa.size(), plan.scene.g_levels.size(),
             plan.scene.layers, plan.scene.dem_scene.string());
  return 0;
}

int deposition_library_command(const LibraryOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path out_dir = fs::absolute(o.out).parent_path();
  const LibraryPlan plan = plan_library(o.scene);
  if (!fs::is_directory(out_dir))
    throw InputError(fmt::format("--out {}: the directory {} does not exist", o.out.string(), out_dir.string()));
  const LibraryScene& ls = plan.scene;
  const auto& jobs = plan.jobs;

  coupling::DemLibrary lib;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const LibraryJob& j = jobs[k];
    if (!o.quiet)
      fmt::print(stderr, "deposition library: {} of {}: kappa = {:g} J/m^3, g = {:g}, layer {}\n", k + 1, jobs.size(),
                 j.kappa, j.g, j.layer);
    coupling::DemLibraryEntry e;
    e.powder_kind = ls.powder_kind;
    e.kappa = j.kappa;
    e.g_level = j.g;
    e.layer = j.layer;
    try {
      e.layer_data = coupling::run_dem_layer(j.dem.values, ls.dem_scene.parent_path(), ls.region);
    } catch (const std::invalid_argument& ex) {
      throw InputError(ls.dem_scene.string() + ": " + ex.what());
    }
    lib.entries.push_back(std::move(e));
  }
  write_deposition_library(o.out, lib, ls.dem_scene.string(), fs::absolute(o.scene).lexically_normal().string());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("{} layers ({}) in {:.2f} s; written to {}\n", lib.entries.size(), lib.describe(), wall, o.out.string());
  return 0;
}

}  // namespace sinter::app
