#include "point_view.hpp"

#include <set>

#include "results_view.hpp"
#include "t_quantile.hpp"

namespace gransweep::runner {
namespace {

// Repeats of a point differ in this swept value only.
constexpr const char* kSeedPointer = "/specimen/seed";

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::vector<std::string> point_statistics(sqlite3* db) {
  const std::vector<std::string> columns = results_columns(db);
  const std::set<std::string> names(columns.begin(), columns.end());
  std::vector<std::string> out;
  for (const std::string& c : columns) {
    if (!ends_with(c, "_mean")) continue;
    const std::string x = c.substr(0, c.size() - 5);
    if (names.count(x + "_sem")) out.push_back(x);
  }
  return out;
}

std::string results_by_point_select(sqlite3* db) {
  const std::vector<std::string> stats = point_statistics(db);
  auto id = [](const std::string& name) { return sql_identifier(name); };

  std::string runs =
      "runs AS (SELECT c.campaign_id AS campaign_id, json_remove(c.params_json, " +
      sql_literal(std::string("$.\"") + kSeedPointer + "\"") +
      ") AS point, r.wall_seconds * COALESCE(json_extract(r.summary_json, '$.threads'), 1) "
      "AS core_seconds";
  std::string totals =
      "totals AS (SELECT campaign_id, point, count(*) AS n, sum(core_seconds) AS core_seconds";
  std::string spread = "spread AS (SELECT t.campaign_id AS campaign_id, t.point AS point";
  std::string select = "SELECT t.campaign_id AS \"campaign_id\", t.point AS \"point\"";
  // A parameter's value at a point: the swept one, or for a campaign that does not sweep
  // it the runs' scene value (the same in every run of the point, whose scenes differ in
  // the seed only).
  std::size_t k = 0;
  for (const ParamColumn& p : param_columns(db)) {
    if (p.pointer == kSeedPointer) continue;
    const std::string value = id("param_" + std::to_string(k++));
    runs += ", " + param_expression(p.pointer) + " AS " + value;
    totals += ", min(" + value + ") AS " + value;
    select += ",\n  t." + value + " AS " + id(p.column);
  }
  select += ",\n  t.n AS \"n\", t.core_seconds AS \"core_seconds\"";
  for (const std::string& x : stats) {
    const std::string mean = id(x + "_mean"), sem = id(x + "_sem"), count = id(x + "_n"),
                      avg = id(x + "_avg"), run_sem = id(x + "_run_sem"), sd = id(x + "_sd");
    runs += ", r." + mean + " AS " + mean + ", r." + sem + " AS " + sem;
    totals += ", avg(" + mean + ") AS " + avg + ", count(" + mean + ") AS " + count + ", avg(" +
              sem + ") AS " + run_sem;
    // Two passes (deviations from the point's mean), not sum(x^2) - n mean^2.
    spread += ", sqrt(sum((r." + mean + " - t." + avg + ") * (r." + mean + " - t." + avg +
              ")) / (t." + count + " - 1)) AS " + sd;
    select += ",\n  t." + avg + " AS " + mean + ",\n  CASE WHEN t." + count + " >= 2 THEN s." + sd +
              " END AS " + sd + ",\n  CASE WHEN t." + count + " >= 2 THEN " +
              t975_sql("t." + count + " - 1") + " * s." + sd + " / sqrt(t." + count + ") WHEN t." +
              count + " = 1 THEN " + z975_sql() + " * t." + run_sem + " END AS " + id(x + "_ci95") +
              ",\n  t." + run_sem + " AS " + run_sem;
  }
  runs +=
      " FROM campaign_jobs c JOIN jobs j ON j.hash = c.job_hash JOIN results r ON r.job_hash = "
      "c.job_hash WHERE j.state = 'done' AND j.role = 'run')";
  totals += " FROM runs GROUP BY campaign_id, point)";
  spread +=
      " FROM totals t JOIN runs r ON r.campaign_id = t.campaign_id AND r.point = t.point "
      "GROUP BY t.campaign_id, t.point)";
  select +=
      ",\n  CASE WHEN t.n >= 2 THEN 'repeats' ELSE 'within-run' END AS \"ci_basis\"\n"
      "FROM totals t JOIN spread s ON s.campaign_id = t.campaign_id AND s.point = t.point";
  return "WITH " + runs + ",\n" + totals + ",\n" + spread + "\n" + select;
}

}  // namespace gransweep::runner
