#include <fmt/format.h>

#include <optional>

#include <algorithm>
#include <chrono>
#include <functional>
#include <fstream>
#include <iostream>

#include "sinter/coupling/atomic_file.hpp"
#include "dem_layer_store.hpp"
#include "deposition_library.hpp"
#include "sinter/coupling/output_lock.hpp"
#include "commands.hpp"
#include "sinter/thermal/petsc_session.hpp"
#include "column_outputs.hpp"
#include "outputs.hpp"
#include "progress.hpp"
#include "scene_loader.hpp"
#include "sinter/coupling/build.hpp"
#include "sinter/coupling/dem_scene.hpp"

namespace sinter::app {
using coupling::write_text_atomic;
namespace fs = std::filesystem;

namespace {
// Writes checkpoints between layers and feeds the progress line.
// A checkpoint holds every cell of the part and is synced and read back, so it costs about as much as a layer
// of a short part and more each layer in a tall one (about 1 MB after 1,000 layers). It is written after the
// first and the last layer, and after any other once the layers since the previous one took (1 - share)/share
// times as long as writing that one did (--checkpoint-share, default 0.1): checkpoints take at most that share
// of the run, and a crash loses at most (1 - share)/share times one checkpoint's write of work.
class RunObserver final : public coupling::BuildObserver {
public:
  RunObserver(fs::path checkpoint, std::string hash, std::vector<InputFile> files, Progress& progress,
              double wall_before, std::chrono::steady_clock::time_point start, bool writer, int last_layer,
              double checkpoint_share)
      : checkpoint_(std::move(checkpoint)), hash_(std::move(hash)), files_(std::move(files)), progress_(progress),
        wall_before_(wall_before), start_(start), writer_(writer), last_layer_(last_layer),
        compute_per_write_((1.0 - checkpoint_share) / checkpoint_share), since_(start) {}
  void on_stage(const coupling::BuildState&, int layer, const char* stage) override { progress_.stage(layer, stage); }
  void on_layer_done(const coupling::BuildState& s) override {
    if (writer_) {
      try {
        if (after_layer_) after_layer_(s);  // before the checkpoint: a resumed run writes it again, not never
        const auto now = std::chrono::steady_clock::now();
        const double computing = std::chrono::duration<double>(now - since_).count();
        if (written_ == 0 || s.layers_done >= last_layer_ || computing >= compute_per_write_ * write_seconds_) {
          write_checkpoint(checkpoint_, s, hash_, wall(), files_, &segments_);
          since_ = std::chrono::steady_clock::now();
          write_seconds_ = std::chrono::duration<double>(since_ - now).count();
          ++written_;
          checkpointed_ = s.layers_done;
        }
      } catch (const std::exception& e) {
        throw std::runtime_error(fmt::format("writing {} failed: {}; {}", checkpoint_.string(), e.what(), intact()));
      }
    }
    progress_.layer_done(s.layers_done);
  }
  // What survives a failure (every file is replaced atomically), and how to go on: after a failed write,
  // once there is space again; after a numerical failure, once the scene's cause is dealt with.
  std::string intact(bool write_failed = true) const {
    const std::string dir = checkpoint_.parent_path().string();
    return (checkpointed_ > 0 ? fmt::format("{} (layers 1 to {}) is intact", checkpoint_.string(), checkpointed_)
                              : std::string("no checkpoint was written yet: --resume starts from the first layer")) +
           (write_failed ? "; free space and run sinter run --resume " + dir
                         : "; sinter run --resume " + dir + " continues from it with the same scene");
  }
  void set_checkpointed(int layers) { checkpointed_ = layers; }
  // Outputs written after each layer, before its checkpoint (the column's snapshots).
  void set_after_layer(std::function<void(const coupling::BuildState&)> f) { after_layer_ = std::move(f); }
  // The timeseries segments the checkpoint resumed from references (written once, never again).
  void set_segments(CheckpointSegments s) { segments_ = std::move(s); }
  double wall() const {
    return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

private:
  fs::path checkpoint_;
  std::string hash_;
  std::vector<InputFile> files_;
  Progress& progress_;
  double wall_before_;
  std::chrono::steady_clock::time_point start_;
  bool writer_;
  int last_layer_;
  double compute_per_write_;  // wall time computed between checkpoints, per second one takes to write
  int checkpointed_ = 0;  // layers in the last checkpoint written (or resumed from)
  int written_ = 0;       // checkpoints this process wrote
  std::chrono::steady_clock::time_point since_;  // the last checkpoint's end (or the run's start)
  double write_seconds_ = 0.0;                    // how long it took
  std::function<void(const coupling::BuildState&)> after_layer_;
  CheckpointSegments segments_;
};

const char* const kOutputs[] = {"summary.json", "timeseries.csv", "layers.csv", "fields.h5", "fields.xdmf", "checkpoint.h5",
                                "column.h5", "column.xdmf", "column_layers.csv", "column_snapshots.xdmf",
                                "checkpoint.previous.h5", "checkpoint.damaged.h5", "dem_layers.h5"};
constexpr const char* kDemLayers = "dem_layers.h5";
}  // namespace

namespace {
// A DEM scene is checked by building it as `sinter dem` does (schema, cross-checks, insertion, walls, moves,
// the time-step check) and running nothing.
int check_dem_scene(const fs::path& scene, const std::vector<std::string>& overrides) {
  const LoadedDemScene loaded = load_dem_scene(scene, overrides);
  const coupling::DemScene d = build_dem_scene(loaded);
  const auto st = d.system->stability();
  fmt::print("{}: valid DEM scene, {} particles, dt {:g} s (safe dt {:.4g} s, limited by {}; scene hash {})\n",
             scene.string(), d.system->particles().size(), d.system->dt(), st.safe_dt, st.limiting,
             loaded.hash);
  return 0;
}
}  // namespace

int check_command(const fs::path& scene, const std::vector<std::string>& overrides) {
  if (is_dem_scene(scene)) return check_dem_scene(scene, overrides);
  if (is_library_scene(scene)) {
    if (!overrides.empty())
      throw InputError(scene.string() + ": --set does not apply to a deposition library scene (sinter "
                       "deposition-library takes none); set the DEM scene's keys in the file it names");
    return check_library_scene(scene);
  }
  LoadedScene s = load_scene(scene, overrides);
  bool partial = false;
  try {
    const AppDepositionInput files;
    const coupling::Build build(s.scene, s.materials, {&files, nullptr}, /*validate_only=*/true);  // runs nothing
    partial = build.checks_need_run();
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.string() + ": " + e.what());
  }
  fmt::print("{}: valid (scene hash {})\n", scene.string(), s.hash);
  if (partial)
    fmt::print("note: the DEM deposition was built, not run: what needs its bed (a printing region that holds no "
               "particle, an empty bin) is checked by sinter run before it writes anything\n");
  return 0;
}

int run_command(const RunOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  LoadedScene scene;
  if (o.resume) {
    if (!o.overrides.empty()) throw InputError("--resume continues a run as it was: --set is not allowed");
    scene = load_scene(o.out / "scene.resolved.toml");
  } else {
    scene = load_scene(o.scene, o.overrides);
  }
  // On resume the checkpoint is checked against the scene (and its input files) first: a changed DEM
  // scene is refused before the Build runs it.
  coupling::BuildState state;
  double wall_before = 0.0;
  bool have_checkpoint = false;
  coupling::ResumeCheckpoint resume_from;
  CheckpointSegments segments;
  if (o.resume) {
    try {
      resume_from = coupling::checkpoint_to_resume(o.out / "checkpoint.h5", build_checkpoint_schema(),
                                                   o.previous_checkpoint, describe_build_checkpoint);
      if (!resume_from.path.empty()) {
        state = read_checkpoint(resume_from.path, scene.hash, &wall_before, scene.input_files, &segments);
        have_checkpoint = true;
      }
    } catch (const coupling::CheckpointRefused& e) {
      throw InputError(std::string("cannot resume: ") + e.what());
    }
  } else if (o.previous_checkpoint) {
    throw InputError("--previous-checkpoint applies to --resume only");
  }
  // The DEM layers computed before a stop are reused, not rerun (the checkpoint above has refused a
  // changed DEM scene).
  DemLayerStore dem_layers;
  if (o.resume) dem_layers.load(o.out / kDemLayers);
  const AppDepositionInput files(&dem_layers);
  std::unique_ptr<coupling::Build> build;
  try {
    build = std::make_unique<coupling::Build>(scene.scene, scene.materials,
                                              coupling::BuildInputs{o.deposition_input ? o.deposition_input : &files});
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.path.string() + ": " + e.what());
  }

  // What the run will need, before it starts.
  const coupling::RunEstimate& need = build->estimate();
  if (!o.quiet)
    fmt::print(stderr, "needs about {:.3g} MB of memory and {:.3g} MB of disk: {} layers, {:.0f} temperature samples "
               "per layer of {:.0f} cells, {:.0f} timeseries rows\n", need.memory_bytes / 1e6, need.disk_bytes / 1e6,
               need.layers, need.samples_per_layer, need.cells, need.timeseries_rows);
  if (need.memory_bytes > o.warn_memory)
    fmt::print(stderr, "warning: the run needs about {:.3g} GB of memory (more than --warn-memory {:.3g} GB); "
               "thermal.history_interval sets most of it\n", need.memory_bytes / 1e9, o.warn_memory / 1e9);
  if (need.disk_bytes > o.warn_disk)
    fmt::print(stderr, "warning: the run writes about {:.3g} GB (more than --warn-disk {:.3g} GB); output.interval "
               "sets most of it\n", need.disk_bytes / 1e9, o.warn_disk / 1e9);

  // Under mpirun (fv3d) every rank runs the build; only rank 0 writes. Asked after the Build is made: the
  // fv3d model is what starts MPI.
  const bool writer = thermal::PetscSession::rank() == 0;
  // One run per directory: taken once everything is validated, before the run writes anything there.
  std::optional<coupling::OutputLock> lock;
  const auto take_lock = [&] {
    try {
      lock.emplace(o.out, o.resume ? "sinter run --resume " + o.out.string()
                                   : "sinter run " + o.scene.string() + " --out " + o.out.string());
    } catch (const coupling::DirectoryBusy& e) {
      throw InputError(e.what());
    }
    if (!lock->stale_holder().empty())
      fmt::print(stderr, "note: {} was locked by a run that did not end normally ({}); taken over\n", o.out.string(),
                 lock->stale_holder());
  };
  if (o.resume) {
    if (state.layers_done > build->total_layers())
      throw InputError(fmt::format("cannot resume: {}: its contents are inconsistent: layers_done = {} but the scene "
                                   "builds {} layers", resume_from.path.string(), state.layers_done,
                                   build->total_layers()));
    if (writer) take_lock();
    if (writer) dem_layers.attach(o.out / kDemLayers);  // kept layers from here on are written at once
    if (!have_checkpoint) state = build->initial_state();  // killed before the first layer finished
    if (writer && resume_from.promote) coupling::promote_previous_checkpoint(o.out / "checkpoint.h5");
    if (writer && !resume_from.note.empty()) fmt::print(stderr, "note: {}\n", resume_from.note);
    if (fs::exists(o.out / "summary.json") && state.layers_done >= build->total_layers()) {
      fmt::print("{}: run already complete\n", o.out.string());
      return 0;
    }
  } else if (writer) {
    // Everything is validated before the output directory is touched.
    fs::create_directories(o.out);
    take_lock();
    for (const char* f : kOutputs) fs::remove(o.out / f);
    fs::remove_all(o.out / kColumnSnapshotDir);
    fs::remove_all(o.out / kSegmentDir);
    write_text_atomic(o.out / "materials.resolved.toml", scene.resolved_materials_toml);
    write_text_atomic(o.out / "scene.resolved.toml", scene.resolved_scene_toml);
    dem_layers.attach(o.out / kDemLayers);  // the layer the build computed already, and those to come
    state = build->initial_state();
  } else {
    state = build->initial_state();
  }

  Progress progress(build->total_layers(), state.layers_done + 1, o.quiet || !writer);
  RunObserver observer(o.out / "checkpoint.h5", scene.hash, scene.input_files, progress, wall_before, start, writer,
                       build->total_layers(), o.checkpoint_share);
  observer.set_checkpointed(have_checkpoint ? state.layers_done : 0);
  observer.set_segments(std::move(segments));
  if (const auto* column = build->particle_column(); column && build->column_snapshot_every() > 0) {
    const int every = build->column_snapshot_every(), last = build->total_layers();
    const double width = column->settings().width;
    observer.set_after_layer([&o, every, last, width](const coupling::BuildState& s) {
      if (s.layers_done % every == 0 || s.layers_done == last) write_column_snapshot(o.out, s.column, width);
    });
  }
  try {
    build->run(state, observer);
  } catch (const std::runtime_error& e) {
    // A numerical failure: explained by the stage that failed; what the run keeps is said here.
    const std::string what = e.what();
    if (what.find("failed:") != std::string::npos && what.find("writing ") == 0) throw;  // a write: said already
    throw std::runtime_error(fmt::format("{}; {} (no summary.json was written)", what, observer.intact(false)));
  } catch (const std::invalid_argument& e) {
    // Input only a layer's own run reveals (a DEM layer whose seed leaves a bin empty): an input error,
    // reported with what the run keeps. The layers before it are checkpointed; summary.json is not written.
    const std::string kept = state.layers_done > 0 ? fmt::format("layers 1 to {} are kept in {}", state.layers_done,
                                                                 (o.out / "checkpoint.h5").string())
                                                   : std::string("no layer was finished");
    throw InputError(fmt::format("{}: layer {} of {}: {} ({}; no summary.json was written)", scene.path.string(),
                                 state.layers_done + 1, build->total_layers(), e.what(), kept));
  }
  progress.finish();

  if (!writer) return 0;
  RunInfo info;
  info.scene_name = std::get<std::string>(*scene.scene.find("scene.name"));
  info.hypothesis = std::get<std::string>(*scene.scene.find("scene.hypothesis"));
  info.fitted = std::get<std::string>(*scene.scene.find("scene.fitted"));
  info.scene_hash = scene.hash;
  info.printing_area = build->printing_area();
  info.resumed = o.resume;
  info.dem_layers_computed = dem_layers.computed();
  info.dem_layers_reused = dem_layers.reused();
  info.estimate = need;
  const auto* ps = build->context().powder_sintering;
  info.degradation_temperature = ps ? ps->degradation_temperature : 0.0;
  try {
    write_text_atomic(o.out / "timeseries.csv", timeseries_csv(state));
    write_text_atomic(o.out / "layers.csv", layers_csv(state));
    write_fields(o.out, state, info.degradation_temperature);
    if (const auto* column = build->particle_column()) {
      write_column_outputs(o.out, *column);
      info.column = column_summary(*column);
    }
    info.wall_seconds = observer.wall();
    write_text_atomic(o.out / "summary.json", summary_json(state, info));  // last: its presence means complete
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("writing the outputs in {} failed: {}; {}", o.out.string(), e.what(),
                                         observer.intact()));
  }

  if (const std::string w = overheating_warning(state, info.degradation_temperature); !w.empty())
    fmt::print(stderr, "warning: {}\n", w);
  if (info.column.is_object() && info.column.contains("warning"))
    fmt::print(stderr, "warning: {}\n", info.column["warning"].get<std::string>());
  const auto part = coupling::density_stats(state.cells, 1, state.layers_done);
  fmt::print("predicted part density {:.4f} +/- {:.4f} over {} layers (max temperature {:.1f} K); outputs in {}\n",
             part.mean, part.std, state.layers_done, state.max_temperature, o.out.string());
  // The heat solver's statistics over the whole build, as summary.json's "solver" (PETSc/SUNDIALS style).
  const std::string linear =
      state.solver_linear_iters > 0
          ? fmt::format("{} Krylov iterations ({:.2f} per Newton)", state.solver_linear_iters,
                        static_cast<double>(state.solver_linear_iters) /
                            static_cast<double>(std::max(1L, state.solver_newton_iters)))
          : std::string("direct linear solves");
  fmt::print("heat solver (CVODE BDF, {}): {} steps, {} right-hand sides, {} Newton iterations, {}, {} Jacobian "
             "evaluations, {} linear-solver setups, {} recovered failures (Newton, error test, linear)\n",
             state.solver_linear_solver.empty() ? "no layer run here" : state.solver_linear_solver, state.solver_steps,
             state.solver_rhs_evals, state.solver_newton_iters, linear, state.solver_jacobian_evals,
             state.solver_linear_setups, state.solver_failures);
  return 0;
}

}  // namespace sinter::app
