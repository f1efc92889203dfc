#include "executor_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "campaign_db.hpp"
#include "executor.hpp"

namespace {

using namespace gransweep::runner;

template <class F>
int guarded(F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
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
  run->add_option("--workers", opts->workers, "parallel workers (default: the number of cores)")
      ->check(CLI::Range(1, 4096));
  run->add_option("--executor", *executor, "where workers run")->check(CLI::IsMember({"local"}));
  run->add_flag("--follow", opts->follow,
                "stay up and run jobs submitted meanwhile, until SIGINT or SIGTERM");
  run->add_option("--dem-run", opts->dem_run, "the dem-run executable (default: found)");
  run->add_flag("--quiet", opts->quiet, "no progress line");
  run->callback([opts] { std::exit(guarded([&] { return run_local(*opts); })); });

  auto db_path = std::make_shared<std::string>();
  auto campaign = std::make_shared<long long>(0);
  CLI::App* retry = app.add_subcommand("retry", "queue the failed jobs again (attempts reset)");
  retry->add_option("--db", *db_path, "campaign database")->required();
  retry->add_option("--campaign", *campaign, "only this campaign's jobs (default: all)")
      ->check(CLI::PositiveNumber);
  retry->callback([db_path, campaign] {
    std::exit(guarded([&] {
      CampaignDb db = CampaignDb::open(*db_path);
      if (*campaign != 0 && !campaign_exists(db, *campaign)) {
        std::cerr << "error: --campaign " << *campaign << ": no such campaign\n";
        return 2;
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
      CampaignDb db = CampaignDb::open(*db_path);
      if (!campaign_exists(db, *campaign)) {
        std::cerr << "error: --campaign " << *campaign << ": no such campaign\n";
        return 2;
      }
      std::cout << cancel_campaign(db, *campaign) << " jobs cancelled\n";
      return 0;
    }));
  });
}
