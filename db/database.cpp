#include "database.hpp"

#include <cctype>
#include <cstring>

#include "schema.hpp"

namespace crater::db {

namespace {
/// Throws a DbError naming the database file, the statement and SQLite's reason.
void check(sqlite3* db, int rc, const std::string& what) {
  if (rc == SQLITE_OK || rc == SQLITE_DONE || rc == SQLITE_ROW) return;
  const char* file = db ? sqlite3_db_filename(db, "main") : nullptr;
  throw DbError(std::string(file && *file ? file : "database") + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)) +
                " (" + what.substr(0, 120) + ")");
}
}  // namespace

Statement::Statement(sqlite3* db, const std::string& sql) : db_(db) {
  const char* tail = nullptr;
  check(db_, sqlite3_prepare_v2(db_, sql.c_str(), int(sql.size()), &st_, &tail), "prepare: " + sql);
  // Blank, ";" or comment-only text compiles to no statement at all.
  if (!st_) throw DbError("empty SQL: no statement to run");
  tail_ = tail ? std::string(tail) : std::string();
}
Statement::~Statement() { sqlite3_finalize(st_); }
Statement& Statement::bind(int i, double v) { check(db_, sqlite3_bind_double(st_, i, v), "bind"); return *this; }
Statement& Statement::bind(int i, int64_t v) { check(db_, sqlite3_bind_int64(st_, i, v), "bind"); return *this; }
Statement& Statement::bind(int i, const std::string& v) {
  check(db_, sqlite3_bind_text(st_, i, v.data(), int(v.size()), SQLITE_TRANSIENT), "bind");
  return *this;
}
Statement& Statement::bindNull(int i) { check(db_, sqlite3_bind_null(st_, i), "bind"); return *this; }
// x86-64 and every machine this builds for is little-endian: the bytes are the doubles.
static_assert(sizeof(double) == 8, "IEEE-754 doubles");
Statement& Statement::bindDoubles(int i, const std::vector<double>& v) {
  check(db_, sqlite3_bind_blob64(st_, i, v.data(), sqlite3_uint64(v.size() * sizeof(double)), SQLITE_TRANSIENT),
        "bind");
  return *this;
}
std::vector<double> Statement::doubles(int c) const {
  const void* p = sqlite3_column_blob(st_, c);
  const size_t n = size_t(sqlite3_column_bytes(st_, c)) / sizeof(double);
  std::vector<double> v(n);
  if (n) std::memcpy(v.data(), p, n * sizeof(double));
  return v;
}
bool Statement::step() {
  const int rc = sqlite3_step(st_);
  check(db_, rc, std::string("step: ") + sqlite3_sql(st_));
  return rc == SQLITE_ROW;
}
void Statement::run() {
  while (step()) {
  }
  reset();
}
void Statement::reset() {
  sqlite3_reset(st_);
  sqlite3_clear_bindings(st_);
}
int Statement::columns() const { return sqlite3_column_count(st_); }
std::string Statement::name(int c) const { return sqlite3_column_name(st_, c); }
bool Statement::isNull(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }
double Statement::real(int c) const { return sqlite3_column_double(st_, c); }
int64_t Statement::integer(int c) const { return sqlite3_column_int64(st_, c); }
std::string Statement::text(int c) const {
  const auto* p = sqlite3_column_text(st_, c);
  return p ? std::string(reinterpret_cast<const char*>(p), size_t(sqlite3_column_bytes(st_, c))) : std::string();
}
std::string Statement::display(int c) const {
  switch (sqlite3_column_type(st_, c)) {
    case SQLITE_NULL: return "";
    case SQLITE_INTEGER: return std::to_string(integer(c));
    case SQLITE_FLOAT: {
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", real(c));
      return b;
    }
    default: return text(c);
  }
}

namespace {
/// The first keyword of a statement's text, upper case (comments and blanks skipped).
std::string firstKeyword(const std::string& sql) {
  size_t i = 0;
  while (i < sql.size()) {
    if (std::isspace(static_cast<unsigned char>(sql[i]))) { ++i; continue; }
    if (sql.compare(i, 2, "--") == 0) { i = sql.find('\n', i); if (i == std::string::npos) return ""; continue; }
    if (sql.compare(i, 2, "/*") == 0) { i = sql.find("*/", i); if (i == std::string::npos) return ""; i += 2; continue; }
    break;
  }
  std::string k;
  while (i < sql.size() && std::isalpha(static_cast<unsigned char>(sql[i]))) k += char(std::toupper(sql[i++]));
  return k;
}
}  // namespace

Statement Database::prepareQuery(const std::string& sql) {
  Statement st = prepare(sql);
  // Exactly one statement: a second one would be silently ignored by prepare.
  {
    sqlite3_stmt* next = nullptr;
    const std::string& rest = st.tail();
    sqlite3_prepare_v2(db_, rest.c_str(), int(rest.size()), &next, nullptr);
    const bool more = next != nullptr;
    sqlite3_finalize(next);
    if (more) throw DbError("more than one SQL statement (give one SELECT)");
  }
  const std::string k = firstKeyword(sql);
  if (!(k == "SELECT" || k == "WITH" || k == "VALUES" || k == "EXPLAIN") || !st.readOnly())
    throw DbError("only a read-only query (SELECT, WITH, VALUES or EXPLAIN) may run here, not " +
                  (k.empty() ? std::string("this statement") : k));
  return st;
}

Database::Database(const std::string& path, Mode mode) : path_(path) {
  const int flags = mode == Mode::ReadOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw DbError("cannot open database " + path + ": " + msg);
  }
  // Readers (sweep status) and the one writer (the driver) never block each other in WAL; a
  // second writer waits up to a minute instead of failing with "database is locked".
  sqlite3_busy_timeout(db_, 60000);
  if (mode == Mode::ReadOnly) {
    // Defensive: no writes to the schema or through PRAGMAs, whatever a query tries.
    sqlite3_db_config(db_, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
    const int v = schemaVersion();
    if (v == 0) throw DbError(path + ": not a craterlab results database (no schema; sweep run creates it)");
    if (v > int(migrations().size()))
      throw DbError(path + ": schema version " + std::to_string(v) + " is newer than this build");
    return;
  }
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  exec("PRAGMA foreign_keys=ON");
  migrate(*this);
}

Database::~Database() { sqlite3_close(db_); }

void Database::exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw DbError(path_ + ": " + msg + " (in: " + sql.substr(0, 80) + ")");
  }
}

std::optional<int64_t> Database::scalarInt(const std::string& sql) {
  Statement s = prepare(sql);
  if (!s.step() || s.isNull(0)) return std::nullopt;
  return s.integer(0);
}

std::string Database::integrityCheck() {
  Statement s = prepare("PRAGMA integrity_check");
  std::string out;
  while (s.step()) out += (out.empty() ? "" : "; ") + s.text(0);
  return out;
}

void Database::setTimeLimit(double seconds) {
  timed_out_ = false;
  if (!(seconds > 0.0)) {
    sqlite3_progress_handler(db_, 0, nullptr, nullptr);
    return;
  }
  deadline_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                      std::chrono::duration<double>(seconds));
  sqlite3_progress_handler(
      db_, 10000,
      [](void* self) -> int {
        auto* d = static_cast<Database*>(self);
        if (std::chrono::steady_clock::now() < d->deadline_) return 0;
        d->timed_out_ = true;
        return 1;  // non-zero: SQLite interrupts the statement (SQLITE_INTERRUPT)
      },
      this);
}

int Database::schemaVersion() { return int(scalarInt("PRAGMA user_version").value_or(0)); }

Transaction::Transaction(Database& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }
Transaction::~Transaction() {
  if (open_) {
    try {
      db_.exec("ROLLBACK");
    } catch (...) {
    }
  }
}
void Transaction::commit() {
  db_.exec("COMMIT");
  open_ = false;
}

}  // namespace crater::db
