// sinter: simulate powder-bed sintering layer by layer.
//   sinter run SCENE --out DIR [--set key=value ...] [--quiet]
//   sinter run --resume DIR
//   sinter check SCENE [--set key=value ...]
//   sinter sweep SCENE --vary key=start:stop:count [...] --out DIR [--jobs N]
//   sinter dem SCENE --out DIR [--set ...] | sinter dem --resume DIR
//   sinter schema            (prints the scene reference, docs/scenes.md)
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "scene_loader.hpp"
#include "sinter/coupling/schema.hpp"
#include "version.hpp"

int main(int argc, char** argv) {
  using namespace sinter::app;
  CLI::App app{"sinter: coupled granular-thermal sintering simulator for powder-based additive manufacturing"};
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);

  RunOptions run;
  std::string resume_dir;
  auto* run_cmd = app.add_subcommand("run", "run a build and write its outputs");
  run_cmd->add_option("scene", run.scene, "scene file (TOML)");
  run_cmd->add_option("--out,-o", run.out, "output directory");
  run_cmd->add_option("--set", run.overrides, "override a scene key: a.b.c=value (repeatable)");
  run_cmd->add_option("--resume", resume_dir, "continue the killed run in this output directory");
  run_cmd->add_flag("--quiet,-q", run.quiet, "no progress output");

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
  dem_cmd->add_flag("--quiet,-q", dem.quiet, "no progress output");

  app.add_subcommand("schema", "print the scene and material file reference (Markdown)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*run_cmd) {
      if (!resume_dir.empty()) {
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
        dem.resume = true;
        dem.out = dem_resume;
      } else if (dem.scene.empty() || dem.out.empty()) {
        fmt::print(stderr, "sinter dem: give SCENE and --out DIR, or --resume DIR\n");
        return 2;
      }
      return dem_command(dem);
    }
    if (*sweep_cmd) return sweep_command(sweep);
    if (app.got_subcommand("schema")) {
      std::cout << sinter::coupling::schema_markdown();
      return 0;
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sinter failed: {}\n", e.what());
    return 1;
  }
  return 0;
}
