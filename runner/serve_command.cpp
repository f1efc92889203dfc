#include "serve_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "gransweep/errors.hpp"
#include "gransweep/exit_codes.hpp"
#include "gransweep/message_text.hpp"
#include "serve_http.hpp"

namespace {

int run(const gransweep::runner::ServeOptions& options) {
  try {
    gransweep::runner::serve_dashboard(options);
    return gransweep::exit_code::kDone;
  } catch (const gransweep::InvalidInput& e) {  // no database at --db
    std::cerr << "error: " << gransweep::echoed(e.what(), gransweep::kMaxErrorLineChars) << "\n";
    return gransweep::exit_code::kInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << gransweep::echoed(e.what(), gransweep::kMaxErrorLineChars) << "\n";
    return gransweep::exit_code::kOther;
  }
}

}  // namespace

void add_serve_command(CLI::App& app) {
  auto options = std::make_shared<gransweep::runner::ServeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "a read-only campaign dashboard in the browser (HTTP, GET and HEAD only)");
  cmd->add_option("--db", options->db, "campaign database")->required();
  cmd->add_option("--port", options->port, "TCP port, 0 to 65535 (0: any free port; default 8765)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--host", options->host,
                  "address to listen on (default 127.0.0.1, the loopback; another interface "
                  "only when named here, e.g. 0.0.0.0)");
  cmd->callback([options] {
    const int rc = run(*options);
    std::cout.flush();
    std::cerr.flush();
    std::exit(rc);
  });
}
