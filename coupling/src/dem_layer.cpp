#include "sinter/coupling/dem_layer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "sinter/coupling/dem_scene.hpp"
#include "sinter/granular/packing_field.hpp"

namespace sinter::coupling {

double DemLayer::mean() const { return region_volume > 0.0 ? solid_volume / region_volume : 0.0; }

DemLayer run_dem_layer(const ParameterValues& values, const std::filesystem::path& scene_dir,
                       const DemLayerRegion& region, granular::ParticleStore* final_particles) {
  DemScene scene;
  try {
    scene = make_dem_scene(values, scene_dir);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {  // an unreadable particle file, an insertion that cannot succeed: input
    throw std::invalid_argument(e.what());
  }
  granular::DemSystem& dem = *scene.system;
  step_dem_scene(scene, dem_stepping(scene), nullptr);  // the stepping of `sinter dem`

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

namespace {
const DepositionInput* g_input = nullptr;
}

void set_deposition_input(const DepositionInput* input) { g_input = input; }

const DepositionInput& deposition_input() {
  if (!g_input) throw std::logic_error("no DepositionInput installed: the application must call set_deposition_input()");
  return *g_input;
}

const std::vector<std::string>& deposition_file_keys() {
  static const std::vector<std::string> keys = {"deposition.scene", "deposition.file"};
  return keys;
}

}  // namespace sinter::coupling
