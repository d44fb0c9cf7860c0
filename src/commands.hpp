#pragma once
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace sinter::coupling {
class DepositionInput;
}

namespace sinter::app {

struct RunOptions {
  std::filesystem::path scene;
  std::filesystem::path out;
  std::vector<std::string> overrides;
  bool resume = false;
  bool previous_checkpoint = false;  // --resume from the checkpoint before the last (the last is damaged)
  bool quiet = false;
  double warn_memory = 4e9;  // bytes: sinter run warns when its estimate needs more (--warn-memory)
  double warn_disk = 10e9;   // bytes: the same for its outputs (--warn-disk)
  double checkpoint_share = 0.1;  // sinter run: the largest share of the wall time checkpoints take (--checkpoint-share)
  std::filesystem::path branch_from;  // sinter dem --from RUN: start from RUN's checkpoint
  std::filesystem::path export_walls;  // sinter dem --export-walls DIR: write the mesh walls as STL and exit
  // sinter run: the files the deposition models read; null: the program's own (files on disk, the run's
  // DEM layer store). Tests hand in their own.
  const coupling::DepositionInput* deposition_input = nullptr;
};

struct SweepOptions {
  std::filesystem::path scene;
  std::filesystem::path out;
  std::vector<std::string> overrides;
  std::vector<std::string> vary;  // key=start:stop:count or key=v1,v2,...
  unsigned jobs = 0;              // 0 = hardware threads
  bool quiet = false;
};

struct AnalyzeOptions {
  std::filesystem::path snapshot;   // particles CSV or HDF5 snapshot
  std::filesystem::path out;        // optional: analysis.json, rings.csv, local_packing.csv
  double diameter = 0.0;            // m; 0 = mean particle diameter
  std::string box;                  // xmin,xmax,ymin,ymax,zmin,zmax; empty = particles' extent
  std::string center;               // cx,cy of the region and rings; empty = box centre
  double cylinder = 0.0;            // m, radius of a z-cylinder wall about the centre; 0 = none
  double bottom = std::numeric_limits<double>::quiet_NaN();  // m, region's bottom; NaN = box bottom
  double region_radius = 15.0, region_height = 5.0, ring_width = 2.0, ring_max = 20.0;  // in diameters
  bool keep_wall_cells = false;
  double max_reach = 3.0;  // radii; 0 = keep open cells
  bool keep_layer_cells = false;  // keep cells bounded only by the bottom and the platform
  std::string platform;    // radius,z of the inner cylinder's platform (a voro++ wall about the centre); empty = none
};

struct XctOptions {
  std::filesystem::path input;  // particle snapshot or voxel image (HDF5)
  std::filesystem::path out;
  double voxel = 8e-6;          // m
  double psf = 0.8;             // voxels, Gaussian PSF sigma
  double noise = 15.0;          // grey levels, Gaussian noise sigma
  std::string threshold = "intermodes";
  std::uint64_t seed = 1;
  std::string box;              // xmin,xmax,ymin,ymax,zmin,zmax; empty = the particles' extent
  int subsamples = 8;
  unsigned threads = 0;         // 0 = hardware threads
};

struct LibraryOptions {
  std::filesystem::path scene;  // library scene (TOML, [library])
  std::filesystem::path out;    // HDF5 file
  bool quiet = false;
};

// Each returns the process exit status: 0 success, 2 bad input, 1 failure.
int run_command(const RunOptions& o);
int check_command(const std::filesystem::path& scene, const std::vector<std::string>& overrides);
int sweep_command(const SweepOptions& o);
int dem_command(const RunOptions& o);
int analyze_command(const AnalyzeOptions& o);
int deposition_library_command(const LibraryOptions& o);
int xct_command(const XctOptions& o);
// A deposition library scene: a top-level [library] table. `check` plans it and builds each of its DEM runs.
bool is_library_scene(const std::filesystem::path& path);
int check_library_scene(const std::filesystem::path& scene);

}  // namespace sinter::app
