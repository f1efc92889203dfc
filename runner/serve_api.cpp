#include "serve_api.hpp"

#include <map>
#include <mutex>

#include "campaign_db.hpp"
#include "gransweep/run_dir_file.hpp"
#include "gransweep/run_dir_names.hpp"
#include "gransweep/series_file.hpp"
#include "query.hpp"
#include "results_view.hpp"
#include "serve_run_dir.hpp"

namespace gransweep::runner {
namespace {

constexpr std::uintmax_t kLogTailBytes = 4096;
// The columns of results_by_params the jobs table shows, when the database has them.
const char* const kJobResultColumns[] = {"inertial_number", "energy_balance_error", "regime",
                                         "mu_s_mean"};

CampaignDb open_db(const std::string& db_path) {
  return CampaignDb::open(db_path, /*read_only=*/true);
}

// Stored JSON as JSON, or as the string it is when it does not parse (a database from
// elsewhere may hold anything).
Json parsed(const std::string& text) {
  if (text.empty()) return nullptr;
  Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? Json(text) : j;
}

Json nullable_text(const Statement& s, int i) {
  return s.column_null(i) ? Json(nullptr) : Json(s.column_text(i));
}

Json nullable_int(const Statement& s, int i) {
  return s.column_null(i) ? Json(nullptr) : Json(s.column_int(i));
}

Json nullable_double(const Statement& s, int i) {
  return s.column_null(i) ? Json(nullptr) : Json(s.column_double(i));
}

// Per campaign: the core seconds of its done runs (results_by_point's core_seconds).
std::map<long long, double> core_seconds(sqlite3* db, std::optional<long long> campaign) {
  QueryOptions q;
  q.by_point = true;
  q.campaign = campaign;
  q.columns = {"campaign_id", "core_seconds"};
  std::map<long long, double> out;
  const QueryResult r = run_query(db, q);
  for (const auto& row : r.rows) {
    const auto* id = std::get_if<long long>(&row[0]);
    if (!id) continue;
    double& sum = out[*id];
    if (const auto* d = std::get_if<double>(&row[1])) sum += *d;
    if (const auto* n = std::get_if<long long>(&row[1])) sum += static_cast<double>(*n);
  }
  return out;
}

// Per campaign: the mean wall time of its done jobs.
std::map<long long, double> mean_wall_seconds(sqlite3* db) {
  Statement s(db,
              "SELECT c.campaign_id, avg(p.wall_seconds) FROM campaign_jobs c "
              "JOIN jobs j ON j.hash = c.job_hash JOIN provenance p ON p.job_hash = j.hash "
              "WHERE j.state = 'done' AND p.wall_seconds IS NOT NULL GROUP BY c.campaign_id");
  std::map<long long, double> out;
  while (s.step()) out[s.column_int(0)] = s.column_double(1);
  return out;
}

Json campaign_summary(const CampaignStatus& s, const std::map<long long, double>& core,
                      const std::map<long long, double>& wall) {
  Json states = Json::object();
  for (const char* state : {"done", "running", "pending", "failed", "cancelled"})
    states[state] = s.by_state.at(state);
  const auto c = core.find(s.id);
  const auto w = wall.find(s.id);
  // A rough ETA: the jobs left at the mean wall time of the done ones, run as many at a
  // time as are running now. None while nothing runs.
  Json eta = nullptr;
  const std::size_t running = s.by_state.at("running");
  const std::size_t left = running + s.by_state.at("pending");
  if (running > 0 && w != wall.end()) {
    eta = w->second * static_cast<double>(left) / static_cast<double>(running);
  }
  return {{"id", s.id},
          {"name", s.name},
          {"created", s.created},
          {"jobs", s.jobs},
          {"states", states},
          {"stale", s.stale},
          {"core_seconds", c == core.end() ? 0.0 : c->second},
          {"eta_seconds", eta}};
}

std::optional<std::filesystem::path> job_run_dir(sqlite3* db, const std::string& db_path,
                                                 const std::string& hash) {
  Statement s(db, "SELECT run_dir FROM jobs WHERE hash = ?");
  s.bind(1, hash);
  if (!s.step() || s.column_null(0)) return std::nullopt;
  return served_run_dir(db_path, hash, s.column_text(0));
}

Json log_tail(const std::optional<std::filesystem::path>& dir) {
  if (!dir || !is_servable_file(*dir, run_dir::kWorkerLog)) return nullptr;
  try {
    return read_run_dir_file(*dir / run_dir::kWorkerLog, kLogTailBytes, Oversize::kReadTail);
  } catch (const RunDirFileError&) {
    return nullptr;
  }
}

Json query_rows(const QueryResult& r) {
  Json rows = Json::array();
  for (std::size_t i = 0; i < r.rows.size(); ++i) rows.push_back(row_json(r, i));
  return {{"columns", r.columns}, {"rows", rows}};
}

void require_campaign(sqlite3* db, long long id) {
  Statement s(db, "SELECT 1 FROM campaigns WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) throw NotFound("no campaign " + std::to_string(id));
}

}  // namespace

Json api_campaigns(const std::string& db_path) {
  CampaignDb db = open_db(db_path);
  const auto core = core_seconds(db.handle(), std::nullopt);
  const auto wall = mean_wall_seconds(db.handle());
  Json out = Json::array();
  Statement spec(db.handle(), "SELECT spec_json FROM campaigns WHERE id = ?");
  for (const CampaignStatus& s : db.status(0)) {
    Json c = campaign_summary(s, core, wall);
    spec.bind(1, s.id);
    c["spec"] = spec.step() ? parsed(spec.column_text(0)) : Json(nullptr);
    spec.reset();
    out.push_back(std::move(c));
  }
  return out;
}

Json api_campaign(const std::string& db_path, long long id) {
  constexpr std::size_t kFailedListed = 50;
  CampaignDb db = open_db(db_path);
  require_campaign(db.handle(), id);
  Json out;
  for (const CampaignStatus& s : db.status(kFailedListed)) {
    if (s.id != id) continue;
    out = campaign_summary(s, core_seconds(db.handle(), id), mean_wall_seconds(db.handle()));
    Json failed = Json::array();
    for (const FailedJob& f : s.failed) {
      failed.push_back({{"hash", f.hash},
                        {"exit_code", f.has_exit_code ? Json(f.exit_code) : Json(nullptr)},
                        {"error", f.error},
                        {"log_tail", log_tail(job_run_dir(db.handle(), db_path, f.hash))}});
    }
    out["failed_listed"] = failed;
  }
  {
    Statement s(db.handle(), "SELECT spec_json, code_version FROM campaigns WHERE id = ?");
    s.bind(1, id);
    if (s.step()) {
      out["spec"] = parsed(s.column_text(0));
      out["code_version"] = s.column_text(1);
    }
  }
  // Its swept parameters, as results_by_params and results_by_point name them.
  std::map<std::string, std::string> column_of;
  for (const ParamColumn& p : param_columns(db.handle())) column_of[p.pointer] = p.column;
  Statement s(db.handle(),
              "SELECT DISTINCT p.key FROM campaign_jobs c, json_each(c.params_json) p "
              "WHERE c.campaign_id = ? AND json_valid(c.params_json) ORDER BY p.key");
  s.bind(1, id);
  Json swept = Json::array();
  while (s.step()) {
    const std::string pointer = s.column_text(0);
    const auto it = column_of.find(pointer);
    swept.push_back({{"pointer", pointer},
                     {"column", it == column_of.end() ? Json(nullptr) : Json(it->second)}});
  }
  out["swept"] = swept;
  return out;
}

Json api_points(const std::string& db_path, long long id) {
  CampaignDb db = open_db(db_path);
  require_campaign(db.handle(), id);
  QueryOptions q;
  q.by_point = true;
  q.campaign = id;
  return query_rows(run_query(db.handle(), q));
}

Json api_jobs(const std::string& db_path, long long id) {
  CampaignDb db = open_db(db_path);
  require_campaign(db.handle(), id);
  // The done jobs' statistics, through results_by_params.
  const std::vector<std::string> known = query_columns(db.handle());
  QueryOptions q;
  q.campaign = id;
  q.columns = {"job_hash"};
  for (const char* c : kJobResultColumns) {
    if (std::find(known.begin(), known.end(), c) != known.end()) q.columns.push_back(c);
  }
  const QueryResult results = run_query(db.handle(), q);
  std::map<std::string, Json> result_of;
  for (std::size_t i = 0; i < results.rows.size(); ++i) {
    Json row = row_json(results, i);
    const std::string hash = row["job_hash"].get<std::string>();
    row.erase("job_hash");
    result_of[hash] = std::move(row);
  }
  Statement s(db.handle(),
              "SELECT j.hash, j.state, j.attempts, j.started, j.finished, j.exit_code, j.error, "
              "c.params_json, p.wall_seconds FROM campaign_jobs c JOIN jobs j ON j.hash = "
              "c.job_hash LEFT JOIN provenance p ON p.job_hash = j.hash WHERE c.campaign_id = ? "
              "ORDER BY j.hash");
  s.bind(1, id);
  Json rows = Json::array();
  while (s.step()) {
    Json row = {{"hash", s.column_text(0)},
                {"state", s.column_text(1)},
                {"attempts", s.column_int(2)},
                {"started", nullable_text(s, 3)},
                {"finished", nullable_text(s, 4)},
                {"exit_code", nullable_int(s, 5)},
                {"error", nullable_text(s, 6)},
                {"params", parsed(s.column_text(7))},
                {"wall_seconds", nullable_double(s, 8)}};
    const auto it = result_of.find(row["hash"].get<std::string>());
    for (const char* c : kJobResultColumns) {
      row[c] = it != result_of.end() && it->second.contains(c) ? it->second[c] : Json(nullptr);
    }
    rows.push_back(std::move(row));
  }
  return {{"campaign_id", id}, {"jobs", rows}};
}

Json api_job(const std::string& db_path, const std::string& hash) {
  if (!is_job_hash(hash)) throw NotFound("not a job hash");
  CampaignDb db = open_db(db_path);
  Statement s(db.handle(),
              "SELECT role, depends_on, state, attempts, host, started, finished, run_dir, error, "
              "exit_code, code_version, scene_json FROM jobs WHERE hash = ?");
  s.bind(1, hash);
  if (!s.step()) throw NotFound("no job " + hash);
  Json out = {{"hash", hash},
              {"role", s.column_text(0)},
              {"depends_on", nullable_text(s, 1)},
              {"state", s.column_text(2)},
              {"attempts", s.column_int(3)},
              {"host", nullable_text(s, 4)},
              {"started", nullable_text(s, 5)},
              {"finished", nullable_text(s, 6)},
              {"run_dir", nullable_text(s, 7)},
              {"error", nullable_text(s, 8)},
              {"exit_code", nullable_int(s, 9)},
              {"code_version", nullable_text(s, 10)},
              {"scene", parsed(s.column_text(11))}};
  {
    Statement r(db.handle(), "SELECT summary_json FROM results WHERE job_hash = ?");
    r.bind(1, hash);
    out["summary"] = r.step() ? parsed(r.column_text(0)) : Json(nullptr);
  }
  {
    Statement p(db.handle(),
                "SELECT code_version, compiler, host, seed, wall_seconds FROM provenance "
                "WHERE job_hash = ?");
    p.bind(1, hash);
    out["provenance"] = p.step() ? Json{{"code_version", nullable_text(p, 0)},
                                        {"compiler", nullable_text(p, 1)},
                                        {"host", nullable_text(p, 2)},
                                        {"seed", nullable_int(p, 3)},
                                        {"wall_seconds", nullable_double(p, 4)}}
                                 : Json(nullptr);
  }
  Statement c(db.handle(),
              "SELECT campaign_id, params_json FROM campaign_jobs WHERE job_hash = ? "
              "ORDER BY campaign_id");
  c.bind(1, hash);
  Json campaigns = Json::array();
  while (c.step())
    campaigns.push_back({{"id", c.column_int(0)}, {"params", parsed(c.column_text(1))}});
  out["campaigns"] = campaigns;
  const auto dir = job_run_dir(db.handle(), db_path, hash);
  Json files = Json::array();
  if (dir) {
    for (const RunDirEntry& e : servable_files(*dir))
      files.push_back({{"name", e.name}, {"bytes", e.bytes}});
  }
  out["files"] = files;
  out["log_tail"] = log_tail(dir);
  return out;
}

Json api_series(const std::string& db_path, const std::string& hash) {
  if (!is_job_hash(hash)) throw NotFound("not a job hash");
  std::optional<std::filesystem::path> dir;
  {
    CampaignDb db = open_db(db_path);
    dir = job_run_dir(db.handle(), db_path, hash);
  }
  if (!dir || !is_servable_file(*dir, run_dir::kSeries)) throw NotFound("no series for " + hash);
  // HDF5 is built without thread safety: one reader at a time.
  static std::mutex hdf5;
  std::vector<SeriesColumn> columns;
  {
    const std::lock_guard<std::mutex> lock(hdf5);
    columns = read_series((*dir / run_dir::kSeries).string());
  }
  Json out = Json::array();
  for (const SeriesColumn& col : columns) {
    out.push_back({{"name", col.name}, {"unit", col.unit}, {"values", col.values}});
  }
  return {{"hash", hash}, {"columns", out}};
}

}  // namespace gransweep::runner
