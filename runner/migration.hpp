// The campaign database's migrations: runner/migrations/NNNN_name.sql takes a database
// from schema NNNN - 1 to NNNN (a database made by runner/schema.sql is schema 1 before
// them). The files are embedded at build time (embed_migrations.cmake), applied in number
// order by the first command that writes an older database, and each applied one is
// recorded in the table schema_migrations (number, name, applied) and in user_version.
//
// Every migration is idempotent, so a database labelled older than it is (a relabelled
// file, an upgrade cut short) upgrades all the same, and reapplying them all changes
// nothing: SQLite has no ADD COLUMN IF NOT EXISTS, so an "ALTER TABLE t ADD COLUMN c" of a
// column t already has is skipped, as is an "ALTER TABLE t RENAME COLUMN a TO b" where t
// has no a or has b already; other statements must be idempotent themselves (IF NOT
// EXISTS). A step that needs C++ names its hook on a line "-- hook: <name>", run after
// the file's statements: generated_result_columns (result_columns.hpp) and
// relative_run_dirs (CampaignDb::relativise_run_dirs).
#pragma once

#include <string_view>

namespace gransweep::runner {

class CampaignDb;

struct Migration {
  int number;             // the schema it brings a database to
  std::string_view name;  // the file's name without .sql, e.g. "0002_jobs_slurm_job"
  std::string_view sql;
};

// Applies the migrations numbered above `from_version` in order, inside the caller's
// transaction, recording each and setting user_version to the last. Returns how many ran.
int apply_migrations(CampaignDb& db, long long from_version);

}  // namespace gransweep::runner
