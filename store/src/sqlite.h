#pragma once
/// @file
/// A small RAII layer over the sqlite3 C API, private to artisan_store (the public header speaks
/// Artisan's types only). Every failure becomes an artisan::Error with one line
/// "STORE_FILE: problem", phrased for the operator ("the store is locked by another process"),
/// not SQLite's result code.

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace artisan::store::internal {

/// One sqlite3 connection, closed on destruction. `name` is the store file as the user gave it
/// (used in every error message).
class Connection {
 public:
  /// Opens `file` with sqlite3_open_v2 `flags`; throws (naming `name`) on failure.
  Connection(const std::string& file, std::string name, int flags, int busy_timeout_ms);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  sqlite3* handle() const { return db_; }
  const std::string& name() const { return name_; }

  /// Throws the artisan::Error for result code `rc` of an attempt to `doing` ("record a
  /// decision"), using the connection's last error message.
  [[noreturn]] void fail(int rc, std::string_view doing) const;
  /// Runs SQL without results (one or more statements); throws on failure.
  void exec(const char* sql, std::string_view doing) const;
  /// True when SQLite will refuse writes on the main database (read-only open, or a file the
  /// operating system does not let us write).
  bool readOnly() const;
  /// True when a transaction is open.
  bool inTransaction() const;

 private:
  sqlite3* db_ = nullptr;
  std::string name_;
  int busy_timeout_ms_ = 0;
};

/// One prepared statement, finalized on destruction. Parameters are 1-based, columns 0-based.
class Statement {
 public:
  Statement(const Connection& connection, std::string_view sql, std::string_view doing);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, std::string_view text);
  /// Steps once: true when a row is available, false when done; throws on failure (with the
  /// SQLite result code, see lastResult()).
  bool step();
  /// Makes the statement ready to run again (bindings cleared).
  void reset();
  /// The result code of the last failed step (for callers that translate constraint failures).
  int lastResult() const { return last_rc_; }

  bool isNull(int column) const;
  std::int64_t int64(int column) const;
  /// Text of a column (bytes, may contain NUL); "" for NULL.
  std::string text(int column) const;

 private:
  const Connection& connection_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string doing_;
  int last_rc_ = SQLITE_OK;
};

/// A transaction: BEGIN IMMEDIATE (write: takes the write lock at once, so two writers never
/// deadlock on a lock upgrade) or BEGIN (read: one consistent snapshot). Rolled back on
/// destruction unless commit() succeeded, so any exception leaves the store as it was.
class Transaction {
 public:
  enum class Kind { kRead, kWrite };
  Transaction(const Connection& connection, Kind kind, std::string_view doing);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  const Connection& connection_;
  std::string doing_;
  bool open_ = false;
};

}  // namespace artisan::store::internal
