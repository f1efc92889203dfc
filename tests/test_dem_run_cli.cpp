// dem-run as a user runs it: exit codes, error lines naming JSON pointers, and a
// summary.json that holds to schemas/summary.schema.json.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gransweep/json_schema.hpp"
#include "gransweep/scene_check_frames.hpp"
#include "gransweep/series_file.hpp"
#include "gransweep/summary.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using gransweep::testing::ScratchDir;

namespace {

struct Outcome {
  int exit_code;
  std::string err;
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Outcome dem_run(const std::string& args, const fs::path& work) {
  const fs::path err = work / "stderr.txt";
  const std::string cmd = std::string(DEM_RUN_PATH) + " " + args + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(err)};
}

fs::path write_scene(const fs::path& dir, const nlohmann::json& scene) {
  const fs::path p = dir / "scene.json";
  std::ofstream(p) << scene.dump(1);
  return p;
}

nlohmann::json pair_scene() {
  return nlohmann::json::parse(
      read_file(fs::path(GRANSWEEP_SOURCE_DIR) / "sweeps/scenes/free-pair.json"));
}

// --version prints the code version that summaries record, and exits 0.
TEST(DemRunCli, VersionIsTheCodeVersionOfTheSummaries) {
  const ScratchDir scratch("cli");
  const fs::path out = scratch.path() / "version.txt";
  const Outcome o = dem_run("--version >" + out.string(), scratch.path());
  EXPECT_EQ(o.exit_code, 0) << o.err;
  const std::string line = read_file(out);
  const std::string version = gransweep::provenance_json()["code_version"].get<std::string>();
  EXPECT_EQ(line.rfind("dem-run " + version + " (", 0), 0u) << line;
}

TEST(DemRunCli, RunsTheExampleSceneAndWritesAValidSummary) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  const Outcome o =
      dem_run((fs::path(GRANSWEEP_SOURCE_DIR) / "sweeps/scenes/free-pair.json").string() +
                  " --out " + (dir / "run").string() + " --threads 1 --quiet",
              dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  // --quiet: no progress, only the time-step line that names the limiting spring.
  EXPECT_EQ(o.err.rfind("dem-run: dt ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find("(set by the "), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  const nlohmann::json summary = nlohmann::json::parse(read_file(dir / "run/summary.json"));
  const std::string schema =
      read_file(fs::path(GRANSWEEP_SOURCE_DIR) / "schemas/summary.schema.json");
  const auto errors = gransweep::validate_against_schema(summary, schema.c_str());
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_EQ(summary["particles"], 2);
  EXPECT_EQ(summary["final_particles"].size(), 2u);
  EXPECT_LT(summary["energy"]["balance_error"].get<double>(), 1e-3);
  EXPECT_GT(summary["energy"]["dissipated"]["normal"].get<double>(), 0.0);
  EXPECT_EQ(summary["time_step"]["limiting_mode"], "rolling");
  for (const auto& entry : fs::directory_iterator(dir / "run"))  // no temp file left behind
    EXPECT_EQ(entry.path().filename(), "summary.json");
}

TEST(DemRunCli, BadSceneExitsTwoWithOneLinePerErrorNamingThePointer) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  nlohmann::json scene = pair_scene();
  scene["contact"]["mup"] = 0.4;     // typo: unknown key
  scene["density"] = "heavy";        // wrong type
  scene["particles"][1].erase("r");  // missing key
  const Outcome o =
      dem_run(write_scene(dir, scene).string() + " --out " + (dir / "run").string(), dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("error: /contact/mup: unknown key"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("error: /density:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("error: /particles/1"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "run"));  // nothing written for a refused scene
}

TEST(DemRunCli, DtAboveTheStableStepIsRefused) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  nlohmann::json scene = pair_scene();
  scene["time"] = {{"duration", 1e-4}, {"dt", 1e-6}};
  const Outcome o =
      dem_run(write_scene(dir, scene).string() + " --out " + (dir / "run").string(), dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("error: /time/dt:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("rolling"), std::string::npos) << o.err;
}

// A run of more than kMaxRunSteps steps is refused before it starts (run_limits.hpp).
TEST(DemRunCli, RunLongerThanTheStepCapIsRefused) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  nlohmann::json scene = pair_scene();
  scene["time"] = {{"duration", 1e3}};  // ~1e11 steps of ~1e-8 s
  const Outcome o =
      dem_run(write_scene(dir, scene).string() + " --out " + (dir / "run").string(), dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("error: /time/duration: time.duration 1000 s takes "), std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("above the limit of 1e+10 steps per run"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "run" / "summary.json"));
}

// --check-scenes answers each framed scene in order, as a run would load it: [] for one
// that can run, the run plan's lines for one that cannot (the step cap), the contract's
// for one that does not parse; a malformed frame is exit 2.
TEST(DemRunCli, CheckScenesAnswersEachFramedSceneInOrder) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  nlohmann::json too_long = pair_scene();
  too_long["time"] = {{"duration", 1e3}};
  const std::vector<std::string> scenes = {pair_scene().dump(), too_long.dump(1),
                                           R"({"kind":"simple_shear","colour":1})"};
  std::ofstream(dir / "request") << gransweep::scene_check_request(scenes);
  const fs::path answers = dir / "answers";
  Outcome o =
      dem_run("--check-scenes <" + (dir / "request").string() + " >" + answers.string(), dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto got = gransweep::read_scene_check_answers(read_file(answers), scenes.size());
  EXPECT_TRUE(got[0].empty());
  ASSERT_EQ(got[1].size(), 1u);
  EXPECT_EQ(got[1][0].rfind("/time/duration: time.duration 1000 s takes ", 0), 0u) << got[1][0];
  EXPECT_NE(got[1][0].find("above the limit of 1e+10 steps per run"), std::string::npos);
  ASSERT_FALSE(got[2].empty());
  EXPECT_EQ(got[2][0].rfind("/colour: unknown key", 0), 0u) << got[2][0];

  std::ofstream(dir / "short") << "100\n{}";
  o = dem_run("--check-scenes <" + (dir / "short").string() + " >" + answers.string(), dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("error: --check-scenes: the input ends inside a scene of 100 bytes"),
            std::string::npos)
      << o.err;
}

TEST(DemRunCli, ViolentImpactStopsWithExitThreeNamingStepAndParticles) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  nlohmann::json scene = pair_scene();
  scene["particles"][0]["v"] = {400.0, 0.0, 0.0};
  const Outcome o =
      dem_run(write_scene(dir, scene).string() + " --out " + (dir / "run").string(), dir);
  EXPECT_EQ(o.exit_code, 3) << o.err;
  EXPECT_NE(o.err.find("numerical failure: step "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("particles 0 and 1 overlap by"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "run/summary.json"));
}

TEST(DemRunCli, MissingOutOptionIsAUsageError) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  const Outcome o = dem_run(write_scene(dir, pair_scene()).string(), dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("--out"), std::string::npos) << o.err;
}

TEST(DemRunCli, UnreadableSceneFileIsInvalidInput) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  const Outcome o = dem_run((dir / "nope.json").string() + " --out " + (dir / "run").string(), dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("nope.json"), std::string::npos) << o.err;
}

}  // namespace

namespace {

TEST(DemRunCli, PrepareOnlyWritesTheSpecimenAndASpecimenSummary) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  const nlohmann::json scene = {{"kind", "simple_shear"},
                                {"specimen", {{"scale", 0.03}}},
                                {"numerics", {{"rotational_inertia_scale", 100}}}};
  const Outcome o = dem_run(write_scene(dir, scene).string() + " --out " + (dir / "run").string() +
                                " --prepare-only --quiet",
                            dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(fs::exists(dir / "run/specimen.h5"));
  const nlohmann::json summary = nlohmann::json::parse(read_file(dir / "run/summary.json"));
  EXPECT_EQ(summary["kind"], "specimen");
  EXPECT_GT(summary["specimen"]["solid_fraction_periodic"].get<double>(), 0.55);
  EXPECT_LT(std::abs(summary["specimen"]["stress_error"].get<double>()), 0.01);
  const std::string schema =
      read_file(fs::path(GRANSWEEP_SOURCE_DIR) / "schemas/summary.schema.json");
  const auto errors = gransweep::validate_against_schema(summary, schema.c_str());
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_FALSE(fs::exists(dir / "run/series.h5"));  // nothing sheared

  // The shear phase's settings do not change the specimen, so a sweep over them shears
  // one and the same specimen.
  nlohmann::json other = scene;
  other["contact"] = {{"mu_p", 0.8}, {"mu_r", 0.0}};
  other["loading"] = {{"shear_velocity", 2.0}};
  const Outcome o2 = dem_run(write_scene(dir, other).string() + " --out " +
                                 (dir / "run2").string() + " --prepare-only --quiet",
                             dir);
  ASSERT_EQ(o2.exit_code, 0) << o2.err;
  const std::string diff =
      "h5diff " + (dir / "run/specimen.h5").string() + " " + (dir / "run2/specimen.h5").string();
  EXPECT_EQ(std::system(diff.c_str()), 0);
}

// A specimen file that does not exist is invalid input (exit 2), named by its pointer.
TEST(DemRunCli, MissingSpecimenFileExitsTwoNamingThePointer) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  const nlohmann::json scene = {{"kind", "simple_shear"},
                                {"specimen", {{"scale", 0.03}, {"file", "nope.h5"}}}};
  const Outcome o = dem_run(
      write_scene(dir, scene).string() + " --out " + (dir / "run").string() + " --quiet", dir);
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("/specimen/file: cannot read "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("nope.h5"), std::string::npos) << o.err;
}

// A specimen file that cannot be read as a specimen is invalid input (exit 2, not
// retried) naming the pointer, whatever is wrong with it, and nothing blocks on a FIFO.
TEST(DemRunCli, UnreadableSpecimenFilesExitTwoNamingThePointer) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  { std::ofstream(dir / "text.h5") << "not HDF5\n"; }
  ASSERT_EQ(::mkfifo((dir / "fifo.h5").c_str(), 0600), 0);
  // A valid HDF5 file that is not a specimen, and the same file cut in half.
  gransweep::write_series((dir / "series.h5").string(), {{"step", "1", "step", {1.0, 2.0}}},
                          nlohmann::json::object());
  fs::copy_file(dir / "series.h5", dir / "truncated.h5");
  fs::resize_file(dir / "truncated.h5", fs::file_size(dir / "series.h5") / 2);
  for (const char* name : {"text.h5", "fifo.h5", "series.h5", "truncated.h5"}) {
    SCOPED_TRACE(name);
    const nlohmann::json scene = {{"kind", "simple_shear"},
                                  {"specimen", {{"scale", 0.03}, {"file", name}}}};
    const Outcome o = dem_run(write_scene(dir, scene).string() + " --out " +
                                  (dir / (std::string("run-") + name)).string() + " --quiet",
                              dir);
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_NE(o.err.find("error: /specimen/file: cannot read \"" + (dir / name).string() +
                         "\" as a specimen: "),
              std::string::npos)
        << o.err;
  }
}

// A preparation that cannot settle within max_steps is final (exit 3, which dem-sweep does
// not retry), and the message names the criteria and the scene keys that set them.
TEST(DemRunCli, PreparationThatDoesNotSettleExitsThreeNamingTheKeys) {
  const ScratchDir scratch("cli");
  const fs::path& dir = scratch.path();
  const nlohmann::json scene = {
      {"kind", "simple_shear"},
      {"specimen", {{"scale", 0.03}, {"preparation", {{"max_steps", 50}}}}},
      {"numerics", {{"rotational_inertia_scale", 100}}}};
  const Outcome o = dem_run(write_scene(dir, scene).string() + " --out " + (dir / "run").string() +
                                " --prepare-only --quiet",
                            dir);
  EXPECT_EQ(o.exit_code, 3) << o.err;
  EXPECT_NE(o.err.find("did not reach equilibrium in 50 steps"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("/specimen/preparation/stress_tolerance"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "run/specimen.h5"));
}

}  // namespace
