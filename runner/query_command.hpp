// The `dem-sweep query` subcommand:
//
//   dem-sweep query --db FILE [--campaign ID] [--where COND] [--columns a,b,c]
//                   [--format table|csv|json]
//
// Its callback runs the query once the command line is parsed and then ends the process
// with the exit code (0 done, 2 invalid input: an unknown column or campaign, a bad
// --where; 1 anything else, e.g. a database error).
#pragma once

namespace CLI {
class App;
}

void add_query_command(CLI::App& app);
