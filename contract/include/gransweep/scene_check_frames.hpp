// The framed exchange of `dem-run --check-scenes`, which dem-sweep submit uses to have the
// kernel check every distinct scene of a spec against the run plan (run_plan.hpp) in one
// process, before anything is stored. Written once here for both sides.
//   request (dem-run's stdin):  per scene "<N>\n" then the N bytes of its JSON text; EOF ends.
//   answer (dem-run's stdout):  per scene, in order, one line: a compact JSON array of its
//                               error lines ("<pointer>: ..."), [] when it can run.
#pragma once

#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace gransweep {

// The request for these scene texts.
std::string scene_check_request(const std::vector<std::string>& scene_texts);

// The next scene text of a request, or nullopt at its end. Throws InvalidInput on a
// malformed frame (not a byte count, a count above kMaxSceneFileBytes, a short text).
std::optional<std::string> read_scene_check_frame(std::istream& in);

// One answer line, with its newline.
std::string scene_check_answer(const std::vector<std::string>& errors);

// The answers of `expected` scenes, in order. Throws std::runtime_error when the text is
// not exactly that many answer lines.
std::vector<std::vector<std::string>> read_scene_check_answers(const std::string& text,
                                                               std::size_t expected);

}  // namespace gransweep
