#include "result_columns.hpp"

#include <set>
#include <stdexcept>

#include "campaign_db.hpp"
#include "gransweep/embedded_schemas.hpp"
#include "results_view.hpp"

namespace gransweep::runner {
namespace {

using Schema = nlohmann::ordered_json;  // keeps the schema's order, the columns' order

// The schema node's type, the first that is not "null" when it lists several.
std::string type_of(const Schema& node) {
  const auto t = node.find("type");
  if (t == node.end()) return {};
  if (t->is_string()) return t->get<std::string>();
  for (const auto& each : *t)
    if (each.is_string() && each != "null") return each.get<std::string>();
  return {};
}

void collect(const Schema& schema, const Schema& node, std::vector<std::string>& path,
             std::vector<ResultColumn>& out) {
  const Schema* n = &node;
  if (const auto ref = node.find("$ref"); ref != node.end())  // "#/$defs/..."
    n = &schema.at(Schema::json_pointer(ref->get<std::string>().substr(1)));
  const std::string type = type_of(*n);
  if (type == "object" || n->contains("properties")) {
    if (!n->contains("properties")) return;  // an open map: stays in summary_json
    for (const auto& [key, child] : n->at("properties").items()) {
      if (path.empty() && (key == "provenance" || key == "outputs")) continue;
      path.push_back(key);
      collect(schema, child, path, out);
      path.pop_back();
    }
    return;
  }
  std::string sql;
  if (type == "number") sql = "REAL";
  if (type == "integer" || type == "boolean") sql = "INTEGER";
  if (type == "string") sql = "TEXT";
  if (sql.empty()) return;  // an array, or an untyped node
  std::string name;
  for (const std::string& key : path) {
    if (!name.empty()) name += '.';
    name += key;
  }
  out.push_back({name, sql, path});
}

std::vector<ResultColumn> generate() {
  const Schema schema = Schema::parse(schemas::kSummarySchema);
  std::vector<ResultColumn> out;
  std::vector<std::string> path;
  collect(schema, schema, path, out);
  std::set<std::string> seen;
  for (const ResultColumn& c : out) {
    if (c.name == "job_hash" || c.name == "summary_json" || !seen.insert(c.name).second)
      throw std::logic_error("summary.schema.json: result column \"" + c.name +
                             "\" is taken twice");
  }
  return out;
}

}  // namespace

const std::vector<ResultColumn>& result_columns() {
  static const std::vector<ResultColumn> columns = generate();
  return columns;
}

void bind_result_value(Statement& stmt, int pos, const ResultColumn& column,
                       const nlohmann::json& summary) {
  const nlohmann::json* v = &summary;
  for (const std::string& key : column.path) {
    if (!v->is_object()) return void(stmt.bind_null(pos));
    const auto it = v->find(key);
    if (it == v->end()) return void(stmt.bind_null(pos));
    v = &*it;
  }
  if (v->is_string()) {
    stmt.bind(pos, v->get<std::string>());
  } else if (v->is_boolean()) {
    stmt.bind(pos, static_cast<long long>(v->get<bool>()));
  } else if (v->is_number_float()) {
    stmt.bind_double(pos, v->get<double>());
  } else if (v->is_number_integer()) {
    stmt.bind(pos, v->get<long long>());
  } else if (v->is_number_unsigned()) {
    stmt.bind_double(pos, static_cast<double>(v->get<unsigned long long>()));
  } else {
    stmt.bind_null(pos);
  }
}

bool add_result_columns(CampaignDb& db) {
  sqlite3* h = db.handle();
  const std::set<std::string> have = columns_of(h, "results");
  std::vector<const ResultColumn*> added;
  for (const ResultColumn& c : result_columns()) {
    if (have.count(c.name)) continue;
    db.exec(
        ("ALTER TABLE results ADD COLUMN " + sql_identifier(c.name) + " " + c.sql_type).c_str());
    added.push_back(&c);
  }
  if (added.empty()) return false;
  // Fill the new columns of the stored rows from their own summaries, as ingest would.
  std::string sets;
  for (const ResultColumn* c : added) {
    if (!sets.empty()) sets += ", ";
    sets += sql_identifier(c->name) + " = ?";
  }
  Statement rows(h, "SELECT job_hash, summary_json FROM results");
  Statement update(h, ("UPDATE results SET " + sets + " WHERE job_hash = ?").c_str());
  while (rows.step()) {
    const nlohmann::json summary =
        nlohmann::json::parse(rows.column_text(1), nullptr, /*allow_exceptions=*/false);
    for (std::size_t i = 0; i < added.size(); ++i)
      bind_result_value(update, static_cast<int>(i) + 1, *added[i], summary);
    update.bind(static_cast<int>(added.size()) + 1, rows.column_text(0));
    update.run();
  }
  return true;
}

}  // namespace gransweep::runner
