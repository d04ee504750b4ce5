#include "sqlite.h"

#include <limits>

#include "artisan/common/error.h"

namespace artisan::store::internal {
namespace {

/// SQLite's message with line breaks flattened (errors are one line).
std::string oneLine(const char* message) {
  std::string text = message != nullptr ? message : "unknown SQLite error";
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

}  // namespace

Connection::Connection(const std::string& file, std::string name, int flags, int busy_timeout_ms)
    : name_(std::move(name)), busy_timeout_ms_(busy_timeout_ms) {
  const int rc = sqlite3_open_v2(file.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    // sqlite3_open_v2 returns a handle even on failure (for its message); it must be closed.
    const std::string message = oneLine(db_ != nullptr ? sqlite3_errmsg(db_) : nullptr);
    sqlite3_close_v2(db_);
    db_ = nullptr;
    ARTISAN_THROW(name_, ": cannot open the store: ", message);
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, busy_timeout_ms_);
  // A store file may come from anywhere: defensive mode forbids SQL that could corrupt the file
  // on purpose (writable_schema and friends), and an untrusted schema may not run functions with
  // side effects from its triggers or views.
  sqlite3_db_config(db_, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_db_config(db_, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
}

Connection::~Connection() { sqlite3_close_v2(db_); }

void Connection::fail(int rc, std::string_view doing) const {
  const std::string message = oneLine(sqlite3_errmsg(db_));
  switch (rc & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      ARTISAN_THROW(name_, ": the store is locked by another process (timed out after ",
                    busy_timeout_ms_ / 1000.0, " s)");
    case SQLITE_READONLY:
      if (rc == SQLITE_READONLY_ROLLBACK) {
        ARTISAN_THROW(name_,
                      ": an interrupted write left a journal to roll back, which a "
                      "read-only open cannot do: open the store read-write once");
      }
      ARTISAN_THROW(name_, ": read-only store: cannot ", doing);
    case SQLITE_NOTADB:
      ARTISAN_THROW(name_, ": file is not a database");
    case SQLITE_CORRUPT:
      ARTISAN_THROW(name_, ": the store is corrupt (", message, ")");
    case SQLITE_FULL:
      ARTISAN_THROW(name_, ": cannot ", doing, ": the disk is full");
    case SQLITE_CANTOPEN:
      // On a write: the rollback journal beside the store could not be created.
      ARTISAN_THROW(name_, ": cannot ", doing, ": ", message,
                    " (can the store's folder be written?)");
    default:
      ARTISAN_THROW(name_, ": cannot ", doing, ": ", message);
  }
}

void Connection::exec(const char* sql, std::string_view doing) const {
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) fail(rc, doing);
}

bool Connection::readOnly() const { return sqlite3_db_readonly(db_, "main") == 1; }

bool Connection::inTransaction() const { return sqlite3_get_autocommit(db_) == 0; }

Statement::Statement(const Connection& connection, std::string_view sql, std::string_view doing)
    : connection_(connection), doing_(doing) {
  ARTISAN_DEMAND(sql.size() < static_cast<std::size_t>(std::numeric_limits<int>::max()));
  const int rc = sqlite3_prepare_v2(connection_.handle(), sql.data(), static_cast<int>(sql.size()),
                                    &stmt_, nullptr);
  if (rc != SQLITE_OK) connection_.fail(rc, doing_);
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, std::int64_t value) {
  const int rc = sqlite3_bind_int64(stmt_, index, value);
  if (rc != SQLITE_OK) connection_.fail(rc, doing_);
  return *this;
}

Statement& Statement::bind(int index, std::string_view text) {
  // SQLITE_TRANSIENT: SQLite copies the bytes, so `text` need not outlive the statement.
  const int rc =
      sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK) connection_.fail(rc, doing_);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  last_rc_ = rc;
  connection_.fail(rc, doing_);
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  last_rc_ = SQLITE_OK;
}

bool Statement::isNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::int64_t Statement::int64(int column) const { return sqlite3_column_int64(stmt_, column); }

std::string Statement::text(int column) const {
  const auto* bytes = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);  // after column_text, as SQLite asks
  if (bytes == nullptr || size <= 0) return {};
  return std::string(bytes, static_cast<std::size_t>(size));
}

Transaction::Transaction(const Connection& connection, Kind kind, std::string_view doing)
    : connection_(connection), doing_(doing) {
  connection_.exec(kind == Kind::kWrite ? "BEGIN IMMEDIATE" : "BEGIN", doing_);
  open_ = true;
}

Transaction::~Transaction() {
  // SQLite rolls some failures back by itself (disk full, I/O errors); ROLLBACK only when a
  // transaction is still open. Errors here cannot be reported (destructor) and leave nothing
  // half-done: an unfinished transaction is rolled back by the next connection at the latest.
  if (open_ && connection_.inTransaction()) {
    sqlite3_exec(connection_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

void Transaction::commit() {
  // A COMMIT that fails (e.g. busy: a reader still holds its lock) leaves the transaction open;
  // the destructor then rolls it back.
  connection_.exec("COMMIT", doing_);
  open_ = false;
}

}  // namespace artisan::store::internal
