#include "sinter/coupling/dem_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dem_particle_fields.hpp"
#include "sinter/coupling/atomic_file.hpp"
#include "sinter/coupling/hdf5_file.hpp"
#include "sinter/granular/triangle_mesh.hpp"

namespace sinter::coupling {
namespace fs = std::filesystem;
using granular::ParticleStore;

std::vector<std::string> dem_timeseries_header(const DemScene& s) {
  std::vector<std::string> h = {"time[s]", "step[-]", "kinetic_translational[J]", "kinetic_rotational[J]",
                                "contacts[-]", "max_overlap[m]"};
  for (const auto& w : s.walls) {
    for (const char* c : {"fx[N]", "fy[N]", "fz[N]", "tx[N m]", "ty[N m]", "tz[N m]"}) h.push_back(w.name + "_" + c);
    if (w.kind == DemWallInfo::Kind::Mesh)
      // Where the part is: its displacement from the scene's position, its angle about its axis and turning rate.
      for (const char* c : {"torque_axis[N m]", "offset_x[m]", "offset_y[m]", "offset_z[m]", "angle[rad]", "omega[rad/s]"})
        h.push_back(w.name + "_" + c);
  }
  return h;
}

std::vector<double> dem_timeseries_row(const DemScene& s) {
  const auto& d = *s.system;
  std::vector<double> r = {d.time(), static_cast<double>(d.steps_done()), d.translational_energy(),
                           d.rotational_energy(), static_cast<double>(d.contact_count()), d.max_overlap()};
  for (const auto& w : s.walls) {
    using K = DemWallInfo::Kind;
    const auto l = w.kind == K::Plane ? d.plane_load(w.index)
                   : w.kind == K::Cylinder ? d.cylinder_load(w.index) : d.mesh(w.index).load();
    r.insert(r.end(), l.begin(), l.end());
    if (w.kind == K::Mesh) {
      const auto& mesh = d.mesh(w.index);
      const granular::Pose pose = mesh.kinematics().pose(d.time());
      r.insert(r.end(), {mesh.axial_torque(), pose.offset[0], pose.offset[1], pose.offset[2], pose.angle, pose.omega});
    }
  }
  return r;
}

void write_dem_snapshot(const fs::path& path, const granular::DemSystem& d) {
  write_h5_atomic(path, [&](H5File& f) {
    ParticleStore p = d.particles();
    f.attribute("/", "time", d.time());
    f.attribute("/", "time_units", std::string("s"));
    for (const auto& fld : kParticleFields) f.write(std::string("/") + fld.name, p.*fld.member, fld.unit);
    f.write("/type", p.type, "1");
    f.write("/fx", d.force_x(), "N");
    f.write("/fy", d.force_y(), "N");
    f.write("/fz", d.force_z(), "N");
    f.write("/contacts", d.contacts_per_particle(), "1");
  });
}

std::string dem_xdmf_series(const std::vector<std::pair<double, std::string>>& snaps, std::size_t n) {
  std::string s = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
                  "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& [t, file] : snaps) {
    s += fmt::format("   <Grid Name=\"t{0}\" GridType=\"Uniform\">\n    <Time Value=\"{0:.9g}\"/>\n"
                     "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{1}\"/>\n"
                     "    <Geometry GeometryType=\"X_Y_Z\">\n",
                     t, n);
    for (const char* c : {"x", "y", "z"})
      s += fmt::format("     <DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:/{}</DataItem>\n",
                       n, file, c);
    s += "    </Geometry>\n";
    for (const char* a : {"radius", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz"})
      s += fmt::format("    <Attribute Name=\"{0}\" Center=\"Node\"><DataItem Dimensions=\"{1}\" NumberType=\"Float\" "
                       "Precision=\"8\" Format=\"HDF\">{2}:/{0}</DataItem></Attribute>\n",
                       a, n, file);
    for (const char* a : {"type", "contacts"})
      s += fmt::format("    <Attribute Name=\"{0}\" Center=\"Node\"><DataItem Dimensions=\"{1}\" NumberType=\"Int\" "
                       "Precision=\"4\" Format=\"HDF\">{2}:/{0}</DataItem></Attribute>\n",
                       a, n, file);
    s += "   </Grid>\n";
  }
  s += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return s;
}

std::string dem_snapshot_name(std::size_t k) { return fmt::format("snapshots/particles_{:06d}.h5", k); }

void write_dem_timeseries(const fs::path& path, const DemScene& scene, const std::vector<std::vector<double>>& rows) {
  std::string csv;
  const auto header = dem_timeseries_header(scene);
  for (std::size_t k = 0; k < header.size(); ++k) csv += (k ? "," : "") + header[k];
  csv += "\n";
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) csv += fmt::format("{}{:.10g}", k ? "," : "", r[k]);
    csv += "\n";
  }
  write_text_atomic(path, csv);
}

nlohmann::ordered_json dem_packing_record(const DemAnalysis& a, const granular::DemSystem& d, const std::string& after,
                                          double wall_seconds) {
  const ParticleStore p = d.particles();
  granular::PackingAnalysisSpec spec = a.spec;
  double top = spec.container.lo[2];
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.z[i] + p.radius[i]);
  spec.container.hi[2] = top + 1e-9;
  if (a.platform_mesh) {
    const auto& part = d.mesh(*a.platform_mesh);
    spec.container.platform->z += part.kinematics().pose(d.time()).offset[2];
    spec.container.platform->cx += part.kinematics().pose(d.time()).offset[0];
    spec.container.platform->cy += part.kinematics().pose(d.time()).offset[1];
  }
  const granular::PackingReport r = granular::analyse_packing(p, spec);
  nlohmann::ordered_json j;
  j["time"] = d.time();
  j["step"] = d.steps_done();
  j["wall_seconds"] = wall_seconds;
  j["after"] = after;
  if (spec.container.platform) j["platform_z"] = spec.container.platform->z;
  j["region"] = {{"particles", r.region.particles}, {"used", r.region.used}, {"phi_mean", r.region.mean},
                 {"phi_std", r.region.std}, {"solid_volume", r.region.solid_volume}, {"solid_fraction", r.solid_fraction}};
  j["cells"] = {{"particles", r.particles}, {"discarded", r.discarded}, {"on_wall", r.on_wall}, {"open", r.open},
                {"not_computed", r.not_computed}};
  auto rings = nlohmann::ordered_json::array();
  for (const auto& q : r.rings)
    rings.push_back({{"r_inner", q.r_inner}, {"r_outer", q.r_outer}, {"particles", q.stats.particles},
                     {"used", q.stats.used}, {"phi_mean", q.stats.mean}, {"phi_std", q.stats.std},
                     {"solid_fraction", q.solid_fraction}});
  j["rings"] = rings;
  return j;
}

void write_dem_packing_tables(const fs::path& dir, const nlohmann::ordered_json& records) {
  std::string region = "time[s],step[-],after,region_particles[-],region_used[-],phi_mean[1],phi_std[1],"
                       "solid_fraction[1],cells_discarded[-],cells_open[-]\n";
  std::string rings = "time[s],after,ring[-],r_inner[m],r_outer[m],particles[-],used[-],phi_mean[1],phi_std[1],solid_fraction[1]\n";
  for (const auto& j : records) {
    const auto& g = j["region"];
    region += fmt::format("{:.10g},{},{},{},{},{:.10g},{:.10g},{:.10g},{},{}\n", j["time"].get<double>(),
                          j["step"].get<long>(), j["after"].get<std::string>(), g["particles"].get<long>(),
                          g["used"].get<long>(), g["phi_mean"].get<double>(), g["phi_std"].get<double>(),
                          g["solid_fraction"].get<double>(), j["cells"]["discarded"].get<long>(),
                          j["cells"]["open"].get<long>());
    long k = 0;
    for (const auto& q : j["rings"])
      rings += fmt::format("{:.10g},{},{},{:.10g},{:.10g},{},{},{:.10g},{:.10g},{:.10g}\n", j["time"].get<double>(),
                           j["after"].get<std::string>(), k++, q["r_inner"].get<double>(), q["r_outer"].get<double>(),
                           q["particles"].get<long>(), q["used"].get<long>(), q["phi_mean"].get<double>(),
                           q["phi_std"].get<double>(), q["solid_fraction"].get<double>());
  }
  write_text_atomic(dir / "packing.csv", region);
  write_text_atomic(dir / "rings.csv", rings);
}

std::vector<std::string> export_dem_mesh_walls(const fs::path& dir, const DemScene& scene) {
  const auto& dem = *scene.system;
  std::vector<const DemWallInfo*> meshes;
  std::vector<std::string> written;
  for (const auto& w : scene.walls)
    if (w.kind == DemWallInfo::Kind::Mesh) meshes.push_back(&w);
  if (meshes.empty()) throw std::invalid_argument("--export-walls: the scene has no mesh walls (planes and cylinders are not exported)");
  fs::create_directories(dir);
  for (const auto* w : meshes) {
    const auto& wall = dem.mesh(w->index);
    const auto& ref = wall.mesh();
    const granular::Pose pose = wall.kinematics().pose(dem.time());
    std::vector<granular::Vec3> v(ref.vertex_count());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = wall.kinematics().to_world(ref.vertex(k), pose);
    std::vector<std::array<std::int32_t, 3>> t(ref.triangle_count());
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = ref.triangle(k);
    const granular::TriangleMesh world(v, t);  // welded already: the same vertices and triangles
    const fs::path path = dir / (w->name + ".stl");
    write_atomic(path, [&](const fs::path& tmp) { granular::write_stl_binary(tmp.string(), world); });
    const auto lo = world.lo(), hi = world.hi();
    written.push_back(fmt::format("{}: {} triangles at t = {:.9g} s (offset {:.9g} {:.9g} {:.9g} m, angle {:.9g} rad), "
                                  "box [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] m",
                                  path.string(), world.triangle_count(), dem.time(), pose.offset[0], pose.offset[1],
                                  pose.offset[2], pose.angle, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]));
  }
  return written;
}

nlohmann::ordered_json dem_contact_force_summary(const granular::DemSystem& dem) {
  // Distribution of particle-particle normal forces at the end, normalised by their mean.
  const auto fn = dem.contact_normal_forces();
  double mean = 0.0, var = 0.0, fmax = 0.0;
  for (double f : fn) { mean += f; fmax = std::max(fmax, f); }
  if (!fn.empty()) mean /= static_cast<double>(fn.size());
  long above2 = 0;
  std::vector<long> hist(20, 0);  // bins of f / <f> of width 0.25 from 0 to 5 (last bin: beyond)
  for (double f : fn) {
    var += (f - mean) * (f - mean);
    if (mean > 0.0) {
      above2 += f > 2.0 * mean;
      const double x = f / mean;
      hist[static_cast<std::size_t>(std::clamp(x / 0.25, 0.0, 19.0))] += 1;
    }
  }
  return {{"count", fn.size()},
          {"mean", mean},
          {"std", fn.empty() ? 0.0 : std::sqrt(var / static_cast<double>(fn.size()))},
          {"max_over_mean", mean > 0.0 ? fmax / mean : 0.0},
          {"fraction_above_twice_mean", fn.empty() ? 0.0 : static_cast<double>(above2) / static_cast<double>(fn.size())},
          {"histogram_f_over_mean_bin_width", 0.25},
          {"histogram_f_over_mean", hist}};
}

}  // namespace sinter::coupling
