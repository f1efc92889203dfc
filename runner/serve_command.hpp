// dem-sweep serve --db F [--port P] [--host H]: the campaign dashboard (serve_http.hpp).
#pragma once

namespace CLI {
class App;
}

void add_serve_command(CLI::App& app);
