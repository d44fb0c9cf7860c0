#include "sinter/coupling/dem_layer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "sinter/coupling/dem_run.hpp"
#include "sinter/coupling/dem_scene.hpp"
#include "sinter/granular/packing_field.hpp"

namespace sinter::coupling {

double DemLayer::mean() const { return region_volume > 0.0 ? solid_volume / region_volume : 0.0; }

std::optional<DemLayer> DemLayerCache::find(const std::string& key) const {
  const std::lock_guard lock(mutex_);
  const auto it = layers_.find(key);
  return it == layers_.end() ? std::nullopt : std::optional<DemLayer>(it->second);
}

void DemLayerCache::keep(const std::string& key, const DemLayer& layer) {
  const std::lock_guard lock(mutex_);
  layers_.emplace(key, layer);
}

long DemLayerCache::runs() const {
  const std::lock_guard lock(mutex_);
  return runs_;
}

void DemLayerCache::count_run() {
  const std::lock_guard lock(mutex_);
  ++runs_;
}

namespace {
DemScene build_dem_layer_scene(const ParameterValues& values, const std::filesystem::path& scene_dir) {
  try {
    DemScene scene = make_dem_scene(values, scene_dir);
    // The layer's packing profile comes from Voronoi cells, which do not see periodic images.
    if (scene.system->periodic().any())
      throw std::invalid_argument("granular.periodic: a build's DEM layer cannot be periodic (its packing profile's "
                                  "Voronoi cells would be cut at the faces)");
    return scene;
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {  // an unreadable particle file, an insertion that cannot succeed: input
    throw std::invalid_argument(e.what());
  }
}
}  // namespace

void check_dem_layer_scene(const ParameterValues& values, const std::filesystem::path& scene_dir) {
  build_dem_layer_scene(values, scene_dir);
}

DemLayer run_dem_layer(const ParameterValues& values, const std::filesystem::path& scene_dir,
                       const DemLayerRegion& region, granular::ParticleStore* final_particles) {
  // The run `sinter dem` makes of the scene, without its files.
  DemRun run = DemRun::start(build_dem_layer_scene(values, scene_dir), {values, "", ""}, std::nullopt);
  run.run();
  const granular::DemSystem& dem = *run.scene().system;

  const granular::ParticleStore p = dem.particles();
  // Voronoi container: the particles' extent, grown to hold the printing region.
  granular::VoronoiContainer box;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = std::numeric_limits<double>::infinity();
    box.hi[a] = -box.lo[a];
  }
  double dsum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i], c[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = std::min(box.lo[a], c[a] - r);
      box.hi[a] = std::max(box.hi[a], c[a] + r);
    }
    dsum += 2.0 * r;
  }
  const double reach = region.radius * 1.01;  // the equal-area polygon reaches 1.0001 R
  box.lo[0] = std::min(box.lo[0], region.axis_x - reach);
  box.hi[0] = std::max(box.hi[0], region.axis_x + reach);
  box.lo[1] = std::min(box.lo[1], region.axis_y - reach);
  box.hi[1] = std::max(box.hi[1], region.axis_y + reach);
  // The region's bottom is the container's floor (its default): when every centre is above it, the box starts
  // there, so the solid of the spheres pressed into the floor (soft contacts) stays in the region.
  double zc_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) zc_min = std::min(zc_min, p.z[i]);
  box.lo[2] = zc_min > region.z_bottom ? region.z_bottom : std::min(box.lo[2], region.z_bottom);
  box.hi[2] = std::max(box.hi[2], region.z_bottom + region.height);
  if (region.container_radius > 0.0)
    box.cylinder = granular::VoronoiContainer::Cylinder{region.axis_x, region.axis_y, region.container_radius};

  granular::PackingFieldRegion fr;
  fr.cx = region.axis_x;
  fr.cy = region.axis_y;
  fr.z_bottom = region.z_bottom;
  fr.radius = region.radius;
  fr.height = region.height;
  fr.bins = region.bins;
  const granular::PackingField f = granular::packing_field(p, box, fr);

  DemLayer out;
  out.region = region;
  for (const auto& b : f.bins) {
    out.packing.push_back(b.phi);
    out.particles.push_back(static_cast<std::int64_t>(b.particles));
    out.used.push_back(static_cast<std::int64_t>(b.used));
    out.local_mean.push_back(b.local_mean);
    out.local_std.push_back(b.local_std);
    out.coverage.push_back(b.tessellated_volume / b.volume);
  }
  out.solid_volume = f.solid_volume;
  out.region_volume = f.region_volume;
  out.region_particles = static_cast<std::int64_t>(f.particles);
  out.region_local_mean = f.local_mean;
  out.region_local_std = f.local_std;
  out.dem_particles = static_cast<std::int64_t>(p.size());
  out.dem_time = dem.time();
  out.mean_diameter = p.size() ? dsum / static_cast<double>(p.size()) : 0.0;
  if (final_particles) *final_particles = p;
  return out;
}

std::string DemLibrary::describe() const {
  std::string s;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    if (i > 0 && entries[i - 1].powder_kind == e.powder_kind && entries[i - 1].kappa == e.kappa &&
        entries[i - 1].g_level == e.g_level)
      continue;
    std::size_t layers = 0;
    for (const auto& o : entries) layers += o.powder_kind == e.powder_kind && o.kappa == e.kappa && o.g_level == e.g_level;
    char buf[160];
    std::snprintf(buf, sizeof buf, " kappa=%g J/m^3 g=%g (%zu layer%s)", e.kappa, e.g_level, layers, layers == 1 ? "" : "s");
    s += (s.empty() ? "" : "; ") + e.powder_kind + buf;
  }
  return s.empty() ? "no entries" : s;
}

const std::vector<std::string>& deposition_file_keys() {
  static const std::vector<std::string> keys = {"deposition.scene", "deposition.file"};
  return keys;
}

}  // namespace sinter::coupling

namespace sinter::coupling {

std::vector<ParameterSpec> dem_region_parameters() {
  return {number("region_radius", 0.03, "m", "printing region: disc radius about the axis (the paper: 15 d, d = 2 mm)")
              .above(0.0),
          number("region_height", 0.01, "m", "printing region: height above region_bottom (the paper: 5 d)").above(0.0),
          number("region_bottom", 0.0, "m", "printing region: z of its bottom (the container bottom in the cases' scenes)"),
          number("axis_x", 0.0, "m", "printing region axis, x"),
          number("axis_y", 0.0, "m", "printing region axis, y"),
          number("container_radius", 0.0, "m",
                 "radius of the container's z-cylinder wall about the axis, given to voro++; 0 = none (box from the particles)")
              .at_least(0.0)};
}

DemLayerRegion dem_region(const ParameterView& p, std::size_t bins) {
  DemLayerRegion r;
  r.radius = p.number("region_radius");
  r.height = p.number("region_height");
  r.z_bottom = p.number("region_bottom");
  r.axis_x = p.number("axis_x");
  r.axis_y = p.number("axis_y");
  r.container_radius = p.number("container_radius");
  r.bins = bins;
  return r;
}

const FileSchema& library_schema() {
  static const FileSchema s = [] {
    FileSchema f;
    f.name = "library";
    f.tables = {
        {"scene", "What the library scene is.", {text("name", "", "free-form name"), text("description", "", "free-form")}, "", "", true},
        {"library", "A deposition library: the DEM scene run for every (kappa, g-level, layer), each layer coarse-grained.",
         {text("dem_scene", std::nullopt, "the DEM scene (relative to this file) every run starts from"),
          text("powder_kind", std::nullopt, "powder kind the layers are stored under (a [powders.*] name of the builds)"),
          number_list("kappa", Numbers{0.0}, "J/m^3", "SJKR cohesion energy densities, set on kappa_pairs").non_empty().at_least(0.0),
          number_list("g_levels", Numbers{1.0}, "", "gravity in units of the DEM scene's (its z and z_changes scaled)").non_empty(),
          text_list("kappa_pairs", Texts{}, "[granular.pairs.*] of the DEM scene that kappa sets; empty: every pair"),
          integer("layers", 1, "DEM runs per (kappa, g): the insertion seed offset by layer - 1").range(1, 10000),
          integer("bins", 10, "bins of the coarse-grained layer (= build.cells_per_layer of the builds that use it)").range(1, 1000)}},
    };
    for (auto& p : dem_region_parameters()) f.tables[1].parameters.push_back(std::move(p));
    return f;
  }();
  return s;
}

DemLayerRegion library_region(const ParameterValues& values) {
  const ParameterView v(values, "library");
  return dem_region(v, static_cast<std::size_t>(v.integer("bins")));
}

}  // namespace sinter::coupling
