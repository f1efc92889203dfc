// The statistic columns of the results table, generated from summary.schema.json (the
// summary's contract, embedded at build time): every scalar leaf of a summary (number,
// integer, boolean, string) outside "provenance" (its own table) and "outputs" (file
// records), in the schema's order, named by its path joined with dots: mu_s_mean,
// energy.dissipated.normal, energy_fraction_eq20.rolling. Arrays (cycles, warnings,
// steady_window, final_particles) and open maps (time_step.mode_times) stay in
// summary_json. Adding a statistic to the summary schema adds its column: the next
// command that writes a database appends it and fills it from each stored summary_json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

struct sqlite3;

namespace gransweep::runner {

class CampaignDb;
class Statement;

struct ResultColumn {
  std::string name;               // "energy.dissipated.normal"
  std::string sql_type;           // REAL, INTEGER (integers and booleans) or TEXT
  std::vector<std::string> path;  // its keys in summary.json
};

// In the summary schema's order.
const std::vector<ResultColumn>& result_columns();

// Binds the column's value in `summary` at position `pos` (NULL where the summary has no
// such value, or a null, array or object there).
void bind_result_value(Statement& stmt, int pos, const ResultColumn& column,
                       const nlohmann::json& summary);

// Appends every generated column the table lacks and fills the appended ones from each
// row's summary_json (the hook generated_result_columns of migration 5, and at every
// open for a statistic new to the summary schema). Idempotent; returns whether it changed
// the table. Runs inside the caller's transaction.
bool add_result_columns(CampaignDb& db);

}  // namespace gransweep::runner
