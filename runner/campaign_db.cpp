#include "campaign_db.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "gransweep/errors.hpp"
#include "gransweep/message_text.hpp"
#include "gransweep/runner_embedded.hpp"
#include "gransweep/summary_warnings.hpp"
#include "migration.hpp"
#include "result_columns.hpp"
#include "results_view.hpp"
#include "sweep_spec.hpp"

namespace gransweep::runner {
namespace {

const char* const kStates[] = {"pending", "running", "done", "failed", "cancelled"};

long long scalar(sqlite3* db, const char* sql) {
  Statement s(db, sql);
  return s.step() ? s.column_int(0) : 0;
}

// URI-escapes a file path for "file:" URIs.
std::string uri_path(const std::string& path) {
  std::string out;
  static const char* const hex = "0123456789ABCDEF";
  for (unsigned char c : path) {
    if (c == '%' || c == '?' || c == '#' || c < 0x20 || c >= 0x7f) {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

// The tables of schema.sql (the tables every campaign database has had since schema 1).
std::vector<std::string> schema_tables() {
  sqlite3* fresh = nullptr;
  if (sqlite3_open(":memory:", &fresh) != SQLITE_OK) {
    sqlite3_close(fresh);
    throw DbError("cannot open an in-memory database to read the schema");
  }
  std::vector<std::string> tables;
  try {
    if (sqlite3_exec(fresh, embedded::kSchemaSql, nullptr, nullptr, nullptr) != SQLITE_OK) {
      throw_db_error(fresh, "cannot create the schema in memory");
    }
    Statement names(fresh,
                    "SELECT name FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE "
                    "'sqlite~_%' ESCAPE '~' ORDER BY name");
    while (names.step()) tables.push_back(names.column_text(0));
  } catch (...) {
    sqlite3_close(fresh);
    throw;
  }
  sqlite3_close(fresh);
  return tables;
}

// The campaign tables the database lacks ("" when it has them all): a file that lacks
// one is not a campaign database, whatever its user_version says.
std::string missing_table(sqlite3* db) {
  for (const std::string& table : schema_tables()) {
    if (columns_of(db, table).empty()) return table;
  }
  return {};
}

// PRAGMA quick_check's first finding, or "" for a sound file (it reads every page; a
// campaign database of 10^5 jobs takes well under a second).
std::string damage(sqlite3* db) {
  Statement check(db, "PRAGMA quick_check(1)");
  const std::string first = check.step() ? check.column_text(0) : std::string("no answer");
  return first == "ok" ? std::string() : first;
}

}  // namespace

// ---- CampaignDb --------------------------------------------------------------------------

CampaignDb CampaignDb::open(const std::string& path, bool read_only) {
  sqlite3* db = nullptr;
  int rc;
  std::error_code ec;
  const std::string shown = echoed(path);
  if (read_only) {
    if (!std::filesystem::exists(path, ec)) {
      throw InvalidInput({"--db: no database at \"" + shown + "\" (dem-sweep submit creates one)"});
    }
    // A reader leaves no file behind. A WAL database has a -wal file exactly while some
    // connection has it open (the last one to close removes it): without one nothing is
    // writing it, and it is read as immutable (no locks, no -shm created); with one, the
    // reader shares the writer's -wal and -shm.
    const bool immutable = !std::filesystem::exists(path + "-wal", ec);
    const std::string uri =
        "file:" + uri_path(path) + (immutable ? "?mode=ro&immutable=1" : "?mode=ro");
    rc = sqlite3_open_v2(uri.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  } else {
    const std::string dir = std::filesystem::absolute(path).parent_path().string();
    if (std::filesystem::exists(path, ec) &&
        (::access(path.c_str(), W_OK) != 0 || ::access(dir.c_str(), W_OK) != 0)) {
      throw DbError("the database \"" + shown +
                    "\" is read-only (no write permission on it or its directory, or a "
                    "read-only filesystem): submit, run, retry and cancel must write it");
    }
    rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  }
  CampaignDb out(db);  // closes db whatever happens next
  out.directory_ = std::filesystem::absolute(path).parent_path().lexically_normal();
  if (rc != SQLITE_OK) throw_db_error(db, "cannot open the database \"" + shown + "\"");
  sqlite3_busy_timeout(db, 5000);
  // A database file may come from elsewhere: its schema (views, triggers) gets no
  // functions with side effects, and SQL cannot corrupt the file on purpose.
  sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  out.exec("PRAGMA trusted_schema = OFF");
  out.exec("PRAGMA foreign_keys = ON");
  // Everything up to the WAL switch only reads: a file refused here is left as it was.
  // Reading user_version also tells a non-database file apart ("file is not a database").
  const long long version = scalar(db, "PRAGMA user_version");
  if (version > kSchemaVersion) {
    throw DbError("\"" + shown + "\" has campaign schema version " + std::to_string(version) +
                  "; this dem-sweep knows version " + std::to_string(kSchemaVersion));
  }
  if (version >= 1) {
    if (const std::string table = missing_table(db); !table.empty()) {
      throw DbError("\"" + shown + "\" is an SQLite database with user_version " +
                    std::to_string(version) + " but no table " + table +
                    ": not a campaign database (left unchanged)");
    }
  }
  if (read_only) {
    if (version < 1) throw DbError("\"" + shown + "\" is not a campaign database");
    return out;
  }
  if (version == 0) {
    if (scalar(db, "SELECT count(*) FROM sqlite_schema") > 0) {
      throw DbError("\"" + shown + "\" is an SQLite database but not a campaign database");
    }
  } else if (const std::string problem = damage(db); !problem.empty()) {
    // Writing into a damaged file spreads the damage and strands jobs as running.
    throw DbError("the database \"" + shown +
                  "\" is damaged (PRAGMA quick_check: " + echoed(problem) +
                  "); it was left unchanged: restore it from a copy, or salvage it with "
                  "sqlite3's .recover");
  }
  {
    Statement wal(db, "PRAGMA journal_mode = WAL");
    if (!wal.step() || wal.column_text(0) != "wal") {
      throw DbError("cannot switch \"" + shown + "\" to WAL mode");
    }
  }  // finalised: no statement may be in progress at COMMIT
  // In WAL mode NORMAL loses no committed transaction when a process crashes, only the
  // last ones at a power cut, which the runner redoes from the run directories (their
  // summary.json is fsynced before the worker exits). FULL would fsync every commit.
  out.exec("PRAGMA synchronous = NORMAL");
  if (version == 0) out.init_schema();
  if (version > 0 && version < kSchemaVersion) {
    Transaction t(out);
    // Read again inside the transaction: another process may have just upgraded it.
    if (const long long now = scalar(db, "PRAGMA user_version"); now < kSchemaVersion) {
      apply_migrations(out, now);
      if (scalar(db, "SELECT count(*) FROM sqlite_schema WHERE name = 'results_by_params'")) {
        refresh_results_view(db);  // they list the results columns
      }
    }
    t.commit();
  }
  out.add_new_result_columns();
  return out;
}

CampaignDb::~CampaignDb() {
  if (db_) sqlite3_close_v2(db_);
}

CampaignDb::CampaignDb(CampaignDb&& other) noexcept
    : db_(other.db_), directory_(std::move(other.directory_)) {
  other.db_ = nullptr;
}

void CampaignDb::exec(const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    std::string text = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw DbError(std::string("SQL error: ") + text, sqlite3_extended_errcode(db_));
  }
}

std::string CampaignDb::stored_run_dir(const std::filesystem::path& run_dir) const {
  const std::filesystem::path dir = std::filesystem::absolute(run_dir).lexically_normal();
  const std::filesystem::path inside = dir.lexically_relative(directory_);
  if (inside.empty() || *inside.begin() == "..") return dir.string();
  return inside.string();
}

void CampaignDb::relativise_run_dirs() {
  std::vector<std::pair<std::string, std::string>> moved;  // hash, stored run dir
  {
    Statement s(db_, "SELECT hash, run_dir FROM jobs WHERE run_dir LIKE '/%'");
    while (s.step()) {
      std::string stored = stored_run_dir(s.column_text(1));
      if (stored != s.column_text(1)) moved.emplace_back(s.column_text(0), std::move(stored));
    }
  }
  Statement u(db_, "UPDATE jobs SET run_dir = ? WHERE hash = ?");
  for (const auto& [hash, stored] : moved) {
    u.bind(1, stored).bind(2, hash);
    u.run();
  }
}

std::filesystem::path resolve_run_dir(const std::string& db_path, const std::string& stored) {
  const std::filesystem::path p(stored);
  if (p.is_absolute()) return p;
  return (std::filesystem::absolute(db_path).parent_path() / p).lexically_normal();
}

void CampaignDb::init_schema() {
  Transaction t(*this);
  // Checked again inside the transaction: another process may have just created it.
  if (scalar(db_, "PRAGMA user_version") == 0) {
    exec(embedded::kSchemaSql);
    // Schema 1 as it is now; the migrations then add nothing to it but their records, the
    // generated results columns and user_version.
    apply_migrations(*this, 1);
  }
  t.commit();
}

void CampaignDb::add_new_result_columns() {
  // Cheap when nothing is new (one pragma_table_info); the transaction only when needed.
  std::set<std::string> have = columns_of(db_, "results");
  bool complete = true;
  for (const ResultColumn& c : result_columns()) complete = complete && have.count(c.name) > 0;
  if (complete) return;
  Transaction t(*this);
  if (add_result_columns(*this) &&
      scalar(db_, "SELECT count(*) FROM sqlite_schema WHERE name = 'results_by_params'")) {
    refresh_results_view(db_);
  }
  t.commit();
}

SubmitCounts CampaignDb::submit(const Sweep& sweep, bool rerun_stale) {
  SubmitCounts counts;
  Transaction t(*this);
  {
    Statement find(db_, "SELECT id FROM campaigns WHERE spec_hash = ?");
    find.bind(1, sweep.spec_hash);
    if (find.step()) {
      counts.campaign_id = find.column_int(0);
      counts.campaign_existed = true;
    }
  }
  if (!counts.campaign_existed) {
    Statement insert(db_,
                     "INSERT INTO campaigns(name, spec_json, spec_hash, created, code_version) "
                     "VALUES (?, ?, ?, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), ?)");
    insert.bind(1, sweep.name).bind(2, sweep.spec_text).bind(3, sweep.spec_hash);
    insert.bind(4, std::string(code_version()));
    insert.run();
    counts.campaign_id = sqlite3_last_insert_rowid(db_);
  }

  Statement insert_job(db_,
                       "INSERT OR IGNORE INTO jobs(hash, scene_json, state, attempts, role, "
                       "depends_on) VALUES (?, ?, 'pending', 0, 'run', ?)");
  Statement insert_specimen(db_,
                            "INSERT OR IGNORE INTO jobs(hash, scene_json, state, attempts, role) "
                            "VALUES (?, ?, 'pending', 0, 'specimen')");
  // A shared specimen job already there: cancelled, or stale with rerun_stale, it is
  // queued again like a run job (its run jobs wait for it).
  Statement requeue_specimen(
      db_,
      "UPDATE jobs SET state = 'pending', error = NULL, exit_code = NULL WHERE hash = ? AND "
      "(state = 'cancelled' OR (? AND state = 'done' AND coalesce(code_version, '') <> ?))");
  Statement job_state(db_, "SELECT state, code_version FROM jobs WHERE hash = ?");
  Statement requeue(db_,
                    "UPDATE jobs SET state = 'pending', error = NULL, exit_code = NULL "
                    "WHERE hash = ?");
  Statement link(db_,
                 "INSERT OR IGNORE INTO campaign_jobs(campaign_id, job_hash, params_json) "
                 "VALUES (?, ?, ?)");
  const std::string version = code_version();
  for (const SweepJob& job : sweep.jobs) {
    if (!job.specimen_hash.empty()) {
      insert_specimen.bind(1, job.specimen_hash).bind(2, job.specimen_text);
      insert_specimen.run();
      if (sqlite3_changes(db_) == 0) {
        requeue_specimen.bind(1, job.specimen_hash)
            .bind(2, static_cast<long long>(rerun_stale))
            .bind(3, version);
        requeue_specimen.run();
      }
    }
    insert_job.bind(1, job.hash).bind(2, job.scene_text);
    if (job.specimen_hash.empty()) {
      insert_job.bind_null(3);
    } else {
      insert_job.bind(3, job.specimen_hash);
    }
    insert_job.run();
    if (sqlite3_changes(db_) == 1) {
      ++counts.fresh;
    } else {
      job_state.bind(1, job.hash);
      job_state.step();
      const std::string state = job_state.column_text(0);
      const std::string produced_by = job_state.column_text(1);
      job_state.reset();
      bool set_pending = false;
      if (state == "done") {
        if (produced_by == version) {
          ++counts.done;
        } else {
          ++counts.stale;
          set_pending = rerun_stale;
        }
      } else if (state == "cancelled") {
        set_pending = true;  // asked for again
      } else {
        ++counts.queued;
      }
      if (set_pending) {
        requeue.bind(1, job.hash);
        requeue.run();
        ++counts.requeued;
      }
    }
    link.bind(1, counts.campaign_id).bind(2, job.hash).bind(3, job.params.dump());
    link.run();
  }
  t.commit();
  counts.jobs = sweep.jobs.size();
  return counts;
}

std::vector<CampaignStatus> CampaignDb::status(std::size_t max_failed_listed) {
  std::vector<CampaignStatus> out;
  Statement campaigns(db_, "SELECT id, name, created FROM campaigns ORDER BY id");
  Statement states(db_,
                   "SELECT j.state, count(*), sum(j.state = 'done' AND "
                   "coalesce(j.code_version, '') <> ?) FROM campaign_jobs c "
                   "JOIN jobs j ON j.hash = c.job_hash WHERE c.campaign_id = ? GROUP BY j.state");
  Statement failed(db_,
                   "SELECT j.hash, j.exit_code, j.error FROM campaign_jobs c "
                   "JOIN jobs j ON j.hash = c.job_hash "
                   "WHERE c.campaign_id = ? AND j.state = 'failed' ORDER BY j.hash LIMIT ?");
  // Done jobs' steady-window flag and summary warnings (from schema 3 on); a summary that
  // is not valid JSON or has no warnings counts as none.
  const bool has_flag = scalar(db_,
                               "SELECT count(*) FROM pragma_table_info('results') "
                               "WHERE name = 'window_before_steady_state'") > 0;
  const char* const done_results =
      "FROM campaign_jobs c JOIN jobs j ON j.hash = c.job_hash "
      "JOIN results r ON r.job_hash = j.hash "
      "WHERE c.campaign_id = ?1 AND j.state = 'done' ";
  const char* const warnings_of =
      "json_each(coalesce(CASE WHEN json_valid(r.summary_json) "
      "THEN json_extract(r.summary_json, '$.warnings') END, '[]')) w ";
  const std::string window_sql = std::string("SELECT j.hash, (SELECT w.value FROM ") + warnings_of +
                                 "WHERE w.type = 'text' AND substr(w.value, 1, length(?2)) = ?2) " +
                                 done_results +
                                 "AND r.window_before_steady_state = 1 ORDER BY j.hash";
  const std::string sem_sql = std::string("SELECT count(*) ") + done_results +
                              "AND EXISTS (SELECT 1 FROM " + warnings_of +
                              "WHERE w.type = 'text' AND instr(w.value, ?2) > 0)";
  Statement window(db_, has_flag ? window_sql.c_str() : "SELECT 1");
  Statement sem(db_, has_flag ? sem_sql.c_str() : "SELECT 1");
  while (campaigns.step()) {
    CampaignStatus s;
    s.id = campaigns.column_int(0);
    s.name = campaigns.column_text(1);
    s.created = campaigns.column_text(2);
    for (const char* state : kStates) s.by_state[state] = 0;
    states.bind(1, std::string(code_version())).bind(2, s.id);
    while (states.step()) {
      const auto n = static_cast<std::size_t>(states.column_int(1));
      s.by_state[states.column_text(0)] = n;
      s.jobs += n;
      s.stale += static_cast<std::size_t>(states.column_int(2));
    }
    states.reset();
    failed.bind(1, s.id).bind(2, static_cast<long long>(max_failed_listed));
    while (failed.step()) {
      FailedJob f;
      f.hash = failed.column_text(0);
      f.has_exit_code = !failed.column_null(1);
      f.exit_code = failed.column_int(1);
      f.error = failed.column_text(2);
      s.failed.push_back(std::move(f));
    }
    failed.reset();
    if (has_flag) {
      window.bind(1, s.id).bind(2, std::string(kWindowWarning));
      while (window.step()) {
        if (s.window_warnings.size() < max_failed_listed) {
          s.window_warnings.push_back({window.column_text(0), window.column_text(1)});
        }
        ++s.window_warned;
      }
      window.reset();
      sem.bind(1, s.id).bind(2, std::string(kSemWarning));
      if (sem.step()) s.sem_warned = static_cast<std::size_t>(sem.column_int(0));
      sem.reset();
    }
    out.push_back(std::move(s));
  }
  return out;
}

Transaction::Transaction(CampaignDb& db) : db_(db) {
  db_.exec("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (!done_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

}  // namespace gransweep::runner
