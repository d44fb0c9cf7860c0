#include "sinter/coupling/build.hpp"

#include "sinter/coupling/dem_layer.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sinter/coupling/particle_column.hpp"
#include "sinter/coupling/registry.hpp"

namespace sinter::coupling {

namespace {
constexpr auto kWindow = static_cast<std::int32_t>(CellBody::Window);
constexpr auto kSubstrate = static_cast<std::int32_t>(CellBody::Substrate);
constexpr auto kLayer = static_cast<std::int32_t>(CellBody::Layer);

std::size_t window_cells(const ColumnCells& c) {
  std::size_t n = 0;
  while (n < c.size() && c.body[n] == kWindow) ++n;
  return n;
}

template <class Model>
std::unique_ptr<Model> make_stage(const Registry<Model>& reg, const std::string& table, const BuildContext& ctx) {
  const ParameterView p(ctx.scene, table);
  return reg.get(p.text("model")).make(p, ctx);
}
}  // namespace

double apply_thermal_degradation(ColumnCells& c, const TemperatureHistory& history,
                                 const sintering::ThermalDegradation& law, std::vector<double>& exposure,
                                 const std::vector<double>* peaks) {
  if (!law.active() || history.times.size() < 2) return 0.0;
  // The law's integral of k dt per history column (a group of deep cells shares its column's temperatures),
  // sample by sample in the history's memory order.
  // A column whose hottest sample cannot count over the whole history is skipped up front (most of a deep
  // part): integral() would skip each of its steps anyway, so the result is the same, without an exp each.
  const std::size_t columns = history.columns();
  std::vector<double> own;
  if (!peaks) own = history.column_peaks();
  const std::vector<double>& hottest = peaks ? *peaks : own;
  const double duration = history.times.back() - history.times.front();
  std::vector<std::size_t> hot;
  for (std::size_t j = 0; j < columns; ++j)
    if (!law.negligible(hottest[j], duration)) hot.push_back(j);
  // Each sample's rate is computed once, from the one before where they are close, and shared by the two
  // steps it bounds.
  exposure.assign(columns, 0.0);
  std::vector<double> k_prev(hot.size()), k_next(hot.size());
  if (!hot.empty())
    for (std::size_t h = 0; h < hot.size(); ++h) k_prev[h] = law.rate_constant(history.row(0)[hot[h]]);
  for (std::size_t k = 0; k + 1 < history.times.size() && !hot.empty(); ++k) {
    const auto a = history.row(k), b = history.row(k + 1);
    const double dt = history.times[k + 1] - history.times[k];
    for (std::size_t h = 0; h < hot.size(); ++h) {
      const std::size_t j = hot[h];
      // Exactly every 256 samples, so the chained rates' rounding cannot build up over a long history.
      k_next[h] = (k & 255) == 255 ? law.rate_constant(b[j]) : law.rate_constant_after(k_prev[h], a[j], b[j]);
      exposure[j] += law.integral(a[j], b[j], dt, k_prev[h], k_next[h]);
    }
    std::swap(k_prev, k_next);
  }
  double lost = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.body[i] != kLayer) continue;
    const double K = exposure[history.column(i)];
    if (!(K > 0.0)) continue;
    const double w0 = c.degraded[i];
    const double w1 = std::min(law.degraded(w0, K), 1.0 - kMinRemainingSolid);
    if (!(w1 > w0)) continue;
    const double before = c.thickness[i] * c.packing[i];
    c.packing[i] *= (1.0 - w1) / (1.0 - w0);  // the thickness stays: the gas leaves, the pores grow
    c.degraded[i] = w1;
    lost += before - c.thickness[i] * c.packing[i];
  }
  return lost;
}

std::vector<double> layer_degraded_fractions(const ColumnCells& c, int layers) {
  std::vector<double> lost(static_cast<std::size_t>(std::max(0, layers)), 0.0), solid(lost.size(), 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.body[i] != kLayer || c.layer[i] < 1 || c.layer[i] > layers) continue;
    const auto l = static_cast<std::size_t>(c.layer[i] - 1);
    const double compressed = c.thickness[i] * c.packing[i] / (1.0 - c.degraded[i]);
    solid[l] += compressed;
    lost[l] += compressed * c.degraded[i];
  }
  for (std::size_t l = 0; l < lost.size(); ++l) lost[l] = solid[l] > 0.0 ? lost[l] / solid[l] : 0.0;
  return lost;
}

Build::Build(ParameterValues scene, ParameterValues materials, BuildInputs inputs, bool validate_only) {
  ctx_.validate_only = validate_only;
  ctx_.inputs = std::move(inputs);
  if (!ctx_.inputs.dem_layers) ctx_.inputs.dem_layers = std::make_shared<DemLayerCache>();
  ctx_.scene = std::move(scene);
  ctx_.materials = make_material_library(materials);
  const ParameterView s(ctx_.scene, "");
  const std::string kind = s.text("powder.kind");
  auto pk = ctx_.materials.powders.find(kind);
  if (pk == ctx_.materials.powders.end())
    throw std::invalid_argument("powder.kind: '" + kind + "' is not in the materials file");
  ctx_.powder = pk->second;
  ctx_.powder_solid = &ctx_.materials.solids.at(ctx_.powder.material);
  auto ps = ctx_.materials.sintering.find(ctx_.powder.material);
  ctx_.powder_sintering = ps == ctx_.materials.sintering.end() ? nullptr : &ps->second;
  if (ctx_.powder_sintering && ctx_.powder_sintering->degradation.pre_exponential > 0.0)
    degradation_ = std::make_unique<sintering::ThermalDegradation>(ctx_.powder_sintering->degradation);
  if (!ctx_.materials.solids.count(s.text("apparatus.window.material")))
    throw std::invalid_argument("apparatus.window.material: not a solid in the materials file");

  layers_ = static_cast<int>(s.integer("build.layers"));
  cells_per_layer_ = static_cast<int>(s.integer("build.cells_per_layer"));
  const double d = s.number("apparatus.printing_diameter");
  printing_area_ = std::numbers::pi * d * d / 4.0;
  output_interval_ = s.number("output.interval");

  deposition_ = make_stage(deposition_registry(), "deposition", ctx_);
  compression_ = make_stage(compression_registry(), "compression", ctx_);
  thermal_ = make_stage(thermal_registry(), "thermal", ctx_);
  sintering_ = make_stage(sintering_registry(), "sintering", ctx_);
  rise_ = make_stage(rise_registry(), "rise", ctx_);
  if (s.text("column.fidelity") == "particles") {
    if (!ctx_.powder_sintering)
      throw std::invalid_argument("column.fidelity: the powder's material has no sintering data for its necks");
    auto key = [&](const char* k) {
      const Value* v = ctx_.scene.find(k);
      if (!v || !std::holds_alternative<double>(*v))
        throw std::invalid_argument(std::string("column.fidelity: the particle column takes its rise and descent from ") +
                                    k + ", which this scene's models do not have");
      return std::get<double>(*v);
    };
    const ParameterView c(ctx_.scene, "column");
    ParticleColumnSettings cs;
    cs.width = c.number("width");
    cs.radius = 0.5 * ctx_.powder.diameter;
    cs.rise = key("deposition.thickness");
    cs.descent = key("compression.descent");
    cs.fill_packing = c.number("fill_packing");
    cs.gravity = -9.81 * c.number("g_level");
    cs.initial_temperature = s.number("build.initial_temperature");
    cs.density = ctx_.powder_solid->density;
    cs.youngs_modulus = c.number("youngs_modulus");
    cs.poisson = c.number("poisson");
    cs.restitution = c.number("restitution");
    cs.friction = c.number("friction");
    cs.rolling_friction = c.number("rolling_friction");
    cs.cohesion_energy_density = c.number("cohesion_energy_density");
    cs.dt = c.number("dt");
    cs.settle_time = c.number("settle_time");
    cs.compression_speed = c.number("compression_speed");
    cs.relax_time = c.number("relax_time");
    cs.threads = static_cast<int>(c.integer("threads"));
    cs.seed = static_cast<std::uint64_t>(c.integer("seed"));
    cs.tangential_ratio = c.number("tangential_ratio");
    cs.max_approach_step = c.number("max_approach_step");
    cs.viscosity_contrast = c.number("viscosity_contrast");
    cs.hold_pressure = c.number("hold_pressure");
    cs.degradation = ctx_.powder_sintering->degradation;
    cs.max_degraded_fraction = c.number("max_degraded_fraction");
    cs.network_strain_limit = c.number("network_strain_limit");
    column_two_way_ = c.text("coupling") == "two_way";
    column_sinter_interval_ = c.number("sinter_interval");
    column_snapshot_every_ = static_cast<int>(c.integer("snapshot_every"));
    thermal_->set_probe(c.number("position_x"), c.number("position_y"));  // fv3d: the column's own lateral cell
    column_ = std::make_unique<ParticleColumn>(cs, sintering::make_neck_contact_law(c.text("contact_law")),
                                               ctx_.powder_sintering->viscosity,
                                               ctx_.powder_sintering->surface_tension);
  }
  // Dry-run the first two stages so inconsistent geometry (a descent larger
  // than the deposited layer) is refused before any output is written.
  compression_->compress(deposition_->deposit(initial_state(), 1));
  estimate_ = estimate_run();
  if (column_sinter_interval_ > 0.0 && !(thermal_->cycle_time() / column_sinter_interval_ <= 1e7))
    throw std::invalid_argument(fmt::format(
        "column.sinter_interval: {:.6g} s samples the {:.6g} s cycle more than 1e7 times: raise it (0: the thermal "
        "stage's history_interval, {:.6g} s)", column_sinter_interval_, thermal_->cycle_time(),
        thermal_->history_interval()));
}

RunEstimate Build::estimate_run() const {
  RunEstimate e;
  e.layers = layers_;
  const double cycle = thermal_->cycle_time(), dt = thermal_->history_interval();
  e.samples_per_layer = std::ceil(cycle / dt) + 2.0;
  e.cells = static_cast<double>(initial_state().cells.size()) + static_cast<double>(layers_) * cells_per_layer_;
  e.timeseries_rows = static_cast<double>(layers_) * (std::ceil(cycle / output_interval_) + 8.0);
  // The history (and the sintering stage's per-cell copy of one column of it), the cells' 10 columns, and a
  // timeseries row (8 numbers and its stage name).
  const double history = e.samples_per_layer * (e.cells + 3.0) * 8.0;
  e.memory_bytes = history + e.cells * 10.0 * 8.0 + e.timeseries_rows * 104.0;
  // timeseries.csv (about 140 characters a row), two checkpoints (cells, layers and the timeseries rows after
  // the last sealed segment), the segments (4,096 rows each, written once) and fields.h5.
  const double sealed_rows = std::floor(e.timeseries_rows / 4096.0) * 4096.0;
  const double checkpoint =
      e.cells * 10.0 * 8.0 + (e.timeseries_rows - sealed_rows) * 9.0 * 8.0 + layers_ * 40.0 * 8.0 + 20e3;
  e.disk_bytes = e.timeseries_rows * 140.0 + sealed_rows * 9.0 * 8.0 + 2.0 * checkpoint + e.cells * 6.0 * 8.0 + 20e3;
  // What cannot run is refused here, with the keys that set it.
  const double ram = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
  if (!std::isfinite(e.samples_per_layer) || e.samples_per_layer > 1e12 || !(e.memory_bytes < ram))
    throw std::invalid_argument(fmt::format(
        "thermal.history_interval: a layer's cycle of {:.6g} s sampled every {:.6g} s keeps {:.3g} temperature samples "
        "of {:.0f} cells, about {:.3g} GB, more than this machine's {:.3g} GB of memory: raise "
        "thermal.history_interval or shorten the cycle (thermal.sintering_time, thermal.cooling_time)",
        cycle, dt, e.samples_per_layer, e.cells, e.memory_bytes / 1e9, ram / 1e9));
  if (!std::isfinite(e.timeseries_rows) || e.timeseries_rows * 104.0 > ram)
    throw std::invalid_argument(fmt::format(
        "output.interval: {:.3g} timeseries rows over {} layers need more than this machine's {:.3g} GB of memory: "
        "raise output.interval", e.timeseries_rows, layers_, ram / 1e9));
  return e;
}

bool Build::checks_need_run() const { return ctx_.validate_only && deposition_->deposits_only_when_run(); }

Build::~Build() = default;

void Build::column_density_to_cells(BuildState& state) const {
  ColumnCells& c = state.cells;
  double z = 0.0;
  for (std::size_t i = window_cells(c); i < c.size() && c.body[i] == kLayer; ++i) {
    // A cell's packing is the spheres' volume in its slab (less what thermal degradation took from them). A slab
    // the spheres have left (the gap a shrinking layer opens at the window) is air to the heat solver, which
    // needs a packing > 0: 1e-6. The pairwise law past its early stage can put more than 1 in a slab: 1.
    c.packing[i] = std::clamp(column_->solid_fraction_in_slab(z, z + c.thickness[i]), 1e-6, 1.0);
    z += c.thickness[i];
  }
}

BuildState Build::initial_state() const {
  const ParameterView s(ctx_.scene, "");
  BuildState st;
  const double T0 = s.number("build.initial_temperature");
  const auto nw = static_cast<std::size_t>(s.integer("apparatus.window.cells"));
  const auto ns = static_cast<std::size_t>(s.integer("apparatus.substrate.cells"));
  const double W = s.number("apparatus.window.thickness"), g = s.number("apparatus.window.grading");
  const double hs = s.number("apparatus.substrate.thickness"), rho_s = s.number("apparatus.substrate.density");
  ColumnCells& c = st.cells;
  c.resize(nw + ns);
  // Geometric grading, finest next to the powder (index nw-1) where gradients are steepest.
  double sum = 0.0;
  for (std::size_t i = 0; i < nw; ++i) sum += std::pow(g, static_cast<double>(nw - 1 - i));
  for (std::size_t i = 0; i < nw; ++i) {
    c.thickness[i] = W * std::pow(g, static_cast<double>(nw - 1 - i)) / sum;
    c.body[i] = kWindow;
    c.initial_packing[i] = c.packing[i] = 1.0;
  }
  for (std::size_t i = nw; i < nw + ns; ++i) {
    c.thickness[i] = hs / static_cast<double>(ns);
    c.body[i] = kSubstrate;
    c.initial_packing[i] = c.packing[i] = rho_s;
  }
  for (std::size_t i = 0; i < c.size(); ++i) c.temperature[i] = c.peak_temperature[i] = T0;
  st.platform_position = hs;
  return st;
}

void Build::record(BuildState& state, const char* stage, double lamp_power, int layer) const {
  record(state, stage, lamp_power, layer, state.time, state.cells.temperature, nullptr,
         density_stats(state.cells, 1, std::max(1, layer)).mean);
}

void Build::record(BuildState& state, const char* stage, double lamp_power, int layer, double time,
                   std::span<const double> T, const TemperatureHistory* layout, double density_mean) const {
  const ColumnCells& c = state.cells;
  const std::size_t nw = window_cells(c);
  const bool grouped = layout && !layout->group_first.empty();
  const auto at = [&](std::size_t i) { return grouped ? T[layout->column(i)] : T[i]; };
  TimeseriesRow r;
  r.time = time;
  r.layer = layer;
  r.stage = stage;
  r.lamp_power = lamp_power;
  r.window_outer_temperature = nw ? at(0) : 0.0;
  r.window_inner_temperature = nw ? at(nw - 1) : 0.0;
  // The hottest powder: over the columns past the window (a group shares one temperature).
  double tmax = 0.0;
  if (grouped) {
    for (std::size_t k = 0; k + 1 < layout->group_first.size(); ++k)
      if (layout->group_first[k] >= nw) tmax = std::max(tmax, T[k]);
  } else {
    for (std::size_t i = nw; i < c.size(); ++i) tmax = std::max(tmax, T[i]);
  }
  // The fresh layer: its cells follow the window (Build::run_layer inserts them there).
  double w = 0.0, m = 0.0;
  for (std::size_t i = nw; i < c.size() && c.body[i] == kLayer && c.layer[i] == layer; ++i) {
    w += c.thickness[i];
    m += c.thickness[i] * at(i);
  }
  r.fresh_layer_temperature = w > 0.0 ? m / w : 0.0;
  r.max_temperature = tmax;
  r.density_mean = density_mean;
  state.timeseries.push_back(r);
}

void Build::run(BuildState& state, BuildObserver& observer) {
  if (ctx_.validate_only) throw std::logic_error("Build::run on a build made only to validate its scene");
  // A resumed particle build continues from the column its checkpoint holds (empty at the start).
  if (column_) column_->restore(state.column);
  while (state.layers_done < layers_) run_layer(state, observer);
}

void Build::run_layer(BuildState& state, BuildObserver& observer) {
  const int k = state.layers_done + 1;
  ColumnCells& c = state.cells;
  const std::size_t nw = window_cells(c);

  observer.on_stage(state, k, "deposition");
  const FreshLayer fresh = deposition_->deposit(state, k);
  record(state, "deposition", 0.0, k);

  observer.on_stage(state, k, "compression");
  const CompressedLayer layer = compression_->compress(fresh);
  const auto n = static_cast<std::size_t>(cells_per_layer_);
  // A packing profile (DEM deposition) goes in cell by cell, its first entry next to the window.
  const bool profiled = !layer.packing_profile.empty();
  if (profiled && layer.packing_profile.size() != n)
    throw std::logic_error("compressed layer profile has " + std::to_string(layer.packing_profile.size()) +
                           " cells, the build has " + std::to_string(n) + " per layer");
  c.insert_cells(nw, n);
  for (std::size_t i = nw; i < nw + n; ++i) {
    c.thickness[i] = layer.thickness / static_cast<double>(n);
    c.body[i] = kLayer;
    c.layer[i] = k;
    c.initial_packing[i] = c.packing[i] = profiled ? layer.packing_profile[i - nw] : layer.packing;
    c.temperature[i] = c.peak_temperature[i] = layer.temperature;
  }
  if (column_) {
    column_->place_layer();
    if (column_two_way_) {
      column_density_to_cells(state);
      for (std::size_t i = nw; i < nw + n; ++i) c.initial_packing[i] = c.packing[i];
    }
  }
  record(state, "compression", 0.0, k);

  observer.on_stage(state, k, "heating");
  const std::vector<double> packing_before = c.packing;
  const double t_start = state.time;
  double next_output = t_start + output_interval_;
  const double power = thermal_->lamp_power();
  const double density_now = density_stats(c, 1, k).mean;  // no stage changes it during the thermal cycle
  auto on_sample = [&](const ThermalSample& s) {
    if (s.time + 1e-9 < next_output) return;
    next_output += output_interval_ * std::floor((s.time - next_output) / output_interval_ + 1.0 + 1e-9);
    record(state, s.lamp_on ? "heating" : "cooling", s.lamp_on ? power : 0.0, k, s.time, s.temperature, &history_,
           density_now);
  };
  // The history's room for the whole cycle at once: growing it by doubling would need up to three times its size.
  history_.temperatures.reserve(static_cast<std::size_t>(estimate_.samples_per_layer) * state.cells.size());
  history_.times.reserve(static_cast<std::size_t>(estimate_.samples_per_layer));
  ThermalCycleResult tr;
  try {
    tr = thermal_->run_cycle(state, history_, on_sample);
  } catch (const std::runtime_error& e) {  // the solver's failure, said where it happened
    throw std::runtime_error(fmt::format("layer {} of {}, heating and cooling: {}", k, layers_, e.what()));
  }

  LayerResult res;
  res.index = k;
  res.packing_deposited = fresh.packing;
  res.packing_compressed = layer.packing;
  res.escaped_solid_fraction = layer.escaped_solid_fraction;
  res.compaction_pressure = layer.compaction_pressure;
  res.thickness_deposited = fresh.thickness;
  res.deposited.packing = fresh.packing_profile.empty() ? std::vector<double>(n, fresh.packing) : fresh.packing_profile;
  if (!fresh.cell_stats.empty()) {
    if (fresh.cell_stats.size() != res.deposited.packing.size())
      throw std::logic_error("deposited layer has " + std::to_string(fresh.cell_stats.size()) + " cell statistics for " +
                             std::to_string(res.deposited.packing.size()) + " cells");
    for (const auto& st : fresh.cell_stats) {
      res.deposited.particles.push_back(st.particles);
      res.deposited.used.push_back(st.used);
      res.deposited.local_mean.push_back(st.local_mean);
      res.deposited.local_std.push_back(st.local_std);
      res.deposited.coverage.push_back(st.coverage);
    }
  }
  // Each column's hottest sample, then each cell's (a group of cells shares its column's).
  column_peak_.assign(history_.columns(), -std::numeric_limits<double>::infinity());
  for (std::size_t row = 0; row < history_.times.size(); ++row) {
    const auto T = history_.row(row);
    for (std::size_t j = 0; j < T.size(); ++j) column_peak_[j] = std::max(column_peak_[j], T[j]);
  }
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double T = column_peak_[history_.column(i)];
    if (history_.times.empty()) break;
    c.peak_temperature[i] = std::max(c.peak_temperature[i], T);
    if (c.body[i] == kWindow) res.max_window_temperature = std::max(res.max_window_temperature, T);
    else res.max_temperature = std::max(res.max_temperature, T);
  }
  res.max_cell_temperature = std::max(res.max_temperature, tr.max_powder_cell_temperature);
  res.absorbed_powder = tr.absorbed_powder;
  res.absorbed_window = tr.absorbed_window;
  res.boundary_losses = tr.boundary_losses;
  res.stored_heat_change = tr.stored_heat_change;
  res.lamp_incident = tr.lamp_incident;
  res.lamp_reflected = tr.lamp_reflected;
  res.lamp_transmitted = tr.lamp_transmitted;
  const double absorbed = tr.absorbed_powder + tr.absorbed_window;
  const double imbalance = absorbed - tr.stored_heat_change - tr.boundary_losses;
  const double scale = std::max({absorbed, std::abs(tr.stored_heat_change), std::abs(tr.boundary_losses), 1e-300});
  res.energy_residual = imbalance / scale;
  res.solver_steps = tr.steps;
  state.solver_steps += tr.steps;
  state.solver_rhs_evals += tr.rhs_evals;
  state.solver_newton_iters += tr.newton_iters;
  state.solver_linear_iters += tr.linear_iters;
  state.solver_jacobian_evals += tr.jacobian_evals;
  state.solver_linear_setups += tr.linear_setups;
  state.solver_failures += tr.failures;
  state.solver_linear_solver = tr.linear_solver;
  state.max_temperature = std::max(state.max_temperature, res.max_temperature);

  observer.on_stage(state, k, "sintering");
  double stack_before = 0.0, stack_after = 0.0;
  for (std::size_t i = nw; i < c.size(); ++i) stack_before += c.thickness[i];
  SinteringResult sr;
  if (column_) {
    // Each sphere's temperature: its cell's (by height from the window), linear in time between samples.
    std::vector<double> top;  // the layer cells' upper faces, from the window
    std::vector<std::size_t> cell;
    double z = 0.0;
    for (std::size_t i = nw; i < c.size() && c.body[i] == kLayer; ++i) {
      z += c.thickness[i];
      top.push_back(z);
      cell.push_back(i);
    }
    std::vector<double> times(history_.times.size());
    for (std::size_t r = 0; r < times.size(); ++r) times[r] = history_.times[r] - t_start;
    // The column's own sampling of the history: every sintering step takes one interval at least, so a
    // coarser one is fewer force balances (the network still sub-steps where necks move fast).
    std::vector<double> column_times;
    if (column_sinter_interval_ > 0.0 && !times.empty()) {
      const double end = times.back();
      const auto steps = static_cast<std::size_t>(std::ceil((end - times.front()) / column_sinter_interval_ - 1e-9));
      for (std::size_t j = 0; j < steps; ++j)
        column_times.push_back(times.front() + static_cast<double>(j) * column_sinter_interval_);
      column_times.push_back(end);
    }
    // fv3d samples the lateral cell at the column's position; a 1-D model's history is the column's already.
    const TemperatureHistory& th = thermal_->probe_history() ? *thermal_->probe_history() : history_;
    auto temperature = [&](double zp, double t) {
      const std::size_t j = std::min<std::size_t>(
          static_cast<std::size_t>(std::upper_bound(top.begin(), top.end(), zp) - top.begin()), top.size() - 1);
      const std::size_t col = th.column(cell[j]);
      const auto it = std::upper_bound(times.begin(), times.end(), t);
      if (it == times.begin()) return th.row(0)[col];
      if (it == times.end()) return th.row(times.size() - 1)[col];
      const std::size_t r = static_cast<std::size_t>(it - times.begin());
      const double w = (t - times[r - 1]) / (times[r] - times[r - 1]);
      return (1.0 - w) * th.row(r - 1)[col] + w * th.row(r)[col];
    };
    column_->sinter(temperature, column_times.empty() ? times : column_times);
  }
  if (column_ && column_two_way_) column_density_to_cells(state);
  else sr = sintering_->sinter(state, history_);
  for (std::size_t i = nw; i < c.size(); ++i) stack_after += c.thickness[i];
  res.sintering_shrinkage = stack_before - stack_after;
  res.applied_pressure = sr.max_pressure;
  // Sintered depth: contiguous powder from the window whose density rose by > 0.01 in this exposure.
  for (std::size_t i = nw; i < c.size() && c.body[i] == kLayer; ++i) {
    if (c.packing[i] - packing_before[i] <= 0.01) break;
    res.sintered_depth += c.thickness[i];
  }
  // Heated depth: contiguous powder from the window whose temperature passed the powder's sintering temperature
  // in this exposure (the paper set its lamp so that 1000 um, two layers, sinter per layer).
  // The exposure's peak per thermal column, once: the heated depth and the degradation both read it.
  const std::vector<double> peaks = history_.column_peaks();
  if (ctx_.powder_sintering && !peaks.empty()) {
    const double t_sinter = ctx_.powder_sintering->sintering_temperature;
    for (std::size_t i = nw; i < c.size() && c.body[i] == kLayer; ++i) {
      if (peaks[history_.column(i)] <= t_sinter) break;
      res.heated_depth += c.thickness[i];
    }
  }
  // Thermal degradation over the same history, after sintering: the lost solid leaves as gas (docs/models.md).
  // A two-way column lost its spheres' solid already, and the cells' packing is the column's.
  if (degradation_ && !(column_ && column_two_way_)) apply_thermal_degradation(c, history_, *degradation_, column_exposure_, &peaks);
  state.time = t_start + thermal_->cycle_time();
  record(state, "sintering", 0.0, k);

  observer.on_stage(state, k, "rise");
  rise_->rise(state, layer);
  res.part_height = density_stats(c, 1, k).thickness;
  state.layers.push_back(res);
  // Earlier layers keep sintering while they are hot: refresh their densities
  // and over-heating flags.
  const double t_bad = ctx_.powder_sintering ? ctx_.powder_sintering->degradation_temperature
                                             : std::numeric_limits<double>::infinity();
  const std::vector<DensityStats> per_layer = layer_density_stats(c, k);
  const std::vector<double> degraded = layer_degraded_fractions(c, k);
  for (auto& l : state.layers) {
    const DensityStats& ls = per_layer.at(static_cast<std::size_t>(l.index - 1));
    l.density_mean = ls.mean;
    l.density_std = ls.std;
    l.degraded_mass_fraction = degraded.at(static_cast<std::size_t>(l.index - 1));
    if (column_ && column_two_way_)  // the column's spheres lost it (the cells' packing is theirs)
      l.degraded_mass_fraction = column_->layers().at(static_cast<std::size_t>(l.index - 1)).degraded_mass_fraction;
    l.overheated_thickness = 0.0;
  }
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.body[i] == kLayer && c.peak_temperature[i] > t_bad)
      state.layers[static_cast<std::size_t>(c.layer[i] - 1)].overheated_thickness += c.thickness[i];
  state.layers_done = k;
  if (column_) state.column = column_->state();
  record(state, "rise", 0.0, k);
  observer.on_layer_done(state);
}

}  // namespace sinter::coupling
