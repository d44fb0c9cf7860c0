// The hand-off of a DEM deposition to the layer pipeline (issue 5): deposition.model = "dem" and
// "library", the per-cell packing profile through compression and into the column.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "commands.hpp"
#include "deposition_library.hpp"
#include "scene_loader.hpp"
#include "sinter/coupling/build.hpp"
#include "sinter/coupling/dem_layer.hpp"
#include "sinter/coupling/registry.hpp"

using namespace sinter;
namespace fs = std::filesystem;

namespace {
const fs::path kCases = fs::path(SINTER_SOURCE_DIR) / "cases";
const fs::path kDemScene = kCases / "dem_layer_small.toml";
const fs::path kBuildScene = kCases / "paper_ss_dem_layer.toml";

// The case's printing region: the container's whole cross-section, the bottom 6 mm, 10 bins.
coupling::DemLayerRegion case_region() {
  coupling::DemLayerRegion r;
  r.radius = r.container_radius = 0.0085;
  r.height = 0.006;
  r.z_bottom = 0.0;
  r.bins = 10;
  return r;
}

// Volume of a sphere (centre z, radius r) between the planes z0 < z1, exactly.
double sphere_slab_volume(double z, double r, double z0, double z1) {
  const double lo = std::max(z0, z - r) - z, hi = std::min(z1, z + r) - z;
  if (hi <= lo) return 0.0;
  auto F = [r](double u) { return std::numbers::pi * (r * r * u - u * u * u / 3.0); };
  return F(hi) - F(lo);
}

// The files the models read, as the program reads them (no DEM layer store).
const app::AppDepositionInput kFiles;

// A build's context for models made directly: the scene, the program's files and `cache` (a fresh one: this
// test's own).
coupling::BuildContext context_of(const app::LoadedScene& s, std::shared_ptr<coupling::DemLayerCache> cache = {}) {
  coupling::BuildContext ctx;
  ctx.scene = s.scene;
  ctx.powder.name = std::get<std::string>(*s.scene.find("powder.kind"));
  ctx.inputs = {&kFiles, cache ? cache : std::make_shared<coupling::DemLayerCache>()};
  return ctx;
}

std::unique_ptr<coupling::DepositionModel> deposition_of(const coupling::BuildContext& ctx) {
  const coupling::ParameterView p(ctx.scene, "deposition");
  return coupling::deposition_registry().get(p.text("model")).make(p, ctx);
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sinter_dem_deposition_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(DemDeposition, SolidVolumeHandedOverEqualsTheParticlesVolumeInTheRegion) {
  // The test: the solid handed to the layer (phi of each bin times the bin's volume) against the
  // volume of the spheres inside the region (exact caps at the region's top plane; the region spans the
  // container's cross-section and starts at the floor), within 1 %.
  const auto dem = app::load_dem_scene(kDemScene);
  granular::ParticleStore p;
  const coupling::DemLayer layer = coupling::run_dem_layer(dem.values, kCases, case_region(), &p);
  double exact = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) exact += sphere_slab_volume(p.z[i], p.radius[i], 0.0, 0.006);
  double handed = 0.0;
  for (std::size_t b = 0; b < layer.packing.size(); ++b) handed += layer.packing[b] * layer.region_volume / 10.0;
  const double err = handed / exact - 1.0;
  RecordProperty("solid_volume_relative_error", std::to_string(err));
  std::printf("solid volume handed over %.6e m^3, spheres in the region %.6e m^3, relative error %.2e\n", handed,
              exact, err);
  EXPECT_NEAR(handed / exact, 1.0, 0.01);
  EXPECT_NEAR(handed, layer.solid_volume, 1e-12 * handed);
  // Every bin lies inside the container: the cells tile it.
  for (double c : layer.coverage) EXPECT_NEAR(c, 1.0, 1e-5);
  // A region holding the whole bed (up to the lid) hands over every particle's volume.
  coupling::DemLayerRegion all = case_region();
  all.height = 0.05;
  const coupling::DemLayer whole = coupling::run_dem_layer(dem.values, kCases, all);
  EXPECT_NEAR(whole.solid_volume / p.solid_volume(), 1.0, 1e-12);
  EXPECT_EQ(whole.region_particles, static_cast<std::int64_t>(p.size()));
}

TEST(DemDeposition, LibraryRoundTripGivesBitwiseTheDirectDemProfile) {
  const fs::path dir = temp_dir("library");
  {
    std::ofstream f(dir / "library.toml");
    f << "[library]\ndem_scene = '" << kDemScene.string() << "'\npowder_kind = \"SS\"\nkappa = [0.0]\n"
      << "g_levels = [1.0]\nbins = 10\nregion_radius = 0.0085\nregion_height = 0.006\ncontainer_radius = 0.0085\n";
  }
  app::LibraryOptions lo;
  lo.scene = dir / "library.toml";
  lo.out = dir / "lib.h5";
  lo.quiet = true;
  ASSERT_EQ(app::deposition_library_command(lo), 0);

  // The direct dem deposition of the case.
  const auto direct_scene = app::load_scene(kBuildScene, app::with_absolute_deposition_paths(kBuildScene, {}));
  const auto direct_ctx = context_of(direct_scene);
  const coupling::FreshLayer direct = deposition_of(direct_ctx)->deposit(coupling::BuildState{}, 1);

  // The library deposition of the same build.
  {
    std::ofstream f(dir / "build.toml");
    f << "[scene]\nmaterials = '" << (kCases / "materials.toml").string() << "'\n[build]\nlayers = 1\n"
      << "cells_per_layer = 10\n[powder]\nkind = \"SS\"\n[deposition]\nmodel = \"library\"\nfile = \"lib.h5\"\n"
      << "kappa = 0.0\ng_level = 1.0\n";
  }
  const auto lib_scene = app::load_scene(dir / "build.toml", app::with_absolute_deposition_paths(dir / "build.toml", {}));
  const auto lib_ctx = context_of(lib_scene);
  const coupling::FreshLayer stored = deposition_of(lib_ctx)->deposit(coupling::BuildState{}, 1);

  ASSERT_EQ(direct.packing_profile.size(), 10u);
  ASSERT_EQ(stored.packing_profile.size(), 10u);
  EXPECT_EQ(std::memcmp(direct.packing_profile.data(), stored.packing_profile.data(), 10 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&direct.packing, &stored.packing, sizeof(double)), 0);
  for (std::size_t b = 0; b < 10; ++b) {
    EXPECT_EQ(direct.cell_stats[b].particles, stored.cell_stats[b].particles);
    EXPECT_EQ(std::memcmp(&direct.cell_stats[b].local_std, &stored.cell_stats[b].local_std, sizeof(double)), 0);
  }
  EXPECT_EQ(stored.powder_kind, "SS");
  EXPECT_DOUBLE_EQ(stored.thickness, 1000e-6);

  // An entry the file does not hold is an input error naming the key and what the file holds.
  app::LoadedScene missing = app::load_scene(dir / "build.toml", app::with_absolute_deposition_paths(
                                                                     dir / "build.toml", {"deposition.kappa=5.0"}));
  try {
    deposition_of(context_of(missing));
    FAIL() << "a missing library entry was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("deposition.file"), std::string::npos) << what;
    EXPECT_NE(what.find("kappa=5"), std::string::npos) << what;
    EXPECT_NE(what.find("SS kappa=0 J/m^3 g=1"), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

TEST(DemDeposition, CompressionOfAProfileIsAffineCappedPerCellAndConservesSolid) {
  coupling::ParameterValues v;
  v.set("compression.model", std::string("platform"));
  v.set("compression.descent", 200e-6);
  v.set("compression.max_packing", 0.64);
  coupling::BuildContext ctx;
  ctx.scene = v;
  const coupling::ParameterView p(ctx.scene, "compression");
  auto model = coupling::compression_registry().get("platform").make(p, ctx);
  coupling::FreshLayer f;
  f.thickness = 1000e-6;
  f.packing_profile = {0.45, 0.50, 0.52, 0.55, 0.56};
  f.packing = (0.45 + 0.50 + 0.52 + 0.55 + 0.56) / 5.0;
  const coupling::CompressedLayer c = model->compress(f);
  ASSERT_EQ(c.packing_profile.size(), 5u);
  EXPECT_DOUBLE_EQ(c.thickness, 800e-6);
  double deposited = 0.0, kept = 0.0;
  for (std::size_t i = 0; i < 5; ++i) {
    const double affine = f.packing_profile[i] * 1000.0 / 800.0;
    EXPECT_DOUBLE_EQ(c.packing_profile[i], std::min(affine, 0.64));
    deposited += f.packing_profile[i] * f.thickness / 5.0;
    kept += c.packing_profile[i] * c.thickness / 5.0;
  }
  // 0.52, 0.55, 0.56 are capped (0.65, 0.6875, 0.70 > 0.64): their excess escapes.
  EXPECT_NEAR(kept + c.escaped_solid_fraction * deposited, deposited, 1e-18);
  EXPECT_NEAR(c.packing * c.thickness, kept, 1e-18);
  EXPECT_GT(c.escaped_solid_fraction, 0.0);
}

TEST(DemDeposition, TheBuildInsertsTheProfileCellByCellFromTheWindowUp) {
  // Without compression the column's fresh cells carry the DEM bins, bin 1 (the container bottom) next to
  // the window; the layer's solid per unit area is the profile's mean times the build's thickness.
  auto s = app::load_scene(kBuildScene, app::with_absolute_deposition_paths(
                                            kBuildScene, {"build.layers=1", "compression.descent=0.0"}));
  coupling::Build build(s.scene, s.materials, {&kFiles});
  struct Probe : coupling::BuildObserver {
    std::vector<double> packing, thickness;
    void on_stage(const coupling::BuildState& st, int, const char* stage) override {
      if (std::string(stage) != "heating") return;
      for (std::size_t i = 0; i < st.cells.size(); ++i)
        if (st.cells.body[i] == static_cast<std::int32_t>(coupling::CellBody::Layer)) {
          packing.push_back(st.cells.packing[i]);
          thickness.push_back(st.cells.thickness[i]);
        }
    }
  } probe;
  coupling::BuildState st = build.initial_state();
  build.run(st, probe);
  const coupling::DemLayer ref = coupling::run_dem_layer(app::load_dem_scene(kDemScene).values, kCases, case_region());
  ASSERT_EQ(probe.packing.size(), 10u);
  double solid = 0.0;
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(probe.packing[i], ref.packing[i]) << "cell " << i;
    EXPECT_DOUBLE_EQ(probe.thickness[i], 100e-6);
    solid += probe.packing[i] * probe.thickness[i];
  }
  EXPECT_NEAR(solid, ref.mean() * 1000e-6, 1e-15);
  EXPECT_NEAR(st.layers.at(0).packing_deposited, ref.mean(), 1e-12);
  // The profile is not flat: the floor loosens the bottom bins (wall effect).
  EXPECT_LT(ref.packing.front(), ref.packing[5] - 0.01);
}

TEST(DemDeposition, EveryLayerRerunsTheDemWithTheSeedOffsetByTheLayer) {
  auto s = app::load_scene(kBuildScene, app::with_absolute_deposition_paths(
                                            kBuildScene, {"build.layers=2", "compression.descent=0.0",
                                                          "deposition.rerun=\"every_layer\""}));
  coupling::Build build(s.scene, s.materials, {&kFiles});
  struct Probe : coupling::BuildObserver {
    std::vector<std::vector<double>> fresh;  // per layer, the fresh layer's cells from the window up
    void on_stage(const coupling::BuildState& st, int k, const char* stage) override {
      if (std::string(stage) != "heating") return;
      std::vector<double> v;
      for (std::size_t i = 0; i < st.cells.size(); ++i)
        if (st.cells.body[i] == static_cast<std::int32_t>(coupling::CellBody::Layer) && st.cells.layer[i] == k)
          v.push_back(st.cells.initial_packing[i]);
      fresh.push_back(v);
    }
  } probe;
  coupling::BuildState st = build.initial_state();
  build.run(st, probe);
  ASSERT_EQ(probe.fresh.size(), 2u);
  // Layer 2 is the scene run with granular.insert.seed = 3 + 1, bitwise; it differs from layer 1.
  const coupling::DemLayer seed4 = coupling::run_dem_layer(
      app::load_dem_scene(kDemScene, {"granular.insert.seed=4"}).values, kCases, case_region());
  ASSERT_EQ(probe.fresh[1].size(), 10u);
  for (std::size_t b = 0; b < 10; ++b) EXPECT_EQ(probe.fresh[1][b], seed4.packing[b]) << "bin " << b;
  double diff = 0.0;
  for (std::size_t b = 0; b < 10; ++b) diff = std::max(diff, std::abs(probe.fresh[1][b] - probe.fresh[0][b]));
  EXPECT_GT(diff, 1e-4);
}

// Builds that share a DEM layer cache run a DEM scene once per printing region (`rerun = "once"`): a sweep
// validates and then runs each point, and a lamp sweep's points share their DEM scene. The reused layer is
// bitwise the fresh run's; a different region is a new run; a build with its own cache runs its own.
TEST(DemDeposition, OneDemRunServesEveryBuildOfTheSameSceneAndRegion) {
  const auto s = app::load_scene(kBuildScene, app::with_absolute_deposition_paths(kBuildScene, {}));
  const auto cache = std::make_shared<coupling::DemLayerCache>();
  const auto ctx = context_of(s, cache);
  const coupling::FreshLayer a = deposition_of(ctx)->deposit(coupling::BuildState{}, 1);
  EXPECT_EQ(cache->runs(), 1);
  const coupling::FreshLayer b = deposition_of(ctx)->deposit(coupling::BuildState{}, 1);
  EXPECT_EQ(cache->runs(), 1) << "the second build reuses the first's layer";
  ASSERT_EQ(a.packing_profile.size(), 10u);
  ASSERT_EQ(b.packing_profile.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(a.packing_profile[i], b.packing_profile[i]) << "cell " << i;
  // The layer itself, against a direct run of the scene (not through the cache).
  const coupling::DemLayer direct = coupling::run_dem_layer(app::load_dem_scene(kDemScene).values, kCases, case_region());
  ASSERT_EQ(direct.packing.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(a.packing_profile[i], direct.packing[i]) << "cell " << i;

  const auto lower = app::load_scene(kBuildScene, app::with_absolute_deposition_paths(kBuildScene, {"deposition.region_height=0.005"}));
  (void)deposition_of(context_of(lower, cache))->deposit(coupling::BuildState{}, 1);
  EXPECT_EQ(cache->runs(), 2) << "another region is another run";
  const auto own = std::make_shared<coupling::DemLayerCache>();
  (void)deposition_of(context_of(s, own))->deposit(coupling::BuildState{}, 1);
  EXPECT_EQ(own->runs(), 1) << "a build with a cache of its own does not see another's layers";
}

// With `rerun = "every_layer"` only a layer's own DEM run shows whether its seed fills every bin: layer 1 is
// checked before anything is written, a later layer when the build reaches it. Such a layer stops `sinter run`
// as an input error (exit 2) that names the layer, its seed, the bin and the key to change, and says what the
// run keeps: the layers before it in checkpoint.h5, no summary.json. The DEM layers come from a stored-layer
// input here (the app's store does the same on resume), so no DEM runs.
TEST(DemDeposition, ALaterLayerWhoseSeedLeavesABinEmptyStopsTheRunAsAnInputErrorNamingIt) {
  struct StoredLayers final : coupling::DepositionInput {
    app::AppDepositionInput files;
    coupling::DemLayer full, holed;
    coupling::ParameterValues load_dem_scene(const fs::path& path, const std::vector<std::string>& ov) const override {
      return files.load_dem_scene(path, ov);
    }
    coupling::DemLibrary load_library(const fs::path& path) const override { return files.load_library(path); }
    std::optional<coupling::DemLayer> stored_dem_layer(const std::string& key) const override {
      if (key.ends_with("|layer 1")) return full;
      if (key.ends_with("|layer 2")) return holed;
      return std::nullopt;
    }
  } input;
  coupling::DemLayer& f = input.full;
  f.region = case_region();
  f.packing.assign(10, 0.55);
  f.particles.assign(10, 30);
  f.used.assign(10, 20);
  f.local_mean.assign(10, 0.56);
  f.local_std.assign(10, 0.05);
  f.coverage.assign(10, 1.0);
  f.region_volume = std::numbers::pi * 0.0085 * 0.0085 * 0.006;
  f.solid_volume = 0.55 * f.region_volume;
  f.region_particles = 300;
  input.holed = f;
  input.holed.packing[9] = 0.0;  // the region's top bin: the bed of seed 4 stops below it
  input.holed.particles[9] = input.holed.used[9] = 0;
  input.holed.region_particles = 270;

  const fs::path out = temp_dir("holed_layer");
  app::RunOptions o;
  o.scene = kBuildScene;
  o.out = out;
  o.overrides = {"build.layers=2", "deposition.rerun=\"every_layer\""};
  o.quiet = true;
  o.deposition_input = &input;
  std::string message;
  try {
    app::run_command(o);
  } catch (const app::InputError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "the run did not stop";
  for (const char* part : {"layer 2 of 2", "granular.insert.seed = 4", "bin 10 of the printing region has packing 0",
                           "lower deposition.region_height", "layers 1 to 1 are kept in", "no summary.json"})
    EXPECT_NE(message.find(part), std::string::npos) << "missing '" << part << "' in: " << message;
  std::printf("%s\n", message.c_str());
  EXPECT_TRUE(fs::exists(out / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}
