// The campaign database (runner/schema.sql, brought to schema version kSchemaVersion by
// the migrations of migration.hpp, and the results columns of result_columns.hpp): SQLite
// in WAL mode with a 5 s busy timeout; every write is one short BEGIN IMMEDIATE ... COMMIT
// transaction.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gransweep/runner_migrations.hpp"
#include "gransweep/version.hpp"
#include "sqlite_statement.hpp"

namespace gransweep::runner {

struct Sweep;

// The number of the last migration (runner/migrations/).
constexpr int kSchemaVersion = embedded::kMigrations.back().number;

// The code version compiled into this binary (git describe at configure time), the one
// dem-run stamps into its summaries.
using gransweep::code_version;

struct SubmitCounts {
  long long campaign_id = 0;
  bool campaign_existed = false;  // the same spec (spec hash) was submitted before
  std::size_t jobs = 0;           // distinct jobs of the campaign
  std::size_t fresh = 0;          // not in the database before
  std::size_t done = 0;           // already done by this code version
  std::size_t stale = 0;          // done by another code version
  std::size_t requeued = 0;       // stale (with rerun_stale) or cancelled jobs set pending
  std::size_t queued = 0;         // already pending, running or failed
};

struct FailedJob {
  std::string hash;
  long long exit_code = 0;
  bool has_exit_code = false;
  std::string error;
};

// A done job's summary warning.
struct JobWarning {
  std::string hash;
  std::string text;
};

struct CampaignStatus {
  long long id = 0;
  std::string name;
  std::string created;
  std::size_t jobs = 0;
  std::map<std::string, std::size_t> by_state;  // every state, zeros included
  std::size_t stale = 0;                        // done by another code version
  std::vector<FailedJob> failed;                // the first few
  // Done jobs whose steady window starts before the steady state their run detected,
  // with that warning (the first few), and the done jobs with a sem read without a
  // blocking plateau. Zero in a database from before schema 3 opened read-only.
  std::size_t window_warned = 0;
  std::vector<JobWarning> window_warnings;
  std::size_t sem_warned = 0;
};

class CampaignDb {
 public:
  // Opens (read-write: creating the file and the schema when needed; a database that
  // cannot be written is refused) or, read-only, an existing database through a mode=ro
  // URI (immutable on a read-only filesystem). Throws DbError.
  static CampaignDb open(const std::string& path, bool read_only = false);
  ~CampaignDb();
  CampaignDb(CampaignDb&&) noexcept;
  CampaignDb& operator=(CampaignDb&&) = delete;
  CampaignDb(const CampaignDb&) = delete;

  sqlite3* handle() const { return db_; }
  void exec(const char* sql);  // one or more statements, no results

  // jobs.run_dir as stored: relative to the database's directory when the run directory
  // lies inside it (so a database moved or copied with its runs keeps working), else
  // absolute. Readers resolve it with resolve_run_dir.
  std::string stored_run_dir(const std::filesystem::path& run_dir) const;
  // Absolute run dirs inside the database's directory become relative (the hook
  // relative_run_dirs of migration 6).
  void relativise_run_dirs();

  // Stores the campaign and its jobs in one transaction (see dem-sweep submit).
  SubmitCounts submit(const Sweep& sweep, bool rerun_stale);

  std::vector<CampaignStatus> status(std::size_t max_failed_listed = 10);

 private:
  explicit CampaignDb(sqlite3* db) : db_(db) {}
  void init_schema();
  // Appends (and fills) the results columns a statistic new to the summary schema adds.
  void add_new_result_columns();
  sqlite3* db_ = nullptr;
  std::filesystem::path directory_;  // absolute, normal: where the database file is
};

// A stored jobs.run_dir as a path: relative ones are taken from the database's directory.
std::filesystem::path resolve_run_dir(const std::string& db_path, const std::string& stored);

// BEGIN IMMEDIATE ... COMMIT, rolled back unless commit() is reached: every write to the
// campaign database is one short transaction of this kind.
class Transaction {
 public:
  explicit Transaction(CampaignDb& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  CampaignDb& db_;
  bool done_ = false;
};

}  // namespace gransweep::runner
