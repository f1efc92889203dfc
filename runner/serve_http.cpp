#include "serve_http.hpp"

#include <httplib.h>

#include <iostream>
#include <stdexcept>

#include "campaign_db.hpp"
#include "gransweep/dashboard_embedded.hpp"
#include "gransweep/message_text.hpp"
#include "gransweep/run_dir_file.hpp"
#include "serve_api.hpp"
#include "serve_run_dir.hpp"

namespace gransweep::runner {
namespace {

namespace embedded = gransweep::runner::embedded;

constexpr std::uintmax_t kMaxServedBytes = 64ull << 20;  // a run-dir file sent whole

// No inline script or style, nothing from elsewhere, never framed.
constexpr const char* kPageCsp =
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'; "
    "form-action 'none'";
// A run-dir file shown in the browser is inert: no script, no origin.
constexpr const char* kFileCsp = "sandbox; default-src 'none'";

struct Asset {
  const char* path;
  const char* type;
  const char* text;
};

const Asset kAssets[] = {
    {"/", "text/html; charset=utf-8", embedded::kCampaignsHtml},
    {"/campaign", "text/html; charset=utf-8", embedded::kCampaignHtml},
    {"/job", "text/html; charset=utf-8", embedded::kJobHtml},
    {"/static/dashboard.css", "text/css; charset=utf-8", embedded::kDashboardCss},
    {"/static/common.js", "text/javascript; charset=utf-8", embedded::kCommonJs},
    {"/static/plot.js", "text/javascript; charset=utf-8", embedded::kPlotJs},
    {"/static/campaigns.js", "text/javascript; charset=utf-8", embedded::kCampaignsJs},
    {"/static/campaign.js", "text/javascript; charset=utf-8", embedded::kCampaignJs},
    {"/static/job.js", "text/javascript; charset=utf-8", embedded::kJobJs},
};

bool is_loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1";
}

// The host part of a Host header: "[::1]:8765" -> "::1", "localhost:8765" -> "localhost".
std::string host_name(const std::string& header) {
  if (!header.empty() && header.front() == '[') {
    const auto close = header.find(']');
    return close == std::string::npos ? header : header.substr(1, close - 1);
  }
  return header.substr(0, header.find(':'));
}

void send_json(httplib::Response& res, const Json& body) {
  // With a charset, cpp-httplib does not compress it: brotli at its default quality takes
  // seconds for the 4 MB of a 10,000-job table, far longer than sending it.
  res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace),
                  "application/json; charset=utf-8");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  send_json(res, Json{{"error", message}});
}

// Runs an API handler; a missing thing is 404, a database that cannot be read now 503.
template <class F>
httplib::Server::Handler api(F f) {
  return [f](const httplib::Request& req, httplib::Response& res) {
    try {
      send_json(res, f(req));
    } catch (const NotFound& e) {
      send_error(res, 404, e.what());
    } catch (const DbError& e) {
      send_error(res, 503, echoed(e.what()));
    } catch (const std::exception& e) {
      send_error(res, 500, echoed(e.what()));
    }
  };
}

long long campaign_id(const httplib::Request& req) {
  try {
    return std::stoll(req.matches[1].str());
  } catch (const std::exception&) {
    throw NotFound("no such campaign");
  }
}

const char* file_type(const std::string& name) {
  auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".json")) return "application/json";
  if (ends(".log") || ends(".txt") || ends(".xmf")) return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

void serve_file(const std::string& db_path, const httplib::Request& req, httplib::Response& res) {
  const std::string hash = req.matches[1].str(), name = req.matches[2].str();
  std::optional<std::filesystem::path> dir;
  {
    CampaignDb db = CampaignDb::open(db_path, /*read_only=*/true);
    Statement s(db.handle(), "SELECT run_dir FROM jobs WHERE hash = ?");
    s.bind(1, hash);
    if (s.step() && !s.column_null(0)) dir = served_run_dir(db_path, hash, s.column_text(0));
  }
  if (!dir || !is_servable_file(*dir, name)) return send_error(res, 404, "no such file");
  try {
    res.set_content(read_run_dir_file(*dir / name, kMaxServedBytes), file_type(name));
  } catch (const RunDirFileError& e) {
    return send_error(res, 404, echoed(e.what()));
  }
  res.set_header("Content-Security-Policy", kFileCsp);
  if (std::string(file_type(name)) == "application/octet-stream")
    res.set_header("Content-Disposition", "attachment; filename=\"" + name + "\"");
}

}  // namespace

void serve_dashboard(const ServeOptions& o) {
  CampaignDb::open(o.db, /*read_only=*/true);  // refuses a missing or foreign file now
  const std::string db = o.db;
  httplib::Server svr;
  const bool loopback = is_loopback(o.host);
  svr.set_pre_routing_handler([loopback](const httplib::Request& req, httplib::Response& res) {
    if (req.method != "GET" && req.method != "HEAD") {
      res.set_header("Allow", "GET, HEAD");
      send_error(res, 405, "read-only dashboard: only GET and HEAD");
      return httplib::Server::HandlerResponse::Handled;
    }
    // Bound to the loopback, answer only requests addressed to it: a page elsewhere that
    // rebinds its own name to 127.0.0.1 must not read the campaigns.
    if (loopback && !is_loopback(host_name(req.get_header_value("Host")))) {
      send_error(res, 403, "the Host header does not name the loopback");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  svr.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.has_header("Content-Security-Policy"))
      res.set_header("Content-Security-Policy", kPageCsp);
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Referrer-Policy", "no-referrer");
    res.set_header("X-Frame-Options", "DENY");
    res.set_header("Cache-Control", "no-store");
  });
  svr.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty())
      send_error(res, res.status, res.status == 404 ? "not found" : "bad request");
  });

  for (const Asset& a : kAssets) {
    svr.Get(a.path, [a](const httplib::Request&, httplib::Response& res) {
      res.set_content(a.text, a.type);
    });
  }
  svr.Get("/api/campaigns", api([db](const httplib::Request&) { return api_campaigns(db); }));
  svr.Get(R"(/api/campaigns/([0-9]{1,18}))",
          api([db](const httplib::Request& r) { return api_campaign(db, campaign_id(r)); }));
  svr.Get(R"(/api/campaigns/([0-9]{1,18})/points)",
          api([db](const httplib::Request& r) { return api_points(db, campaign_id(r)); }));
  svr.Get(R"(/api/campaigns/([0-9]{1,18})/jobs)",
          api([db](const httplib::Request& r) { return api_jobs(db, campaign_id(r)); }));
  svr.Get(R"(/api/jobs/([0-9a-f]{64}))",
          api([db](const httplib::Request& r) { return api_job(db, r.matches[1].str()); }));
  svr.Get(R"(/api/jobs/([0-9a-f]{64})/series)",
          api([db](const httplib::Request& r) { return api_series(db, r.matches[1].str()); }));
  svr.Get(R"(/api/jobs/([0-9a-f]{64})/files/([A-Za-z0-9._-]{1,128}))",
          [db](const httplib::Request& req, httplib::Response& res) {
            try {
              serve_file(db, req, res);
            } catch (const std::exception& e) {
              send_error(res, 503, echoed(e.what()));
            }
          });

  int port = o.port;
  if (port == 0) {
    port = svr.bind_to_any_port(o.host);
    if (port < 0) port = 0;
  } else if (!svr.bind_to_port(o.host, port)) {
    port = 0;
  }
  if (port <= 0) {
    throw std::runtime_error("cannot listen on " + echoed(o.host) + " port " +
                             std::to_string(o.port) + " (in use, or not an address of this host)");
  }
  const bool v6 = o.host.find(':') != std::string::npos;
  std::cout << "serving http://" << (v6 ? "[" + o.host + "]" : o.host) << ":" << port
            << "/ (read-only: " << echoed(o.db) << ")" << std::endl;
  if (!svr.listen_after_bind()) throw std::runtime_error("the server stopped listening");
}

}  // namespace gransweep::runner
