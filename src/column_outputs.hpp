#pragma once
// What a particle-scale build ([column] fidelity = "particles") leaves beside the layer cells' outputs:
// column.h5 (spheres, layers, temperatures, necks; readable by sinter xct as it is) with column.xdmf for
// ParaView, column_layers.csv, and summary.json's "column".
#include <filesystem>
#include <nlohmann/json.hpp>

#include "sinter/coupling/particle_column.hpp"

namespace sinter::app {

nlohmann::ordered_json column_summary(const coupling::ParticleColumn& column);
std::string column_layers_csv(const coupling::ParticleColumn& column);
void write_column_outputs(const std::filesystem::path& dir, const coupling::ParticleColumn& column);

}  // namespace sinter::app
