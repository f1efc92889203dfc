// Process control of the local executor's workers: starting dem-run with its output in
// the run directory's log, recognising a worker by its command line, and waiting for one
// to exit.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace gransweep::runner {

// Starts argv (program first) in its own process group, stdin /dev/null, stdout and
// stderr to log_fd, dying with the runner; the runner's SIGINT/SIGTERM handlers are not
// inherited. Returns the pid, or -1 (errno set) when fork failed.
pid_t spawn_worker(const std::vector<std::string>& args, int log_fd);

// The arguments of a live process, or empty when it is gone (or a zombie).
std::vector<std::string> process_args(long pid);

// A dem-run process whose --out or --resume is run_dir (so a recycled pid is never
// killed by mistake).
bool is_worker_of(long pid, const std::string& run_dir);

// Sleeps up to `timeout`, or until a worker exits (SIGCHLD, blocked by run_local so it
// is taken here) or a stop signal arrives: a finished job's successor starts at once.
void wait_for_child_or(std::chrono::milliseconds timeout);

}  // namespace gransweep::runner
