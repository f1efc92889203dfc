#include "sqlite_statement.hpp"

#include <sqlite3.h>

#include "gransweep/message_text.hpp"

namespace gransweep::runner {

bool DbError::disk_full() const {
  return (sqlite_code_ & 0xff) == SQLITE_FULL;
}

void throw_db_error(sqlite3* db, const std::string& what) {
  throw DbError(what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"),
                db ? sqlite3_extended_errcode(db) : SQLITE_NOMEM);
}

Statement::Statement(sqlite3* db, const std::string& sql) : db_(db) {
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &stmt_, &tail) !=
      SQLITE_OK) {
    throw_db_error(db, "cannot prepare \"" + clipped(sql, 60) + "\"");
  }
  if (tail != nullptr && std::string(tail).find_first_not_of(" \n\t;") != std::string::npos) {
    sqlite3_finalize(stmt_);
    throw DbError("SQL error: more than one statement in \"" + clipped(sql, 60) + "\"");
  }
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

std::set<std::string> columns_of(sqlite3* db, const std::string& table) {
  std::set<std::string> have;
  Statement info(db, "SELECT name FROM pragma_table_info(?)");
  info.bind(1, table);
  while (info.step()) have.insert(info.column_text(0));
  return have;
}

bool Statement::compiles(sqlite3* db, const std::string& sql) {
  sqlite3_stmt* probe = nullptr;
  const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &probe, nullptr);
  sqlite3_finalize(probe);
  return rc == SQLITE_OK;
}

Statement& Statement::bind(int i, const std::string& v) {
  if (sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) !=
      SQLITE_OK) {
    throw_db_error(db_, "cannot bind a parameter");
  }
  return *this;
}

Statement& Statement::bind(int i, long long v) {
  if (sqlite3_bind_int64(stmt_, i, v) != SQLITE_OK) throw_db_error(db_, "cannot bind a parameter");
  return *this;
}

Statement& Statement::bind_double(int i, double v) {
  if (sqlite3_bind_double(stmt_, i, v) != SQLITE_OK) throw_db_error(db_, "cannot bind a parameter");
  return *this;
}

Statement& Statement::bind_null(int i) {
  if (sqlite3_bind_null(stmt_, i) != SQLITE_OK) throw_db_error(db_, "cannot bind a parameter");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw_db_error(db_, "cannot run \"" + clipped(sqlite3_sql(stmt_), 60) + "\"");
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

int Statement::column_count() const {
  return sqlite3_column_count(stmt_);
}

std::string Statement::column_name(int i) const {
  const char* name = sqlite3_column_name(stmt_, i);
  return name ? name : "";
}

Statement::Type Statement::column_type(int i) const {
  switch (sqlite3_column_type(stmt_, i)) {
    case SQLITE_INTEGER:
      return Type::kInteger;
    case SQLITE_FLOAT:
      return Type::kReal;
    case SQLITE_TEXT:
      return Type::kText;
    case SQLITE_BLOB:
      return Type::kBlob;
    default:
      return Type::kNull;
  }
}

long long Statement::column_int(int i) const {
  return sqlite3_column_int64(stmt_, i);
}

double Statement::column_double(int i) const {
  return sqlite3_column_double(stmt_, i);
}

std::string Statement::column_text(int i) const {
  const auto* text = sqlite3_column_text(stmt_, i);
  return text ? std::string(reinterpret_cast<const char*>(text),
                            static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)))
              : std::string();
}

std::string Statement::column_bytes(int i) const {
  const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, i));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)))
           : std::string();
}

bool Statement::column_null(int i) const {
  return sqlite3_column_type(stmt_, i) == SQLITE_NULL;
}

}  // namespace gransweep::runner
