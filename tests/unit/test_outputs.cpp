// Checkpoints restore the build state bit for bit; outputs carry units.
#include <gtest/gtest.h>

#include <filesystem>

#include "outputs.hpp"
#include "scene_loader.hpp"
#include "sinter/coupling/build.hpp"

using namespace sinter;
namespace fs = std::filesystem;

TEST(Checkpoint, RoundTripIsBitwise) {
  const auto scene = app::load_scene(fs::path(SINTER_SOURCE_DIR) / "cases/paper_ss_ground.toml",
                                     {"build.layers=2", "build.cells_per_layer=4", "apparatus.window.cells=8"});
  coupling::Build build(scene.scene, scene.materials);
  auto s = build.initial_state();
  coupling::BuildObserver none;
  build.run(s, none);
  const fs::path p = fs::temp_directory_path() / "sinter_checkpoint_test.h5";
  app::write_checkpoint(p, s, scene.hash, 1.5);
  double wall = 0.0;
  const auto r = app::read_checkpoint(p, scene.hash, &wall);
  EXPECT_EQ(wall, 1.5);
  EXPECT_EQ(r.layers_done, s.layers_done);
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.cells.temperature, s.cells.temperature);
  EXPECT_EQ(r.cells.packing, s.cells.packing);
  EXPECT_EQ(r.cells.tau, s.cells.tau);
  EXPECT_EQ(r.cells.thickness, s.cells.thickness);
  EXPECT_EQ(r.cells.body, s.cells.body);
  ASSERT_EQ(r.layers.size(), s.layers.size());
  EXPECT_EQ(r.layers[1].density_mean, s.layers[1].density_mean);
  EXPECT_EQ(r.layers[1].energy_residual, s.layers[1].energy_residual);
  ASSERT_EQ(r.timeseries.size(), s.timeseries.size());
  EXPECT_EQ(r.timeseries.back().stage, s.timeseries.back().stage);
  EXPECT_EQ(r.timeseries[5].max_temperature, s.timeseries[5].max_temperature);
  EXPECT_THROW(app::read_checkpoint(p, "0000000000000000", nullptr), std::runtime_error);
  fs::remove(p);
}

TEST(Timeseries, HeaderCarriesUnits) {
  coupling::BuildState s;
  const std::string csv = app::timeseries_csv(s);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time[s],layer[-],stage[-],lamp_power[W],T_window_outer[K],T_window_inner[K],T_fresh_layer[K],T_max[K],"
            "density_mean[-]");
}
