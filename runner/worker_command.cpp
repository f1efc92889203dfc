#include "worker_command.hpp"

#include "gransweep/run_dir_names.hpp"

namespace gransweep::runner {

const char* task_word(WorkerTask task) {
  switch (task) {
    case WorkerTask::kPrepare:
      return "prepare";
    case WorkerTask::kResume:
      return "resume";
    default:
      return "run";
  }
}

std::vector<std::string> worker_arguments(WorkerTask task, const std::filesystem::path& run_dir,
                                          const std::string& threads) {
  std::vector<std::string> args;
  if (task == WorkerTask::kResume) {
    args = {"--resume", run_dir.string()};
  } else {
    args = {(run_dir / gransweep::run_dir::kScene).string(), "--out", run_dir.string()};
    if (task == WorkerTask::kPrepare) args.push_back("--prepare-only");
  }
  // progress.json: what the runner's ETA reads of a running job.
  args.insert(args.end(), {"--progress-file", (run_dir / gransweep::run_dir::kProgress).string(),
                           "--quiet", "--threads", threads});
  return args;
}

std::string worker_run_dir(const std::vector<std::string>& argv) {
  if (argv.empty() || std::filesystem::path(argv[0]).filename() != "dem-run") return {};
  for (std::size_t i = 1; i + 1 < argv.size(); ++i) {
    if (argv[i] == "--out" || argv[i] == "--resume") return argv[i + 1];
  }
  return {};
}

}  // namespace gransweep::runner
