#include "column_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include "sinter/coupling/atomic_file.hpp"
#include "sinter/coupling/hdf5_file.hpp"

namespace sinter::app {

using coupling::ParticleColumn;
using coupling::ParticleColumnLayer;

nlohmann::ordered_json column_summary(const ParticleColumn& column) {
  nlohmann::ordered_json j;
  const auto& s = column.settings();
  j["width"] = s.width;
  j["radius"] = s.radius;
  j["particles"] = column.x().size();
  j["necks"] = column.contacts().size();
  j["platform_height"] = column.platform_height();
  nlohmann::ordered_json units;
  for (const auto& f : coupling::column_layer_fields()) units[f.name] = f.unit;
  j["units"] = units;
  nlohmann::ordered_json layers = nlohmann::ordered_json::array();
  for (const ParticleColumnLayer& l : column.layers()) {
    nlohmann::ordered_json row;
    for (const auto& f : coupling::column_layer_fields()) row[f.name] = coupling::column_layer_value(l, f);
    layers.push_back(row);
  }
  j["layers"] = layers;
  // Past the pairwise law's early stage (x/a0 > 0.5) neighbouring necks impinge, which the law does not see: a
  // layer mostly there, or whose band holds more solid than it can, is the law's breakdown, not a density.
  std::vector<int> past;
  for (const ParticleColumnLayer& l : column.layers())
    if (l.late_neck_fraction > 0.5 || l.density_sintered > 1.0) past.push_back(l.index);
  if (!past.empty())
    j["warning"] = fmt::format(
        "the particle column's necks are past the pairwise law's early stage (x/a0 > 0.5) in {} of its {} layers "
        "(first: layer {}): their densities (up to {:.3g}) are the law's breakdown, not predictions; the "
        "network limit (column.network_strain_limit) or a cooler cycle keeps the necks in the law's range",
        past.size(), column.layers().size(), past.front(),
        std::max_element(column.layers().begin(), column.layers().end(), [](const auto& a, const auto& b) {
          return a.density_sintered < b.density_sintered;
        })->density_sintered);
  return j;
}

std::string column_layers_csv(const ParticleColumn& column) {
  std::string out;
  for (const auto& f : coupling::column_layer_fields())
    out += fmt::format("{}{}[{}]", out.empty() ? "" : ",", f.name, f.unit);
  out += "\n";
  for (const ParticleColumnLayer& l : column.layers()) {
    bool first = true;
    for (const auto& f : coupling::column_layer_fields()) {
      out += fmt::format("{}{:.17g}", first ? "" : ",", coupling::column_layer_value(l, f));
      first = false;
    }
    out += "\n";
  }
  return out;
}

namespace {
// The spheres of a column state as sinter xct reads them, into `path` (atomically), and its XDMF grid naming
// `h5_name` (the file's name as the XDMF sees it).
// Returns the points written (spheres and images).
std::size_t write_column_h5(const std::filesystem::path& path, const coupling::ColumnState& st, double W,
                            const std::string& when) {
  // The spheres, then the periodic images of those that cross a lateral face, so that the box [0, W)^2 holds
  // all the solid it has (sinter xct images a box: --box 0,W,0,W,...); /image_of names each image's sphere.
  std::vector<double> x = st.x, y = st.y, z = st.z, r = st.radius, T = st.temperature;
  std::vector<double> w = st.degraded.empty() ? std::vector<double>(x.size(), 0.0) : st.degraded;
  std::vector<std::int32_t> layer = st.layer;
  const std::size_t n = x.size();
  std::vector<std::int64_t> image_of(n, -1);
  std::map<std::tuple<std::size_t, int, int>, std::size_t> image;  // (sphere, shift x, shift y) -> index
  for (std::size_t i = 0; i < n; ++i)
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy) {
        if (sx == 0 && sy == 0) continue;
        const double px = x[i] + sx * W, py = y[i] + sy * W;
        if (px + r[i] <= 0.0 || px - r[i] >= W || py + r[i] <= 0.0 || py - r[i] >= W) continue;
        image[{i, sx, sy}] = x.size();
        x.push_back(px);
        y.push_back(py);
        z.push_back(z[i]);
        r.push_back(r[i]);
        T.push_back(T[i]);
        w.push_back(w[i]);
        layer.push_back(layer[i]);
        image_of.push_back(static_cast<std::int64_t>(i));
      }
  // Necks as sinter xct reads them (radius > 0): between the two spheres, or between a sphere and the image of
  // its partner across a face, and the mirror neck of that pair's other image when it is in the box too.
  std::vector<std::int64_t> ni, nj;
  std::vector<double> na, nu;
  auto add = [&](std::size_t a, std::size_t b, const sinter::sintering::NeckContact& c) {
    ni.push_back(static_cast<std::int64_t>(a));
    nj.push_back(static_cast<std::int64_t>(b));
    // A neck past x = r (late coalescence, r (theta) sin(theta) up to 2^(1/3)) is drawn at the sphere's radius.
    na.push_back(std::min(c.neck_radius, std::min(r[a], r[b])));
    nu.push_back(c.approach);
  };
  for (const auto& c : st.necks) {
    if (!(c.neck_radius > 0.0)) continue;
    const int sx = static_cast<int>(std::lround((x[c.i] - x[c.j]) / W)), sy = static_cast<int>(std::lround((y[c.i] - y[c.j]) / W));
    if (sx == 0 && sy == 0) {
      add(c.i, c.j, c);
      continue;
    }
    if (auto it = image.find({c.j, sx, sy}); it != image.end()) add(c.i, it->second, c);
    if (auto it = image.find({c.i, -sx, -sy}); it != image.end()) add(it->second, c.j, c);
  }
  coupling::write_h5_atomic(path, [&](coupling::H5File& f) {
    f.attribute("/", "description",
                "sinter particle column " + when + ": spheres periodic in x and y over [0, width), then the images "
                "of those crossing a lateral face (/image_of >= 0); z = 0 at the window's face, the part above");
    f.attribute("/", "width", W);
    f.attribute("/", "platform_height", st.platform_z);
    f.attribute("/", "spheres", static_cast<std::int64_t>(n));
    f.attribute("/", "layers", static_cast<std::int64_t>(st.layers.size()));
    f.write("/x", x, "m");
    f.write("/y", y, "m");
    f.write("/z", z, "m");
    f.write("/radius", r, "m");
    f.write("/layer", layer, "1 (1-based, the first layer printed is 1)");
    f.write("/temperature", T, "K (at the end of the last cycle)");
    f.write("/degraded", w, "1 (fraction of the sphere's solid lost to thermal degradation)");
    f.write("/image_of", image_of, "1 (the sphere an image repeats; -1 for the spheres themselves)");
    f.write("/neck_i", ni, "1 (particle index)");
    f.write("/neck_j", nj, "1 (particle index)");
    f.write("/neck_radius", na, "m");
    f.write("/neck_approach", nu, "1 (centre approach since touching / a0)");
  });
  return x.size();
}

// One XDMF grid of the spheres of `h5` (a path relative to the XDMF file) holding `count` points.
std::string column_xdmf_grid(const std::string& name, const std::string& h5, std::size_t count, const std::string& indent) {
  return fmt::format(
      "{2}<Grid Name=\"{3}\" GridType=\"Uniform\">\n"
      "{2}  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{0}\"/>\n"
      "{2}  <Geometry GeometryType=\"X_Y_Z\">\n"
      "{2}    <DataItem Dimensions=\"{0}\" Format=\"HDF\">{1}:/x</DataItem>\n"
      "{2}    <DataItem Dimensions=\"{0}\" Format=\"HDF\">{1}:/y</DataItem>\n"
      "{2}    <DataItem Dimensions=\"{0}\" Format=\"HDF\">{1}:/z</DataItem>\n"
      "{2}  </Geometry>\n"
      "{2}  <Attribute Name=\"radius\" Center=\"Node\"><DataItem Dimensions=\"{0}\" Format=\"HDF\">{1}:/radius</DataItem></Attribute>\n"
      "{2}  <Attribute Name=\"layer\" Center=\"Node\"><DataItem Dimensions=\"{0}\" NumberType=\"Int\" Format=\"HDF\">{1}:/layer</DataItem></Attribute>\n"
      "{2}  <Attribute Name=\"temperature\" Center=\"Node\"><DataItem Dimensions=\"{0}\" Format=\"HDF\">{1}:/temperature</DataItem></Attribute>\n"
      "{2}  <Attribute Name=\"degraded\" Center=\"Node\"><DataItem Dimensions=\"{0}\" Format=\"HDF\">{1}:/degraded</DataItem></Attribute>\n"
      "{2}</Grid>\n",
      count, h5, indent, name);
}

std::size_t spheres_in(const std::filesystem::path& h5) {
  const coupling::H5File f = coupling::H5File::open_read(h5);
  return f.read_doubles("/x").size();
}
}  // namespace

void write_column_outputs(const std::filesystem::path& dir, const ParticleColumn& column) {
  const std::size_t points =
      write_column_h5(dir / "column.h5", column.state(), column.settings().width, "at the end of the build");
  coupling::write_text_atomic(dir / "column.xdmf",
                              "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n" +
                                  column_xdmf_grid("column", "column.h5", points, "    ") +
                                  "  </Domain>\n</Xdmf>\n");
  coupling::write_text_atomic(dir / "column_layers.csv", column_layers_csv(column));
}

void write_column_snapshot(const std::filesystem::path& dir, const coupling::ColumnState& state, double width) {
  const auto layers = state.layers.size();
  const std::filesystem::path sub = dir / kColumnSnapshotDir;
  std::filesystem::create_directories(sub);
  write_column_h5(sub / fmt::format("layer_{:04d}.h5", layers), state, width,
                  fmt::format("after layer {} (sintered)", layers));
  // The time series of every snapshot in the directory, in layer order (ParaView's time is the layer count).
  std::vector<std::pair<long, std::string>> found;
  for (const auto& e : std::filesystem::directory_iterator(sub)) {
    const std::string name = e.path().filename().string();
    long k = 0;
    if (name.size() == 13 && name.rfind("layer_", 0) == 0 && name.ends_with(".h5") &&
        std::sscanf(name.c_str(), "layer_%4ld.h5", &k) == 1)
      found.emplace_back(k, name);
  }
  std::sort(found.begin(), found.end());
  std::string xdmf = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
                     "    <Grid Name=\"column_layers\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& [k, name] : found) {
    std::string grid = column_xdmf_grid(fmt::format("layer_{}", k), std::string(kColumnSnapshotDir) + "/" + name,
                                        spheres_in(sub / name), "      ");
    grid.insert(grid.find('\n') + 1, fmt::format("        <Time Value=\"{}\"/>\n", k));
    xdmf += grid;
  }
  xdmf += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  coupling::write_text_atomic(dir / "column_snapshots.xdmf", xdmf);
}

}  // namespace sinter::app
