#include "results_view.hpp"

#include <sqlite3.h>

#include <set>

#include "campaign_db.hpp"
#include "point_view.hpp"
#include "result_columns.hpp"

namespace gransweep::runner {
namespace {

// Runs a query and collects its first column as text.
std::vector<std::string> first_column(sqlite3* db, const char* sql) {
  Statement s(db, sql);
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.column_text(0));
  return out;
}

// Runs exactly one statement (Statement refuses a second one): the view's SQL is built
// from names found in the database.
void exec(sqlite3* db, const std::string& sql) {
  Statement(db, sql).run();
}

// The SQL expression reading a pointer's value from c.params_json. SQLite's JSON path
// quotes an object label in double quotes without escapes, so a key holding '"' or '\'
// is read through json_each instead.
std::string swept_value(const std::string& pointer) {
  if (pointer.find_first_of("\"\\") == std::string::npos) {
    return "json_extract(c.params_json, " + sql_literal("$.\"" + pointer + "\"") + ")";
  }
  return "(SELECT p.value FROM json_each(c.params_json) p WHERE p.key = " + sql_literal(pointer) +
         ")";
}

// The JSON path of a pointer's value in j.scene_json, or "" when the path cannot spell
// it (a key holding '"' or '\\').
std::string scene_path(const std::string& pointer) {
  std::string path = "$";
  std::size_t at = 1;
  while (at <= pointer.size() && !pointer.empty()) {
    const std::size_t end = std::min(pointer.find('/', at), pointer.size());
    std::string token;
    for (std::size_t i = at; i < end; ++i) {
      if (pointer[i] == '~' && i + 1 < end && (pointer[i + 1] == '0' || pointer[i + 1] == '1')) {
        token += pointer[++i] == '1' ? '/' : '~';
      } else {
        token += pointer[i];
      }
    }
    if (token.find_first_of("\"\\") != std::string::npos) return {};
    const bool index = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
    path += index ? "[" + token + "]" : ".\"" + token + "\"";
    at = end + 1;
  }
  return path;
}

}  // namespace

// The resolved scene has every default, so no row shows NULL for a value its run had.
std::string param_expression(const std::string& pointer) {
  const std::string path = scene_path(pointer);
  if (path.empty()) return swept_value(pointer);
  return "coalesce(" + swept_value(pointer) + ", json_extract(j.scene_json, " + sql_literal(path) +
         "))";
}

std::string sql_identifier(const std::string& name) {
  std::string out = "\"";
  for (char c : name) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

std::string sql_literal(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string param_column_name(const std::string& pointer) {
  std::string out;
  const std::size_t start = (!pointer.empty() && pointer[0] == '/') ? 1 : 0;
  for (std::size_t i = start; i < pointer.size(); ++i) {
    const char c = pointer[i];
    if (c == '/') {
      out += '.';
    } else if (c == '~' && i + 1 < pointer.size() &&
               (pointer[i + 1] == '1' || pointer[i + 1] == '0')) {
      out += pointer[i + 1] == '1' ? '/' : '~';
      ++i;
    } else {
      out += c;
    }
  }
  return out;
}

std::vector<std::string> results_columns(sqlite3* db) {
  const std::vector<std::string> table =
      first_column(db, "SELECT name FROM pragma_table_info('results') ORDER BY cid");
  if (table.empty()) throw DbError("the database has no results table");
  const std::set<std::string> present(table.begin(), table.end());
  // The generated order, whatever order the columns were added to this file in, then any
  // column of an older schema that the summary no longer has (so nothing stored vanishes).
  std::vector<std::string> out;
  std::set<std::string> listed = {"job_hash", "summary_json"};
  for (const ResultColumn& c : result_columns()) {
    if (present.count(c.name)) out.push_back(c.name);
    listed.insert(c.name);
  }
  for (const std::string& name : table)
    if (!listed.count(name)) out.push_back(name);
  return out;
}

std::vector<ParamColumn> param_columns(sqlite3* db) {
  std::set<std::string> taken = {"campaign_id", "job_hash"};
  for (const std::string& name : results_columns(db)) taken.insert(name);
  std::vector<ParamColumn> out;
  for (std::string& pointer :
       first_column(db,
                    "SELECT DISTINCT p.key FROM campaign_jobs c, json_each(c.params_json) p "
                    "WHERE json_type(c.params_json) = 'object' ORDER BY p.key")) {
    std::string column = param_column_name(pointer);
    if (column.empty() || !taken.insert(column).second) column = pointer;
    out.push_back({std::move(pointer), std::move(column)});
  }
  return out;
}

std::string results_view_select(sqlite3* db) {
  std::string sql = "SELECT c.campaign_id AS \"campaign_id\", c.job_hash AS \"job_hash\"";
  for (const ParamColumn& p : param_columns(db)) {
    sql += ",\n  " + param_expression(p.pointer) + " AS " + sql_identifier(p.column);
  }
  for (const std::string& name : results_columns(db)) {
    sql += ",\n  r." + sql_identifier(name) + " AS " + sql_identifier(name);
  }
  sql +=
      "\nFROM campaign_jobs c\n  JOIN jobs j ON j.hash = c.job_hash\n"
      "  LEFT JOIN results r ON r.job_hash = c.job_hash\nWHERE j.state = 'done' AND j.role = 'run'";
  return sql;
}

void refresh_results_view(sqlite3* db) {
  const bool own_transaction = sqlite3_get_autocommit(db) != 0;
  if (own_transaction) exec(db, "BEGIN IMMEDIATE");
  try {
    exec(db, "DROP VIEW IF EXISTS results_by_params");
    exec(db, "CREATE VIEW results_by_params AS\n" + results_view_select(db));
    exec(db, "DROP VIEW IF EXISTS results_by_point");
    exec(db, "CREATE VIEW results_by_point AS\n" + results_by_point_select(db));
    if (own_transaction) exec(db, "COMMIT");
  } catch (...) {
    if (own_transaction) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

}  // namespace gransweep::runner
