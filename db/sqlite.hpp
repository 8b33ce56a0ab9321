#pragma once
// Thin RAII over the SQLite C API: a connection, a prepared statement with bound parameters, and a
// write transaction. Every failure throws StoreError carrying SQLite's own message, so no caller
// checks return codes.
#include <sqlite3.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hvi {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The file is not a sound database: SQLite found it corrupt (SQLITE_CORRUPT, SQLITE_NOTADB), its
// integrity check failed, or a column the store wrote reads back as something else. Nothing is
// read from or written to such a store; the commands say so and exit 2.
class StoreDamaged : public StoreError {
 public:
  using StoreError::StoreError;
};

// How a file is opened: read_write creates it when absent; read_only never writes (nor creates),
// so that reading works on a file this process may not write, also in a folder it may not write
// (then, with no -wal file beside it, the file is read as immutable: see sqlite.cpp).
enum class OpenMode { read_write, read_only };

class Database {
 public:
  // Opens the file; busy_timeout is how long a statement waits for another connection's lock
  // before failing with SQLITE_BUSY.
  Database(const std::string& path, std::chrono::milliseconds busy_timeout, OpenMode mode = OpenMode::read_write);

  sqlite3* handle() const { return db_.get(); }
  const std::string& path() const { return path_; }

  // Runs fixed SQL (schema, pragmas) statement by statement, each one prepared; never for values.
  void exec_script(std::string_view sql);

  std::int64_t last_insert_rowid() const { return sqlite3_last_insert_rowid(db_.get()); }
  int changes() const { return sqlite3_changes(db_.get()); }

  // Throws StoreError "<path>: <what>: <sqlite message>" for result code rc (StoreDamaged when rc
  // says the file is corrupt or not a database).
  [[noreturn]] void fail(std::string_view what, int rc) const;

 private:
  struct Close {
    void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
  };
  std::string path_;
  std::unique_ptr<sqlite3, Close> db_;
};

class Statement {
 public:
  Statement(Database& db, std::string_view sql);

  // Parameters are 1-based, as in SQLite. Each bind copies its value.
  Statement& bind(int index, std::nullptr_t);
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, std::int64_t(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, const std::string& text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, const std::optional<double>& value);

  // Advances: true when a row is ready to read, false when the statement has finished.
  bool step();
  // Steps a statement that returns no rows (INSERT/UPDATE/DELETE).
  void run();

  bool is_null(int column) const;
  std::int64_t column_int(int column) const;
  double column_double(int column) const;
  std::optional<double> column_optional_double(int column) const;
  std::string column_text(int column) const;  // "" for NULL

 private:
  struct Finalize {
    void operator()(sqlite3_stmt* stmt) const { sqlite3_finalize(stmt); }
  };
  Database* db_;
  std::unique_ptr<sqlite3_stmt, Finalize> stmt_;
};

// BEGIN IMMEDIATE: takes the write lock up front, so two writers queue on the busy timeout instead
// of deadlocking on a read-to-write upgrade. Rolled back unless commit() is reached.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace hvi
