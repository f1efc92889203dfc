// The contract's scene parsing plus the run plan (gransweep/scene.hpp).
#include "gransweep/errors.hpp"
#include "gransweep/run_plan.hpp"
#include "gransweep/scene.hpp"

namespace gransweep {
namespace {

Scene with_run_plan_checked(Scene scene) {
  if (auto plan = check_run_plan(scene); !plan.empty()) throw InvalidInput(std::move(plan));
  return scene;
}

}  // namespace

Scene load_scene_text(const std::string& json_text, const std::string& source_dir) {
  return with_run_plan_checked(parse_scene_text(json_text, source_dir));
}

Scene load_scene_file(const std::string& path) {
  return with_run_plan_checked(parse_scene_file(path));
}

}  // namespace gransweep
