#include "query.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>

#include "gransweep/message_text.hpp"
#include "point_view.hpp"
#include "results_view.hpp"
#include "where_parser.hpp"

namespace gransweep::runner {
namespace {

// The filter around a 0-based position, on one line, with a caret under it: at most
// 60 characters before and 20 after, control characters escaped (the caret counts them).
std::string caret_excerpt(const std::string& text, std::size_t position) {
  constexpr std::size_t kBefore = 60, kAfter = 20;
  position = std::min(position, text.size());
  const std::size_t from = position > kBefore ? position - kBefore : 0;
  const std::string head = (from > 0 ? "..." : "") + printable(text.substr(from, position - from));
  const std::string tail =
      printable(text.substr(position, kAfter)) + (position + kAfter < text.size() ? "..." : "");
  return "  " + head + tail + "\n  " + std::string(head.size(), ' ') + "^";
}

void bind_where_value(Statement& s, int i, const WhereValue& v) {
  if (const auto* n = std::get_if<long long>(&v)) {
    s.bind(i, *n);
  } else if (const auto* d = std::get_if<double>(&v)) {
    s.bind_double(i, *d);
  } else {
    s.bind(i, std::get<std::string>(v));
  }
}

// True when the view exists and still compiles against the tables.
bool view_usable(sqlite3* db, const std::string& view) {
  {
    Statement s(db, "SELECT 1 FROM sqlite_schema WHERE type = 'view' AND name = ?");
    s.bind(1, view);
    if (!s.step()) return false;
  }
  return Statement::compiles(db, "SELECT * FROM " + view + " LIMIT 0");
}

// What the query reads from: the view, or the SELECT it would have.
std::string source(sqlite3* db, bool by_point) {
  const std::string view = by_point ? "results_by_point" : "results_by_params";
  if (view_usable(db, view)) return view;
  return "(" + (by_point ? results_by_point_select(db) : results_view_select(db)) + ") AS " + view;
}

std::string known_list(const std::vector<std::string>& known) {
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  return list;
}

std::string format_number(double d) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, d);
  return std::string(buf, r.ptr);
}

std::string cell_text(const QueryCell& c) {
  if (const auto* n = std::get_if<long long>(&c)) return std::to_string(*n);
  if (const auto* d = std::get_if<double>(&c)) return format_number(*d);
  if (const auto* s = std::get_if<std::string>(&c)) return *s;
  return "";
}

// Tables are read by people: four significant digits (csv and json stay exact), and
// control characters escaped (a string from the database must not drive the terminal).
std::string table_cell_text(const QueryCell& c) {
  if (const auto* d = std::get_if<double>(&c)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", *d);
    return buf;
  }
  return printable(cell_text(c));
}

bool is_number(const QueryCell& c) {
  return std::holds_alternative<long long>(c) || std::holds_alternative<double>(c);
}

void rstrip_line(std::string& line) {
  while (!line.empty() && line.back() == ' ') line.pop_back();
}

}  // namespace

CampaignDb open_query_db(const std::string& path) {
  return CampaignDb::open(path, /*read_only=*/true);
}

std::vector<std::string> query_columns(sqlite3* db, bool by_point) {
  Statement s(db, "SELECT * FROM " + source(db, by_point) + " LIMIT 0");
  std::vector<std::string> out;
  const int n = s.column_count();
  for (int i = 0; i < n; ++i) out.push_back(s.column_name(i));
  return out;
}

std::vector<std::string> split_columns(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    std::string name =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto first = name.find_first_not_of(" \t");
    const auto last = name.find_last_not_of(" \t");
    name = first == std::string::npos ? "" : name.substr(first, last - first + 1);
    if (name.empty()) {
      throw QueryError("--columns: an empty column name at name " + std::to_string(out.size() + 1) +
                       " of \"" + echoed(list) + "\"");
    }
    out.push_back(std::move(name));
    if (out.size() > kMaxQueryColumns) {
      throw QueryError("--columns: more than " + std::to_string(kMaxQueryColumns) +
                       " names (name " + std::to_string(out.size()) +
                       " is one too many), the most a query may show");
    }
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

QueryResult run_query(sqlite3* db, const QueryOptions& options) {
  const std::vector<std::string> known = query_columns(db, options.by_point);
  QueryResult result;
  result.columns = options.columns.empty() ? known : options.columns;
  for (const std::string& c : result.columns) {
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      throw QueryError("--columns: unknown column \"" + echoed(c) +
                       "\" (known columns: " + known_list(known) + ")");
    }
  }
  if (options.campaign) {
    Statement s(db, "SELECT 1 FROM campaigns WHERE id = ?");
    s.bind(1, static_cast<long long>(*options.campaign));
    if (!s.step()) {
      throw QueryError("--campaign: no campaign " + std::to_string(*options.campaign) +
                       " in the database");
    }
  }
  WhereClause where;
  if (options.where) {
    try {
      where = parse_where(*options.where, known);
    } catch (const WhereError& e) {
      throw QueryError("--where: " + std::string(e.what()) + "\n" +
                       caret_excerpt(*options.where, e.position()));
    }
  }

  std::string sql = "SELECT ";
  for (std::size_t i = 0; i < result.columns.size(); ++i) {
    sql += (i ? ", " : "") + sql_identifier(result.columns[i]);
  }
  sql += " FROM " + source(db, options.by_point);
  std::vector<WhereValue> values;
  std::string condition;
  if (options.campaign) {
    condition = "\"campaign_id\" = ?";
    values.emplace_back(*options.campaign);
  }
  if (options.where) {
    condition += (condition.empty() ? "(" : " AND (") + where.sql + ")";
    values.insert(values.end(), where.values.begin(), where.values.end());
  }
  if (!condition.empty()) sql += " WHERE " + condition;
  // Campaign, then the swept parameters, then the job (or the point).
  sql += " ORDER BY \"campaign_id\"";
  const std::set<std::string> present(known.begin(), known.end());
  for (const ParamColumn& p : param_columns(db)) {
    if (present.count(p.column)) sql += ", " + sql_identifier(p.column);
  }
  sql += options.by_point ? ", \"point\"" : ", \"job_hash\"";

  Statement s(db, sql);
  for (std::size_t i = 0; i < values.size(); ++i)
    bind_where_value(s, static_cast<int>(i + 1), values[i]);
  const int n = static_cast<int>(result.columns.size());
  while (s.step()) {
    std::vector<QueryCell> row;
    row.reserve(result.columns.size());
    for (int i = 0; i < n; ++i) {
      switch (s.column_type(i)) {
        case Statement::Type::kInteger:
          row.emplace_back(s.column_int(i));
          break;
        case Statement::Type::kReal:
          row.emplace_back(s.column_double(i));
          break;
        case Statement::Type::kNull:
          row.emplace_back(std::monostate{});
          break;
        default:
          row.emplace_back(s.column_bytes(i));
      }
    }
    result.rows.push_back(std::move(row));
  }
  return result;
}

void write_table(const QueryResult& result, std::ostream& out) {
  const std::size_t n = result.columns.size();
  std::vector<std::size_t> width(n);
  std::vector<bool> numeric(n, false);
  for (std::size_t c = 0; c < n; ++c) {
    width[c] = printable(result.columns[c]).size();
    bool any = false, all = true;
    for (const auto& row : result.rows) {
      width[c] = std::max(width[c], table_cell_text(row[c]).size());
      if (std::holds_alternative<std::monostate>(row[c])) continue;
      any = true;
      all = all && is_number(row[c]);
    }
    numeric[c] = any && all;
  }
  auto pad = [](const std::string& text, std::size_t w, bool right) {
    const std::string fill(w - std::min(w, text.size()), ' ');
    return right ? fill + text : text + fill;
  };
  std::string header, rule;
  for (std::size_t c = 0; c < n; ++c) {
    header += (c ? "  " : "") + pad(printable(result.columns[c]), width[c], numeric[c]);
    rule += (c ? "  " : "") + std::string(width[c], '-');
  }
  rstrip_line(header);
  out << header << "\n" << rule << "\n";
  for (const auto& row : result.rows) {
    std::string line;
    for (std::size_t c = 0; c < n; ++c) {
      line += (c ? "  " : "") + pad(table_cell_text(row[c]), width[c], is_number(row[c]));
    }
    rstrip_line(line);
    out << line << "\n";
  }
}

void write_csv(const QueryResult& result, std::ostream& out) {
  // CSV is printed to terminals too: control characters escaped, CR and LF included.
  auto field = [](const std::string& raw) {
    const std::string text = printable(raw);
    if (text.find_first_of(",\"") == std::string::npos) return text;
    std::string q = "\"";
    for (char c : text) {
      q += c;
      if (c == '"') q += '"';
    }
    return q + "\"";
  };
  for (std::size_t c = 0; c < result.columns.size(); ++c) {
    out << (c ? "," : "") << field(result.columns[c]);
  }
  out << "\n";
  for (const auto& row : result.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << field(cell_text(row[c]));
    out << "\n";
  }
}

nlohmann::ordered_json row_json(const QueryResult& result, std::size_t r) {
  nlohmann::ordered_json object = nlohmann::ordered_json::object();
  for (std::size_t c = 0; c < result.columns.size(); ++c) {
    const QueryCell& cell = result.rows[r][c];
    nlohmann::ordered_json& v = object[result.columns[c]];
    if (const auto* n = std::get_if<long long>(&cell)) {
      v = *n;
    } else if (const auto* d = std::get_if<double>(&cell)) {
      if (std::isfinite(*d)) v = *d;  // else null: JSON has no infinity
    } else if (const auto* s = std::get_if<std::string>(&cell)) {
      v = *s;
    }
  }
  return object;
}

void write_json(const QueryResult& result, std::ostream& out) {
  if (result.rows.empty()) {
    out << "[]\n";
    return;
  }
  out << "[\n";
  for (std::size_t r = 0; r < result.rows.size(); ++r) {
    out << "  "
        << row_json(result, r).dump(-1, ' ', false,
                                    nlohmann::ordered_json::error_handler_t::replace)
        << (r + 1 < result.rows.size() ? ",\n" : "\n");
  }
  out << "]\n";
}

}  // namespace gransweep::runner
