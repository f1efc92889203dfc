// The one SQLite layer of the runner: DbError and Statement, used by the campaign
// database, the generated views, the queries and the executors alike.
#pragma once

#include <set>
#include <stdexcept>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace gransweep::runner {

// A database problem (cannot open, not a campaign database, SQL error), with SQLite's
// extended result code when it came from SQLite.
class DbError : public std::runtime_error {
 public:
  explicit DbError(const std::string& what, int sqlite_code = 0)
      : std::runtime_error(what), sqlite_code_(sqlite_code) {}
  // The database's file system (or quota) is full: SQLITE_FULL.
  bool disk_full() const;

 private:
  int sqlite_code_;
};

// Throws DbError with what, SQLite's message and its extended result code.
[[noreturn]] void throw_db_error(sqlite3* db, const std::string& what);

// The column names of a table (empty when there is no such table).
std::set<std::string> columns_of(sqlite3* db, const std::string& table);

// One prepared statement: SQL holding a second statement is refused (generated SQL, built
// from names found in a database, can then never smuggle one in). Binds by position
// (1-based), steps, reads columns. Errors show the SQL's opening words only.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Whether `sql` prepares against the database as it is (a view that still compiles).
  static bool compiles(sqlite3* db, const std::string& sql);

  Statement& bind(int i, const std::string& v);
  Statement& bind(int i, long long v);
  Statement& bind_double(int i, double v);
  Statement& bind_null(int i);
  bool step();  // true while a row is available
  void reset();
  void run();  // step to completion, then reset

  int column_count() const;
  std::string column_name(int i) const;
  enum class Type { kInteger, kReal, kText, kBlob, kNull };
  Type column_type(int i) const;
  long long column_int(int i) const;
  double column_double(int i) const;
  std::string column_text(int i) const;   // "" for NULL
  std::string column_bytes(int i) const;  // a text or blob as stored, "" for NULL
  bool column_null(int i) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace gransweep::runner
