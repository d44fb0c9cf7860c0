#include "column_outputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sinter/coupling/atomic_file.hpp"
#include "sinter/coupling/hdf5_file.hpp"

namespace sinter::app {

using coupling::ParticleColumn;
using coupling::ParticleColumnLayer;

namespace {
struct Field {
  const char* name;
  double (*get)(const ParticleColumnLayer&);
  const char* unit;
};
// One table for summary.json's column.layers[] and column_layers.csv.
const Field kFields[] = {
    {"index", [](const ParticleColumnLayer& l) { return static_cast<double>(l.index); }, "1"},
    {"particles", [](const ParticleColumnLayer& l) { return static_cast<double>(l.particles); }, "1"},
    {"fill_packing", [](const ParticleColumnLayer& l) { return l.fill_packing; }, "1"},
    {"settled_height", [](const ParticleColumnLayer& l) { return l.settled_height; }, "m"},
    {"settled_low", [](const ParticleColumnLayer& l) { return l.settled_low; }, "m"},
    {"compaction_pressure", [](const ParticleColumnLayer& l) { return l.compaction_pressure; }, "Pa"},
    {"final_pressure", [](const ParticleColumnLayer& l) { return l.final_pressure; }, "Pa"},
    {"density_compressed", [](const ParticleColumnLayer& l) { return l.density_compressed; }, "1"},
    {"density_sintered", [](const ParticleColumnLayer& l) { return l.density_sintered; }, "1"},
    {"band_low", [](const ParticleColumnLayer& l) { return l.band_low; }, "m"},
    {"band_high", [](const ParticleColumnLayer& l) { return l.band_high; }, "m"},
    {"mean_neck_ratio", [](const ParticleColumnLayer& l) { return l.mean_neck_ratio; }, "1"},
    {"coordination", [](const ParticleColumnLayer& l) { return l.coordination; }, "1"},
    {"max_temperature", [](const ParticleColumnLayer& l) { return l.max_temperature; }, "K"},
    {"lift_off", [](const ParticleColumnLayer& l) { return l.lift_off; }, "m"},
    {"dem_steps", [](const ParticleColumnLayer& l) { return static_cast<double>(l.dem_steps); }, "1"},
    {"sinter_steps", [](const ParticleColumnLayer& l) { return static_cast<double>(l.sinter_steps); }, "1"},
    {"solver_iterations", [](const ParticleColumnLayer& l) { return static_cast<double>(l.solver_iterations); }, "1"},
    {"dem_seconds", [](const ParticleColumnLayer& l) { return l.dem_seconds; }, "s"},
    {"sinter_seconds", [](const ParticleColumnLayer& l) { return l.sinter_seconds; }, "s"},
};
}  // namespace

nlohmann::ordered_json column_summary(const ParticleColumn& column) {
  nlohmann::ordered_json j;
  const auto& s = column.settings();
  j["width"] = s.width;
  j["radius"] = s.radius;
  j["particles"] = column.x().size();
  j["necks"] = column.contacts().size();
  j["platform_height"] = column.platform_height();
  nlohmann::ordered_json units;
  for (const Field& f : kFields) units[f.name] = f.unit;
  j["units"] = units;
  nlohmann::ordered_json layers = nlohmann::ordered_json::array();
  for (const ParticleColumnLayer& l : column.layers()) {
    nlohmann::ordered_json row;
    for (const Field& f : kFields) row[f.name] = f.get(l);
    layers.push_back(row);
  }
  j["layers"] = layers;
  return j;
}

std::string column_layers_csv(const ParticleColumn& column) {
  std::string out;
  for (const Field& f : kFields) out += fmt::format("{}{}[{}]", out.empty() ? "" : ",", f.name, f.unit);
  out += "\n";
  for (const ParticleColumnLayer& l : column.layers()) {
    bool first = true;
    for (const Field& f : kFields) {
      out += fmt::format("{}{:.17g}", first ? "" : ",", f.get(l));
      first = false;
    }
    out += "\n";
  }
  return out;
}

void write_column_outputs(const std::filesystem::path& dir, const ParticleColumn& column) {
  const auto n = column.x().size();
  const double W = column.settings().width;
  // Necks as sinter xct reads them: pairs that touch directly, not through the periodic faces (a neck drawn
  // between a pair's stored positions would cross the column), and with a radius > 0.
  std::vector<std::int64_t> ni, nj;
  std::vector<double> na, nu;
  for (const auto& c : column.contacts()) {
    const double dx = column.x()[c.i] - column.x()[c.j], dy = column.y()[c.i] - column.y()[c.j];
    if (std::abs(dx) > 0.5 * W || std::abs(dy) > 0.5 * W || !(c.neck_radius > 0.0)) continue;
    ni.push_back(c.i);
    nj.push_back(c.j);
    na.push_back(c.neck_radius);
    nu.push_back(c.approach);
  }
  std::vector<std::int32_t> layer(column.layer_of().begin(), column.layer_of().end());
  auto vec = [](std::span<const double> s) { return std::vector<double>(s.begin(), s.end()); };
  coupling::write_h5_atomic(dir / "column.h5", [&](coupling::H5File& f) {
    f.attribute("/", "description",
                std::string("sinter particle column at the end of the build: spheres periodic in x and y over "
                            "[0, width); z = 0 at the window's face, the part above"));
    f.attribute("/", "width", W);
    f.attribute("/", "platform_height", column.platform_height());
    f.write("/x", vec(column.x()), "m");
    f.write("/y", vec(column.y()), "m");
    f.write("/z", vec(column.z()), "m");
    f.write("/radius", vec(column.radius()), "m");
    f.write("/layer", layer, "1 (1-based, the first layer printed is 1)");
    f.write("/temperature", vec(column.temperature()), "K (at the end of the last cycle)");
    f.write("/neck_i", ni, "1 (particle index)");
    f.write("/neck_j", nj, "1 (particle index)");
    f.write("/neck_radius", na, "m");
    f.write("/neck_approach", nu, "1 (centre approach since touching / a0)");
  });
  const std::string xdmf = fmt::format(
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n    <Grid Name=\"column\" GridType=\"Uniform\">\n"
      "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{0}\"/>\n"
      "      <Geometry GeometryType=\"X_Y_Z\">\n"
      "        <DataItem Dimensions=\"{0}\" Format=\"HDF\">column.h5:/x</DataItem>\n"
      "        <DataItem Dimensions=\"{0}\" Format=\"HDF\">column.h5:/y</DataItem>\n"
      "        <DataItem Dimensions=\"{0}\" Format=\"HDF\">column.h5:/z</DataItem>\n"
      "      </Geometry>\n"
      "      <Attribute Name=\"radius\" Center=\"Node\"><DataItem Dimensions=\"{0}\" Format=\"HDF\">column.h5:/radius</DataItem></Attribute>\n"
      "      <Attribute Name=\"layer\" Center=\"Node\"><DataItem Dimensions=\"{0}\" NumberType=\"Int\" Format=\"HDF\">column.h5:/layer</DataItem></Attribute>\n"
      "      <Attribute Name=\"temperature\" Center=\"Node\"><DataItem Dimensions=\"{0}\" Format=\"HDF\">column.h5:/temperature</DataItem></Attribute>\n"
      "    </Grid>\n  </Domain>\n</Xdmf>\n",
      n);
  coupling::write_text_atomic(dir / "column.xdmf", xdmf);
  coupling::write_text_atomic(dir / "column_layers.csv", column_layers_csv(column));
}

}  // namespace sinter::app
