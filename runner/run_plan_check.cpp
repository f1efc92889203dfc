#include "run_plan_check.hpp"

#include <stdexcept>

#include "command.hpp"
#include "gransweep/message_text.hpp"
#include "gransweep/scene_check_frames.hpp"

namespace gransweep::runner {

std::vector<std::vector<std::string>> check_run_plans(const std::string& dem_run,
                                                      const std::vector<std::string>& scene_texts) {
  if (scene_texts.empty()) return {};
  const CommandResult r =
      run_command({dem_run, "--check-scenes"}, scene_check_request(scene_texts));
  const std::string failed = "cannot check the scenes' run plan: " + dem_run + " --check-scenes ";
  const std::string said = r.err.empty() ? "" : ": " + echoed(r.err, kMaxErrorLineChars);
  if (r.exit_code < 0) throw std::runtime_error(failed + "did not start" + said);
  if (r.exit_code != 0) {
    throw std::runtime_error(failed + "exited with status " + std::to_string(r.exit_code) + said);
  }
  try {
    return read_scene_check_answers(r.out, scene_texts.size());
  } catch (const std::exception& e) {
    throw std::runtime_error(failed + "answered wrongly: " + e.what());
  }
}

}  // namespace gransweep::runner
