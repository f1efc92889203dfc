#include "executor_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "campaign_db.hpp"
#include "executor.hpp"
#include "gransweep/message_text.hpp"
#include "runner_lock.hpp"
#include "slurm_executor.hpp"

namespace {

using namespace gransweep::runner;

// Only submit creates a database: retry and cancel given a wrong path say so (exit 2)
// instead of leaving an empty database file there.
bool database_exists(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return true;
  std::cerr << "error: no database at \"" << path << "\" (dem-sweep submit creates one)\n";
  return false;
}

template <class F>
int guarded(F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << "error: " << gransweep::echoed(e.what(), gransweep::kMaxErrorLineChars) << "\n";
    return 1;
  }
}

}  // namespace

void add_run_commands(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  auto executor = std::make_shared<std::string>("local");
  CLI::App* run = app.add_subcommand(
      "run", "run the pending jobs, N dem-run workers at a time, and ingest their results");
  run->add_option("--db", opts->db_path, "campaign database")->required();
  run->add_option("--campaign", opts->campaign, "only this campaign's jobs (default: all)")
      ->check(CLI::PositiveNumber);
  run->add_option("--workers", opts->workers,
                  "parallel workers (default: the usable cores, as taskset and cgroup quotas "
                  "allow, divided by --threads)")
      ->check(CLI::Range(1, 4096));
  run->add_option("--threads", opts->threads,
                  "OpenMP threads per worker (default: the usable cores divided by the "
                  "workers; slurm: the tasks' --cpus-per-task, default 1)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--executor", *executor,
                  "where workers run: local (this machine) or slurm (job arrays)")
      ->check(CLI::IsMember({"local", "slurm"}));
  auto slurm = std::make_shared<SlurmOptions>();
  run->add_option("--partition", slurm->partition, "slurm: the partition (default: the cluster's)");
  run->add_option("--slurm-opt", slurm->sbatch_opts,
                  "slurm: an extra sbatch option, e.g. --slurm-opt=--time=02:00:00 (repeatable)")
      ->allow_extra_args(false);
  run->add_option("--array-throttle", slurm->throttle,
                  "slurm: at most K tasks of an array at once (sbatch --array=...%K)")
      ->check(CLI::Range(1, 1000000));
  run->add_option("--max-array-size", slurm->max_array,
                  "slurm: tasks per array (default: the cluster's MaxArraySize)")
      ->check(CLI::Range(1, 10000000));
  run->add_option("--runs-dir", slurm->runs_dir,
                  "slurm: the run directories, on a filesystem the nodes share (default: "
                  "<db>.runs)");
  run->add_option("--poll", slurm->poll_seconds, "slurm: seconds between squeue polls (default 2)")
      ->check(CLI::Range(0.1, 3600.0));
  run->add_flag("--follow", opts->follow,
                "stay up and run jobs submitted meanwhile, until SIGINT or SIGTERM");
  run->add_option("--dem-run", opts->dem_run, "the dem-run executable (default: found)");
  run->add_flag("--quiet", opts->quiet, "no progress line");
  run->callback([opts, executor, slurm] {
    std::exit(guarded(
        [&] { return *executor == "slurm" ? run_slurm(*opts, *slurm) : run_local(*opts); }));
  });

  auto db_path = std::make_shared<std::string>();
  auto campaign = std::make_shared<long long>(0);
  CLI::App* retry = app.add_subcommand("retry", "queue the failed jobs again (attempts reset)");
  retry->add_option("--db", *db_path, "campaign database")->required();
  retry->add_option("--campaign", *campaign, "only this campaign's jobs (default: all)")
      ->check(CLI::PositiveNumber);
  auto host = std::make_shared<std::string>();
  retry->add_option("--host", *host,
                    "instead: the jobs a runner on this host left running (its workers are "
                    "gone) back to pending; refused while a runner holds the database");
  retry->callback([db_path, campaign, host] {
    std::exit(guarded([&] {
      if (!database_exists(*db_path)) return 2;
      RunnerLock lock;  // --host only: no runner may be using the jobs it releases
      long holder = 0;
      if (!host->empty() && !lock.acquire(*db_path, &holder)) {
        std::cerr << "error: a runner (pid " << holder << ") is using " << *db_path
                  << "; --host releases jobs only while none is\n";
        return 1;
      }
      CampaignDb db = CampaignDb::open(*db_path);
      if (*campaign != 0 && !campaign_exists(db, *campaign)) {
        std::cerr << "error: --campaign " << *campaign << ": no such campaign\n";
        return 2;
      }
      if (!host->empty()) {
        std::cout << requeue_host(db, *campaign, *host) << " jobs of host " << *host
                  << " queued again\n";
        return 0;
      }
      std::cout << requeue_failed(db, *campaign) << " failed jobs queued again\n";
      return 0;
    }));
  });

  CLI::App* cancel = app.add_subcommand(
      "cancel", "cancel a campaign's pending and running jobs (a runner stops their workers)");
  cancel->add_option("--db", *db_path, "campaign database")->required();
  cancel->add_option("--campaign", *campaign, "the campaign")
      ->required()
      ->check(CLI::PositiveNumber);
  cancel->callback([db_path, campaign] {
    std::exit(guarded([&] {
      if (!database_exists(*db_path)) return 2;
      CampaignDb db = CampaignDb::open(*db_path);
      if (!campaign_exists(db, *campaign)) {
        std::cerr << "error: --campaign " << *campaign << ": no such campaign\n";
        return 2;
      }
      const auto in_slurm = slurm_ids_of_running(db, *campaign);
      std::cout << cancel_campaign(db, *campaign) << " jobs cancelled\n";
      if (const std::string error = slurm_cancel(in_slurm); !error.empty()) {
        std::cerr << "error: " << error << "\n";
        return 1;
      }
      if (!in_slurm.empty()) std::cout << in_slurm.size() << " Slurm tasks scancelled\n";
      return 0;
    }));
  });
}
