#include "outputs.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sinter/coupling/atomic_file.hpp"
#include "sinter/coupling/checkpoint_file.hpp"
#include "sinter/coupling/hdf5_file.hpp"
#include "sinter/coupling/version.hpp"

namespace sinter::app {
namespace fs = std::filesystem;
using coupling::kVersion;
using coupling::H5File;
using coupling::write_h5_atomic;
using coupling::write_atomic;
using coupling::write_text_atomic;
using coupling::BuildState;
using coupling::CellBody;

namespace {
// Units of layers[].deposited (the fresh layer before compression, per cell from the window side up).
nlohmann::ordered_json deposited_units() {
  return {{"cells", "1 (count, build.cells_per_layer)"},
          {"cell_thickness", "m (as deposited, before compression)"},
          {"packing", "1 (solid volume fraction per cell, window side up)"},
          {"particles", "1 (count: particle centres in the cell's DEM bin)"},
          {"used", "1 (count: of those, with a Voronoi cell off the walls)"},
          {"local_mean", "1 (mean local packing V_i / vol(C_i) of the used particles)"},
          {"local_std", "1 (standard deviation of the local packing)"},
          {"coverage", "1 (tessellated volume / bin volume)"}};
}

// The deposited profile of one layer; `stats` is null for a deposition without particles (uniform).
nlohmann::ordered_json deposited_json(const coupling::LayerResult& l) {
  const auto& d = l.deposited;
  const std::size_t n = d.packing.size();
  nlohmann::ordered_json j;
  j["cells"] = n;
  j["cell_thickness"] = n ? l.thickness_deposited / static_cast<double>(n) : 0.0;
  j["packing"] = d.packing;
  if (d.has_stats())
    j["stats"] = {{"particles", d.particles}, {"used", d.used}, {"local_mean", d.local_mean},
                  {"local_std", d.local_std}, {"coverage", d.coverage}};
  else
    j["stats"] = nullptr;
  return j;
}
}  // namespace

std::string summary_json(const BuildState& state, const RunInfo& info) {
  nlohmann::ordered_json j;
  j["program"] = "sinter";
  j["version"] = kVersion;
  j["scene_name"] = info.scene_name;
  j["scene_hash"] = info.scene_hash;
  if (!info.hypothesis.empty() || !info.fitted.empty())
    j["hypothesis"] = {{"class", info.hypothesis}, {"fitted", info.fitted}};
  j["resumed"] = info.resumed;
  if (info.dem_layers_computed + info.dem_layers_reused > 0)
    j["dem_layers"] = {{"computed", info.dem_layers_computed}, {"reused", info.dem_layers_reused},
                       {"file", "dem_layers.h5"}};
  j["wall_seconds"] = info.wall_seconds;
  j["units"] = {{"density", "1 (solid volume fraction)"}, {"temperature", "K"}, {"length", "m"},
                {"energy_per_area", "J/m^2"}, {"energy", "J"}, {"time", "s"}, {"pressure", "Pa"},
                {"deposited", deposited_units()}};
  const auto part = coupling::density_stats(state.cells, 1, state.layers_done);
  j["layers_done"] = state.layers_done;
  j["density_mean"] = part.mean;
  j["density_std"] = part.std;
  j["max_temperature"] = state.max_temperature;
  j["part_height"] = part.thickness;
  j["build_time"] = state.time;
  double absorbed = 0.0, losses = 0.0, stored = 0.0, worst = 0.0, overheated = 0.0, degraded = 0.0;
  int overheated_layers = 0;
  for (const auto& l : state.layers) {
    degraded = std::max(degraded, l.degraded_mass_fraction);
    overheated += l.overheated_thickness;
    overheated_layers += l.overheated_thickness > 0.0 ? 1 : 0;
  }
  j["estimate"] = {{"description", "needs estimated from the scene before the run (bytes, samples, rows)"},
                   {"samples_per_layer", info.estimate.samples_per_layer},
                   {"cells", info.estimate.cells},
                   {"timeseries_rows", info.estimate.timeseries_rows},
                   {"memory_bytes", info.estimate.memory_bytes},
                   {"disk_bytes", info.estimate.disk_bytes}};
  j["overheating"] = {{"degradation_temperature", info.degradation_temperature},
                      {"overheated_thickness", overheated},
                      {"overheated_layers", overheated_layers},
                      {"max_degraded_mass_fraction", degraded}};
  if (const std::string w = overheating_warning(state, info.degradation_temperature); !w.empty())
    j["overheating"]["warning"] = w;
  auto layers = nlohmann::ordered_json::array();
  for (const auto& l : state.layers) {
    absorbed += l.absorbed_powder + l.absorbed_window;
    losses += l.boundary_losses;
    stored += l.stored_heat_change;
    worst = std::max(worst, std::abs(l.energy_residual));
    nlohmann::ordered_json row;
    for (const auto& f : coupling::layer_fields()) std::visit([&](auto m) { row[f.name] = l.*m; }, f.member);
    row["deposited"] = deposited_json(l);
    layers.push_back(std::move(row));
  }
  j["energy"] = {{"absorbed_per_area", absorbed},
                 {"boundary_losses_per_area", losses},
                 {"stored_heat_change_per_area", stored},
                 {"absorbed_over_printing_area", absorbed * info.printing_area},
                 {"max_relative_residual", worst}};
  double incident = 0.0, reflected = 0.0, transmitted = 0.0, window = 0.0, powder = 0.0;
  for (const auto& l : state.layers) {
    incident += l.lamp_incident;
    reflected += l.lamp_reflected;
    transmitted += l.lamp_transmitted;
    window += l.absorbed_window;
    powder += l.absorbed_powder;
  }
  const auto frac = [&](double v) { return incident > 0.0 ? v / incident : 0.0; };
  j["lamp"] = {{"incident_per_area", incident},
               {"reflected_fraction", frac(reflected)},
               {"absorbed_window_fraction", frac(window)},
               {"absorbed_powder_fraction", frac(powder)},
               {"transmitted_fraction", frac(transmitted)}};
  j["solver"] = {{"integrator", "CVODE BDF"},
                 {"steps", state.solver_steps},
                 {"rhs_evals", state.solver_rhs_evals},
                 {"newton_iters", state.solver_newton_iters},
                 {"linear_iters", state.solver_linear_iters},
                 {"linear_iters_per_newton", state.solver_newton_iters > 0
                                                 ? static_cast<double>(state.solver_linear_iters) /
                                                       static_cast<double>(state.solver_newton_iters)
                                                 : 0.0},
                 {"jacobian_evals", state.solver_jacobian_evals},
                 {"linear_setups", state.solver_linear_setups},
                 {"failures", state.solver_failures},
                 {"linear_solver", state.solver_linear_solver}};
  j["layers"] = layers;
  if (!info.column.is_null()) j["column"] = info.column;
  return j.dump(2) + "\n";
}

std::string timeseries_csv(const BuildState& state) {
  std::string out =
      "time[s],layer[-],stage[-],lamp_power[W],T_window_outer[K],T_window_inner[K],T_fresh_layer[K],T_max[K],"
      "density_mean[-]\n";
  for (const auto& r : state.timeseries)
    out += fmt::format("{:.6f},{},{},{:.6g},{:.6f},{:.6f},{:.6f},{:.6f},{:.8f}\n", r.time, r.layer, r.stage,
                       r.lamp_power, r.window_outer_temperature, r.window_inner_temperature, r.fresh_layer_temperature,
                       r.max_temperature, r.density_mean);
  return out;
}

std::string overheating_warning(const BuildState& state, double degradation_temperature) {
  int layers = 0;
  for (const auto& l : state.layers) layers += l.overheated_thickness > 0.0 ? 1 : 0;
  if (degradation_temperature <= 0.0 || layers == 0) return {};
  return fmt::format("the powder reached {:.0f} K, {:.0f} K above its degradation temperature ({:.0f} K), in {} of {} "
                     "layers: the polymer decomposes there, so the predicted density is not a print's; lower the lamp "
                     "power or the exposure", state.max_temperature, state.max_temperature - degradation_temperature,
                     degradation_temperature, layers, state.layers.size());
}

std::string layers_csv(const BuildState& state) {
  std::string out;
  for (const auto& f : coupling::layer_fields()) out += fmt::format("{}{}[{}]", out.empty() ? "" : ",", f.name, f.unit);
  out += "\n";
  for (const auto& l : state.layers) {
    std::string row;
    for (const auto& f : coupling::layer_fields())
      row += fmt::format("{}{:.10g}", row.empty() ? "" : ",", coupling::layer_value(l, f));
    out += row + "\n";
  }
  return out;
}

namespace {
std::vector<double> cell_faces(const coupling::ColumnCells& c) {
  // z = 0 at the window's inner face (the powder side); the window lies below.
  std::size_t nw = 0;
  double w = 0.0;
  while (nw < c.size() && c.body[nw] == static_cast<std::int32_t>(CellBody::Window)) w += c.thickness[nw++];
  std::vector<double> z(c.size() + 1);
  z[0] = -w;
  for (std::size_t i = 0; i < c.size(); ++i) z[i + 1] = z[i] + c.thickness[i];
  return z;
}

std::string xdmf(const std::string& h5name, std::size_t n, double width) {
  std::string s = fmt::format(
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"column\" GridType=\"Uniform\">\n"
      "   <Topology TopologyType=\"3DRectMesh\" Dimensions=\"{0} 2 2\"/>\n"
      "   <Geometry GeometryType=\"VXVYVZ\">\n"
      "    <DataItem Dimensions=\"2\" Format=\"XML\">0 {1}</DataItem>\n"
      "    <DataItem Dimensions=\"2\" Format=\"XML\">0 {1}</DataItem>\n"
      "    <DataItem Dimensions=\"{0}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{2}:/grid/z_faces</DataItem>\n"
      "   </Geometry>\n",
      n + 1, width, h5name);
  for (const char* f : {"density", "porosity", "shrinkage", "temperature", "peak_temperature", "neck_ratio",
                        "initial_packing", "degraded"})
    s += fmt::format(
        "   <Attribute Name=\"{0}\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        "    <DataItem Dimensions=\"{1} 1 1\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{2}:/fields/{0}</DataItem>\n"
        "   </Attribute>\n",
        f, n, h5name);
  for (const char* f : {"layer", "body", "overheated"})
    s += fmt::format(
        "   <Attribute Name=\"{0}\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        "    <DataItem Dimensions=\"{1} 1 1\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">{2}:/fields/{0}</DataItem>\n"
        "   </Attribute>\n",
        f, n, h5name);
  s += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return s;
}
}  // namespace

namespace {
// /deposition: every layer's fresh layer as deposited (before compression), one entry per (layer, cell),
// layer by layer, cells from the window side up. The statistics only when every layer has them (dem, library).
void write_deposited(H5File& f, const BuildState& state) {
  std::vector<std::int32_t> layer, cell;
  std::vector<double> thickness, packing, local_mean, local_std, coverage;
  std::vector<std::int64_t> particles, used;
  bool stats = !state.layers.empty();
  for (const auto& l : state.layers) stats = stats && l.deposited.has_stats();
  for (const auto& l : state.layers) {
    const auto& d = l.deposited;
    const std::size_t n = d.packing.size();
    for (std::size_t i = 0; i < n; ++i) {
      layer.push_back(l.index);
      cell.push_back(static_cast<std::int32_t>(i + 1));
      thickness.push_back(l.thickness_deposited / static_cast<double>(n));
      packing.push_back(d.packing[i]);
    }
    if (stats) {
      particles.insert(particles.end(), d.particles.begin(), d.particles.end());
      used.insert(used.end(), d.used.begin(), d.used.end());
      local_mean.insert(local_mean.end(), d.local_mean.begin(), d.local_mean.end());
      local_std.insert(local_std.end(), d.local_std.begin(), d.local_std.end());
      coverage.insert(coverage.end(), d.coverage.begin(), d.coverage.end());
    }
  }
  f.create_group("/deposition");
  f.attribute("/deposition", "description",
              std::string("each layer as deposited, before compression: one entry per (layer, cell), layer by layer, "
                          "cells from the window side up; statistics of the DEM bins when the deposition has particles"));
  f.write("/deposition/layer", layer, "1 (layer index)");
  f.write("/deposition/cell", cell, "1 (cell within the layer, 1 = next to the window)");
  f.write("/deposition/thickness", thickness, "m");
  f.write("/deposition/packing", packing, "1");
  if (!stats) return;
  f.write("/deposition/particles", particles, "1 (count: particle centres in the cell's DEM bin)");
  f.write("/deposition/used", used, "1 (count: of those, with a Voronoi cell off the walls)");
  f.write("/deposition/local_mean", local_mean, "1");
  f.write("/deposition/local_std", local_std, "1");
  f.write("/deposition/coverage", coverage, "1 (tessellated volume / bin volume)");
}
}  // namespace

void write_fields(const std::filesystem::path& dir, const BuildState& state, double degradation_temperature) {
  const auto& c = state.cells;
  std::vector<double> porosity(c.size()), shrinkage(c.size());
  std::vector<std::int32_t> overheated(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    porosity[i] = 1.0 - c.packing[i];
    // Uniaxial: the cell's solid volume per area is conserved but for what degradation took (which leaves the
    // thickness alone), so h/h0 = phi0 (1 - w)/phi.
    shrinkage[i] = c.packing[i] > 0.0 ? 1.0 - c.initial_packing[i] * (1.0 - c.degraded[i]) / c.packing[i] : 0.0;
    overheated[i] = degradation_temperature > 0.0 && c.body[i] == static_cast<std::int32_t>(CellBody::Layer) &&
                    c.peak_temperature[i] > degradation_temperature;
  }
  write_h5_atomic(dir / "fields.h5", [&](H5File& f) {
    f.attribute("/", "description",
                std::string("sinter column fields at the end of the build; z = 0 at the window's inner face, "
                            "window below, part above"));
    f.create_group("/grid");
    f.write("/grid/z_faces", cell_faces(c), "m");
    f.write("/grid/thickness", c.thickness, "m");
    f.create_group("/fields");
    f.write("/fields/density", c.packing, "1");
    f.write("/fields/initial_packing", c.initial_packing, "1");
    f.write("/fields/temperature", c.temperature, "K");
    f.write("/fields/peak_temperature", c.peak_temperature, "K");
    f.write("/fields/neck_ratio", c.neck_ratio, "1");
    f.write("/fields/sintering_clock", c.tau, "1");
    f.write("/fields/degraded", c.degraded, "1 (fraction of the solid lost to thermal degradation)");
    f.write("/fields/porosity", porosity, "1");
    f.write("/fields/shrinkage", shrinkage, "1 (vertical, 1 - h/h0)");
    f.write("/fields/overheated", overheated, "1 if the peak temperature exceeded the degradation limit");
    f.write("/fields/layer", c.layer, "1");
    f.write("/fields/body", c.body, "0 window, 1 substrate, 2 printed layer");
    write_deposited(f, state);
  });
  // The column is drawn as a 1 mm wide prism so ParaView shows it as a solid.
  write_text_atomic(dir / "fields.xdmf", xdmf("fields.h5", c.size(), 1e-3));
}

namespace {
const char* const kStages[] = {"deposition", "compression", "heating", "cooling", "sintering", "rise"};
std::int32_t stage_code(const std::string& s) {
  for (std::int32_t i = 0; i < 6; ++i)
    if (s == kStages[i]) return i;
  throw std::logic_error("unknown stage " + s);
}
}  // namespace

const coupling::CheckpointSchema& build_checkpoint_schema() {
  // 3: the timeseries in sealed segments beside the checkpoint; 2: all of it inside (still read).
  static const coupling::CheckpointSchema s{"sinter-checkpoint-1", 3, 2};
  return s;
}

namespace {
// A build checkpoint's timeseries: its first rows in sealed segment files of kSegmentRows rows each, written
// once (DIR/checkpoint.segments/timeseries_K.h5) and referenced by every later checkpoint with their CRC-32,
// the rest inside the checkpoint. So a checkpoint's size, and the work of writing and verifying it, does not
// grow with the rows (44 a layer).
constexpr std::size_t kSegmentRows = 4096;
const coupling::CheckpointSchema& segment_schema() {
  static const coupling::CheckpointSchema s{"sinter-timeseries-segment-1", 3};
  return s;
}
std::filesystem::path segment_path(const std::filesystem::path& checkpoint, std::size_t k) {
  return checkpoint.parent_path() / kSegmentDir / fmt::format("timeseries_{:06d}.h5", k);
}

using Rows = std::vector<coupling::TimeseriesRow>;
void write_timeseries(H5File& f, const std::string& group, Rows::const_iterator begin, Rows::const_iterator end) {
  f.create_group(group);
  auto tcol = [&](auto member) {
    std::vector<double> v;
    v.reserve(static_cast<std::size_t>(end - begin));
    for (auto r = begin; r != end; ++r) v.push_back(static_cast<double>((*r).*member));
    return v;
  };
  using R = coupling::TimeseriesRow;
  std::vector<std::int32_t> stages;
  for (auto r = begin; r != end; ++r) stages.push_back(stage_code(r->stage));
  f.write(group + "/time", tcol(&R::time), "s");
  f.write(group + "/layer", tcol(&R::layer), "1");
  f.write(group + "/stage", stages, "0 deposition,1 compression,2 heating,3 cooling,4 sintering,5 rise");
  f.write(group + "/lamp_power", tcol(&R::lamp_power), "W");
  f.write(group + "/window_outer_temperature", tcol(&R::window_outer_temperature), "K");
  f.write(group + "/window_inner_temperature", tcol(&R::window_inner_temperature), "K");
  f.write(group + "/fresh_layer_temperature", tcol(&R::fresh_layer_temperature), "K");
  f.write(group + "/max_temperature", tcol(&R::max_temperature), "K");
  f.write(group + "/density_mean", tcol(&R::density_mean), "1");
}

// Appends the rows of `group` to `out`, refusing columns of other lengths and unknown stage codes.
void read_timeseries(const H5File& f, const std::string& group, const std::filesystem::path& path, Rows& out) {
  const auto t = f.read_doubles(group + "/time");
  const std::size_t first = out.size();
  out.resize(first + t.size());
  auto tcol = [&](const char* name, auto member) {
    const auto v = f.read_doubles(group + "/" + name);
    if (v.size() != t.size())
      throw coupling::CheckpointRefused(fmt::format("{}: its contents are inconsistent: {}/{} has {} rows, {}/time {}",
                                                    path.string(), group, name, v.size(), group, t.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
      auto& m = out[first + i].*member;
      m = static_cast<std::remove_reference_t<decltype(m)>>(v[i]);
    }
  };
  using R = coupling::TimeseriesRow;
  tcol("time", &R::time);
  tcol("layer", &R::layer);
  tcol("lamp_power", &R::lamp_power);
  tcol("window_outer_temperature", &R::window_outer_temperature);
  tcol("window_inner_temperature", &R::window_inner_temperature);
  tcol("fresh_layer_temperature", &R::fresh_layer_temperature);
  tcol("max_temperature", &R::max_temperature);
  tcol("density_mean", &R::density_mean);
  const auto stages = f.read_int32(group + "/stage");
  if (stages.size() != t.size())
    throw coupling::CheckpointRefused(fmt::format("{}: its contents are inconsistent: {}/stage has {} rows, {}/time {}",
                                                  path.string(), group, stages.size(), group, t.size()));
  for (std::size_t i = 0; i < stages.size(); ++i) {
    if (stages[i] < 0 || stages[i] >= static_cast<std::int32_t>(std::size(kStages)))
      throw coupling::CheckpointRefused(fmt::format("{}: its contents are inconsistent: stage code {} in row {}",
                                                    path.string(), stages[i], first + i));
    out[first + i].stage = kStages[stages[i]];
  }
}

// What a checkpoint records of its segments, and whether their rows were read.
struct SegmentsRead {
  bool read_rows = true;            // false (the read-back of a checkpoint just written): count them only
  std::vector<std::uint32_t> crc;   // recorded, in order
  std::size_t rows = 0;             // rows in the segments
};
BuildState read_checkpoint_contents(const std::filesystem::path& path, const std::string& expected_hash,
                                    double* wall_seconds, const std::vector<InputFile>& files, SegmentsRead& segments);
void check_build_state(const BuildState& s, const std::filesystem::path& path);
}  // namespace

std::string describe_build_checkpoint(const std::filesystem::path& path) {
  try {
    const auto f = H5File::open_read(path);
    const auto n = f.attribute_int("/", "layers_done");
    return n > 0 ? fmt::format("layers 1 to {}", n) : std::string("no layer");
  } catch (const std::exception&) {
    return "unreadable";
  }
}

namespace {
// The particle column (coupling/column_state.hpp) under /column: spheres, necks and the layers' records.
void write_column_state(H5File& f, const coupling::ColumnState& c) {
  f.create_group("/column");
  f.attribute("/column", "platform_z", c.platform_z);
  f.write("/column/x", c.x, "m");
  f.write("/column/y", c.y, "m");
  f.write("/column/z", c.z, "m");
  f.write("/column/radius", c.radius, "m");
  f.write("/column/temperature", c.temperature, "K");
  f.write("/column/degraded", c.degraded, "1");
  f.write("/column/layer", c.layer, "1");
  std::vector<std::int64_t> ni, nj;
  std::vector<double> nu, na;
  for (const auto& k : c.necks) {
    ni.push_back(k.i);
    nj.push_back(k.j);
    nu.push_back(k.approach);
    na.push_back(k.neck_radius);
  }
  f.write("/column/neck_i", ni, "1");
  f.write("/column/neck_j", nj, "1");
  f.write("/column/neck_approach", nu, "1");
  f.write("/column/neck_radius", na, "m");
  f.create_group("/column/layers");
  for (const auto& field : coupling::column_layer_fields()) {
    std::vector<double> v;
    for (const auto& l : c.layers) v.push_back(coupling::column_layer_value(l, field));
    f.write(std::string("/column/layers/") + field.name, v, field.unit);
  }
}

coupling::ColumnState read_column_state(const H5File& f, const std::filesystem::path& path) {
  coupling::ColumnState c;
  c.platform_z = f.attribute_double("/column", "platform_z");
  c.x = f.read_doubles("/column/x");
  c.y = f.read_doubles("/column/y");
  c.z = f.read_doubles("/column/z");
  c.radius = f.read_doubles("/column/radius");
  c.temperature = f.read_doubles("/column/temperature");
  if (f.exists("/column/degraded")) c.degraded = f.read_doubles("/column/degraded");  // else none lost (older)
  c.layer = f.read_int32("/column/layer");
  const auto ni = f.read_int64("/column/neck_i"), nj = f.read_int64("/column/neck_j");
  const auto nu = f.read_doubles("/column/neck_approach"), na = f.read_doubles("/column/neck_radius");
  if (nj.size() != ni.size() || nu.size() != ni.size() || na.size() != ni.size())
    throw coupling::CheckpointRefused(path.string() + ": its contents are inconsistent: its /column neck arrays differ in length");
  const auto n = static_cast<std::int64_t>(c.x.size());
  for (std::size_t k = 0; k < ni.size(); ++k) {
    if (ni[k] < 0 || nj[k] < 0 || ni[k] >= n || nj[k] >= n || ni[k] == nj[k])
      throw coupling::CheckpointRefused(fmt::format("{}: its contents are inconsistent: /column neck {} joins {} and {}, not two of {} spheres", path.string(), k, ni[k], nj[k], n));
    sinter::sintering::NeckContact nc;
    nc.i = static_cast<std::uint32_t>(ni[k]);
    nc.j = static_cast<std::uint32_t>(nj[k]);
    nc.approach = nu[k];
    nc.neck_radius = na[k];
    c.necks.push_back(nc);
  }
  std::size_t rows = 0;
  for (const auto& field : coupling::column_layer_fields()) {
    const std::string name = std::string("/column/layers/") + field.name;
    // Fields later versions added: an older checkpoint has none (nothing lost, memory not recorded).
    if ((field.name == std::string("degraded_mass_fraction") || field.name == std::string("peak_memory")) &&
        !f.exists(name))
      continue;
    const auto v = f.read_doubles(name);
    if (field.name == std::string("index")) rows = v.size(), c.layers.resize(rows);
    if (v.size() != rows)
      throw coupling::CheckpointRefused(fmt::format("{}: its contents are inconsistent: /column/layers/{} has {} rows, not {}", path.string(), field.name, v.size(), rows));
    for (std::size_t k = 0; k < rows; ++k) coupling::set_column_layer_value(c.layers[k], field, v[k]);
  }
  return c;
}
}  // namespace

void write_checkpoint(const std::filesystem::path& path, const BuildState& s, const std::string& hash,
                      double wall_seconds, const std::vector<InputFile>& files, CheckpointSegments* known) {
  CheckpointSegments local;
  CheckpointSegments* segments = known ? known : &local;
  // The segments the rows fill that are not written yet (a segment, once written, never changes: a state's
  // first rows are those of every later state of the run).
  const std::size_t sealed = s.timeseries.size() / kSegmentRows;
  if (segments->crc.size() > sealed) segments->crc.resize(sealed);
  for (std::size_t k = segments->crc.size(); k < sealed; ++k) {
    const fs::path seg = segment_path(path, k);
    fs::create_directories(seg.parent_path());
    const auto first = s.timeseries.begin() + static_cast<std::ptrdiff_t>(k * kSegmentRows);
    segments->crc.push_back(coupling::write_sealed_file(seg, segment_schema(), [&](H5File& f) {
      f.attribute("/", "format", segment_schema().format);
      f.attribute("/", "scene_hash", hash);
      f.attribute("/", "first_row", static_cast<std::int64_t>(k * kSegmentRows));
      write_timeseries(f, "/timeseries", first, first + static_cast<std::ptrdiff_t>(kSegmentRows));
    }));
  }
  const auto read_back = [&](const std::filesystem::path& tmp) {
    SegmentsRead got;
    got.read_rows = false;
    BuildState r = read_checkpoint_contents(tmp, hash, nullptr, files, got);
    check_build_state(r, tmp);
    if (r.layers_done != s.layers_done || r.cells.size() != s.cells.size() ||
        got.rows + r.timeseries.size() != s.timeseries.size() || got.crc.size() != sealed ||
        !std::equal(got.crc.begin(), got.crc.end(), segments->crc.begin()) || !(r.column == s.column))
      throw std::runtime_error("it reads back with other contents than were written");
  };
  coupling::write_checkpoint_file(path, build_checkpoint_schema(), [&](H5File& f) {
    f.attribute("/", "format", std::string("sinter-checkpoint-1"));
    f.attribute("/", "scene_hash", hash);
    f.attribute("/", "layers_done", static_cast<std::int64_t>(s.layers_done));
    f.attribute("/", "time", s.time);
    f.attribute("/", "platform_position", s.platform_position);
    f.attribute("/", "max_temperature", s.max_temperature);
    f.attribute("/", "wall_seconds", wall_seconds);
    f.create_group("/input_files");
    f.attribute("/input_files", "description",
                std::string("files the scene names whose bytes are in scene_hash: key_i, path_i, hash_i (FNV-1a 64)"));
    f.attribute("/input_files", "count", static_cast<std::int64_t>(files.size()));
    for (std::size_t i = 0; i < files.size(); ++i) {
      f.attribute("/input_files", fmt::format("key_{}", i), files[i].key);
      f.attribute("/input_files", fmt::format("path_{}", i), files[i].path);
      f.attribute("/input_files", fmt::format("hash_{}", i), files[i].hash);
    }
    f.write("/solver", std::vector<std::int64_t>{s.solver_steps, s.solver_rhs_evals, s.solver_newton_iters,
                                                 s.solver_failures, s.solver_linear_iters, s.solver_jacobian_evals,
                                                 s.solver_linear_setups},
            "steps, rhs_evals, newton_iters, failures, linear_iters, jacobian_evals, linear_setups");
    f.attribute("/solver", "linear_solver", s.solver_linear_solver);
    f.create_group("/cells");
    const auto& c = s.cells;
    f.write("/cells/thickness", c.thickness, "m");
    f.write("/cells/body", c.body, "1");
    f.write("/cells/layer", c.layer, "1");
    f.write("/cells/initial_packing", c.initial_packing, "1");
    f.write("/cells/packing", c.packing, "1");
    f.write("/cells/tau", c.tau, "1");
    f.write("/cells/neck_ratio", c.neck_ratio, "1");
    f.write("/cells/temperature", c.temperature, "K");
    f.write("/cells/peak_temperature", c.peak_temperature, "K");
    f.write("/cells/degraded", c.degraded, "1 (fraction of the solid lost to thermal degradation)");
    f.create_group("/layers");
    for (const auto& field : coupling::layer_fields()) {
      std::vector<double> v;
      for (const auto& l : s.layers) v.push_back(coupling::layer_value(l, field));
      f.write(std::string("/layers/") + field.name, v, field.unit);
    }
    // The deposited profiles, concatenated layer by layer; *_cells holds each layer's count.
    std::vector<std::int64_t> cells, stat_cells, particles, used;
    std::vector<double> packing, local_mean, local_std, coverage;
    for (const auto& l : s.layers) {
      const auto& d = l.deposited;
      cells.push_back(static_cast<std::int64_t>(d.packing.size()));
      stat_cells.push_back(static_cast<std::int64_t>(d.particles.size()));
      packing.insert(packing.end(), d.packing.begin(), d.packing.end());
      particles.insert(particles.end(), d.particles.begin(), d.particles.end());
      used.insert(used.end(), d.used.begin(), d.used.end());
      local_mean.insert(local_mean.end(), d.local_mean.begin(), d.local_mean.end());
      local_std.insert(local_std.end(), d.local_std.begin(), d.local_std.end());
      coverage.insert(coverage.end(), d.coverage.begin(), d.coverage.end());
    }
    f.write("/layers/deposited_cells", cells, "1");
    f.write("/layers/deposited_packing", packing, "1");
    f.write("/layers/deposited_stat_cells", stat_cells, "1");
    f.write("/layers/deposited_particles", particles, "1");
    f.write("/layers/deposited_used", used, "1");
    f.write("/layers/deposited_local_mean", local_mean, "1");
    f.write("/layers/deposited_local_std", local_std, "1");
    f.write("/layers/deposited_coverage", coverage, "1");
    if (!s.column.empty()) write_column_state(f, s.column);
    std::vector<std::int64_t> crcs(segments->crc.begin(), segments->crc.begin() + static_cast<std::ptrdiff_t>(sealed));
    f.write("/timeseries_segments", crcs, "1 (CRC-32 of checkpoint.segments/timeseries_K.h5, K = 0, 1, ...)");
    f.attribute("/timeseries_segments", "rows", static_cast<std::int64_t>(kSegmentRows));
    write_timeseries(f, "/timeseries", s.timeseries.begin() + static_cast<std::ptrdiff_t>(sealed * kSegmentRows),
                     s.timeseries.end());
  }, read_back);
}

namespace {

// A checkpoint's contents must be a state the build can continue: every column the same length, codes and
// indices in range, finite values. A checksum catches damage on disk; this catches a file that was written
// wrongly or edited, before a byte of it is used.
void check_build_state(const BuildState& s, const std::filesystem::path& path) {
  const auto bad = [&](const std::string& what) {
    throw coupling::CheckpointRefused(fmt::format("{}: its contents are inconsistent: {}", path.string(), what));
  };
  if (s.layers_done < 0) bad(fmt::format("layers_done = {}", s.layers_done));
  if (static_cast<std::size_t>(s.layers_done) != s.layers.size())
    bad(fmt::format("layers_done = {} but /layers holds {} layers", s.layers_done, s.layers.size()));
  if (!std::isfinite(s.time) || s.time < 0.0) bad(fmt::format("time = {}", s.time));
  if (!std::isfinite(s.platform_position)) bad("platform_position is not finite");
  if (!s.column.empty()) {
    const auto& col = s.column;
    const std::size_t n = col.x.size();
    for (const std::size_t m : {col.y.size(), col.z.size(), col.radius.size(), col.temperature.size(), col.layer.size()})
      if (m != n) bad(fmt::format("the /column sphere arrays differ in length ({} and {})", n, m));
    if (col.layers.size() != static_cast<std::size_t>(s.layers_done))
      bad(fmt::format("layers_done = {} but /column/layers holds {}", s.layers_done, col.layers.size()));
    if (!std::isfinite(col.platform_z)) bad("the column's platform_z is not finite");
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(col.x[i]) || !std::isfinite(col.y[i]) || !std::isfinite(col.z[i]) || !(col.radius[i] > 0.0) ||
          !std::isfinite(col.radius[i]) || !(col.temperature[i] > 0.0) || !std::isfinite(col.temperature[i]))
        bad(fmt::format("column sphere {} has a non-finite position, radius or temperature", i));
      if (col.layer[i] < 1 || col.layer[i] > s.layers_done) bad(fmt::format("column sphere {} is of layer {}", i, col.layer[i]));
    }
    for (const auto& k : col.necks)
      if (!std::isfinite(k.approach) || !std::isfinite(k.neck_radius) || k.neck_radius < 0.0)
        bad(fmt::format("a column neck of spheres {} and {} has approach {} and radius {}", k.i, k.j, k.approach, k.neck_radius));
  }
  const auto& c = s.cells;
  const std::size_t n = c.thickness.size();
  for (const std::size_t m : {c.body.size(), c.layer.size(), c.initial_packing.size(), c.packing.size(), c.tau.size(),
                              c.neck_ratio.size(), c.temperature.size(), c.peak_temperature.size(),
                              c.degraded.size()})
    if (m != n) bad(fmt::format("the /cells arrays differ in length ({} and {})", n, m));
  for (std::size_t i = 0; i < n; ++i) {
    if (!(c.thickness[i] > 0.0) || !std::isfinite(c.thickness[i])) bad(fmt::format("cell {} has thickness {}", i, c.thickness[i]));
    if (c.body[i] < 0 || c.body[i] > 2) bad(fmt::format("cell {} has body code {}", i, c.body[i]));
    if (c.layer[i] < 0 || c.layer[i] > s.layers_done) bad(fmt::format("cell {} is of layer {}", i, c.layer[i]));
    for (const double v : {c.initial_packing[i], c.packing[i], c.tau[i], c.neck_ratio[i], c.temperature[i],
                           c.peak_temperature[i]})
      if (!std::isfinite(v)) bad(fmt::format("cell {} holds a non-finite value", i));
    if (!(c.packing[i] >= 0.0 && c.packing[i] <= 1.0)) bad(fmt::format("cell {} has packing {}", i, c.packing[i]));
    if (!(c.degraded[i] >= 0.0 && c.degraded[i] <= 1.0))
      bad(fmt::format("cell {} has degraded mass fraction {}", i, c.degraded[i]));
    if (!(c.temperature[i] > 0.0)) bad(fmt::format("cell {} has temperature {} K", i, c.temperature[i]));
  }
  for (std::size_t k = 0; k < s.layers.size(); ++k)
    if (s.layers[k].index != static_cast<int>(k) + 1) bad(fmt::format("layer {} has index {}", k + 1, s.layers[k].index));
}
}  // namespace

BuildState read_checkpoint(const std::filesystem::path& path, const std::string& expected_hash, double* wall_seconds,
                           const std::vector<InputFile>& files, CheckpointSegments* segments) {
  try {
    SegmentsRead got;
    BuildState s = read_checkpoint_contents(path, expected_hash, wall_seconds, files, got);
    check_build_state(s, path);
    if (segments) segments->crc = got.crc;
    return s;
  } catch (const InputError&) {
    throw;
  } catch (const coupling::CheckpointRefused&) {
    throw;
  } catch (const std::exception& e) {  // HDF5: a missing dataset, a wrong type
    throw coupling::CheckpointRefused(fmt::format("{}: cannot be read as a build checkpoint: {}", path.string(), e.what()));
  }
}

namespace {
BuildState read_checkpoint_contents(const std::filesystem::path& path, const std::string& expected_hash,
                                    double* wall_seconds, const std::vector<InputFile>& files, SegmentsRead& segments) {
  auto f = H5File::open_read(path);
  if (f.attribute_string("/", "format") != "sinter-checkpoint-1")
    throw coupling::CheckpointRefused(path.string() + ": not a sinter build checkpoint (its format attribute differs)");
  const std::string hash = f.attribute_string("/", "scene_hash");
  if (hash != expected_hash) {
    // Name the input file whose bytes changed, when that is what differs.
    if (f.exists("/input_files")) {
      const auto n = f.attribute_int("/input_files", "count");
      for (std::int64_t i = 0; i < n; ++i) {
        const std::string key = f.attribute_string("/input_files", fmt::format("key_{}", i));
        const std::string file = f.attribute_string("/input_files", fmt::format("path_{}", i));
        const std::string was = f.attribute_string("/input_files", fmt::format("hash_{}", i));
        for (const auto& now : files)
          if (now.key == key && now.path == file && now.hash != was)
            throw InputError(fmt::format(
                "{}: cannot resume: {} names {}, whose content changed since the run started (hash {}, now {}); "
                "the layers already built used the old file: start a new run",
                path.string(), key, file, was, now.hash));
      }
    }
    throw InputError(fmt::format("{}: cannot resume: checkpoint is of scene {} but the resolved scene is {}",
                                 path.string(), hash, expected_hash));
  }
  BuildState s;
  s.layers_done = static_cast<int>(f.attribute_int("/", "layers_done"));
  s.time = f.attribute_double("/", "time");
  s.platform_position = f.attribute_double("/", "platform_position");
  s.max_temperature = f.attribute_double("/", "max_temperature");
  if (wall_seconds) *wall_seconds = f.attribute_double("/", "wall_seconds");
  const auto solver = f.read_int64("/solver");
  s.solver_steps = solver.at(0);
  s.solver_rhs_evals = solver.at(1);
  s.solver_newton_iters = solver.at(2);
  s.solver_failures = solver.at(3);
  s.solver_linear_iters = solver.size() > 4 ? solver.at(4) : 0;
  s.solver_jacobian_evals = solver.size() > 5 ? solver.at(5) : 0;  // older checkpoints: not counted
  s.solver_linear_setups = solver.size() > 6 ? solver.at(6) : 0;
  if (f.has_attribute("/solver", "linear_solver")) s.solver_linear_solver = f.attribute_string("/solver", "linear_solver");
  if (f.exists("/column")) s.column = read_column_state(f, path);
  auto& c = s.cells;
  c.thickness = f.read_doubles("/cells/thickness");
  c.body = f.read_int32("/cells/body");
  c.layer = f.read_int32("/cells/layer");
  c.initial_packing = f.read_doubles("/cells/initial_packing");
  c.packing = f.read_doubles("/cells/packing");
  c.tau = f.read_doubles("/cells/tau");
  c.neck_ratio = f.read_doubles("/cells/neck_ratio");
  c.temperature = f.read_doubles("/cells/temperature");
  c.peak_temperature = f.read_doubles("/cells/peak_temperature");
  // Checkpoints of versions without thermal degradation: nothing was lost.
  c.degraded = f.exists("/cells/degraded") ? f.read_doubles("/cells/degraded") : std::vector<double>(c.thickness.size(), 0.0);
  const auto idx = f.read_doubles("/layers/index");
  s.layers.resize(idx.size());
  for (const auto& field : coupling::layer_fields()) {
    const std::string name = std::string("/layers/") + field.name;
    if (!field.in_every_checkpoint && !f.exists(name)) continue;  // an earlier version's checkpoint
    const auto v = f.read_doubles(name);
    if (v.size() != s.layers.size())
      throw std::runtime_error(path.string() + ": " + name + " has " + std::to_string(v.size()) + " entries, /layers/index " +
                               std::to_string(s.layers.size()) + ": the checkpoint is damaged");
    for (std::size_t i = 0; i < v.size(); ++i) coupling::set_layer_value(s.layers[i], field, v[i]);
  }
  if (f.exists("/layers/deposited_cells")) {
    const auto cells = f.read_int64("/layers/deposited_cells");
    const auto stat_cells = f.read_int64("/layers/deposited_stat_cells");
    const auto packing = f.read_doubles("/layers/deposited_packing");
    const auto particles = f.read_int64("/layers/deposited_particles");
    const auto used = f.read_int64("/layers/deposited_used");
    const auto local_mean = f.read_doubles("/layers/deposited_local_mean");
    const auto local_std = f.read_doubles("/layers/deposited_local_std");
    const auto coverage = f.read_doubles("/layers/deposited_coverage");
    if (cells.size() != s.layers.size() || stat_cells.size() != s.layers.size())
      throw std::runtime_error(path.string() + ": deposited profiles for " + std::to_string(cells.size()) +
                               " layers, the checkpoint has " + std::to_string(s.layers.size()));
    std::size_t a = 0, b = 0;
    for (std::size_t k = 0; k < s.layers.size(); ++k) {
      auto& d = s.layers[k].deposited;
      if (cells[k] < 0 || stat_cells[k] < 0) throw std::runtime_error("negative deposited cell counts");
      const auto n = static_cast<std::size_t>(cells[k]), m = static_cast<std::size_t>(stat_cells[k]);
      if (a + n > packing.size() || b + m > particles.size() || b + m > used.size() || b + m > local_mean.size() ||
          b + m > local_std.size() || b + m > coverage.size())
        throw std::runtime_error(path.string() + ": deposited profiles are truncated");
      const auto sub = [](const auto& v, std::size_t from, std::size_t len) {
        using V = std::decay_t<decltype(v)>;
        return V(v.begin() + static_cast<std::ptrdiff_t>(from), v.begin() + static_cast<std::ptrdiff_t>(from + len));
      };
      d.packing = sub(packing, a, n);
      d.particles = sub(particles, b, m);
      d.used = sub(used, b, m);
      d.local_mean = sub(local_mean, b, m);
      d.local_std = sub(local_std, b, m);
      d.coverage = sub(coverage, b, m);
      a += n;
      b += m;
    }
  }
  // Schema 3: the first rows in sealed segments, each verified (header, size, CRC-32) and matched to the CRC
  // this checkpoint recorded for it, so a segment of another run or another state is refused.
  if (f.exists("/timeseries_segments")) {
    const auto crcs = f.read_int64("/timeseries_segments");
    const auto rows = f.attribute_int("/timeseries_segments", "rows");
    if (rows != static_cast<std::int64_t>(kSegmentRows))
      throw coupling::CheckpointRefused(fmt::format("{}: its timeseries segments have {} rows; this sinter writes {}",
                                                    path.string(), rows, kSegmentRows));
    for (std::size_t k = 0; k < crcs.size(); ++k) {
      if (crcs[k] < 0 || crcs[k] > 0xffffffffLL)
        throw coupling::CheckpointRefused(fmt::format("{}: its contents are inconsistent: segment {} has CRC {}",
                                                      path.string(), k, crcs[k]));
      segments.crc.push_back(static_cast<std::uint32_t>(crcs[k]));
      segments.rows += kSegmentRows;
      if (!segments.read_rows) continue;
      const fs::path seg = segment_path(path, k);
      const auto check = coupling::verify_checkpoint_file(seg, segment_schema());
      if (check.crc != segments.crc.back())
        throw coupling::CheckpointRefused(fmt::format(
            "{}: is not the segment {} references (CRC-32 {:08x}, recorded {:08x}): it belongs to another run or state",
            seg.string(), path.string(), check.crc, segments.crc.back()));
      const auto g = H5File::open_read(seg);
      const std::size_t before = s.timeseries.size();
      read_timeseries(g, "/timeseries", seg, s.timeseries);
      if (s.timeseries.size() - before != kSegmentRows)
        throw coupling::CheckpointRefused(fmt::format("{}: holds {} rows, not {}", seg.string(),
                                                      s.timeseries.size() - before, kSegmentRows));
    }
  }
  read_timeseries(f, "/timeseries", path, s.timeseries);
  return s;
}
}  // namespace

}  // namespace sinter::app
