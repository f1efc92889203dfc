#include "worker_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <ctime>
#include <fstream>

#include "worker_command.hpp"

namespace gransweep::runner {

pid_t spawn_worker(const std::vector<std::string>& args, int fd) {
  std::vector<std::string> copy = args;  // execv wants mutable strings
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  // SIGINT and SIGTERM stay blocked across fork: a signal sent to the new worker before
  // it drops the runner's handlers must not be caught by a copy of them (and lost);
  // it stays pending and acts with the default disposition once unblocked.
  sigset_t stop_signals, saved_mask;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &stop_signals, &saved_mask);
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Own process group (a terminal's Ctrl-C reaches the runner only, which stops the
    // workers itself); dies with the runner (a SIGKILLed runner leaves no orphans).
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(1);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, STDIN_FILENO);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigdelset(&saved_mask, SIGCHLD);  // the runner's own block of SIGCHLD
    ::sigprocmask(SIG_SETMASK, &saved_mask, nullptr);
    ::execv(argv[0], argv.data());
    const char msg[] = "dem-sweep: cannot execute dem-run\n";
    if (::write(STDERR_FILENO, msg, sizeof msg - 1) < 0) {
    }
    ::_exit(127);
  }
  ::sigprocmask(SIG_SETMASK, &saved_mask, nullptr);
  return pid;
}

// The arguments of a live process, or empty when it is gone (or a zombie).
std::vector<std::string> process_args(long pid) {
  std::vector<std::string> out;
  {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return out;
    const auto paren = line.rfind(')');
    if (paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] == 'Z') {
      return out;
    }
  }
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
  std::string arg;
  while (std::getline(in, arg, '\0')) out.push_back(arg);
  return out;
}

// A dem-run process whose --out or --resume is run_dir (so a recycled pid is never
// killed by mistake).
bool is_worker_of(long pid, const std::string& run_dir) {
  return !run_dir.empty() && worker_run_dir(process_args(pid)) == run_dir;
}

// Sleeps up to `timeout`, or until a worker exits (SIGCHLD, blocked by run_local so it
// is taken here) or a stop signal arrives: a finished job's successor starts at once.
void wait_for_child_or(std::chrono::milliseconds timeout) {
  sigset_t child;
  sigemptyset(&child);
  sigaddset(&child, SIGCHLD);
  const timespec ts{0, static_cast<long>(timeout.count()) * 1000000L};
  ::sigtimedwait(&child, nullptr, &ts);
}

}  // namespace gransweep::runner
