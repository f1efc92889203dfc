// The generated view results_by_params (documented in runner/schema.sql): one row per done
// job per campaign, the swept parameters as columns next to the results statistics.
#pragma once

#include <string>
#include <vector>

struct sqlite3;

namespace gransweep::runner {

// The column a swept scene pointer becomes: the pointer without its leading slash, each
// token unescaped (~1 -> '/', ~0 -> '~') and the tokens joined by '.', e.g.
// "/contact/mu_p" -> "contact.mu_p".
std::string param_column_name(const std::string& pointer);

// A swept parameter of the database: its pointer and the view column it becomes.
struct ParamColumn {
  std::string pointer;
  std::string column;
};

// Every pointer found in any campaign_jobs.params_json of the database, sorted by
// pointer, with its column name. A name that would clash with a fixed column of the view
// (campaign_id, job_hash, a results column) or with another pointer's name is the raw
// pointer itself (it starts with '/', so it cannot clash).
std::vector<ParamColumn> param_columns(sqlite3* db);

// A parameter's value in a row of campaign_jobs c joined to jobs j: the campaign's swept
// value or, for a campaign that does not sweep it, the job's own scene value.
std::string param_expression(const std::string& pointer);

// The results columns of the view: every column of the results table but job_hash and
// summary_json, in table order.
std::vector<std::string> results_columns(sqlite3* db);

// The SELECT that defines results_by_params for the database as it is now (read-only).
std::string results_view_select(sqlite3* db);

// DROP VIEW IF EXISTS results_by_params; CREATE VIEW results_by_params AS <select>; the
// same for results_by_point (point_view.hpp).
// Outside a transaction it runs in its own BEGIN IMMEDIATE ... COMMIT; inside one, it
// joins it. dem-sweep submit calls it after storing a campaign (parameters only grow
// there); nothing else needs to, since the view reads jobs and results live.
// Throws DbError.
void refresh_results_view(sqlite3* db);

// A string as an SQL identifier ("...", inner quotes doubled) or literal ('...').
std::string sql_identifier(const std::string& name);
std::string sql_literal(const std::string& text);

}  // namespace gransweep::runner
