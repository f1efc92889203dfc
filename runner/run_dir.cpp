#include "run_dir.hpp"

#include <algorithm>
#include <cstring>
#include <deque>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "campaign_db.hpp"
#include "gransweep/atomic_file.hpp"
#include "gransweep/json_input.hpp"
#include "gransweep/run_dir_file.hpp"
#include "gransweep/run_dir_names.hpp"
#include "gransweep/scene_data.hpp"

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

// The last `lines` lines of worker.log written by the latest attempt (after its header),
// from the log's last kLogTailBytes (a worker may write a log of any size, or none).
std::string log_tail(const fs::path& log, std::size_t lines) {
  constexpr std::uintmax_t kLogTailBytes = 256 << 10;
  std::string text;
  try {
    text = read_run_dir_file(log, kLogTailBytes, Oversize::kReadTail);
  } catch (const RunDirFileError& e) {
    return e.what();
  }
  std::istringstream in(text);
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
nlohmann::json run_scene(const std::string& scene_json, bool specimen_job,
                         const std::string& specimen_file) {
  nlohmann::json scene = parse_json_input(scene_json);  // the database may be hostile too
  if (!specimen_file.empty()) scene["specimen"]["file"] = specimen_file;
  if (!specimen_job && scene.value("kind", "") == to_string(SceneKind::kSimpleShear)) {
    nlohmann::json& out = scene["output"];
    if (!out.is_object()) out = nlohmann::json::object();
    if (!out.contains("checkpoint_every_minutes") || out["checkpoint_every_minutes"] == 10 ||
        out["checkpoint_every_minutes"] == 10.0) {
      out["checkpoint_every_minutes"] = 1;
    }
  }
  return scene;
}

namespace {

// True when the directory's scene.json holds the same JSON as `expected` (dem-run rewrites
// the file of a shear run, so the text may differ while the scene is the same).
bool holds_scene(const fs::path& dir, const nlohmann::json& expected) {
  try {
    return parse_json_input(
               read_run_dir_file(dir / gransweep::run_dir::kScene, kMaxJsonFileBytes)) == expected;
  } catch (const std::exception&) {  // missing, not a regular file, not JSON: not this job's
    return false;
  }
}

}  // namespace

RunDirPlan plan_run_dir(const fs::path& runs_root, const ClaimedJob& job) {
  RunDirPlan plan;
  for (const std::string* h : {&job.hash, &job.depends_on}) {
    if ((h == &job.hash || !h->empty()) && !is_job_hash(*h)) {
      plan.error = "the database holds an invalid job hash \"" + h->substr(0, 80) +
                   "\" (64 lower-case hex digits expected); refusing to use it as a path";
      return plan;
    }
  }
  plan.dir = runs_root / job.hash;
  std::error_code ec;
  fs::create_directories(plan.dir, ec);
  // A run directory must be a real directory inside the runs root, not a symlink to
  // somewhere else (the runner deletes and writes files in it).
  if (fs::is_symlink(plan.dir, ec) || !fs::is_directory(fs::symlink_status(plan.dir, ec))) {
    plan.error =
        "the run directory " + plan.dir.string() + " is a symlink or not a directory; refusing it";
    return plan;
  }
  remove_partial_files(plan.dir);
  const std::string specimen_file =
      job.depends_on.empty()
          ? std::string()
          : (runs_root / job.depends_on / gransweep::run_dir::kSpecimen).string();
  nlohmann::json scene;
  try {
    scene = run_scene(job.scene_json, job.specimen_job, specimen_file);
  } catch (const std::exception& e) {
    plan.error = std::string("the database holds a job scene that is not JSON: ") + e.what();
    return plan;
  }
  if (holds_scene(plan.dir, scene)) {
    if (fs::exists(plan.dir / gransweep::run_dir::kSummary)) {
      try {
        plan.summary = read_summary(plan.dir);
        const auto prov = plan.summary.json.find("provenance");
        if (prov != plan.summary.json.end() && prov->is_object() &&
            prov->value("code_version", "") == code_version()) {
          plan.kind = RunDirPlan::kIngest;
          return plan;
        }
      } catch (const SummaryError&) {
      }
    } else if (fs::exists(plan.dir / gransweep::run_dir::kCheckpoint)) {
      plan.kind = RunDirPlan::kResume;
      return plan;
    }
  }
  plan.summary = {};
  for (const char* stale : {gransweep::run_dir::kSummary, gransweep::run_dir::kCheckpoint})
    fs::remove(plan.dir / stale, ec);
  try {
    write_file_atomically((plan.dir / gransweep::run_dir::kScene).string(), scene.dump(2) + "\n");
  } catch (const std::exception& e) {
    plan.error = std::string("cannot write scene.json: ") + e.what();
    return plan;
  }
  plan.kind = RunDirPlan::kFresh;
  return plan;
}

}  // namespace gransweep::runner
