// dem-sweep: campaigns of dem-run jobs in an SQLite database.
//
//   dem-sweep submit SPEC --db FILE [--rerun-stale] [--dem-run PATH]
//   dem-sweep status --db FILE
//   dem-sweep query --db FILE [--campaign ID] [--where COND] [--columns a,b,c]
//                   [--format table|csv|json]      (runner/query_command.hpp)
//   dem-sweep run|retry|cancel --db FILE ...        (runner/executor_command.hpp)
//   dem-sweep serve --db FILE [--port P] [--host H] (runner/serve_command.hpp)
//
// Exit codes: 0 done, 2 invalid input (the spec, the options, a missing database), 1
// anything else (e.g. a damaged, foreign or read-only database; submit: no dem-run to
// check the run plan with, or it failed); run adds 75 (the database's file system is
// full) and 130 (stopped by a signal). An invalid spec, its run plan included (checked by
// one dem-run --check-scenes for all its distinct scenes, run_plan_check.hpp), prints one
// line per error, each naming the JSON pointer of the spec field at fault, and leaves the
// database untouched (not even created), as does exit 1 of submit. Everything printed
// from an input or the database is bounded and printable (gransweep/message_text.hpp).
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <set>

#include "campaign_db.hpp"
#include "executor.hpp"
#include "executor_command.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/exit_codes.hpp"
#include "gransweep/message_text.hpp"
#include "gransweep/version.hpp"
#include "precision.hpp"
#include "query_command.hpp"
#include "results_view.hpp"
#include "run_plan_check.hpp"
#include "serve_command.hpp"
#include "slurm_executor.hpp"
#include "sweep_spec.hpp"

namespace {

using namespace gransweep::runner;

// One line per merged point (at most kShown): which point, the point whose job it
// shares, and the swept pointers whose values resolved alike.
void print_merged(const std::vector<MergedPoint>& merged, std::ostream& out) {
  constexpr std::size_t kShown = 10;
  for (std::size_t i = 0; i < merged.size() && i < kShown; ++i) {
    const MergedPoint& m = merged[i];
    std::string pointers;
    for (const std::string& p : m.pointers) pointers += (pointers.empty() ? "" : ", ") + p;
    out << "    " << m.params.dump() << " runs as " << m.same_as.dump() << " ("
        << (m.pointers.size() == 1 ? pointers + " resolves" : pointers + " resolve")
        << " to the same scene)\n";
  }
  if (merged.size() > kShown) out << "    ... and " << merged.size() - kShown << " more\n";
}

int submit(const std::string& spec_path, const std::string& db_path, bool rerun_stale,
           const std::string& dem_run_option) {
  // Everything is expanded and validated, the run plan by dem-run, before the database is
  // opened. dem-run is looked for only when the rest of the spec is valid.
  const Sweep sweep = load_sweep_file(spec_path, [&](const std::vector<std::string>& scenes) {
    return check_run_plans(find_dem_run(dem_run_option), scenes);
  });
  CampaignDb db = CampaignDb::open(db_path);
  const SubmitCounts c = db.submit(sweep, rerun_stale);
  refresh_results_view(db.handle());  // the swept parameters may have grown
  std::cout << "campaign " << c.campaign_id << ": " << c.jobs << " jobs (" << c.fresh << " new, "
            << c.done << " already done, " << c.stale << " stale)\n";
  if (c.campaign_existed) {
    std::cout << "  the same spec was submitted before: campaign " << c.campaign_id << " reused\n";
  }
  if (!sweep.merged.empty()) {
    std::cout << "  " << sweep.merged.size()
              << " grid points give the same resolved scene as another and were merged:\n";
    print_merged(sweep.merged, std::cout);
  }
  if (c.stale > 0) {
    std::cout << "  " << c.stale << " stale results (from another code version than "
              << code_version() << ") "
              << (rerun_stale ? "were queued to run again\n"
                              : "are kept; submit with --rerun-stale to run them again\n");
  }
  if (c.queued > 0) {
    std::cout << "  " << c.queued
              << " jobs were already queued (pending, running or failed) by an earlier "
                 "submission\n";
  }
  return 0;
}

// The line of a job's error that says why it failed: the last "error:", "numerical
// failure:" or "killed by" line of the worker's log tail, else its first line, as
// printable text (the log is the worker's output, not trusted text).
std::string headline(const std::string& error) {
  // "specimen job H failed" and, on the next lines, that job's own error.
  if (error.rfind("specimen job ", 0) == 0 && error.find('\n') != std::string::npos) {
    const std::size_t cut = error.find('\n');
    return headline(error.substr(0, cut)) + ": " + headline(error.substr(cut + 1));
  }
  std::string pick, first;
  std::size_t start = 0;
  while (start <= error.size()) {
    const std::size_t end = std::min(error.find('\n', start), error.size());
    const std::string line = error.substr(start, end - start);
    if (first.empty()) first = line;
    for (const char* mark : {"error:", "numerical failure:", "killed by "}) {
      if (line.rfind(mark, 0) == 0) pick = line;
    }
    start = end + 1;
  }
  return gransweep::echoed(pick.empty() ? first : pick, gransweep::kMaxErrorLineChars);
}

// "Slurm: 3 RUNNING, 5 PENDING" for the jobs in Slurm's hands, as squeue says now.
void print_slurm_states(CampaignDb& db) {
  const auto ids = slurm_ids_of_running(db, 0);
  if (ids.empty()) return;
  std::set<std::string> arrays;
  for (const auto& id : ids) arrays.insert(id.substr(0, id.find('_')));
  const SlurmStates states = slurm_states({arrays.begin(), arrays.end()});
  std::map<std::string, std::string> state_of(states.states.begin(), states.states.end());
  std::map<std::string, int> counts;
  for (const auto& id : ids) {
    const auto it = state_of.find(id);
    ++counts[!states.ok ? "unknown (squeue failed)" : it == state_of.end() ? "gone" : it->second];
  }
  std::cout << "Slurm: " << ids.size() << " tasks:";
  bool first = true;
  for (const auto& [state, n] : counts) {
    std::cout << (first ? " " : ", ") << n << " " << gransweep::echoed(state);
    first = false;
  }
  std::cout << "\n";
}

// A precision campaign's points: repeats, interval against the target, cost, verdict.
void print_precision(CampaignDb& db, long long campaign, const PrecisionTarget& target) {
  std::cout << "  precision: " << target.statistic << " to a 95 % interval of +-"
            << gransweep::format_number(target.ci95) << " over the repeats (" << target.min_repeats
            << " to " << target.max_repeats << " per point)\n";
  for (const PointProgress& p : precision_progress(db, campaign, target)) {
    std::cout << "    " << p.point.dump() << ": n " << p.n << " of " << p.jobs << " jobs, ci95 "
              << (p.ci95 ? gransweep::format_number(*p.ci95, 3) : std::string("-")) << ", "
              << gransweep::format_number(p.core_seconds, 3) << " core-s: " << p.verdict << "\n";
  }
}

int status(const std::string& db_path) {
  CampaignDb db = CampaignDb::open(db_path, /*read_only=*/true);
  const auto campaigns = db.status();
  print_slurm_states(db);
  if (campaigns.empty()) std::cout << "no campaigns\n";
  for (const CampaignStatus& s : campaigns) {
    // The name is the spec's: a string with ESC or CR in it must not drive the terminal.
    std::cout << "campaign " << s.id << " \"" << gransweep::echoed(s.name) << "\" ("
              << gransweep::echoed(s.created) << "): " << s.jobs << " jobs: ";
    bool first = true;
    for (const char* state : {"pending", "running", "done", "failed", "cancelled"}) {
      std::cout << (first ? "" : ", ") << s.by_state.at(state) << " " << state;
      first = false;
    }
    std::cout << " (" << s.stale << " stale)\n";
    if (const auto target = campaign_precision(db, s.id)) print_precision(db, s.id, *target);
    for (const FailedJob& f : s.failed) {
      const std::string line = headline(f.error);
      std::cout << "  failed " << gransweep::echoed(f.hash.substr(0, 12)) << ": "
                << (f.has_exit_code ? "exit " + std::to_string(f.exit_code) : "no exit code")
                << (line.empty() ? "" : ": " + line) << "\n";
    }
    if (s.window_warned > 0) {
      std::cout << "  warning: " << s.window_warned
                << " done jobs start their steady window before the steady state their run "
                   "detects (steady_from_detected); their window means include transient:\n";
      for (const JobWarning& w : s.window_warnings) {
        std::cout << "    " << gransweep::echoed(w.hash.substr(0, 12)) << ": " << headline(w.text)
                  << "\n";
      }
      if (s.window_warned > s.window_warnings.size()) {
        std::cout << "    ... and " << s.window_warned - s.window_warnings.size() << " more\n";
      }
    }
    if (s.sem_warned > 0) {
      std::cout << "  note: " << s.sem_warned
                << " done jobs report a sem without a blocking plateau, likely too small "
                   "(the warnings of their summary say which)\n";
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Never group- or world-writable files (databases, run directories, HDF5), whatever
  // umask the caller had; a stricter umask is kept.
  ::umask(::umask(0) | 022);
  CLI::App app{"dem-sweep: sweep campaigns of dem-run jobs in an SQLite database"};
  app.require_subcommand(1);
  app.set_version_flag("--version", gransweep::version_line("dem-sweep"));

  std::string spec_path, db_path;
  bool rerun_stale = false;
  CLI::App* submit_cmd =
      app.add_subcommand("submit", "expand and validate a sweep spec, store its campaign and jobs");
  submit_cmd->add_option("SPEC", spec_path, "sweep spec (JSON)")->required();
  submit_cmd->add_option("--db", db_path, "campaign database (created when missing)")->required();
  submit_cmd->add_flag("--rerun-stale", rerun_stale,
                       "queue again the done jobs whose results came from another code version");
  std::string dem_run;
  submit_cmd->add_option("--dem-run", dem_run,
                         "the dem-run that checks the scenes' run plan (default: found as by run)");

  CLI::App* status_cmd =
      app.add_subcommand("status", "per-campaign job counts, failures and steady-window warnings");
  status_cmd->add_option("--db", db_path, "campaign database")->required();

  add_query_command(app);
  add_run_commands(app);  // run, retry, cancel (runner/executor_command.hpp)
  add_serve_command(app);

  // "dem-sweep help" is what many tools take for --help.
  if (argc == 2 && std::string(argv[1]) == "help") {
    app.name(argv[0]);
    std::cout << app.help();
    return gransweep::exit_code::kDone;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty()) {
      // No subcommand, or an unknown word where one belongs: say which, then the usage.
      const std::vector<std::string> words = app.remaining();
      if (words.empty()) {
        std::cerr << "error: a subcommand is required\n";
      } else {
        std::cerr << "error: unknown subcommand \""
                  << gransweep::echoed(words.front(), gransweep::kMaxErrorLineChars) << "\"\n";
      }
      std::cerr << app.help();
      return gransweep::exit_code::kInvalidInput;
    }
    std::cerr << "error: " << e.what() << "\n";
    return gransweep::exit_code::kInvalidInput;
  }

  try {
    if (*submit_cmd) return submit(spec_path, db_path, rerun_stale, dem_run);
    if (*status_cmd) return status(db_path);
  } catch (const gransweep::InvalidInput& e) {
    // Each value in a line is bounded where it is echoed; the whole line is bounded here.
    for (const auto& line : e.errors()) {
      std::cerr << "error: " << gransweep::echoed(line, gransweep::kMaxErrorLineChars) << "\n";
    }
    return gransweep::exit_code::kInvalidInput;
  } catch (const std::exception& e) {  // DbError and anything else
    std::cerr << "error: " << gransweep::echoed(e.what(), gransweep::kMaxErrorLineChars) << "\n";
    return 1;
  }
  return 1;
}
