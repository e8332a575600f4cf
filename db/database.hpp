#pragma once
/// @file database.hpp
/// @brief A thin RAII layer over SQLite: one connection, prepared statements, transactions.
/// Opening applies the schema migrations (schema.hpp), WAL journaling and a busy timeout.
#include <sqlite3.h>

#include <cstdint>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace crater::db {

class DbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql);
  Statement(Statement&& o) noexcept : db_(o.db_), st_(o.st_), tail_(std::move(o.tail_)) { o.st_ = nullptr; }
  Statement(const Statement&) = delete;
  ~Statement();

  Statement& bind(int i, double v);
  Statement& bind(int i, int64_t v);
  Statement& bind(int i, int v) { return bind(i, int64_t(v)); }
  Statement& bind(int i, const std::string& v);
  Statement& bind(int i, const char* v) { return bind(i, std::string(v)); }
  Statement& bindNull(int i);
  /// Doubles as a BLOB of little-endian IEEE-754 values (the packed series).
  Statement& bindDoubles(int i, const std::vector<double>& v);
  /// Step once: true while a row is available.
  bool step();
  /// Run to completion (statements without rows), then reset for reuse.
  void run();
  void reset();

  int columns() const;
  std::string name(int c) const;
  bool isNull(int c) const;
  double real(int c) const;
  int64_t integer(int c) const;
  std::string text(int c) const;
  /// A BLOB column of doubles (bindDoubles).
  std::vector<double> doubles(int c) const;
  /// The column as display text ("" for NULL), whatever its type.
  std::string display(int c) const;
  /// The text after the first statement (what prepare did not compile).
  const std::string& tail() const { return tail_; }
  /// The statement does not write the database (sqlite3_stmt_readonly).
  bool readOnly() const { return sqlite3_stmt_readonly(st_) != 0; }

 private:
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
  std::string tail_;
};

class Database {
 public:
  enum class Mode { ReadWrite, ReadOnly };
  /// Open (creating if needed) and migrate to the current schema; ReadOnly opens an existing
  /// file for queries only (no migration, no writes).
  explicit Database(const std::string& path, Mode mode = Mode::ReadWrite);
  Database(const Database&) = delete;
  ~Database();

  void exec(const std::string& sql);
  Statement prepare(const std::string& sql) { return Statement(db_, sql); }
  /// A user's query (sweep query): exactly one read-only statement, else DbError.
  Statement prepareQuery(const std::string& sql);
  /// Single value of a one-row query, if any.
  std::optional<int64_t> scalarInt(const std::string& sql);
  int64_t lastInsertId() const { return sqlite3_last_insert_rowid(db_); }
  /// Interrupt any statement still running `seconds` from now (0: never): its step() then
  /// throws DbError (sweep query --timeout). Checked every few thousand virtual-machine steps.
  void setTimeLimit(double seconds);
  /// True when the last interrupted statement ran into that limit.
  bool timedOut() const { return timed_out_; }
  /// PRAGMA integrity_check result ("ok" when healthy).
  std::string integrityCheck();
  int schemaVersion();
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
  std::chrono::steady_clock::time_point deadline_;
  bool timed_out_ = false;
};

/// BEGIN IMMEDIATE ... COMMIT; rolls back if destroyed before commit() (an exception, a kill
/// leaves the file as before the transaction: SQLite's journal guarantees it).
class Transaction {
 public:
  explicit Transaction(Database& db);
  Transaction(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace crater::db
