// The `dem-sweep run`, `retry` and `cancel` subcommands (runner/executor.hpp):
//
//   dem-sweep run --db FILE [--campaign ID] [--workers N] [--executor local] [--follow]
//                 [--dem-run PATH] [--quiet]
//   dem-sweep retry --db FILE [--campaign ID]
//   dem-sweep cancel --db FILE --campaign ID
//
// Each callback runs once the command line is parsed and ends the process with its exit
// code. run: 0 nothing left to do (failed jobs are counted in its last line, not in the
// exit code), 130 stopped by SIGINT/SIGTERM, 1 another runner holds the database (or
// another error), 2 invalid options (an unknown campaign). retry, cancel: 0, 2 unknown
// campaign, 1 a database error.
#pragma once

namespace CLI {
class App;
}

void add_run_commands(CLI::App& app);
