#pragma once
// What a particle-scale build ([column] fidelity = "particles") leaves beside the layer cells' outputs:
// column.h5 (spheres, layers, temperatures, necks; readable by sinter xct as it is) with column.xdmf for
// ParaView, column_layers.csv, summary.json's "column", and per-layer snapshots.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "sinter/coupling/particle_column.hpp"

namespace sinter::app {

nlohmann::ordered_json column_summary(const coupling::ParticleColumn& column);
std::string column_layers_csv(const coupling::ParticleColumn& column);
void write_column_outputs(const std::filesystem::path& dir, const coupling::ParticleColumn& column);
// A snapshot of the column after a layer ([column] snapshot_every): column_snapshots/layer_NNNN.h5, read by
// sinter xct as column.h5 is, and column_snapshots.xdmf, the time series of every snapshot in the directory.
inline constexpr const char* kColumnSnapshotDir = "column_snapshots";
void write_column_snapshot(const std::filesystem::path& dir, const coupling::ColumnState& state, double width);

}  // namespace sinter::app
