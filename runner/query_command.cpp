#include "query_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "gransweep/errors.hpp"
#include "gransweep/exit_codes.hpp"
#include "gransweep/message_text.hpp"
#include "query.hpp"

namespace {

using namespace gransweep::runner;

struct QueryArgs {
  std::string db;
  long long campaign = 0;
  std::string where;
  std::string columns;
  std::string format = "table";
  bool by_point = false;
  CLI::Option* campaign_opt = nullptr;
  CLI::Option* where_opt = nullptr;
  CLI::Option* columns_opt = nullptr;
};

int run(const QueryArgs& args) {
  try {
    QueryOptions options;
    if (*args.campaign_opt) options.campaign = args.campaign;
    if (*args.where_opt) options.where = args.where;
    if (*args.columns_opt) options.columns = split_columns(args.columns);
    options.by_point = args.by_point;
    const CampaignDb db = open_query_db(args.db);
    const QueryResult result = run_query(db.handle(), options);
    if (args.format == "csv") {
      write_csv(result, std::cout);
    } else if (args.format == "json") {
      write_json(result, std::cout);
    } else {
      write_table(result, std::cout);
    }
    std::cout.flush();
    return std::cout ? 0 : 1;
  } catch (const QueryError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return gransweep::exit_code::kInvalidInput;
  } catch (const gransweep::InvalidInput& e) {  // e.g. no database at --db
    std::cerr << "error: " << gransweep::echoed(e.what(), gransweep::kMaxErrorLineChars) << "\n";
    return gransweep::exit_code::kInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void add_query_command(CLI::App& app) {
  auto args = std::make_shared<QueryArgs>();
  CLI::App* cmd = app.add_subcommand(
      "query",
      "print rows of results_by_params, or of results_by_point with --by-point (read-only), "
      "filtered and as a table, CSV or JSON");
  cmd->add_option("--db", args->db, "campaign database")->required();
  args->campaign_opt = cmd->add_option("--campaign", args->campaign, "only this campaign's rows");
  args->where_opt = cmd->add_option(
      "--where", args->where,
      "condition over the columns, e.g. \"contact.mu_p >= 0.4 and loading.shear_velocity < 1\" "
      "(=, !=, <, <=, >, >=, IS [NOT] NULL, IN (...), AND, OR, NOT, parentheses)");
  args->columns_opt =
      cmd->add_option("--columns", args->columns, "comma-separated columns (default: all)");
  cmd->add_flag("--by-point", args->by_point,
                "one row per grid point: its repeats (runs that differ only in specimen.seed) "
                "as n, <x>_mean, <x>_sd and <x>_ci95 (95 % interval; ci_basis says whether it "
                "comes from the repeats or, for one run, from the run's own sem)");
  cmd->add_option("--format", args->format, "table (default), csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}));
  // Runs once the whole command line is parsed; the exit code ends the process here, so
  // main needs no other change.
  cmd->callback([args] {
    const int rc = run(*args);
    std::cout.flush();
    std::cerr.flush();
    std::exit(rc);
  });
}
