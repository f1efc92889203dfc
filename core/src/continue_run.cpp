#include "gransweep/continue_run.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "gransweep/errors.hpp"
#include "gransweep/input_file.hpp"
#include "gransweep/json_input.hpp"
#include "gransweep/message_text.hpp"
#include "gransweep/run_dir_names.hpp"
#include "gransweep/run_limits.hpp"
#include "gransweep/summary.hpp"

namespace gransweep {
namespace {

namespace fs = std::filesystem;

std::string shown(double x) {
  return nlohmann::json(x).dump();
}

// The scene text with the new end of the loading, checked against the run's own.
nlohmann::json extended_scene(nlohmann::json scene_json, const Scene& scene,
                              const ContinueTarget& target) {
  if (scene.loading.mode == LoadingMode::kCyclic) {
    if (!target.to_cycles)
      throw InvalidInput({"--to-strain: the run is cyclic: give --to-cycles N (N > " +
                          std::to_string(scene.loading.cycles) + ")"});
    if (*target.to_cycles <= scene.loading.cycles || *target.to_cycles > 100000)
      throw InvalidInput({"--to-cycles: " + std::to_string(*target.to_cycles) +
                          " must be above the run's " + std::to_string(scene.loading.cycles) +
                          " cycles and at most 100000"});
    scene_json["loading"]["cycles"] = *target.to_cycles;
  } else {
    if (!target.to_strain)
      throw InvalidInput({"--to-cycles: the run is monotonic: give --to-strain S (S > " +
                          shown(scene.loading.max_strain) + ")"});
    if (!(*target.to_strain > scene.loading.max_strain) || *target.to_strain > 10)
      throw InvalidInput({"--to-strain: " + shown(*target.to_strain) +
                          " must be above the run's max_strain " + shown(scene.loading.max_strain) +
                          " and at most 10"});
    scene_json["loading"]["max_strain"] = *target.to_strain;
  }
  return scene_json;
}

}  // namespace

Scene prepare_continuation(const std::string& dir, const ContinueTarget& target) {
  const std::string scene_path = run_dir::in(dir, run_dir::kScene);
  if (!fs::is_regular_file(scene_path))
    throw InvalidInput({"--continue: " + echoed(dir) + " holds no " + run_dir::kScene +
                        " (give the run directory of a shear run)"});
  const std::string text = read_regular_file(scene_path, {kMaxSceneFileBytes});
  const std::string scene_dir = fs::absolute(dir).string();  // as load_scene_file resolves
  const Scene scene = load_scene_text(text, scene_dir);
  if (scene.kind != SceneKind::kSimpleShear)
    throw InvalidInput({"--continue: " + echoed(dir) + " holds a " +
                        std::string(to_string(scene.kind)) +
                        " scene; only simple_shear runs go on"});
  const nlohmann::json json = extended_scene(parse_json_input(text), scene, target);
  const Scene extended = load_scene_text(json.dump(), scene_dir);

  const std::string summary = run_dir::in(dir, run_dir::kSummary);
  const std::string checkpoint = run_dir::in(dir, run_dir::kCheckpoint);
  const std::string from = run_dir::in(dir, run_dir::kContinue);
  const bool finished = fs::exists(summary);
  if (finished || !fs::exists(checkpoint)) {
    if (!fs::is_regular_file(from))
      throw InvalidInput({"--continue: " + echoed(dir) + " has no " + run_dir::kContinue +
                          (finished ? " (a run by a dem-run older than --continue)"
                                    : " and no " + std::string(run_dir::kCheckpoint)) +
                          ": nothing to go on from"});
    // A copy, then a rename: a checkpoint is never seen half written.
    const std::string partial = checkpoint + ".tmp";
    fs::copy_file(from, partial, fs::copy_options::overwrite_existing);
    fs::rename(partial, checkpoint);
  }
  // Summary first: killed in between, DIR is the old run interrupted, which --resume
  // finishes as it was.
  fs::remove(summary);
  write_file_atomically(scene_path, json.dump(2) + "\n");
  return extended;
}

}  // namespace gransweep
