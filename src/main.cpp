// sinter: simulate powder-bed sintering layer by layer.
//   sinter run SCENE --out DIR [--set key=value ...] [--quiet]
//   sinter run --resume DIR [--previous-checkpoint]
//   sinter check SCENE [--set key=value ...]
//   sinter sweep SCENE --vary key=start:stop:count [...] --out DIR [--jobs N]
//   sinter dem SCENE --out DIR [--set ...] [--from RUN] | sinter dem --resume DIR [--previous-checkpoint]
//   sinter dem SCENE --export-walls DIR [--from RUN] [--set ...]
//   sinter analyze SNAPSHOT [--out DIR] [--box ...] [--cylinder R] ...
//   sinter xct INPUT --out DIR [--voxel 8e-6] [--psf S] [--noise S] [--threshold intermodes|otsu] [--box ...]
//   sinter deposition-library LIBRARY_SCENE --out lib.h5
//   sinter schema            (prints the scene reference, docs/scenes.md)
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "deposition_library.hpp"
#include "scene_loader.hpp"
#include "sinter/coupling/schema.hpp"
#include "sinter/coupling/version.hpp"

int main(int argc, char** argv) {
  using namespace sinter::app;
  CLI::App app{"sinter: coupled granular-thermal sintering simulator for powder-based additive manufacturing"};
  app.set_version_flag("--version", sinter::coupling::kVersion);
  app.require_subcommand(1);

  RunOptions run;
  std::string resume_dir;
  auto* run_cmd = app.add_subcommand("run", "run a build and write its outputs");
  run_cmd->add_option("scene", run.scene, "scene file (TOML)");
  run_cmd->add_option("--out,-o", run.out, "output directory");
  run_cmd->add_option("--set", run.overrides, "override a scene key: a.b.c=value (repeatable)");
  run_cmd->add_option("--resume", resume_dir, "continue the killed run in this output directory");
  run_cmd->add_flag("--previous-checkpoint", run.previous_checkpoint,
                    "with --resume: continue from the checkpoint before the last (when the last is damaged)");
  run_cmd->add_flag("--quiet,-q", run.quiet, "no progress output");
  run_cmd->add_option("--warn-memory", run.warn_memory, "warn when the run is estimated to need more memory (bytes; "
                      "default 4e9)")->check(CLI::PositiveNumber);
  run_cmd->add_option("--warn-disk", run.warn_disk, "warn when the run is estimated to write more (bytes; default 1e10)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--checkpoint-share", run.checkpoint_share,
                      "checkpoints take at most this share of the wall time: after the first and the last layer, and "
                      "after another once the layers since the last took (1 - share)/share times its write (default "
                      "0.1; 1 = after every layer)")
      ->check(CLI::Range(1e-6, 1.0));

  std::filesystem::path check_scene;
  std::vector<std::string> check_overrides;
  auto* check_cmd = app.add_subcommand("check", "validate a scene and exit");
  check_cmd->add_option("scene", check_scene, "scene file (TOML)")->required();
  check_cmd->add_option("--set", check_overrides, "override a scene key: a.b.c=value (repeatable)");

  SweepOptions sweep;
  auto* sweep_cmd = app.add_subcommand("sweep", "run a grid of scene variants in parallel");
  sweep_cmd->add_option("scene", sweep.scene, "scene file (TOML)")->required();
  sweep_cmd->add_option("--vary", sweep.vary, "key=start:stop:count or key=v1,v2,... (repeatable: a grid)")->required();
  sweep_cmd->add_option("--set", sweep.overrides, "override a scene key for every point (repeatable)");
  sweep_cmd->add_option("--out,-o", sweep.out, "output directory (sweep.csv)")->required();
  sweep_cmd->add_option("--jobs,-j", sweep.jobs, "parallel points (default: hardware threads)");
  sweep_cmd->add_flag("--quiet,-q", sweep.quiet, "no progress output");

  RunOptions dem;
  std::string dem_resume;
  auto* dem_cmd = app.add_subcommand("dem", "run a DEM scene (granular only) and write its outputs");
  dem_cmd->add_option("scene", dem.scene, "DEM scene file (TOML)");
  dem_cmd->add_option("--out,-o", dem.out, "output directory");
  dem_cmd->add_option("--set", dem.overrides, "override a scene key: a.b.c=value (repeatable)");
  dem_cmd->add_option("--resume", dem_resume, "continue the killed DEM run in this output directory");
  dem_cmd->add_flag("--previous-checkpoint", dem.previous_checkpoint,
                    "with --resume: continue from the checkpoint before the last (when the last is damaged)");
  dem_cmd->add_option("--warn-memory", dem.warn_memory, "warn when the run is estimated to need more memory (bytes; "
                      "default 4e9)")->check(CLI::PositiveNumber);
  dem_cmd->add_option("--warn-disk", dem.warn_disk, "warn when the run is estimated to write more (bytes; default 1e10)")
      ->check(CLI::PositiveNumber);
  dem_cmd->add_option("--from", dem.branch_from,
                      "start SCENE from the last checkpoint of the DEM run in this directory (a branch: same particles, "
                      "walls and past moves; its own gravity, contacts and later moves; docs/dem.md)");
  dem_cmd->add_option("--export-walls", dem.export_walls,
                      "write every mesh wall as DIR/<wall>.stl (binary, world frame, at its pose at t = 0, or at the "
                      "checkpoint's time with --from RUN) and exit without running");
  dem_cmd->add_flag("--quiet,-q", dem.quiet, "no progress output");

  AnalyzeOptions an;
  auto* an_cmd = app.add_subcommand("analyze", "Voronoi packing analysis of a particle snapshot (CSV or HDF5)");
  an_cmd->add_option("snapshot", an.snapshot, "particles CSV (x,y,z,...,radius,type) or sinter dem HDF5 snapshot")
      ->required();
  an_cmd->add_option("--out,-o", an.out, "write analysis.json, rings.csv and local_packing.csv here");
  an_cmd->add_option("--diameter", an.diameter, "particle diameter d for the region and rings [m] (default: mean)");
  an_cmd->add_option("--box", an.box, "container box xmin,xmax,ymin,ymax,zmin,zmax [m] (default: particles' extent)");
  an_cmd->add_option("--center", an.center, "axis of the region, rings and cylinder: cx,cy [m] (default: box centre)");
  an_cmd->add_option("--cylinder", an.cylinder, "radius of the container's cylindrical wall about the axis [m]");
  an_cmd->add_option("--bottom", an.bottom, "z of the container bottom [m] (default: box bottom)");
  an_cmd->add_option("--region-radius", an.region_radius, "printing region radius [d] (paper: 15)");
  an_cmd->add_option("--region-height", an.region_height, "printing region height [d] (paper: 5)");
  an_cmd->add_option("--ring-width", an.ring_width, "ring width [d] (paper: 2)");
  an_cmd->add_option("--ring-max", an.ring_max, "outermost ring radius [d] (paper: 20)");
  an_cmd->add_flag("--keep-wall-cells", an.keep_wall_cells, "keep Voronoi cells cut by a wall (default: discard)");
  an_cmd->add_flag("--keep-layer-cells", an.keep_layer_cells,
                   "keep cells bounded only by the bottom and the platform (the layer's own faces), as sinter dem does");
  an_cmd->add_option("--platform", an.platform,
                     "the inner cylinder's platform as a wall: radius,z [m] about the centre (as sinter dem's platform_part)");
  an_cmd->add_option("--max-reach", an.max_reach,
                     "discard cells reaching farther than this many radii from their centre (a free surface); 0 = keep")
      ->check(CLI::NonNegativeNumber);

  XctOptions xct;
  auto* xct_cmd = app.add_subcommand("xct", "virtual XCT of a particle snapshot or voxel image: slices, chords, pores");
  xct_cmd->add_option("input", xct.input, "sinter dem HDF5 snapshot, or a voxel image HDF5 (/solid_fraction or /grey)")
      ->required();
  xct_cmd->add_option("--out,-o", xct.out, "output directory (xct.json, CSV tables, image.h5 + image.xdmf)")->required();
  xct_cmd->add_option("--voxel", xct.voxel, "voxel edge [m] (the paper's: 8e-6)");
  xct_cmd->add_option("--psf", xct.psf, "point-spread function: Gaussian sigma [voxels] (default 0.8)");
  xct_cmd->add_option("--noise", xct.noise, "Gaussian noise sigma [grey levels, contrast 100] (default 15)");
  xct_cmd->add_option("--threshold", xct.threshold, "threshold method: intermodes (the paper's, ImageJ) or otsu");
  xct_cmd->add_option("--seed", xct.seed, "noise seed");
  xct_cmd->add_option("--box", xct.box, "imaged region xmin,xmax,ymin,ymax,zmin,zmax [m] (default: the particles' extent)");
  xct_cmd->add_option("--subsamples", xct.subsamples, "voxelisation sub-lines per voxel edge (default 8)");
  xct_cmd->add_option("--threads", xct.threads, "threads (default: hardware threads; results do not depend on it)");

  LibraryOptions lib;
  auto* lib_cmd = app.add_subcommand("deposition-library",
                                     "run a DEM scene for every kappa and g-level of a library scene and store the layers (HDF5)");
  lib_cmd->add_option("library_scene", lib.scene, "library scene (TOML, [library])")->required();
  lib_cmd->add_option("--out,-o", lib.out, "library file to write (HDF5)")->required();
  lib_cmd->add_flag("--quiet,-q", lib.quiet, "no progress output");

  app.add_subcommand("schema", "print the scene and material file reference (Markdown)");

  // An unknown command is named as such (CLI11 would say only that a subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      fmt::print(stderr, "sinter: unknown command '{}' (the commands: {}; sinter --help)\n", argv[1], names);
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*run_cmd) {
      if (!resume_dir.empty()) {
        if (!run.scene.empty() || !run.out.empty()) {  // the run's own resolved scene is what resumes
          fmt::print(stderr, "sinter run: --resume DIR continues the run in DIR with its own scene.resolved.toml: "
                             "give no SCENE or --out with it\n");
          return 2;
        }
        run.resume = true;
        run.out = resume_dir;
      } else if (run.scene.empty() || run.out.empty()) {
        fmt::print(stderr, "sinter run: give SCENE and --out DIR, or --resume DIR\n");
        return 2;
      }
      return run_command(run);
    }
    if (*check_cmd) return check_command(check_scene, check_overrides);
    if (*dem_cmd) {
      if (!dem_resume.empty()) {
        if (!dem.scene.empty() || !dem.out.empty()) {  // the run's own resolved scene is what resumes
          fmt::print(stderr, "sinter dem: --resume DIR continues the run in DIR with its own scene.resolved.toml: "
                             "give no SCENE or --out with it\n");
          return 2;
        }
        if (!dem.branch_from.empty()) {
          fmt::print(stderr, "sinter dem: --resume DIR continues a run (a branch too): give no --from with it\n");
          return 2;
        }
        if (!dem.export_walls.empty()) {
          fmt::print(stderr, "sinter dem: --export-walls DIR writes a scene's walls: give SCENE (and --from RUN), not --resume\n");
          return 2;
        }
        dem.resume = true;
        dem.out = dem_resume;
      } else if (!dem.export_walls.empty()) {
        if (dem.scene.empty() || !dem.out.empty()) {
          fmt::print(stderr, "sinter dem: --export-walls DIR needs SCENE and no --out (it writes the walls and exits)\n");
          return 2;
        }
      } else if (dem.scene.empty() || dem.out.empty()) {
        fmt::print(stderr, "sinter dem: give SCENE and --out DIR, or --resume DIR\n");
        return 2;
      }
      return dem_command(dem);
    }
    if (*sweep_cmd) return sweep_command(sweep);
    if (*lib_cmd) return deposition_library_command(lib);
    if (*xct_cmd) return xct_command(xct);
    if (*an_cmd) {
      for (double v : {an.region_radius, an.region_height, an.ring_width, an.ring_max})
        if (!(v > 0.0)) throw InputError("sinter analyze: region and ring sizes must be > 0 (in diameters)");
      if (an.diameter < 0.0 || an.cylinder < 0.0) throw InputError("sinter analyze: --diameter and --cylinder must be >= 0");
      return analyze_command(an);
    }
    if (app.got_subcommand("schema")) {
      std::cout << sinter::coupling::schema_markdown();
      return 0;
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A place the user named that cannot be written (no such directory, not a directory, no permission, a
    // read-only filesystem) is bad input; anything else (a full disk mid-run) is a failure.
    const auto c = e.code();
    const bool input = c == std::errc::no_such_file_or_directory || c == std::errc::not_a_directory ||
                       c == std::errc::permission_denied || c == std::errc::read_only_file_system ||
                       c == std::errc::file_exists || c == std::errc::is_a_directory;
    std::string paths = e.path1().string();
    if (!e.path2().empty()) paths += " -> " + e.path2().string();
    fmt::print(stderr, "{}: {}: {}\n", input ? "error" : "sinter failed", paths,
               input ? "cannot be used as an output location (" + c.message() + ")" : c.message());
    return input ? 2 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sinter failed: {}\n", e.what());
    return 1;
  }
  return 0;
}
