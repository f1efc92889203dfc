#include "gransweep/scene_check_frames.hpp"

#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "gransweep/errors.hpp"
#include "gransweep/run_limits.hpp"

namespace gransweep {

std::string scene_check_request(const std::vector<std::string>& scene_texts) {
  std::string out;
  for (const std::string& text : scene_texts) out += std::to_string(text.size()) + "\n" + text;
  return out;
}

std::optional<std::string> read_scene_check_frame(std::istream& in) {
  std::string count;
  if (!std::getline(in, count)) return std::nullopt;
  if (count.empty() || count.size() > 20 ||
      count.find_first_not_of("0123456789") != std::string::npos) {
    throw InvalidInput(
        {"--check-scenes: expected a byte count line, got \"" + count.substr(0, 40) + "\""});
  }
  const unsigned long long n = std::stoull(count);
  if (n > kMaxSceneFileBytes) {
    throw InvalidInput({"--check-scenes: a scene of " + count + " bytes, above the limit of " +
                        std::to_string(kMaxSceneFileBytes)});
  }
  std::string text(n, '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(n))) {
    throw InvalidInput({"--check-scenes: the input ends inside a scene of " + count + " bytes"});
  }
  return text;
}

std::string scene_check_answer(const std::vector<std::string>& errors) {
  return nlohmann::json(errors).dump() + "\n";
}

std::vector<std::vector<std::string>> read_scene_check_answers(const std::string& text,
                                                               std::size_t expected) {
  std::vector<std::vector<std::string>> answers;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const nlohmann::json a = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    bool ok = a.is_array();
    for (const auto& e : a) ok = ok && e.is_string();
    if (!ok)
      throw std::runtime_error("answer " + std::to_string(answers.size() + 1) +
                               " is not a JSON array of strings");
    answers.push_back(a.get<std::vector<std::string>>());
  }
  if (answers.size() != expected) {
    throw std::runtime_error(std::to_string(answers.size()) + " answers for " +
                             std::to_string(expected) + " scenes");
  }
  return answers;
}

}  // namespace gransweep
