#include "migration.hpp"

#include <sqlite3.h>

#include <cctype>
#include <regex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign_db.hpp"
#include "gransweep/runner_migrations.hpp"
#include "result_columns.hpp"
#include "sqlite_statement.hpp"

namespace gransweep::runner {
namespace {

constexpr bool numbered_from_two_without_gaps() {
  int expected = 2;
  for (const Migration& m : embedded::kMigrations)
    if (m.number != expected++) return false;
  return true;
}
static_assert(numbered_from_two_without_gaps(),
              "runner/migrations/: the files must be numbered 0002, 0003, ... without gaps");

// The C++ steps a migration names on a "-- hook: <name>" line.
void run_hook(CampaignDb& db, const std::string& hook, const Migration& m) {
  if (hook == "generated_result_columns") {
    add_result_columns(db);
  } else if (hook == "relative_run_dirs") {
    db.relativise_run_dirs();
  } else {
    throw std::logic_error(std::string(m.name) + ": no migration hook \"" + hook + "\"");
  }
}

// A name as SQL writes it: bare or in double quotes.
const std::string kName = R"re((?:"([^"]+)"|([A-Za-z_][A-Za-z0-9_.]*)))re";

std::string name_at(const std::smatch& m, int group) {
  return m[group].matched ? m[group].str() : m[group + 1].str();
}

// Whether the statement is an ALTER TABLE whose change the database already has (SQLite
// has no IF NOT EXISTS for columns): an ADD COLUMN of a column there, or a RENAME COLUMN
// whose old column is gone or whose new one is there.
bool already_applied(sqlite3* db, const std::string& statement) {
  static const std::regex add("^\\s*ALTER\\s+TABLE\\s+" + kName + "\\s+ADD\\s+COLUMN\\s+" + kName,
                              std::regex::icase);
  static const std::regex rename(
      "^\\s*ALTER\\s+TABLE\\s+" + kName + "\\s+RENAME\\s+COLUMN\\s+" + kName + "\\s+TO\\s+" + kName,
      std::regex::icase);
  std::smatch m;
  if (std::regex_search(statement, m, add))
    return columns_of(db, name_at(m, 1)).count(name_at(m, 3)) > 0;
  if (std::regex_search(statement, m, rename)) {
    const std::set<std::string> have = columns_of(db, name_at(m, 1));
    return !have.count(name_at(m, 3)) || have.count(name_at(m, 5));
  }
  return false;
}

// The text after leading blank lines and "--" comments.
std::string without_leading_comments(std::string_view sql) {
  std::size_t at = 0;
  while (at < sql.size()) {
    if (std::isspace(static_cast<unsigned char>(sql[at]))) {
      ++at;
    } else if (sql.substr(at, 2) == "--") {
      const std::size_t end = sql.find('\n', at);
      at = end == std::string_view::npos ? sql.size() : end + 1;
    } else {
      break;
    }
  }
  return std::string(sql.substr(at));
}

// The file's statements, each ending with its semicolon: lines gathered until SQLite
// calls the text a complete statement (sqlite3_complete knows quotes, comments and
// triggers). Not split by sqlite3_prepare, which already fails on a column that is there.
std::vector<std::string> statements_of(std::string_view sql) {
  std::vector<std::string> out;
  std::string pending;
  std::size_t at = 0;
  while (at < sql.size()) {
    std::size_t end = sql.find('\n', at);
    end = end == std::string_view::npos ? sql.size() : end + 1;
    pending.append(sql.substr(at, end - at));
    at = end;
    if (sqlite3_complete(pending.c_str())) {
      out.push_back(without_leading_comments(pending));
      pending.clear();
    }
  }
  if (!without_leading_comments(pending).empty())
    throw std::logic_error("a migration ends inside a statement: " + pending);
  return out;
}

void apply(CampaignDb& db, const Migration& m) {
  for (const std::string& statement : statements_of(m.sql))
    if (!already_applied(db.handle(), statement)) db.exec(statement.c_str());
  const std::string text(m.sql);
  static const std::regex hook_line("^-- hook: ([a-z_]+)$", std::regex::multiline);
  for (std::sregex_iterator it(text.begin(), text.end(), hook_line), end; it != end; ++it)
    run_hook(db, (*it)[1].str(), m);
}

}  // namespace

int apply_migrations(CampaignDb& db, long long from_version) {
  db.exec(
      "CREATE TABLE IF NOT EXISTS schema_migrations (number INTEGER PRIMARY KEY, "
      "name TEXT NOT NULL, applied TEXT NOT NULL)");
  Statement record(db.handle(),
                   "INSERT OR REPLACE INTO schema_migrations(number, name, applied) "
                   "VALUES (?, ?, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))");
  int applied = 0;
  for (const Migration& m : embedded::kMigrations) {
    if (m.number <= from_version) continue;
    apply(db, m);
    record.bind(1, static_cast<long long>(m.number)).bind(2, std::string(m.name));
    record.run();
    ++applied;
  }
  if (applied > 0)
    db.exec(
        ("PRAGMA user_version = " + std::to_string(embedded::kMigrations.back().number)).c_str());
  return applied;
}

}  // namespace gransweep::runner
