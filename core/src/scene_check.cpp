#include "gransweep/scene_check.hpp"

#include "gransweep/errors.hpp"
#include "gransweep/scene.hpp"
#include "gransweep/scene_check_frames.hpp"

namespace gransweep {

void check_scenes(std::istream& in, std::ostream& out) {
  while (const auto text = read_scene_check_frame(in)) {
    std::vector<std::string> errors;
    try {
      load_scene_text(*text);
    } catch (const InvalidInput& e) {
      errors = e.errors();
    } catch (const std::exception& e) {  // what a run would stop on with exit 1
      errors = {e.what()};
    }
    out << scene_check_answer(errors);
  }
  out.flush();
}

}  // namespace gransweep
