#include "slurm_executor.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "campaign_db.hpp"
#include "command.hpp"
#include "gransweep/atomic_file.hpp"
#include "gransweep/exit_codes.hpp"
#include "gransweep/run_dir_names.hpp"
#include "ingest.hpp"
#include "job_queue.hpp"
#include "precision.hpp"
#include "run_dir.hpp"
#include "run_display.hpp"
#include "runner_lock.hpp"
#include "worker_command.hpp"

namespace gransweep::runner {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kHost = "slurm";
constexpr const char* kExitFile = "slurm-exit";
constexpr const char* kSubmitting = "submitting:";
constexpr char kUnitSeparator = '\x1f';  // between a task line's fields

// The array script: task i runs line i+1 of the task file ("run|prepare|resume DIR"),
// appends its output to DIR/worker.log, and leaves dem-run's exit status in
// DIR/slurm-exit (written atomically) for the runner. Only paths the runner made reach
// it, as arguments, never as shell text.
const char* const kArrayScript = R"(#!/bin/bash
# gransweep Slurm array task (written by dem-sweep run --executor slurm).
# usage: sbatch --array=0-N gransweep-task.sh TASK_FILE DEM_RUN
set -u
tasks="$1"; dem_run="$2"
line=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$tasks")
# KIND US DIR US dem-run's arguments (worker_command.hpp), US = the unit separator 0x1f.
IFS=$'\x1f' read -r -a field <<< "$line"
kind="${field[0]:-}"; dir="${field[1]:-}"; args=("${field[@]:2}")
[ -n "$dir" ] || { echo "gransweep: no task $SLURM_ARRAY_TASK_ID in $tasks" >&2; exit 1; }
args=("${args[@]/#@SLURM_CPUS_PER_TASK@/${SLURM_CPUS_PER_TASK:-1}}")
exec >>"$dir/worker.log" 2>&1
echo "=== dem-sweep: attempt (Slurm task ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID} on $(hostname)): $kind $dir ==="
"$dem_run" "${args[@]}"
code=$?
echo "$code $kind" > "$dir/slurm-exit.tmp" && mv -f "$dir/slurm-exit.tmp" "$dir/slurm-exit"
exit "$code"
)";

bool slurm_state_is_live(const std::string& s) {
  static const std::set<std::string> live = {"PENDING",    "RUNNING",   "CONFIGURING",
                                             "COMPLETING", "SUSPENDED", "REQUEUED",
                                             "RESIZING",   "SIGNALING", "STAGE_OUT"};
  return live.count(s) > 0;
}

std::string array_of(const std::string& task_id) {
  return task_id.substr(0, task_id.find('_'));
}

struct Running {
  std::string hash, scene_json, slurm_job;
  fs::path run_dir;
};

class SlurmRunner {
 public:
  SlurmRunner(const RunOptions& o, const SlurmOptions& s, std::string dem_run, CampaignDb& db)
      : o_(o), s_(s), dem_run_(std::move(dem_run)), db_(db) {
    runs_root_ = fs::absolute(fs::path(s.runs_dir.empty() ? o.db_path + ".runs" : s.runs_dir))
                     .lexically_normal();
    slurm_dir_ = runs_root_ / "slurm";
  }

  int run() {
    std::error_code ec;
    fs::create_directories(slurm_dir_, ec);
    if (ec) {
      std::cerr << "error: cannot create " << slurm_dir_ << ": " << ec.message() << "\n";
      return 1;
    }
    max_array_ = s_.max_array > 0 ? s_.max_array : cluster_max_array_size();
    write_file_atomically((slurm_dir_ / "gransweep-task.sh").string(), kArrayScript);
    fs::permissions(slurm_dir_ / "gransweep-task.sh",
                    fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                        fs::perms::others_read | fs::perms::others_exec);
    adopt_submitting();
    while (!stop_signal()) {
      reconcile();
      if (stop_signal()) break;
      grow_precision_points(db_, o_.campaign);  // after the jobs reconcile() finished
      if (!submit_pending()) return 1;
      const auto c = counts();
      progress();
      if (!o_.follow && c.at("pending") == 0 && c.at("running") == 0) break;
      const auto until = Clock::now() + std::chrono::duration<double>(s_.poll_seconds);
      while (!stop_signal() && Clock::now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
    const auto c = counts();
    if (stop_signal()) {
      std::cerr << "dem-sweep: stopped by signal " << stop_signal() << "; " << c.at("running")
                << " jobs stay with Slurm: the next dem-sweep run --executor slurm adopts them\n";
      return exit_code::kStoppedBySignal;
    }
    const JobCounts runs = scope_counts(db_, o_.campaign, "run"),
                    specimens = scope_counts(db_, o_.campaign, "specimen");
    display_.update(runs, specimens, true);
    std::cerr << finished_line(runs, specimens) << "\n";
    return finished_exit_code(runs, specimens);
  }

 private:
  JobCounts counts() { return scope_counts(db_, o_.campaign); }

  void progress() {
    if (!display_.due(false)) return;
    display_.update(scope_counts(db_, o_.campaign, "run"),
                    scope_counts(db_, o_.campaign, "specimen"), false);
  }

  long long cluster_max_array_size() {
    const CommandResult r = run_command({"scontrol", "show", "config"});
    std::istringstream in(r.out);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("MaxArraySize", 0) == 0) {
        const auto eq = line.find('=');
        if (eq != std::string::npos) {
          try {
            return std::max(1LL, std::stoll(line.substr(eq + 1)));
          } catch (const std::exception&) {
          }
        }
      }
    }
    return 1001;  // Slurm's default
  }

  std::vector<Running> running_jobs(const std::string& slurm_like) {
    std::vector<Running> out;
    Statement s(db_.handle(), in_scope("SELECT hash, scene_json, slurm_job FROM jobs WHERE state = "
                                       "'running' AND slurm_job LIKE ?2 ESCAPE '\\' AND ")
                                  .c_str());
    s.bind(1, o_.campaign).bind(2, slurm_like);
    while (s.step()) {  // a task runs in runs_root_/<hash>, whatever the stored run_dir
      out.push_back(
          {s.column_text(0), s.column_text(1), s.column_text(2), runs_root_ / s.column_text(0)});
    }
    return out;
  }

  // Jobs claimed by a runner that died around its sbatch: the array, if sbatch made it,
  // is found by name and adopted; otherwise the claim is undone.
  void adopt_submitting() {
    {  // claimed, and the runner died before it marked them for sbatch
      Statement u(db_.handle(),
                  in_scope("UPDATE jobs SET state = 'pending', attempts = max(attempts - 1, 0) "
                           "WHERE state = 'running' AND host = 'slurm' AND slurm_job IS NULL AND ")
                      .c_str());
      u.bind(1, o_.campaign);
      u.run();
    }
    for (const Running& j : running_jobs(std::string(kSubmitting) + "%")) {
      const std::string rest = j.slurm_job.substr(std::string(kSubmitting).size());
      const std::string tag = rest.substr(0, rest.find('_'));
      const std::string task = rest.substr(rest.find('_') + 1);
      const SlurmStates found = slurm_states({"gransweep-" + tag}, /*by_name=*/true);
      std::string adopted;
      for (const auto& [id, state] : found.states) {
        if (id.substr(id.find('_') + 1) == task) adopted = id;
      }
      if (!adopted.empty()) {
        set_slurm_job(j.hash, adopted);
      } else if (found.ok && !fs::exists(j.run_dir / kExitFile)) {
        mark_job(db_, j.hash, "pending", std::nullopt, "", /*undo_claim=*/true);
        clear_slurm_job(j.hash);
      }
    }
  }

  void set_slurm_job(const std::string& hash, const std::string& id) {
    Statement u(db_.handle(), "UPDATE jobs SET slurm_job = ? WHERE hash = ?");
    u.bind(1, id).bind(2, hash);
    u.run();
  }

  void clear_slurm_job(const std::string& hash) {
    Statement u(db_.handle(), "UPDATE jobs SET slurm_job = NULL WHERE hash = ?");
    u.bind(1, hash);
    u.run();
  }

  // Ingests or fails the tasks that ended; re-queues those that vanished.
  void reconcile() {
    const std::vector<Running> jobs = running_jobs("%\\_%");
    if (jobs.empty()) return;
    std::set<std::string> arrays;
    for (const Running& j : jobs) {
      if (j.slurm_job.rfind(kSubmitting, 0) != 0) arrays.insert(array_of(j.slurm_job));
    }
    const SlurmStates states = slurm_states({arrays.begin(), arrays.end()});
    std::map<std::string, std::string> state_of(states.states.begin(), states.states.end());
    for (const Running& j : jobs) {
      if (j.slurm_job.rfind(kSubmitting, 0) == 0) continue;
      std::ifstream exit_file(j.run_dir / kExitFile);
      long long code = 0;
      if (exit_file >> code) {
        std::string kind;  // what the task ran: run, prepare or resume (none: an older script)
        exit_file >> kind;
        finish(j, code, kind == task_word(WorkerTask::kResume));
        continue;
      }
      const auto it = state_of.find(j.slurm_job);
      if (it != state_of.end() && slurm_state_is_live(it->second)) {
        missing_[j.hash] = 0;
        continue;
      }
      // Ended without an exit file, or unknown to squeue: seen so twice (an exit file
      // written on another node may take a moment to show here), it vanished.
      if (!states.ok || ++missing_[j.hash] < 2) continue;
      missing_.erase(j.hash);
      const std::string how =
          it == state_of.end() ? "is no longer known to Slurm" : "ended (" + it->second + ")";
      std::string error = "Slurm task " + j.slurm_job + " " + how + " without a result";
      const std::string tail = log_tail(j.run_dir / gransweep::run_dir::kWorkerLog);
      if (!tail.empty()) error += "\n" + tail;
      record_failed_attempt(db_, j.hash, j.run_dir, {std::nullopt, /*killed=*/true, false, error});
      display_.job_finished();
    }
  }

  void finish(const Running& j, long long code, bool resumed) {
    std::error_code ec;
    if (code == 0) {
      try {
        ingest_summary(db_, j.hash, j.scene_json, read_summary(j.run_dir));
      } catch (const SummaryError& e) {
        mark_job(db_, j.hash, "failed", 0, e.what());
      }
    } else {
      // The task script reports a signal the shell's way, 128 + N.
      record_failed_attempt(
          db_, j.hash, j.run_dir,
          {code, code > 128, resumed, log_tail(j.run_dir / gransweep::run_dir::kWorkerLog)});
    }
    fs::remove(j.run_dir / kExitFile, ec);
    display_.job_finished();
  }

  // Prepares a claimed job's run directory; returns its task line (worker_command.hpp), or empty
  // when the job needed no task (ingested from an earlier result, or failed).
  std::string prepare(const ClaimedJob& c) {
    const RunDirPlan plan = plan_run_dir(runs_root_, c);
    if (plan.kind == RunDirPlan::kFailed) {
      mark_job(db_, c.hash, "failed", std::nullopt, plan.error);
      return {};
    }
    if (plan.kind == RunDirPlan::kIngest) {
      ingest_summary(db_, c.hash, c.scene_json, plan.summary);
      return {};
    }
    std::error_code ec;
    fs::remove(plan.dir / kExitFile, ec);  // of an earlier attempt
    const WorkerTask task = plan.kind == RunDirPlan::kResume ? WorkerTask::kResume
                            : c.specimen_job                 ? WorkerTask::kPrepare
                                                             : WorkerTask::kRun;
    std::string line = std::string(task_word(task)) + kUnitSeparator + plan.dir.string();
    for (const std::string& a : worker_arguments(task, plan.dir, kSlurmThreads))
      line += kUnitSeparator + a;
    return line;
  }

  // Claims and submits what is claimable, one array per at most max_array_ jobs. False
  // when sbatch failed (the jobs are pending again; the error was printed).
  bool submit_pending() {
    while (!stop_signal()) {
      const std::vector<ClaimedJob> claimed =
          claim_jobs(db_, o_.campaign, max_array_, kHost, runs_root_);
      if (claimed.empty()) return true;
      std::vector<std::pair<std::string, std::string>> tasks;  // hash, task line
      for (const ClaimedJob& c : claimed) {
        const std::string line = prepare(c);
        if (!line.empty()) tasks.emplace_back(c.hash, line);
      }
      if (tasks.empty()) continue;
      const std::string tag = std::to_string(::getpid()) + "-" +
                              std::to_string(std::time(nullptr)) + "-" + std::to_string(++batches_);
      const fs::path task_file = slurm_dir_ / ("tasks-" + tag + ".txt");
      std::string text;
      for (const auto& t : tasks) text += t.second + "\n";
      write_file_atomically(task_file.string(), text);
      {
        Transaction t(db_);
        for (std::size_t i = 0; i < tasks.size(); ++i) {
          set_slurm_job(tasks[i].first, kSubmitting + tag + "_" + std::to_string(i));
        }
        t.commit();
      }
      std::vector<std::string> argv = {
          "sbatch",
          "--parsable",
          "--job-name=gransweep-" + tag,
          "--array=0-" + std::to_string(tasks.size() - 1) +
              (s_.throttle > 0 ? "%" + std::to_string(s_.throttle) : ""),
          "--output=" + (slurm_dir_ / "%A_%a.out").string(),
          "--cpus-per-task=" + std::to_string(std::max(1, o_.threads)),
      };
      if (!s_.partition.empty()) argv.push_back("--partition=" + s_.partition);
      argv.insert(argv.end(), s_.sbatch_opts.begin(), s_.sbatch_opts.end());
      argv.insert(argv.end(),
                  {(slurm_dir_ / "gransweep-task.sh").string(), task_file.string(), dem_run_});
      const CommandResult r = run_command(argv);
      std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
      if (r.exit_code != 0 || id.empty() ||
          id.find_first_not_of("0123456789") != std::string::npos) {
        Transaction t(db_);
        for (const auto& task : tasks) {
          mark_job(db_, task.first, "pending", std::nullopt, "", /*undo_claim=*/true);
          clear_slurm_job(task.first);
        }
        t.commit();
        std::cerr << "error: sbatch failed (exit " << r.exit_code << "): " << r.err << r.out
                  << "\n";
        return false;
      }
      Transaction t(db_);
      for (std::size_t i = 0; i < tasks.size(); ++i) {
        set_slurm_job(tasks[i].first, id + "_" + std::to_string(i));
      }
      t.commit();
      if (!o_.quiet) {
        std::cerr << "dem-sweep: submitted " << tasks.size() << " jobs as Slurm array " << id
                  << "\n";
      }
    }
    return true;
  }

  const RunOptions& o_;
  const SlurmOptions& s_;
  std::string dem_run_;
  CampaignDb& db_;
  fs::path runs_root_, slurm_dir_;
  long long max_array_ = 1001;
  long long batches_ = 0;
  std::map<std::string, int> missing_;
  ProgressDisplay display_{o_.quiet, "in Slurm"};
};

}  // namespace

SlurmStates slurm_states(const std::vector<std::string>& ids_or_names, bool by_name) {
  SlurmStates out;
  if (ids_or_names.empty()) {
    out.ok = true;
    return out;
  }
  std::string list;
  for (const auto& i : ids_or_names) list += (list.empty() ? "" : ",") + i;
  // -r: one line per array task, pending ones too; -t all: ended tasks while Slurm still
  // remembers them (MinJobAge).
  const CommandResult r =
      run_command({"squeue", "-h", "-r", "-t", "all", "-o", "%i %T", by_name ? "-n" : "-j", list});
  // squeue exits 1 for a -j list it no longer knows at all: an empty answer.
  out.ok =
      r.exit_code == 0 || (r.exit_code == 1 && r.err.find("Invalid job id") != std::string::npos);
  std::istringstream in(r.out);
  std::string id, state;
  while (in >> id >> state) out.states.emplace_back(id, state);
  return out;
}

std::vector<std::string> slurm_ids_of_running(CampaignDb& db, long long campaign) {
  std::vector<std::string> out;
  {  // a schema-1 database opened read-only has no Slurm jobs (nor the column)
    Statement has(db.handle(),
                  "SELECT count(*) FROM pragma_table_info('jobs') WHERE name = 'slurm_job'");
    if (!has.step() || has.column_int(0) == 0) return out;
  }
  Statement s(db.handle(), in_scope("SELECT slurm_job FROM jobs WHERE state = 'running' AND "
                                    "slurm_job LIKE '%\\_%' ESCAPE '\\' AND "
                                    "slurm_job NOT LIKE 'submitting:%' AND ")
                               .c_str());
  s.bind(1, campaign);
  while (s.step()) out.push_back(s.column_text(0));
  return out;
}

std::string slurm_cancel(const std::vector<std::string>& ids) {
  if (ids.empty()) return {};
  std::vector<std::string> argv = {"scancel"};
  argv.insert(argv.end(), ids.begin(), ids.end());
  const CommandResult r = run_command(argv);
  return r.exit_code == 0 ? std::string()
                          : "scancel failed (exit " + std::to_string(r.exit_code) + "): " + r.err;
}

int run_slurm(const RunOptions& options, const SlurmOptions& slurm) {
  const std::string dem_run = find_dem_run(options.dem_run);
  if (run_command({"squeue", "--version"}).exit_code != 0) {
    std::cerr << "error: --executor slurm: squeue does not run here (no Slurm client, or "
                 "SLURM_CONF unset?)\n";
    return gransweep::exit_code::kInvalidInput;
  }
  RunnerLock lock;
  int code = 0;
  std::optional<CampaignDb> db = open_for_runner(options, lock, &code);
  if (!db) return code;
  on_stop_signals();
  SlurmRunner runner(options, slurm, dem_run, *db);
  return runner.run();
}

}  // namespace gransweep::runner
