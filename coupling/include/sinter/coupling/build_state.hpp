#pragma once
// Everything a layer-by-layer build carries from one layer to the next. A
// checkpoint is exactly this struct, so a resumed build continues bit for bit.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "sinter/coupling/column_state.hpp"

namespace sinter::coupling {

enum class CellBody : std::int32_t { Window = 0, Substrate = 1, Layer = 2 };

// Structure of arrays over the column's cells, ordered from the lamp side
// (window outer face) up to the platform. Fresh layers are inserted right
// above the window, so the part grows downward, as in the printer.
struct ColumnCells {
  std::vector<double> thickness;        // m
  std::vector<std::int32_t> body;       // CellBody
  std::vector<std::int32_t> layer;      // layer index (1-based), 0 for window/substrate
  std::vector<double> initial_packing;  // solid fraction when the cell was compressed
  std::vector<double> packing;          // current solid fraction (relative density)
  std::vector<double> tau;              // sintering clock, dimensionless
  std::vector<double> neck_ratio;       // x/a
  std::vector<double> temperature;      // K
  std::vector<double> peak_temperature; // K, highest temperature the cell has seen
  // Fraction of the cell's solid (as compressed) lost to thermal degradation, 0..1. The sintering skeleton's
  // density is packing / (1 - degraded): sintering densifies the skeleton, the lost solid stays lost.
  std::vector<double> degraded;

  std::size_t size() const { return thickness.size(); }
  void insert_cells(std::size_t at, std::size_t n);
  void resize(std::size_t n);
};

// The fresh layer as deposited (before compression), per cell from the window side up
// (build.cells_per_layer cells of thickness_deposited / n each). `packing` is always
// filled (uniform deposition: every cell at packing_deposited); the statistics come
// with a particle deposition (dem, library: FreshLayer::cell_stats) and are empty otherwise.
struct DepositedProfile {
  std::vector<double> packing;            // solid fraction per cell
  std::vector<std::int64_t> particles;    // particle centres in the cell's DEM bin
  std::vector<std::int64_t> used;         // of those, with a Voronoi cell off the walls
  std::vector<double> local_mean;         // mean local packing V_i / vol(C_i) of the used particles
  std::vector<double> local_std;          // its standard deviation
  std::vector<double> coverage;           // tessellated volume / bin volume
  bool has_stats() const { return !particles.empty(); }
  bool operator==(const DepositedProfile&) const = default;
};

struct LayerResult {
  int index = 0;                        // 1-based
  double density_mean = 0.0;            // solid fraction, thickness-weighted over the layer
  double density_std = 0.0;
  double packing_deposited = 0.0;
  double packing_compressed = 0.0;
  double thickness_deposited = 0.0;     // m, the fresh layer before compression
  DepositedProfile deposited;           // the fresh layer's per-cell packing and statistics
  double escaped_solid_fraction = 0.0;  // of the deposited solid, pushed out laterally
  double compaction_pressure = 0.0;     // Pa, the bed's pressure at the end of the compression (0: not modelled)
  double max_temperature = 0.0;         // K, powder, during this layer's exposure
  double max_window_temperature = 0.0;  // K
  double max_cell_temperature = 0.0;    // K, the hottest powder cell the heat solver resolved (fv3d: the 3-D
                                        // peak; column1d: max_temperature), during this layer's exposure
  double sintered_depth = 0.0;          // m, from the window, where density rose by > 0.01
  double heated_depth = 0.0;            // m, from the window, heated past the powder's sintering temperature
  double overheated_thickness = 0.0;    // m of this layer whose peak temperature exceeds the degradation limit
  double degraded_mass_fraction = 0.0;  // of the layer's solid as compressed, lost to thermal degradation so far
  double sintering_shrinkage = 0.0;     // m, how much the whole stack shrank in this exposure: the platform's
                                        // travel under load, the gap left under a fixed platform
  double applied_pressure = 0.0;        // Pa, largest pressure the platform applied in this exposure
  double absorbed_powder = 0.0;         // J/m^2
  double absorbed_window = 0.0;         // J/m^2
  double boundary_losses = 0.0;         // J/m^2
  double stored_heat_change = 0.0;      // J/m^2
  double lamp_incident = 0.0;           // J/m^2 of lamp radiation reaching the window's outer face
  double lamp_reflected = 0.0;          // J/m^2 reflected at the window's faces and by the powder
  double lamp_transmitted = 0.0;        // J/m^2 passing the powder unabsorbed (to the part and platform)
  double energy_residual = 0.0;         // relative: (absorbed - stored - losses) / absorbed
  double part_height = 0.0;             // m, printed layers only, after this layer
  long solver_steps = 0;
};

// LayerResult's scalars as one table (name, member, unit), in summary.json's order: summary.json's layers[],
// layers.csv and the checkpoint's /layers group are written from it and the checkpoint is read back through it,
// so a new result is one member and one row here.
struct LayerField {
  const char* name;
  std::variant<int LayerResult::*, long LayerResult::*, double LayerResult::*> member;
  const char* unit;
  bool in_every_checkpoint = true;  // false: checkpoints of earlier versions lack it (read as 0)
};
const std::vector<LayerField>& layer_fields();
double layer_value(const LayerResult& layer, const LayerField& field);
void set_layer_value(LayerResult& layer, const LayerField& field, double value);

struct TimeseriesRow {
  double time = 0.0;                    // s
  int layer = 0;
  std::string stage;
  double lamp_power = 0.0;              // W (electrical, as set)
  double window_outer_temperature = 0.0;  // K
  double window_inner_temperature = 0.0;  // K, face under the powder
  double fresh_layer_temperature = 0.0;   // K, mean over the fresh layer
  double max_temperature = 0.0;           // K, powder
  double density_mean = 0.0;              // part, printed layers
};

struct BuildState {
  int layers_done = 0;
  double time = 0.0;                    // s
  double platform_position = 0.0;       // m above the window's inner face
  ColumnCells cells;
  std::vector<LayerResult> layers;
  std::vector<TimeseriesRow> timeseries;
  double max_temperature = 0.0;
  long solver_steps = 0, solver_rhs_evals = 0, solver_newton_iters = 0, solver_failures = 0;
  long solver_linear_iters = 0;  // Krylov iterations (fv3d); 0 for direct (banded) solves
  long solver_jacobian_evals = 0, solver_linear_setups = 0;  // factorisations (band) or PC setups (KSP)
  std::string solver_linear_solver;  // of the last thermal cycle run by this process ("" before one)
  ColumnState column;  // the particle column ([column] fidelity = "particles"); empty otherwise
};

// Thickness-weighted mean and standard deviation of packing over the cells
// whose body is Layer and whose layer index is in [first, last].
struct DensityStats { double mean = 0.0, std = 0.0, thickness = 0.0; };
DensityStats density_stats(const ColumnCells& cells, int first_layer, int last_layer);
// density_stats(cells, l, l) of every layer l = 1..layers in one pass over the cells (entry l - 1), bit for bit.
std::vector<DensityStats> layer_density_stats(const ColumnCells& cells, int layers);

}  // namespace sinter::coupling
