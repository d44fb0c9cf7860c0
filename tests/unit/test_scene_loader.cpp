// Bad scenes are refused with file, line, key and what was expected.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scene_loader.hpp"
#include "sinter/coupling/choices.hpp"

using namespace sinter::app;
namespace fs = std::filesystem;

namespace {
const fs::path kCases = fs::path(SINTER_SOURCE_DIR) / "cases";

fs::path write_scene(const std::string& name, const std::string& body) {
  // One directory per process: ctest -j runs each test in its own process, and a materials.toml being
  // rewritten by one was read half-written by another (SceneLoader.MissingMaterialIsNamed failed so).
  const fs::path dir = fs::temp_directory_path() / ("sinter_scene_tests_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(kCases / "materials.toml", dir / "materials.toml", fs::copy_options::overwrite_existing);
  const fs::path p = dir / name;
  std::ofstream(p) << body;
  return p;
}

const std::string kMinimal = "[build]\nlayers = 2\n\n[powder]\nkind = \"SS\"\n";

std::string error_of(const fs::path& p, const std::vector<std::string>& overrides = {}) {
  try {
    load_scene(p, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SceneLoader, MinimalSceneResolvesDefaults) {
  const auto s = load_scene(write_scene("min.toml", kMinimal));
  EXPECT_EQ(std::get<std::int64_t>(*s.scene.find("build.layers")), 2);
  EXPECT_EQ(std::get<double>(*s.scene.find("thermal.lamp.power")), 500.0);
  EXPECT_EQ(std::get<std::string>(*s.scene.find("thermal.model")), "column1d");
}

TEST(SceneLoader, UnknownKeyNamesFileLineAndSuggestion) {
  const auto p = write_scene("unknown.toml", kMinimal + "\n[thermal.lamp]\npowr = 300\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find(p.string() + ":8:"), std::string::npos) << e;
  EXPECT_NE(e.find("thermal.lamp.powr"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'thermal.lamp.power'"), std::string::npos) << e;
}

TEST(SceneLoader, WrongTypeIsRefused) {
  const auto p = write_scene("type.toml", "[build]\nlayers = \"five\"\n\n[powder]\nkind = \"SS\"\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find(":2:"), std::string::npos) << e;
  EXPECT_NE(e.find("build.layers"), std::string::npos) << e;
  EXPECT_NE(e.find("expected an integer"), std::string::npos) << e;
}

TEST(SceneLoader, NegativeThicknessIsOutOfRange) {
  const auto p = write_scene("neg.toml", kMinimal + "[deposition]\nthickness = -1e-3\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find(":7:"), std::string::npos) << e;
  EXPECT_NE(e.find("deposition.thickness"), std::string::npos) << e;
  EXPECT_NE(e.find("expected > 0"), std::string::npos) << e;
}

TEST(SceneLoader, MissingRequiredKey) {
  const auto p = write_scene("missing.toml", "[build]\nlayers = 2\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find("powder.kind"), std::string::npos) << e;
  EXPECT_NE(e.find("required key is missing"), std::string::npos) << e;
}

TEST(SceneLoader, MissingMaterialIsNamed) {
  const auto p = write_scene("mat.toml", "[build]\nlayers = 2\n\n[powder]\nkind = \"XX\"\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find(":5:"), std::string::npos) << e;
  EXPECT_NE(e.find("'XX' is not defined"), std::string::npos) << e;
  EXPECT_NE(e.find("RS, SS"), std::string::npos) << e;
  const auto q = write_scene("win.toml", kMinimal + "[apparatus.window]\nmaterial = \"sapphire\"\n");
  EXPECT_NE(error_of(q).find("apparatus.window.material"), std::string::npos);
}

TEST(SceneLoader, UnknownModelListsTheKnownOnes) {
  const auto p = write_scene("model.toml", kMinimal + "[thermal]\nmodel = \"fv9d\"\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find("unknown model 'fv9d'"), std::string::npos) << e;
  EXPECT_NE(e.find("column1d"), std::string::npos) << e;
}

TEST(SceneLoader, ModelKeysAreOnlyAllowedWithTheirModel) {
  const auto p = write_scene("modelkey.toml", kMinimal + "[compression]\nmodel = \"platform\"\nthickness = 1e-3\n");
  EXPECT_NE(error_of(p).find("unknown key"), std::string::npos);
}

TEST(SceneLoader, SetOverridesAndReportsItsOrigin) {
  const auto p = write_scene("set.toml", kMinimal);
  const auto s = load_scene(p, {"thermal.lamp.power=300", "powder.kind=RS"});
  EXPECT_EQ(std::get<double>(*s.scene.find("thermal.lamp.power")), 300.0);
  EXPECT_EQ(std::get<std::string>(*s.scene.find("powder.kind")), "RS");
  const std::string e = error_of(p, {"thermal.lamp.power=-5"});
  EXPECT_NE(e.find("--set thermal.lamp.power=-5"), std::string::npos) << e;
}

TEST(SceneLoader, TomlSyntaxErrorHasALine) {
  const auto p = write_scene("syntax.toml", "[build]\nlayers = = 2\n");
  EXPECT_NE(error_of(p).find(":2:"), std::string::npos);
}

TEST(SceneLoader, ResolvedSceneReloadsToTheSameHash) {
  const auto s = load_scene(kCases / "paper_ss_ground.toml", {"thermal.lamp.power=450.5"});
  const fs::path dir = fs::temp_directory_path() / "sinter_resolved_test";
  fs::create_directories(dir);
  std::ofstream(dir / "scene.resolved.toml") << s.resolved_scene_toml;
  std::ofstream(dir / "materials.resolved.toml") << s.resolved_materials_toml;
  const auto r = load_scene(dir / "scene.resolved.toml");
  EXPECT_EQ(r.hash, s.hash);
  EXPECT_EQ(std::get<double>(*r.scene.find("thermal.lamp.power")), 450.5);
}

// A choice table refuses a name it does not hold, naming the key and every choice: no value falls through to
// a default (the DEM scene's contact, rolling, wall, part, motion and move-end tables are such tables).
TEST(Choices, AnUnknownNameIsAnErrorNamingTheKeyAndTheChoices) {
  const sinter::coupling::Choices<int> c{{"none", 0}, {"cdt", 1}, {"epsd2", 2}};
  EXPECT_EQ(c.at("k", "epsd2"), 2);
  EXPECT_EQ(c.names(), (std::vector<std::string>{"none", "cdt", "epsd2"}));
  try {
    (void)c.at("granular.pairs.PS_PS.rolling", "spin");
    FAIL() << "an unknown choice was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "granular.pairs.PS_PS.rolling: unknown choice 'spin', expected one of none, cdt, epsd2");
  }
}
