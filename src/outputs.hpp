#pragma once
// The files a run leaves in its output directory, each written atomically:
// summary.json, timeseries.csv, fields.h5 (+ fields.xdmf for ParaView) and
// checkpoint.h5 (the full build state at the last completed layer).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene_loader.hpp"
#include "sinter/coupling/build.hpp"
#include "sinter/coupling/build_state.hpp"
#include "sinter/coupling/checkpoint_file.hpp"

namespace sinter::app {

struct RunInfo {
  std::string scene_name;
  std::string hypothesis, fitted;  // scene.hypothesis, scene.fitted
  std::string scene_hash;
  double wall_seconds = 0.0;
  double printing_area = 0.0;  // m^2
  bool resumed = false;
  double degradation_temperature = 0.0;  // K, over-heating threshold of the powder (0: none)
  long dem_layers_computed = 0;  // DEM depositions run by this process (deposition.model = "dem")
  long dem_layers_reused = 0;    // taken from dem_layers.h5 on resume instead
  coupling::RunEstimate estimate;  // what the run was estimated to need before it started
  nlohmann::ordered_json column;   // the particle column's record (column_outputs.hpp); null: none
};

std::string summary_json(const coupling::BuildState& state, const RunInfo& info);
std::string timeseries_csv(const coupling::BuildState& state);
// A warning when a layer's powder went above the degradation temperature (empty otherwise): printed at the
// end of the run and kept in summary.json's "overheating".
std::string overheating_warning(const coupling::BuildState& state, double degradation_temperature);
// One row per finished layer, a column per coupling::layer_fields() entry (units in the header).
std::string layers_csv(const coupling::BuildState& state);
void write_fields(const std::filesystem::path& dir, const coupling::BuildState& state,
                  double degradation_temperature);
// `files`: the scene's input files (LoadedScene::input_files), stored with their hashes so that
// read_checkpoint can name the one that changed.
// The build checkpoint's kind and schema (coupling/checkpoint_file.hpp), and a description of one for messages
// ("layers 1 to 4").
const coupling::CheckpointSchema& build_checkpoint_schema();
std::string describe_build_checkpoint(const std::filesystem::path& path);
// The directory beside checkpoint.h5 that holds its timeseries segments (outputs.cpp), and the CRC-32 of those
// written so far: a run passes the same object to every write_checkpoint (and fills it from read_checkpoint on a
// resume), so each segment is written once. Without it every segment is written again.
inline constexpr const char* kSegmentDir = "checkpoint.segments";
struct CheckpointSegments {
  std::vector<std::uint32_t> crc;
};
void write_checkpoint(const std::filesystem::path& path, const coupling::BuildState& state, const std::string& hash,
                      double wall_seconds, const std::vector<InputFile>& files = {},
                      CheckpointSegments* segments = nullptr);
// Throws InputError if the checkpoint belongs to another scene, naming the input file whose
// content changed when that is the difference, and coupling::CheckpointRefused when it cannot be read or its
// contents are not a state a build can continue (lengths, codes, indices, finite values). It does not check
// the file's checksum: coupling::checkpoint_to_resume does, before.
coupling::BuildState read_checkpoint(const std::filesystem::path& path, const std::string& expected_hash,
                                     double* wall_seconds, const std::vector<InputFile>& files = {},
                                     CheckpointSegments* segments = nullptr);

}  // namespace sinter::app
