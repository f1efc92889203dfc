// dem-sweep serve: the campaign dashboard over HTTP (cpp-httplib). Read-only: every
// request opens the database afresh through a read-only connection; only GET and HEAD are
// answered; what is served is the embedded pages (runner/dashboard/), the JSON API
// (serve_api.hpp) and the servable files of the runner's own run directories
// (serve_run_dir.hpp).
#pragma once

#include <string>

namespace gransweep::runner {

struct ServeOptions {
  std::string db;
  std::string host = "127.0.0.1";
  int port = 8765;  // 0: any free port (the one chosen is printed)
};

// Serves until the process is stopped. Prints "serving http://HOST:PORT/ ..." once it
// listens. Throws InvalidInput (no database at --db), DbError, or std::runtime_error when
// it cannot listen.
void serve_dashboard(const ServeOptions& options);

}  // namespace gransweep::runner
