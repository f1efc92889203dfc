#include "executor.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "campaign_db.hpp"
#include "core_count.hpp"
#include "disk_reserve.hpp"
#include "gransweep/atomic_file.hpp"
#include "gransweep/exit_codes.hpp"
#include "gransweep/message_text.hpp"
#include "gransweep/progress_file.hpp"
#include "gransweep/run_dir_file.hpp"
#include "gransweep/run_dir_names.hpp"
#include "ingest.hpp"
#include "job_queue.hpp"
#include "precision.hpp"
#include "run_dir.hpp"
#include "run_display.hpp"
#include "runner_lock.hpp"
#include "worker_command.hpp"
#include "worker_process.hpp"

#ifndef GRANSWEEP_DEM_RUN_PATH
#define GRANSWEEP_DEM_RUN_PATH ""
#endif

namespace gransweep::runner {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

bool is_executable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

struct Worker {
  std::string hash;
  std::string scene_json;
  fs::path run_dir;
  bool resumed = false;
  bool cancelled = false;  // its job was cancelled: SIGTERMed, the state stays cancelled
  bool stopping = false;   // the runner is stopping: SIGTERMed, the job goes back to pending
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

class Runner {
 public:
  Runner(const RunOptions& o, std::string dem_run, CampaignDb& db, DiskReserve& reserve)
      : o_(o), dem_run_(std::move(dem_run)), db_(db), reserve_(reserve), host_(host_name()) {
    // The cores this runner may use (taskset, cgroup quota), shared out: a given
    // --threads sets how many workers fit, given --workers how many threads each gets.
    cores_ = usable_cores();
    workers_ = o.workers > 0 ? o.workers : std::max(1, cores_ / std::max(1, o.threads));
    threads_ = o.threads > 0 ? o.threads : std::max(1, cores_ / workers_);
    runs_root_ = fs::absolute(fs::path(o.db_path + ".runs")).lexically_normal();
  }

  // The loop, stopped cleanly if the database's file system fills up (see disk_reserve.hpp).
  int run() {
    try {
      return run_jobs();
    } catch (const DbError& e) {
      if (!e.disk_full()) throw;
      return stop_on_full_disk(e);
    }
  }

 private:
  int run_jobs() {
    if (!o_.quiet) {
      std::cerr << "dem-sweep: " << workers_ << (workers_ == 1 ? " worker" : " workers") << " x "
                << threads_ << (threads_ == 1 ? " thread" : " threads") << " (" << cores_
                << (cores_ == 1 ? " usable core" : " usable cores")
                << ": the affinity mask and cgroup quota)\n";
    }
    recover();
    grow_precision_points(db_, o_.campaign);  // what a killed runner may not have added
    auto next_claim = Clock::now();
    auto next_cancel_check = Clock::now();
    while (true) {
      const bool reaped = reap();
      if (g_stop_signal) break;
      if (reaped) grow_precision_points(db_, o_.campaign);
      const auto now = Clock::now();
      if (!live_.empty() && now >= next_cancel_check) {
        check_cancelled();
        next_cancel_check = now + std::chrono::milliseconds(500);
      }
      bool idle = false;
      if (static_cast<int>(live_.size()) < workers_ && (reaped || now >= next_claim)) {
        const std::size_t started = claim_and_start(workers_ - static_cast<int>(live_.size()));
        idle = started == 0 && live_.empty();
        next_claim =
            now + (o_.follow ? std::chrono::milliseconds(1000) : std::chrono::milliseconds(250));
        if (started > 0) next_claim = now;  // maybe more to claim on the next turn
      }
      progress(false);
      if (idle && !o_.follow) {
        // Done, or what is left waits for jobs another host holds (see recover()).
        if (counts()["pending"] == 0 || (claimed_ == 0 && !foreign_running().empty())) break;
      }
      wait_for_child_or(std::chrono::milliseconds(20));
    }
    if (g_stop_signal) {
      stop_workers();
      progress(true);
      if (!o_.quiet)
        std::cerr << "dem-sweep: stopped by signal " << g_stop_signal
                  << "; the jobs that were running are pending again\n";
      return exit_code::kStoppedBySignal;
    }
    progress(true);
    const JobCounts runs = scope_counts(db_, o_.campaign, "run"),
                    specimens = scope_counts(db_, o_.campaign, "specimen");
    std::cerr << finished_line(runs, specimens) << "\n";
    return finished_exit_code(runs, specimens);
  }

  // Stops every worker without writing their outcome (the database takes no writes), then
  // frees the reserve and puts this host's running jobs back to pending in that space.
  int stop_on_full_disk(const DbError& e) {
    for (auto& [pid, w] : live_) ::kill(pid, SIGTERM);
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (!live_.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, Clock::now() < deadline ? WNOHANG : 0);
      if (pid < 0 && errno == EINTR) continue;
      if (pid < 0) break;
      if (pid == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (Clock::now() >= deadline) {
          for (auto& [p, w] : live_) ::kill(p, SIGKILL);
        }
        continue;
      }
      if (auto it = live_.find(pid); it != live_.end()) {
        remove_partial_files(it->second.run_dir);
        live_.erase(it);
      }
    }
    reserve_.release();
    std::string requeued;
    try {
      Transaction t(db_);
      Statement u(db_.handle(),
                  "UPDATE jobs SET state = 'pending', attempts = max(attempts - 1, 0), pid = NULL "
                  "WHERE state = 'running' AND slurm_job IS NULL AND host = ?");
      u.bind(1, host_);
      u.run();
      const int n = sqlite3_changes(db_.handle());
      t.commit();
      requeued = std::to_string(n) + " running job" + (n == 1 ? " is" : "s are") + " pending again";
    } catch (const DbError&) {
      requeued =
          "its running jobs could not be put back now (the next dem-sweep run on this host does "
          "it)";
    }
    progress(true);
    std::cerr << "dem-sweep: error: " << describe_file_system(o_.db_path)
              << ", which holds the database " << echoed(o_.db_path) << ", is full ("
              << echoed(e.what()) << "): the runner stopped; " << requeued
              << ". Free space there and run again.\n";
    return kExitDiskFull;
  }

  // Jobs left 'running' by a runner that died: kill their orphan workers, if any, and
  // put them back to pending (undoing the claim).
  void recover() {
    struct Orphan {
      long pid;
      std::string run_dir;
    };
    std::vector<Orphan> orphans;
    {
      // A worker runs in runs_root_/<hash> (its command line says so), whatever the
      // stored run_dir: a moved database stores it relative.
      Statement s(db_.handle(),
                  "SELECT pid, hash FROM jobs WHERE state IN ('running', 'cancelled') AND "
                  "pid IS NOT NULL AND run_dir IS NOT NULL AND host = ?");
      s.bind(1, host_);
      while (s.step()) {
        orphans.push_back(
            {static_cast<long>(s.column_int(0)), (runs_root_ / s.column_text(1)).string()});
      }
    }
    for (const Orphan& w : orphans) {
      if (w.pid <= 0 || w.pid == ::getpid() || !is_worker_of(w.pid, w.run_dir)) continue;
      ::kill(static_cast<pid_t>(w.pid), SIGKILL);
      const auto deadline = Clock::now() + std::chrono::seconds(10);
      while (!process_args(w.pid).empty() && Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    Transaction t(db_);
    // This host's jobs have no worker any more (killed above, or dead with their runner),
    // nor have the Slurm executor's claims that never reached sbatch. Jobs in Slurm's
    // hands (slurm_job set) stay running: the Slurm executor adopts them.
    Statement u(db_.handle(),
                "UPDATE jobs SET state = 'pending', attempts = max(attempts - 1, 0), pid = NULL "
                "WHERE state = 'running' AND slurm_job IS NULL AND "
                "(host = ? OR host = 'slurm' OR host IS NULL)");
    u.bind(1, host_);
    u.run();
    t.commit();
    // Another host's workers cannot be seen from here: they may still be running (a
    // runner there lost its lock with its network), so their jobs are not run twice.
    for (const auto& [host, n] : foreign_running()) {
      std::cerr << "dem-sweep: warning: " << n << " job" << (n == 1 ? " is" : "s are")
                << " marked running on host " << host
                << ", whose runner stopped without putting them back; they are left alone. "
                   "Once no worker of them runs there, `dem-sweep retry --db "
                << o_.db_path << " --host " << host << "` queues them again\n";
    }
  }

  // Jobs of the scope marked running (outside Slurm) by a runner on another host.
  std::map<std::string, long long> foreign_running() {
    std::map<std::string, long long> out;
    Statement s(db_.handle(), in_scope("SELECT host, count(*) FROM jobs WHERE state = 'running' "
                                       "AND slurm_job IS NULL AND host <> ?2 AND host <> 'slurm' "
                                       "AND ",
                                       " GROUP BY host")
                                  .c_str());
    s.bind(1, o_.campaign).bind(2, host_);
    while (s.step()) out[s.column_text(0)] = s.column_int(1);
    return out;
  }

  JobCounts counts() { return scope_counts(db_, o_.campaign); }

  void progress(bool final) {
    if (!display_.due(final)) return;  // two queries and a file per worker: once a second
    std::vector<RunningJob> running;
    const auto now = Clock::now();
    for (const auto& [pid, w] : live_) {
      running.push_back(
          {worker_seconds_left(w.run_dir), std::chrono::duration<double>(now - w.started).count()});
    }
    display_.update(scope_counts(db_, o_.campaign, "run"),
                    scope_counts(db_, o_.campaign, "specimen"), final, &running, workers_);
  }

  // A worker's seconds to go from its progress.json (its steps/s and steps left), when it
  // is in a phase of known length (shear, cyclic, free); nullopt otherwise or unreadable.
  static std::optional<double> worker_seconds_left(const fs::path& run_dir) {
    try {
      return progress_seconds_left(
          nlohmann::json::parse(read_run_dir_file(run_dir / gransweep::run_dir::kProgress, 4096)));
    } catch (const std::exception&) {
    }
    return std::nullopt;
  }

  // Claims up to n pending jobs (one transaction) and starts their workers.
  // A run job is claimable once its specimen job (if any) is done; specimen jobs come
  // first. Pending run jobs whose specimen job failed fail too (cancelled: are cancelled).
  std::size_t claim_and_start(int n) {
    std::size_t started = 0;
    const std::vector<ClaimedJob> claimed = claim_jobs(db_, o_.campaign, n, host_, runs_root_);
    claimed_ = claimed.size();
    for (const ClaimedJob& c : claimed) {
      if (start(c)) ++started;
    }
    return started;
  }

  // Starts the worker of a claimed job; false when the job needed none (its run dir held
  // a result already, now ingested) or could not be started (then it failed).
  bool start(const ClaimedJob& c) {
    const std::string& hash = c.hash;
    RunDirPlan plan = plan_run_dir(runs_root_, c);
    if (plan.kind == RunDirPlan::kFailed) {
      mark(hash, "failed", std::nullopt, plan.error);
      return false;
    }
    if (plan.kind == RunDirPlan::kIngest) {
      ingest_summary(db_, hash, c.scene_json, plan.summary);
      display_.job_finished();
      return false;
    }
    const fs::path& dir = plan.dir;
    const bool resume = plan.kind == RunDirPlan::kResume;
    const WorkerTask task = resume           ? WorkerTask::kResume
                            : c.specimen_job ? WorkerTask::kPrepare
                                             : WorkerTask::kRun;
    std::vector<std::string> args = {dem_run_};
    for (std::string& a : worker_arguments(task, dir, std::to_string(threads_)))
      args.push_back(std::move(a));

    const fs::path log = dir / gransweep::run_dir::kWorkerLog;
    // Anything but a regular file there (a FIFO would block the open) is replaced.
    std::error_code ec;
    if (const auto st = fs::symlink_status(log, ec); fs::exists(st) && !fs::is_regular_file(st)) {
      fs::remove(log, ec);
    }
    const int fd = ::open(
        log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
    if (fd < 0) {
      mark(hash, "failed", std::nullopt,
           "cannot open " + log.string() + ": " + std::strerror(errno));
      return false;
    }
    std::string header = "=== dem-sweep: attempt " + std::to_string(c.attempt) + ":";
    for (const auto& a : args) header += " " + a;
    header += " ===\n";
    if (::write(fd, header.data(), header.size()) < 0) {
      // the log is a convenience: run anyway
    }
    const pid_t pid = spawn_worker(args, fd);
    const int fork_error = errno;  // before close() may set it
    ::close(fd);
    if (pid < 0) {
      mark(hash, "pending", std::nullopt, std::string("fork: ") + std::strerror(fork_error), true);
      return false;
    }
    Statement u(db_.handle(), "UPDATE jobs SET pid = ? WHERE hash = ?");
    u.bind(1, static_cast<long long>(pid)).bind(2, hash);
    u.run();
    Worker w;
    w.hash = hash;
    w.scene_json = c.scene_json;
    w.run_dir = dir;
    w.resumed = resume;
    live_[pid] = std::move(w);
    return true;
  }

  void mark(const std::string& hash, const std::string& state, std::optional<long long> exit_code,
            const std::string& error, bool undo_claim = false) {
    mark_job(db_, hash, state, exit_code, error, undo_claim);
  }

  // Reaps finished workers; true if any.
  bool reap() {
    bool any = false;
    while (!live_.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid <= 0) break;
      auto it = live_.find(pid);
      if (it == live_.end()) continue;
      Worker w = std::move(it->second);
      live_.erase(it);
      finish(w, status);
      any = true;
    }
    return any;
  }

  void finish(const Worker& w, int status) {
    const bool exited = WIFEXITED(status);
    const long long code = exited ? WEXITSTATUS(status) : -static_cast<long long>(WTERMSIG(status));
    if (!exited)
      remove_partial_files(w.run_dir);  // a killed worker cannot clean up (also
                                        // before a cancel, which keeps its state)
    if (w.cancelled) {
      // The user's cancel stands even if the run finished meanwhile: its summary.json
      // stays in the run directory, and a retry or resubmission ingests it unrun.
      Statement u(
          db_.handle(),
          "UPDATE jobs SET exit_code = ?, error = ? WHERE hash = ? AND state = 'cancelled'");
      u.bind(1, code)
          .bind(2, std::string(exited && code == 0
                                   ? "cancelled while running (it finished; its result is kept "
                                     "in the run directory)"
                                   : "cancelled while running"))
          .bind(3, w.hash);
      u.run();
      return;
    }
    if (exited && code == 0) {
      try {
        ingest_summary(db_, w.hash, w.scene_json, read_summary(w.run_dir));
        display_.job_finished(std::chrono::duration<double>(Clock::now() - w.started).count());
      } catch (const SummaryError& e) {
        mark(w.hash, "failed", 0, e.what());
      }
      return;
    }
    std::string tail = log_tail(w.run_dir / gransweep::run_dir::kWorkerLog);
    if (!exited) tail = killed_by(WTERMSIG(status)) + (tail.empty() ? "" : "\n" + tail);
    if (w.stopping) {
      mark(w.hash, "pending", code, tail, /*undo_claim=*/true);
      return;
    }
    record_failed_attempt(db_, w.hash, w.run_dir, {code, !exited, w.resumed, tail});
    display_.job_finished();
  }

  // Workers whose job is no longer 'running' (cancelled) are SIGTERMed.
  void check_cancelled() {
    Statement s(db_.handle(), "SELECT state FROM jobs WHERE hash = ?");
    for (auto& [pid, w] : live_) {
      if (w.cancelled) continue;
      s.bind(1, w.hash);
      const std::string state = s.step() ? s.column_text(0) : "";
      s.reset();
      if (state != "running") {
        w.cancelled = true;
        ::kill(pid, SIGTERM);
      }
    }
  }

  // SIGTERM every worker, wait up to 10 s, then SIGKILL the rest.
  void stop_workers() {
    for (auto& [pid, w] : live_) {
      w.stopping = true;
      ::kill(pid, SIGTERM);
    }
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (!live_.empty() && Clock::now() < deadline) {
      reap();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (auto& [pid, w] : live_) ::kill(pid, SIGKILL);
    while (!live_.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, 0);
      if (pid < 0 && errno == EINTR) continue;
      if (pid < 0) break;
      auto it = live_.find(pid);
      if (it == live_.end()) continue;
      Worker w = std::move(it->second);
      live_.erase(it);
      finish(w, status);
    }
  }

  const RunOptions& o_;
  std::string dem_run_;
  CampaignDb& db_;
  DiskReserve& reserve_;
  std::string host_;
  std::size_t claimed_ = 0;  // by the latest claim
  int cores_ = 1, workers_ = 1, threads_ = 1;
  fs::path runs_root_;
  std::map<pid_t, Worker> live_;
  ProgressDisplay display_{o_.quiet, "running"};
};

}  // namespace

std::string find_dem_run(const std::string& explicit_path) {
  if (!explicit_path.empty()) {
    if (!is_executable(explicit_path)) {
      throw std::runtime_error("--dem-run " + explicit_path + ": not an executable file");
    }
    return fs::absolute(explicit_path).string();
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& p :
         {self.parent_path() / "dem-run",
          (self.parent_path() / ".." / "core" / "dem-run").lexically_normal()}) {
      if (is_executable(p)) return p.string();
    }
  }
  if (const char* path = std::getenv("PATH")) {
    std::stringstream dirs(path);
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
      if (!dir.empty() && is_executable(fs::path(dir) / "dem-run")) {
        return fs::absolute(fs::path(dir) / "dem-run").string();
      }
    }
  }
  if (is_executable(GRANSWEEP_DEM_RUN_PATH)) return GRANSWEEP_DEM_RUN_PATH;
  throw std::runtime_error(
      "cannot find dem-run (not next to dem-sweep, nor in ../core, nor on PATH); give "
      "--dem-run PATH");
}

bool campaign_exists(CampaignDb& db, long long campaign) {
  Statement s(db.handle(), "SELECT 1 FROM campaigns WHERE id = ?");
  s.bind(1, campaign);
  return s.step();
}

std::optional<CampaignDb> open_for_runner(const RunOptions& options, RunnerLock& lock,
                                          int* exit_code) {
  std::error_code ec;
  *exit_code = 2;
  if (!fs::exists(options.db_path, ec)) {
    std::cerr << "error: no database at \"" << options.db_path << "\"\n";
    return std::nullopt;
  }
  long holder = 0;
  if (!lock.acquire(options.db_path, &holder)) {
    std::cerr << "dem-sweep: another runner (pid " << holder << ") is using " << options.db_path
              << "; stop it or wait\n";
    *exit_code = 1;
    return std::nullopt;
  }
  CampaignDb db = CampaignDb::open(options.db_path);
  if (options.campaign != 0 && !campaign_exists(db, options.campaign)) {
    std::cerr << "error: --campaign " << options.campaign << ": no such campaign in "
              << options.db_path << "\n";
    return std::nullopt;
  }
  *exit_code = 0;
  return db;
}

void on_stop_signals() {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: sleeps end early
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

int stop_signal() {
  return g_stop_signal;
}

int run_local(const RunOptions& options) {
  const std::string dem_run = find_dem_run(options.dem_run);
  RunnerLock lock;
  int code = 0;
  // The reserve comes first: on a file system already full, nothing is opened or written.
  DiskReserve reserve;
  std::error_code ec;
  if (fs::exists(options.db_path, ec)) {
    try {
      reserve.hold_beside(options.db_path);
    } catch (const DiskFull& e) {
      std::cerr << "dem-sweep: error: " << e.what() << ", which holds the database "
                << echoed(options.db_path) << ": nothing was started. Free space there and "
                << "run again.\n";
      return kExitDiskFull;
    }
  }
  std::optional<CampaignDb> db = open_for_runner(options, lock, &code);
  if (!db) return code;
  on_stop_signals();
  sigset_t child;  // taken synchronously by wait_for_child_or
  sigemptyset(&child);
  sigaddset(&child, SIGCHLD);
  ::sigprocmask(SIG_BLOCK, &child, nullptr);
  Runner runner(options, dem_run, *db, reserve);
  return runner.run();
}

std::size_t requeue_failed(CampaignDb& db, long long campaign) {
  Transaction t(db);
  Statement u(db.handle(), in_scope("UPDATE jobs SET state = 'pending', attempts = 0, "
                                    "error = NULL, exit_code = NULL "
                                    "WHERE state = 'failed' AND ")
                               .c_str());
  u.bind(1, campaign);
  u.run();
  const auto n = static_cast<std::size_t>(sqlite3_changes(db.handle()));
  t.commit();
  return n;
}

std::size_t requeue_host(CampaignDb& db, long long campaign, const std::string& host) {
  Transaction t(db);
  Statement u(db.handle(), in_scope("UPDATE jobs SET state = 'pending', pid = NULL, "
                                    "attempts = max(attempts - 1, 0) WHERE state = 'running' "
                                    "AND slurm_job IS NULL AND host = ?2 AND ")
                               .c_str());
  u.bind(1, campaign).bind(2, host);
  u.run();
  const auto n = static_cast<std::size_t>(sqlite3_changes(db.handle()));
  t.commit();
  return n;
}

std::size_t cancel_campaign(CampaignDb& db, long long campaign) {
  Transaction t(db);
  Statement u(db.handle(), in_scope("UPDATE jobs SET state = 'cancelled' "
                                    "WHERE state IN ('pending', 'running') AND role = 'run' AND ")
                               .c_str());
  u.bind(1, campaign);
  u.run();
  const auto n = static_cast<std::size_t>(sqlite3_changes(db.handle()));
  // Specimen jobs no pending or running run job (of any campaign) waits for any more.
  db.exec(
      "UPDATE jobs SET state = 'cancelled' WHERE role = 'specimen' AND "
      "state IN ('pending', 'running') AND NOT EXISTS (SELECT 1 FROM jobs d WHERE "
      "d.depends_on = jobs.hash AND d.state IN ('pending', 'running'))");
  t.commit();
  return n;
}

}  // namespace gransweep::runner
