// dem-sweep query: rows of results_by_params (results_view.hpp), or with --by-point of
// results_by_point (point_view.hpp), filtered by campaign and by a --where condition
// (where_parser.hpp), printed as an aligned table, CSV or JSON.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "campaign_db.hpp"

struct sqlite3;

namespace gransweep::runner {

// Invalid query input (an unknown column, a bad --where, an unknown campaign): exit 2.
class QueryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct QueryOptions {
  std::optional<long long> campaign;
  std::optional<std::string> where;
  std::vector<std::string> columns;  // empty: every column of the view
  bool by_point = false;             // results_by_point instead of results_by_params
};

using QueryCell = std::variant<std::monostate, long long, double, std::string>;

struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<QueryCell>> rows;
};

// The database opened read-only (a mode=ro URI with SQLITE_OPEN_READONLY): any write
// through it fails. Throws DbError.
CampaignDb open_query_db(const std::string& path);

// The columns of results_by_params (or results_by_point), in view order. A database
// whose view has not been generated yet (no submit by a dem-sweep that makes it) is read
// through the same SELECT the view would have, so a read-only query never needs to write.
std::vector<std::string> query_columns(sqlite3* db, bool by_point = false);

// Most names --columns may list (SQLite refuses a result of more than 2000 columns).
constexpr std::size_t kMaxQueryColumns = 500;

// "a,b , c" -> {"a", "b", "c"}; throws QueryError on an empty name or more than
// kMaxQueryColumns names.
std::vector<std::string> split_columns(const std::string& list);

// Rows ordered by campaign_id, then the swept parameters, then job_hash (point). Throws
// QueryError (unknown column, --where error, unknown campaign) or DbError.
QueryResult run_query(sqlite3* db, const QueryOptions& options);

// Numbers in the shortest form that reads back exactly; NULL is an empty cell (table,
// CSV) or null (JSON).
void write_table(const QueryResult& result, std::ostream& out);  // aligned, with a header
void write_csv(const QueryResult& result, std::ostream& out);    // header row, RFC 4180 quoting
void write_json(const QueryResult& result, std::ostream& out);   // array of one object per row

// Row r as the JSON object write_json prints (column -> value; NULL and non-finite
// numbers as null), e.g. for dem-sweep serve's API.
nlohmann::ordered_json row_json(const QueryResult& result, std::size_t r);

}  // namespace gransweep::runner
