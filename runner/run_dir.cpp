#include "run_dir.hpp"

#include <algorithm>
#include <cstring>
#include <deque>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

namespace gransweep::runner {

namespace fs = std::filesystem;

bool is_job_hash(const std::string& h) {
  return h.size() == 64 && std::all_of(h.begin(), h.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

// "killed by SIGXFSZ (File size limit exceeded)": the first line of a killed job's error.
std::string killed_by(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  const char* what = ::strsignal(sig);
  return std::string("killed by ") +
         (abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig)) +
         (what ? std::string(" (") + what + ")" : std::string());
}

// Leftovers of an attempt that was killed: the temporary files of its atomic writes
// (name.tmp, name.tmp.PID). Only called while no worker of the job runs.
void remove_partial_files(const fs::path& run_dir) {
  static const std::regex partial(R"(.*\.tmp(\.[0-9]+)?)");
  std::error_code ec;
  for (fs::directory_iterator it(run_dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (std::regex_match(it->path().filename().string(), partial)) fs::remove(it->path(), ec);
  }
}

// The last `lines` lines of worker.log written by the latest attempt (after its header).
std::string log_tail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log, std::ios::binary);
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("=== dem-sweep: attempt", 0) == 0) {
      tail.clear();
      continue;
    }
    tail.push_back(line);
    if (tail.size() > lines) tail.pop_front();
  }
  std::string out;
  for (const auto& l : tail) out += (out.empty() ? "" : "\n") + l;
  return out;
}

// The scene a worker runs: the job's scene, and for shear scenes a checkpoint at least
// every minute unless the scene asks for another cadence than the default (10 min). A
// specimen job's scene is run as it is; a run job with a specimen job gets that job's
// specimen.h5 as its specimen.file (specimen_file, absolute).
std::string run_scene_text(const std::string& scene_json, bool specimen_job,
                           const std::string& specimen_file) {
  nlohmann::json scene = nlohmann::json::parse(scene_json);
  if (!specimen_file.empty()) scene["specimen"]["file"] = specimen_file;
  if (!specimen_job && scene.value("kind", "") == "simple_shear") {
    nlohmann::json& out = scene["output"];
    if (!out.is_object()) out = nlohmann::json::object();
    if (!out.contains("checkpoint_every_minutes") || out["checkpoint_every_minutes"] == 10 ||
        out["checkpoint_every_minutes"] == 10.0) {
      out["checkpoint_every_minutes"] = 1;
    }
  }
  return scene.dump(2) + "\n";
}

}  // namespace gransweep::runner
