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
#include <toml++/toml.h>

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

class TomlReader {
public:
  TomlReader(const fs::path& file, const toml::table& t) : file_(file.string()), t_(t) {}
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
    std::string where = file_;
    if (n && n->source().begin.line > 0) where += fmt::format(":{}:{}", n->source().begin.line, n->source().begin.column);
    throw InputError(fmt::format("{}: key 'library.{}': {}", where, key, what));
  }
  const toml::node* get(const std::string& key) const { return t_.get(key); }
  double number(const std::string& key, std::optional<double> def) const {
    const auto* n = get(key);
    if (!n) {
      if (!def) fail(&t_, key, "required key is missing (number)");
      return *def;
    }
    if (!n->is_number()) fail(n, key, "expected a number");
    const double v = *n->value<double>();
    if (!std::isfinite(v)) fail(n, key, "expected a finite number");
    return v;
  }
  std::string text(const std::string& key, std::optional<std::string> def) const {
    const auto* n = get(key);
    if (!n) {
      if (!def) fail(&t_, key, "required key is missing (string)");
      return *def;
    }
    if (!n->is_string()) fail(n, key, "expected a string");
    return n->as_string()->get();
  }
  std::int64_t integer(const std::string& key, std::int64_t def, std::int64_t lo, std::int64_t hi) const {
    const auto* n = get(key);
    if (!n) return def;
    if (!n->is_integer()) fail(n, key, "expected an integer");
    const auto v = n->as_integer()->get();
    if (v < lo || v > hi) fail(n, key, fmt::format("value {} is out of range, expected >= {} and <= {}", v, lo, hi));
    return v;
  }
  std::vector<double> numbers(const std::string& key, std::optional<std::vector<double>> def) const {
    const auto* n = get(key);
    if (!n) {
      if (!def) fail(&t_, key, "required key is missing (list of numbers)");
      return *def;
    }
    const auto* a = n->as_array();
    if (!a || a->empty()) fail(n, key, "expected a non-empty list of numbers");
    std::vector<double> out;
    for (const auto& e : *a) {
      if (!e.is_number() || !std::isfinite(*e.value<double>())) fail(&e, key, "expected a finite number");
      out.push_back(*e.value<double>());
    }
    return out;
  }
  std::vector<std::string> strings(const std::string& key) const {
    const auto* n = get(key);
    if (!n) return {};
    const auto* a = n->as_array();
    if (!a) fail(n, key, "expected a list of strings");
    std::vector<std::string> out;
    for (const auto& e : *a) {
      if (!e.is_string()) fail(&e, key, "expected a string");
      out.push_back(e.as_string()->get());
    }
    return out;
  }

private:
  std::string file_;
  const toml::table& t_;
};

LibraryScene read_library_scene(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open file", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  toml::table doc;
  try {
    doc = toml::parse(ss.str(), path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", path.string(), e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  for (const auto& [k, n] : doc)
    if (k.str() != "library" && k.str() != "scene")
      throw InputError(fmt::format("{}:{}: unknown table '{}' (a library scene has [library])", path.string(),
                                   n.source().begin.line, k.str()));
  const auto* lt = doc.get("library") ? doc.get("library")->as_table() : nullptr;
  if (!lt) throw InputError(fmt::format("{}: key 'library': required table is missing", path.string()));
  static const std::set<std::string> known = {"dem_scene", "powder_kind", "kappa", "g_levels", "kappa_pairs",
                                              "layers", "bins", "region_radius", "region_height", "region_bottom",
                                              "axis_x", "axis_y", "container_radius"};
  TomlReader r(path, *lt);
  for (const auto& [k, n] : *lt)
    if (!known.count(std::string(k.str())))
      r.fail(&n, std::string(k.str()), "unknown key (expected one of dem_scene, powder_kind, kappa, g_levels, "
                                       "kappa_pairs, layers, bins, region_*, axis_x, axis_y, container_radius)");
  LibraryScene s;
  const std::string dem = r.text("dem_scene", std::nullopt);
  s.dem_scene = fs::absolute(fs::path(dem).is_absolute() ? fs::path(dem) : path.parent_path() / dem).lexically_normal();
  if (!fs::is_regular_file(s.dem_scene))
    r.fail(r.get("dem_scene"), "dem_scene", fmt::format("DEM scene file '{}' does not exist", s.dem_scene.string()));
  s.powder_kind = r.text("powder_kind", std::nullopt);
  s.kappa = r.numbers("kappa", std::vector<double>{0.0});
  for (double k : s.kappa)
    if (k < 0.0) r.fail(r.get("kappa"), "kappa", fmt::format("{} J/m^3 is negative", k));
  s.g_levels = r.numbers("g_levels", std::vector<double>{1.0});
  s.kappa_pairs = r.strings("kappa_pairs");
  s.layers = r.integer("layers", 1, 1, 10000);
  s.bins = r.integer("bins", 10, 1, 1000);
  s.region.radius = r.number("region_radius", 0.03);
  s.region.height = r.number("region_height", 0.01);
  s.region.z_bottom = r.number("region_bottom", 0.0);
  s.region.axis_x = r.number("axis_x", 0.0);
  s.region.axis_y = r.number("axis_y", 0.0);
  s.region.container_radius = r.number("container_radius", 0.0);
  if (!(s.region.radius > 0.0)) r.fail(r.get("region_radius"), "region_radius", "expected > 0 m");
  if (!(s.region.height > 0.0)) r.fail(r.get("region_height"), "region_height", "expected > 0 m");
  if (s.region.container_radius < 0.0) r.fail(r.get("container_radius"), "container_radius", "expected >= 0 m");
  s.region.bins = static_cast<std::size_t>(s.bins);
  return s;
}

std::string number_text(double v) { return fmt::format("{:.17g}", v); }
}  // namespace

int deposition_library_command(const LibraryOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const LibraryScene ls = read_library_scene(o.scene);
  const fs::path out_dir = fs::absolute(o.out).parent_path();
  if (!fs::is_directory(out_dir))
    throw InputError(fmt::format("--out {}: the directory {} does not exist", o.out.string(), out_dir.string()));
  const LoadedDemScene base = load_dem_scene(ls.dem_scene);
  const auto& v = base.values;

  // The pairs whose cohesion kappa sets.
  std::vector<std::string> pairs = v.children("granular.pairs");
  if (!ls.kappa_pairs.empty()) {
    for (const auto& p : ls.kappa_pairs)
      if (std::find(pairs.begin(), pairs.end(), p) == pairs.end())
        throw InputError(fmt::format("{}: key 'library.kappa_pairs': '{}' is not a [granular.pairs.*] of {} (it has: {})",
                                     o.scene.string(), p, ls.dem_scene.string(), fmt::join(pairs, ", ")));
    pairs = ls.kappa_pairs;
  }
  if (pairs.empty())
    throw InputError(fmt::format("{}: {} has no [granular.pairs.*] for kappa", o.scene.string(), ls.dem_scene.string()));
  const double gz = std::get<double>(*v.find("granular.gravity.z"));
  const auto& gz_changes = std::get<coupling::Table2>(*v.find("granular.gravity.z_changes"));
  const bool has_insert = v.find("granular.insert.radius") != nullptr;
  if (ls.layers > 1 && !has_insert)
    throw InputError(fmt::format("{}: key 'library.layers': more than one layer offsets granular.insert.seed, but {} "
                                 "has no [granular.insert]",
                                 o.scene.string(), ls.dem_scene.string()));
  const std::int64_t seed0 = has_insert ? std::get<std::int64_t>(*v.find("granular.insert.seed")) : 0;

  struct Job {
    double kappa, g;
    int layer;
    std::vector<std::string> overrides;
    coupling::ParameterValues values;
  };
  std::vector<Job> jobs;
  for (double kappa : ls.kappa)
    for (double g : ls.g_levels)
      for (int layer = 1; layer <= ls.layers; ++layer) {
        Job j{kappa, g, layer, {}, {}};
        for (const auto& p : pairs) j.overrides.push_back("granular.pairs." + p + ".cohesion_energy_density=" + number_text(kappa));
        j.overrides.push_back("granular.gravity.z=" + number_text(g * gz));
        if (!gz_changes.empty()) {
          std::string c = "granular.gravity.z_changes=[";
          for (std::size_t k = 0; k < gz_changes.size(); ++k)
            c += fmt::format("{}[{}, {}]", k ? ", " : "", number_text(gz_changes[k].first), number_text(g * gz_changes[k].second));
          j.overrides.push_back(c + "]");
        }
        if (layer > 1) j.overrides.push_back("granular.insert.seed=" + std::to_string(seed0 + layer - 1));
        j.values = load_dem_scene(ls.dem_scene, j.overrides).values;  // every combination validated before any run
        jobs.push_back(std::move(j));
      }

  coupling::DemLibrary lib;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const Job& j = jobs[k];
    if (!o.quiet)
      fmt::print(stderr, "deposition library: {} of {}: kappa = {:g} J/m^3, g = {:g}, layer {}\n", k + 1, jobs.size(),
                 j.kappa, j.g, j.layer);
    coupling::DemLibraryEntry e;
    e.powder_kind = ls.powder_kind;
    e.kappa = j.kappa;
    e.g_level = j.g;
    e.layer = j.layer;
    try {
      e.layer_data = coupling::run_dem_layer(j.values, ls.dem_scene.parent_path(), ls.region);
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
