// sinter dem: a DEM run with its outputs (particles_final.csv, HDF5 snapshots
// with an XDMF time series, timeseries.csv with energies, contacts and wall
// loads, summary.json) and checkpoints that resume bit for bit.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "atomic_file.hpp"
#include "commands.hpp"
#include "hdf5_file.hpp"
#include "scene_loader.hpp"
#include "sinter/coupling/dem_scene.hpp"
#include "sinter/granular/particle_csv.hpp"
#include "sinter/granular/triangle_mesh.hpp"
#include "version.hpp"

namespace sinter::app {
namespace fs = std::filesystem;
using granular::DemState;
using granular::ParticleStore;

namespace {
const char* const kParticleFields[] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius"};

std::vector<double>& field(ParticleStore& p, int k) {
  std::vector<double>* f[] = {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.radius};
  return *f[k];
}

std::vector<std::string> timeseries_header(const coupling::DemScene& s) {
  std::vector<std::string> h = {"time[s]", "step[-]", "kinetic_translational[J]", "kinetic_rotational[J]",
                                "contacts[-]", "max_overlap[m]"};
  for (const auto& w : s.walls) {
    for (const char* c : {"fx[N]", "fy[N]", "fz[N]", "tx[N m]", "ty[N m]", "tz[N m]"}) h.push_back(w.name + "_" + c);
    if (w.kind == coupling::DemWallInfo::Kind::Mesh)
      // Where the part is: its displacement from the scene's position, its angle about its axis and turning rate.
      for (const char* c : {"torque_axis[N m]", "offset_x[m]", "offset_y[m]", "offset_z[m]", "angle[rad]", "omega[rad/s]"})
        h.push_back(w.name + "_" + c);
  }
  return h;
}

std::vector<double> timeseries_row(const coupling::DemScene& s) {
  const auto& d = *s.system;
  std::vector<double> r = {d.time(), static_cast<double>(d.steps_done()), d.translational_energy(),
                           d.rotational_energy(), static_cast<double>(d.contact_count()), d.max_overlap()};
  for (const auto& w : s.walls) {
    using K = coupling::DemWallInfo::Kind;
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

void write_snapshot(const fs::path& path, const granular::DemSystem& d) {
  write_atomic(path, [&](const fs::path& tmp) {
    auto f = H5File::create(tmp);
    ParticleStore p = d.particles();
    f.attribute("/", "time", d.time());
    f.attribute("/", "time_units", std::string("s"));
    const char* units[] = {"m", "m", "m", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "m"};
    for (int k = 0; k < 10; ++k) f.write(std::string("/") + kParticleFields[k], field(p, k), units[k]);
    f.write("/type", p.type, "1");
    f.write("/fx", d.force_x(), "N");
    f.write("/fy", d.force_y(), "N");
    f.write("/fz", d.force_z(), "N");
    f.write("/contacts", d.contacts_per_particle(), "1");
  });
}

std::string xdmf_series(const std::vector<std::pair<double, std::string>>& snaps, std::size_t n) {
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

void write_dem_checkpoint(const fs::path& path, const DemState& s, const std::string& hash,
                          const std::vector<std::vector<double>>& rows,
                          const std::vector<std::pair<double, std::string>>& snaps, double wall,
                          const granular::MoveSchedule& schedule, const nlohmann::ordered_json& analyses,
                          const nlohmann::ordered_json& branched_from) {
  write_atomic(path, [&](const fs::path& tmp) {
    auto f = H5File::create(tmp);
    f.attribute("/", "format", std::string("sinter-dem-checkpoint-1"));
    f.attribute("/", "scene_hash", hash);
    f.attribute("/", "time", s.time);
    f.attribute("/", "steps", static_cast<std::int64_t>(s.steps));
    f.attribute("/", "builds", static_cast<std::int64_t>(s.builds));
    f.attribute("/", "last_ke", s.last_ke);
    f.attribute("/", "peak_overlap", s.peak_overlap);
    f.attribute("/", "max_overlap", s.max_overlap);
    f.attribute("/", "contacts", static_cast<std::int64_t>(s.contacts));
    f.attribute("/", "wall_seconds", wall);
    ParticleStore p = s.particles;
    f.create_group("/particles");
    for (int k = 0; k < 10; ++k) f.write(std::string("/particles/") + kParticleFields[k], field(p, k), "SI");
    f.write("/particles/type", p.type, "1");
    f.write("/particles/id", p.id, "1");  // storage order: the engine's reordering
    f.write("/gravity", std::vector<double>(s.gravity, s.gravity + 3), "m/s^2");
    f.write("/gravity_schedule", s.gravity_schedule, "s, m/s^2 x3");
    f.write("/forces", s.forces, "N, N m");
    f.write("/contacts_per_particle", s.contacts_per_particle, "1");
    f.write("/nbr_offset", s.nbr_offset, "1");
    f.write("/nbr", s.nbr, "1");
    f.write("/shear", s.shear, "m");
    f.write("/roll", s.roll, "N m");
    f.write("/wall_shear", s.wall_shear, "m");
    f.write("/wall_roll", s.wall_roll, "N m");
    f.write("/build_positions", s.build_positions, "m");
    f.write("/plane_points", s.plane_points, "m");
    f.write("/plane_points_build", s.plane_points_build, "m");
    f.write("/mesh_features", s.mesh_features, "1");
    f.write("/mesh_shear", s.mesh_shear, "m");
    f.write("/mesh_roll", s.mesh_roll, "N m");
    f.write("/mesh_normals", s.mesh_normals, "1");
    f.write("/mesh_build_times", s.mesh_build_times, "s");
    f.write("/mesh_builds", std::vector<std::int64_t>{s.mesh_builds}, "1");
    f.write("/moves", schedule.state(), "s, s, 1 (start, end, last measured value per move)");
    std::string reasons;
    for (const auto& r : schedule.reasons()) reasons += r + "\n";
    f.attribute("/moves", "reasons", reasons);
    f.write_text("/packing_analyses", analyses.dump(), "JSON records of the packing analyses (SI)");
    std::vector<double> flat;
    for (const auto& r : rows) flat.insert(flat.end(), r.begin(), r.end());
    f.write("/timeseries", flat, "see timeseries.csv header");
    f.attribute("/timeseries", "columns", static_cast<std::int64_t>(rows.empty() ? 0 : rows.front().size()));
    std::vector<double> st;
    for (const auto& [t, name] : snaps) st.push_back(t);
    f.write("/snapshot_times", st, "s");
    if (!branched_from.is_null()) f.write_text("/branched_from", branched_from.dump(), "JSON: the run this one started from");
  });
}

DemState read_dem_checkpoint(const fs::path& path, const std::string& hash, std::vector<std::vector<double>>& rows,
                             std::vector<double>& snapshot_times, double& wall, std::vector<double>& moves,
                             std::vector<std::string>& reasons, nlohmann::ordered_json& analyses,
                             nlohmann::ordered_json& branched_from) {
  auto f = H5File::open_read(path);
  if (f.attribute_string("/", "format") != "sinter-dem-checkpoint-1")
    throw InputError(path.string() + ": not a sinter DEM checkpoint (format attribute is not sinter-dem-checkpoint-1)");
  if (const std::string was = f.attribute_string("/", "scene_hash"); was != hash)
    throw InputError(fmt::format("{}: cannot resume: the checkpoint is of scene {} but the resolved scene is {} (the "
                                 "scene.resolved.toml beside it or a file it names (particles_file, an STL wall) changed, or this "
                                 "sinter resolves the scene differently, e.g. a new key with its default): resume it "
                                 "with the files and the sinter that started it",
                                 path.string(), was, hash));
  DemState s;
  s.time = f.attribute_double("/", "time");
  s.steps = static_cast<long>(f.attribute_int("/", "steps"));
  s.builds = static_cast<long>(f.attribute_int("/", "builds"));
  s.last_ke = f.attribute_double("/", "last_ke");
  s.peak_overlap = f.attribute_double("/", "peak_overlap");
  s.max_overlap = f.attribute_double("/", "max_overlap");
  s.contacts = static_cast<long>(f.attribute_int("/", "contacts"));
  wall = f.attribute_double("/", "wall_seconds");
  for (int k = 0; k < 10; ++k) field(s.particles, k) = f.read_doubles(std::string("/particles/") + kParticleFields[k]);
  s.particles.type = f.read_int32("/particles/type");
  if (f.exists("/particles/id")) s.particles.id = f.read_int32("/particles/id");
  const auto g = f.read_doubles("/gravity");
  for (int a = 0; a < 3; ++a) s.gravity[a] = g.at(static_cast<std::size_t>(a));
  s.gravity_schedule = f.read_doubles("/gravity_schedule");
  s.forces = f.read_doubles("/forces");
  s.contacts_per_particle = f.read_int32("/contacts_per_particle");
  s.nbr_offset = f.read_int64("/nbr_offset");
  s.nbr = f.read_int32("/nbr");
  s.shear = f.read_doubles("/shear");
  s.roll = f.read_doubles("/roll");
  s.wall_shear = f.read_doubles("/wall_shear");
  s.wall_roll = f.read_doubles("/wall_roll");
  s.build_positions = f.read_doubles("/build_positions");
  s.plane_points = f.read_doubles("/plane_points");
  s.plane_points_build = f.read_doubles("/plane_points_build");
  s.mesh_features = f.read_int32("/mesh_features");
  s.mesh_shear = f.read_doubles("/mesh_shear");
  s.mesh_roll = f.read_doubles("/mesh_roll");
  s.mesh_normals = f.read_doubles("/mesh_normals");
  s.mesh_build_times = f.read_doubles("/mesh_build_times");
  if (f.exists("/mesh_builds")) s.mesh_builds = static_cast<long>(f.read_int64("/mesh_builds").at(0));
  moves = f.read_doubles("/moves");
  reasons.clear();
  const std::string joined = f.attribute_string("/moves", "reasons");
  for (std::size_t a = 0, b; (b = joined.find('\n', a)) != std::string::npos; a = b + 1) reasons.push_back(joined.substr(a, b - a));
  const auto flat = f.read_doubles("/timeseries");
  const auto cols = static_cast<std::size_t>(f.attribute_int("/timeseries", "columns"));
  rows.clear();
  for (std::size_t k = 0; cols > 0 && k + cols <= flat.size(); k += cols)
    rows.emplace_back(flat.begin() + static_cast<std::ptrdiff_t>(k), flat.begin() + static_cast<std::ptrdiff_t>(k + cols));
  snapshot_times = f.read_doubles("/snapshot_times");
  analyses = nlohmann::ordered_json::parse(f.read_text("/packing_analyses"));
  branched_from = f.exists("/branched_from") ? nlohmann::ordered_json::parse(f.read_text("/branched_from"))
                                             : nlohmann::ordered_json();
  return s;
}

// What a branch (`sinter dem SCENE --from RUN`) may change: what acts from its start time t0 on (gravity,
// the contact laws, moves RUN had not started, the end time, outputs, checks, threads, the analysis
// interval; the analysis itself is RUN's, so that the records before and after t0 are of one region). What
// made RUN's state at t0 must be the same: particles, types, walls, dt and skin, and every move RUN had
// started, key for key. Returns the first key that differs where it may not, or "".
std::string branch_difference(const coupling::ParameterValues& parent, const coupling::ParameterValues& branch,
                              const std::set<std::string>& started_moves) {
  static const std::set<std::string> free_keys = {
      "granular.time", "granular.output_interval", "granular.snapshot_interval", "granular.checkpoint_interval",
      "granular.threads", "granular.check_time_step", "granular.max_overlap_fraction", "granular.max_impact_speed",
      "granular.runaway_speed_factor", "granular.check_interval", "granular.reorder_interval",
      "granular.mesh_lists_alone"};
  auto free_key = [&](const std::string& k) {
    if (free_keys.count(k) || k.rfind("scene.", 0) == 0) return true;
    if (k == "granular.analysis.interval") return true;  // the region, rings and container must be RUN's
    for (const char* prefix : {"granular.gravity.", "granular.pairs."})
      if (k.rfind(prefix, 0) == 0) return true;
    if (k.rfind("granular.moves.", 0) == 0) {
      const std::string rest = k.substr(std::string("granular.moves.").size());
      return !started_moves.count(rest.substr(0, rest.find('.')));
    }
    return false;
  };
  std::set<std::string> keys;
  for (const auto& [k, v] : parent.all()) keys.insert(k);
  for (const auto& [k, v] : branch.all()) keys.insert(k);
  for (const auto& k : keys) {
    if (free_key(k)) continue;
    const auto* a = parent.find(k);
    const auto* b = branch.find(k);
    if (!a || !b || !(*a == *b)) return k;
  }
  return "";
}

// Loads the last checkpoint of the DEM run in `run` into `scene` (built from the branch's own scene) once
// the branch may start from it, with the branch's own gravity from t0 on; `rows`, `analyses` and `wall`
// get the run's records up to t0, which are the branch's past. Returns what summary.json says of it.
nlohmann::ordered_json start_branch(const fs::path& run, const LoadedDemScene& loaded, coupling::DemScene& scene,
                                    std::vector<std::vector<double>>& rows, nlohmann::ordered_json& analyses,
                                    double& wall) {
  const fs::path cp = run / "checkpoint.h5", resolved = run / "scene.resolved.toml";
  if (!fs::exists(cp) || !fs::exists(resolved))
    throw InputError(fmt::format("--from {}: not a DEM run with a checkpoint (a branch starts from its checkpoint.h5 and "
                                 "scene.resolved.toml; a run writes a checkpoint every granular.checkpoint_interval and "
                                 "at its end)", run.string()));
  const LoadedDemScene parent = load_dem_scene(resolved);
  std::vector<double> times, moves;
  std::vector<std::string> reasons;
  nlohmann::ordered_json parent_origin;
  // The run's inputs must be as they were: the hash its checkpoint records is that of its scene.resolved.toml
  // and the files it names (a later sinter may resolve that text with more keys, at their defaults).
  std::string recorded;
  {
    auto f = H5File::open_read(cp);
    recorded = f.attribute_string("/", "scene_hash");
  }
  std::ifstream in(resolved, std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string as_written = dem_scene_hash(written, parent.values);
  if (recorded != parent.hash && recorded != as_written)
    throw InputError(fmt::format("--from {}: its checkpoint is of scene {}, but its scene.resolved.toml and the files it "
                                 "names now hash to {}: a file it read (particles_file, an STL wall) or the "
                                 "scene.resolved.toml itself changed since it ran", run.string(), recorded, as_written));
  DemState s;
  try {
    s = read_dem_checkpoint(cp, recorded, rows, times, wall, moves, reasons, analyses, parent_origin);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("--from {}: cannot read its checkpoint: {}", run.string(), e.what()));
  }
  const double t0 = s.time;
  const auto names = parent.values.children("granular.moves");  // the order of its schedule's records
  if (moves.size() != 3 * names.size() || reasons.size() != names.size())
    throw InputError(cp.string() + ": its moves do not match the scene.resolved.toml beside it");
  std::vector<granular::MoveRecord> records;
  std::set<std::string> started;
  for (std::size_t k = 0; k < names.size(); ++k) {
    granular::MoveRecord r;
    r.name = names[k];
    r.start = moves[3 * k];
    r.end = moves[3 * k + 1];
    r.measured = moves[3 * k + 2];
    r.reason = reasons[k];
    if (r.start <= t0 + 1e-12) started.insert(r.name);
    records.push_back(r);
  }
  if (const std::string key = branch_difference(parent.values, loaded.values, started); !key.empty())
    throw InputError(locate_scene_error(
        loaded, fmt::format("{}: differs from the run it starts from ({}); a branch starts from that run's state at t = "
                            "{:.9g} s and may change only what acts after it: gravity, the contact pairs, the moves "
                            "not started by then, the end time, outputs, checks and threads",
                            key, resolved.string(), t0)));
  // A run written by an older sinter may have fewer timeseries columns: its rows stay in its own
  // timeseries.csv, and the branch's start with its own first step.
  if (!rows.empty() && rows.front().size() != timeseries_header(scene).size()) {
    fmt::print(stderr, "note: {} has {} timeseries columns, this sinter writes {}: the branch's timeseries.csv starts at "
                       "t = {:.9g} s (the earlier rows are in {})\n", cp.string(), rows.front().size(),
               timeseries_header(scene).size(), t0, (run / "timeseries.csv").string());
    rows.clear();
  }
  // What the parent recorded at its last step because it was its end is not the branch's past: its "end"
  // analysis, and its last timeseries row and analyses unless that step is one of the branch's outputs
  // (the branch records them at its next output, as a run straight through would).
  const bool output_step = s.steps % coupling::dem_stepping(scene).out_every == 0;
  if (!rows.empty() && rows.back().size() > 1 && static_cast<long>(rows.back()[1]) == s.steps && !output_step)
    rows.pop_back();
  while (!analyses.empty() && analyses.back()["step"].get<long>() == s.steps &&
         (!output_step || analyses.back()["after"] == "end"))
    analyses.erase(analyses.size() - 1);
  auto& dem = *scene.system;
  if (scene.end_time <= t0 + 0.5 * dem.dt())
    throw InputError(locate_scene_error(loaded, fmt::format("granular.time: the branch ends at {:.9g} s, not after the "
                                                            "time it starts from ({:.9g} s, {})", scene.end_time, t0,
                                                            cp.string())));
  // Gravity is the branch's own, as its schedule stands at t0.
  const DemState own = dem.state();
  std::copy(own.gravity, own.gravity + 3, s.gravity);
  s.gravity_schedule.clear();
  for (std::size_t k = 0; k + 3 < own.gravity_schedule.size(); k += 4) {
    if (own.gravity_schedule[k] <= t0 + 1e-15)
      std::copy(own.gravity_schedule.begin() + static_cast<std::ptrdiff_t>(k + 1),
                own.gravity_schedule.begin() + static_cast<std::ptrdiff_t>(k + 4), s.gravity);
    else
      s.gravity_schedule.insert(s.gravity_schedule.end(), own.gravity_schedule.begin() + static_cast<std::ptrdiff_t>(k),
                                own.gravity_schedule.begin() + static_cast<std::ptrdiff_t>(k + 4));
  }
  // The moves' windows first: the restored mesh lists are rebuilt at the parts' poses of their builds.
  try {
    if (!scene.schedule.empty()) scene.schedule.adopt(records, t0, dem);
  } catch (const std::invalid_argument& e) {
    throw InputError(locate_scene_error(loaded, std::string("granular.") + e.what()));
  }
  try {
    dem.restore(s);
  } catch (const std::exception& e) {  // walls, meshes or particles that do not fit the checkpoint
    throw InputError(fmt::format("--from {}: {}", run.string(), e.what()));
  }
  nlohmann::ordered_json j = {{"run", fs::absolute(run).lexically_normal().string()}, {"time", t0},
                              {"steps", s.steps}, {"scene_hash", recorded}};
  if (!parent_origin.is_null()) j["branched_from"] = parent_origin;
  return j;
}

std::string snapshot_name(std::size_t k) { return fmt::format("snapshots/particles_{:06d}.h5", k); }

void write_timeseries(const fs::path& path, const coupling::DemScene& scene, const std::vector<std::vector<double>>& rows) {
  std::string csv;
  const auto header = timeseries_header(scene);
  for (std::size_t k = 0; k < header.size(); ++k) csv += (k ? "," : "") + header[k];
  csv += "\n";
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) csv += fmt::format("{}{:.10g}", k ? "," : "", r[k]);
    csv += "\n";
  }
  write_text_atomic(path, csv);
}

// One packing analysis of the current configuration, as a JSON record
// (kept in the checkpoint as text, so a resumed run carries them on).
nlohmann::ordered_json packing_record(const coupling::DemAnalysis& a, const granular::DemSystem& d, const std::string& after,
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

void write_packing_tables(const fs::path& dir, const nlohmann::ordered_json& records) {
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

// sinter dem SCENE --export-walls DIR [--from RUN]: every mesh wall as DIR/<wall>.stl (binary STL, world
// frame) at its pose at the scene's start, or at the time of RUN's checkpoint (its moves as RUN made them,
// e.g. a move that a force condition ended), for peers that read the walls as STL.
int export_walls(const fs::path& dir, const coupling::DemScene& scene) {
  const auto& dem = *scene.system;
  std::vector<const coupling::DemWallInfo*> meshes;
  for (const auto& w : scene.walls)
    if (w.kind == coupling::DemWallInfo::Kind::Mesh) meshes.push_back(&w);
  if (meshes.empty()) throw InputError("--export-walls: the scene has no mesh walls (planes and cylinders are not exported)");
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
    fmt::print("{}: {} triangles at t = {:.9g} s (offset {:.9g} {:.9g} {:.9g} m, angle {:.9g} rad), box [{:.6g}, {:.6g}] x "
               "[{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] m\n", path.string(), world.triangle_count(), dem.time(), pose.offset[0],
               pose.offset[1], pose.offset[2], pose.angle, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
  }
  return 0;
}
}  // namespace

int dem_command(const RunOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  LoadedDemScene loaded = o.resume ? load_dem_scene(o.out / "scene.resolved.toml") : load_dem_scene(o.scene, o.overrides);
  if (o.resume && !o.overrides.empty()) throw InputError("--resume continues a run as it was: --set is not allowed");
  coupling::DemScene scene = build_dem_scene(loaded);
  auto& dem = *scene.system;
  std::vector<std::vector<double>> rows;
  std::vector<std::pair<double, std::string>> snaps;
  auto analyses = nlohmann::ordered_json::array();  // packing analyses so far (move ends, intervals)
  double wall_before = 0.0;
  nlohmann::ordered_json branched_from;  // null unless this run started from another's checkpoint
  if (!o.export_walls.empty()) {  // the walls at the start (or at RUN's checkpoint), then exit
    if (!o.branch_from.empty()) {
      if (!fs::is_directory(o.branch_from))
        throw InputError("--from " + o.branch_from.string() + ": no such directory (a DEM run's output directory)");
      scene.end_time = std::numeric_limits<double>::infinity();  // nothing runs: any end time will do
      start_branch(o.branch_from, loaded, scene, rows, analyses, wall_before);
    }
    return export_walls(o.export_walls, scene);
  }
  if (o.resume) {
    std::vector<double> times;
    if (fs::exists(o.out / "checkpoint.h5")) {
      std::vector<double> moves;
      std::vector<std::string> reasons;
      const DemState saved = read_dem_checkpoint(o.out / "checkpoint.h5", loaded.hash, rows, times, wall_before, moves,
                                                 reasons, analyses, branched_from);
      // The moves' windows first: the restored mesh lists are rebuilt at the parts' poses of their builds.
      if (!scene.schedule.empty()) scene.schedule.restore(moves, reasons, dem);
      dem.restore(saved);
      if (fs::exists(o.out / "summary.json") && dem.steps_done() >= coupling::dem_stepping(scene).end_step) {
        fmt::print("{}: run already complete\n", o.out.string());  // its outputs stay as they are
        return 0;
      }
      if (!rows.empty() && rows.front().size() != timeseries_header(scene).size())
        throw InputError(fmt::format("{}: its timeseries has {} columns, this sinter writes {}: resume it with the sinter "
                                     "that started it", (o.out / "checkpoint.h5").string(), rows.front().size(),
                                     timeseries_header(scene).size()));
      for (std::size_t k = 0; k < times.size(); ++k) snaps.emplace_back(times[k], snapshot_name(k));
    }
  } else {
    if (!o.branch_from.empty()) {  // read all of it before anything in OUT is touched
      if (!fs::is_directory(o.branch_from))
        throw InputError("--from " + o.branch_from.string() + ": no such directory (a DEM run's output directory)");
      if (fs::exists(o.out) && fs::equivalent(o.branch_from, o.out))
        throw InputError("--from " + o.branch_from.string() + ": a branch needs its own --out directory");
      branched_from = start_branch(o.branch_from, loaded, scene, rows, analyses, wall_before);
    }
    fs::create_directories(o.out);
    for (const char* f : {"summary.json", "timeseries.csv", "particles_final.csv", "particles.xdmf", "checkpoint.h5",
                          "particles_last_good.csv", "particles_failed.csv", "packing.csv", "rings.csv"})
      fs::remove(o.out / f);
    fs::remove_all(o.out / "snapshots");
    write_text_atomic(o.out / "scene.resolved.toml", loaded.resolved_toml);
    // A branch checkpoints its start at once, so that --resume never restarts it from t = 0.
    if (!branched_from.is_null())
      write_dem_checkpoint(o.out / "checkpoint.h5", dem.state(), loaded.hash, rows, snaps, wall_before, scene.schedule,
                           analyses, branched_from);
  }
  fs::create_directories(o.out / "snapshots");

  const double dt = dem.dt();
  const coupling::DemStepping stepping = coupling::dem_stepping(scene);
  const long end_step = stepping.end_step, out_every = stepping.out_every, snap_every = stepping.snap_every,
             cp_every = stepping.cp_every;
  const long first_step = dem.steps_done();
  if (rows.empty()) rows.push_back(timeseries_row(scene));
  ParticleStore last_good = dem.particles();
  const auto loop_start = std::chrono::steady_clock::now();
  auto wall = [&] { return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  // Moves already analysed (from a resumed run's records), and the next interval analysis.
  std::set<std::string> analysed;
  double next_interval = std::numeric_limits<double>::infinity();
  if (scene.analysis) {
    for (const auto& j : analyses) {
      const std::string after = j["after"].get<std::string>();
      for (std::size_t a = 0, b; a <= after.size(); a = b + 1) {
        b = after.find('+', a);
        if (b == std::string::npos) b = after.size();
        if (b > a) analysed.insert(after.substr(a, b - a));
      }
    }
    // The next interval analysis as a run straight through has it: it moves on only at output steps, so
    // it follows from the last output step (a checkpoint or a branch's start may lie between two).
    if (scene.analysis->interval > 0.0) {
      const double last_output = static_cast<double>((dem.steps_done() / stepping.out_every) * stepping.out_every) * dt;
      next_interval = scene.analysis->interval * (std::floor(last_output / scene.analysis->interval + 1e-9) + 1.0);
    }
  }
  auto analyse_if_due = [&](bool final_state) {
    if (!scene.analysis) return;
    std::string after;
    for (const auto& r : scene.schedule.records())
      if (!r.reason.empty() && !analysed.count(r.name)) {  // ended (a future end is known early)
        after += (after.empty() ? "" : "+") + r.name;
        analysed.insert(r.name);
      }
    const bool interval_due = dem.time() >= next_interval - 0.5 * dt;
    if (interval_due)
      next_interval = scene.analysis->interval * (std::floor(dem.time() / scene.analysis->interval + 1e-9) + 1.0);
    if (final_state && after.empty()) after = "end";
    if (after.empty() && !interval_due) return;
    analyses.push_back(packing_record(*scene.analysis, dem, after, wall()));
  };
  try {
    coupling::step_dem_scene(scene, stepping, [&](long s) {  // the moves are judged: outputs
      if (s % out_every == 0 || s == end_step) {
        analyse_if_due(false);
        rows.push_back(timeseries_row(scene));
        last_good = dem.particles();
        if (!o.quiet && s % (out_every * 10) == 0) {
          // The rate of this process so far, and what it gives for the rest (moves differ in cost: a guide).
          const double loop = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
          const double per_step = s > first_step ? loop / static_cast<double>(s - first_step) : 0.0;
          const double left = per_step * static_cast<double>(end_step - s);
          fmt::print(stderr, "t = {:.6g} s of {:.6g} s  step {}  contacts {}  {:.0f} steps/s  about {} to go\n",
                     dem.time(), scene.end_time, s, dem.contact_count(), per_step > 0.0 ? 1.0 / per_step : 0.0,
                     left < 120.0 ? fmt::format("{:.0f} s", left)
                                  : left < 7200.0 ? fmt::format("{:.0f} min", left / 60.0) : fmt::format("{:.1f} h", left / 3600.0));
        }
      }
      if (snap_every && s % snap_every == 0 && s != end_step) {
        snaps.emplace_back(dem.time(), snapshot_name(snaps.size()));
        write_snapshot(o.out / snaps.back().second, dem);
        write_text_atomic(o.out / "particles.xdmf", xdmf_series(snaps, dem.particles().size()));
      }
      if (cp_every && s % cp_every == 0) write_dem_checkpoint(o.out / "checkpoint.h5", dem.state(), loaded.hash, rows, snaps, wall(),
                                                scene.schedule, analyses, branched_from);
    });
  } catch (const granular::DemBlowUp& e) {
    write_atomic(o.out / "particles_last_good.csv",
                 [&](const fs::path& tmp) { granular::write_particles_csv(tmp.string(), last_good); });
    // The state that failed, for diagnosis (where the overlap is, which part pinched it).
    write_atomic(o.out / "particles_failed.csv",
                 [&](const fs::path& tmp) { granular::write_particles_csv(tmp.string(), dem.particles()); });
    // What was computed up to the last good output stays: the timeseries and the packing records.
    write_timeseries(o.out / "timeseries.csv", scene, rows);
    if (scene.analysis) write_packing_tables(o.out, analyses);
    throw std::runtime_error(std::string(e.what()) + "; the last good state (t = " + fmt::format("{:.6g}", rows.back()[0]) +
                             " s) is in " + (o.out / "particles_last_good.csv").string());
  }
  const double loop_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  if (scene.analysis && (analyses.empty() || analyses.back()["step"].get<long>() != dem.steps_done())) analyse_if_due(true);
  if (scene.analysis) write_packing_tables(o.out, analyses);

  snaps.emplace_back(dem.time(), snapshot_name(snaps.size()));
  write_snapshot(o.out / snaps.back().second, dem);
  write_text_atomic(o.out / "particles.xdmf", xdmf_series(snaps, dem.particles().size()));
  write_atomic(o.out / "particles_final.csv",
               [&](const fs::path& tmp) { granular::write_particles_csv(tmp.string(), dem.particles()); });
  write_timeseries(o.out / "timeseries.csv", scene, rows);
  // The end state too (unless the last step wrote it), so a finished run can be branched from where it
  // stopped; a branch always, since its start checkpoint must not stand for its end.
  if ((cp_every || !branched_from.is_null()) && !(cp_every && end_step % cp_every == 0))
    write_dem_checkpoint(o.out / "checkpoint.h5", dem.state(), loaded.hash, rows, snaps, wall(), scene.schedule, analyses,
                         branched_from);

  const auto st = dem.stability();
  const long steps_here = dem.steps_done() - first_step;
  nlohmann::ordered_json j;
  j["program"] = "sinter dem";
  j["version"] = kVersion;
  j["scene_hash"] = loaded.hash;
  j["resumed"] = o.resume;
  if (!branched_from.is_null()) j["branched_from"] = branched_from;
  j["particles"] = dem.particles().size();
  j["steps"] = dem.steps_done();
  j["dt"] = dt;
  j["time"] = dem.time();
  j["wall_seconds"] = wall();
  j["particle_steps_per_second"] =
      loop_seconds > 0 ? static_cast<double>(steps_here) * static_cast<double>(dem.particles().size()) / loop_seconds : 0.0;
  j["threads"] = std::get<std::int64_t>(*loaded.values.find("granular.threads"));
  j["neighbour_builds"] = dem.neighbour_builds();
  j["mesh_list_builds"] = dem.mesh_list_builds();
  j["contacts"] = dem.contact_count();
  j["max_overlap"] = dem.max_overlap();
  j["kinetic_translational"] = dem.translational_energy();
  j["kinetic_rotational"] = dem.rotational_energy();
  {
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
    j["contact_forces"] = {{"count", fn.size()},
                           {"mean", mean},
                           {"std", fn.empty() ? 0.0 : std::sqrt(var / static_cast<double>(fn.size()))},
                           {"max_over_mean", mean > 0.0 ? fmax / mean : 0.0},
                           {"fraction_above_twice_mean", fn.empty() ? 0.0 : static_cast<double>(above2) / static_cast<double>(fn.size())},
                           {"histogram_f_over_mean_bin_width", 0.25},
                           {"histogram_f_over_mean", hist}};
  }
  j["stability"] = {{"safe_dt", st.safe_dt}, {"limiting", st.limiting}, {"hertz_time", st.hertz_time},
                    {"rayleigh_time", st.rayleigh_time}, {"damping_limit", st.damping_limit},
                    {"oscillation_limit", st.oscillation_limit},
                    {"tangential_damping_limit", st.tangential_damping_limit},
                    {"tangential_oscillation_limit", st.tangential_oscillation_limit}};
  auto moves = nlohmann::ordered_json::array();
  for (const auto& r : scene.schedule.records()) {
    nlohmann::ordered_json m = {{"name", r.name}, {"start", std::isfinite(r.start) ? nlohmann::ordered_json(r.start) : nullptr},
                                {"end", std::isfinite(r.end) ? nlohmann::ordered_json(r.end) : nullptr},
                                {"ended_by", r.reason.empty() ? std::string("still running") : r.reason},
                                {"last_measured", r.measured}};
    // The analysis taken when this move ended: the packing "after move k", and the run's cost up to then.
    for (const auto& a : analyses) {
      const std::string after = "+" + a["after"].get<std::string>() + "+";
      if (after.find("+" + r.name + "+") == std::string::npos) continue;
      m["analysed_at"] = a["time"];
      m["steps_at_end"] = a["step"];
      m["wall_seconds_at_end"] = a["wall_seconds"];
      m["packing"] = a["region"];
    }
    moves.push_back(m);
  }
  j["moves"] = moves;
  if (scene.analysis) {
    const auto& sp = scene.analysis->spec;
    j["packing_analysis"] = {{"region", {{"center", {sp.region.cx, sp.region.cy}}, {"bottom", sp.region.z_bottom},
                                         {"radius", sp.region.radius}, {"height", sp.region.height}}},
                             {"container_radius", sp.container.cylinder->radius},
                             {"ring_width", sp.ring_width}, {"ring_max", sp.ring_max},
                             {"max_reach_radii", sp.container.max_reach},
                             {"phi", "particle volume / Voronoi cell volume, mean over kept cells with centres in the region"},
                             {"solid_fraction", "solid volume of the centres in the region / region volume"},
                             {"records", analyses}};
  }
  j["units"] = {{"time", "s"}, {"dt", "s"}, {"energy", "J"}, {"length", "m"}, {"force", "N"}, {"volume", "m^3"},
                {"phi", "1"}, {"solid_fraction", "1"}};
  write_text_atomic(o.out / "summary.json", j.dump(2) + "\n");
  fmt::print("{} particles, {} steps in {:.2f} s ({:.3g} particle-steps/s); outputs in {}\n", dem.particles().size(),
             dem.steps_done(), loop_seconds, j["particle_steps_per_second"].get<double>(), o.out.string());
  return 0;
}

}  // namespace sinter::app
