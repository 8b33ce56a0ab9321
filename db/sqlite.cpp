#include "sqlite.hpp"

#include <cctype>
#include <filesystem>

namespace hvi {

namespace {

bool is_damage(int rc) {
  const int primary = rc & 0xff;
  return primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB;
}

// Whether a first read works: a read-only connection to a WAL file needs the file's -shm index,
// which SQLite creates beside it, and fails with SQLITE_READONLY (or CANTOPEN) where it cannot.
bool first_read_refused(sqlite3* db) {
  sqlite3_stmt* stmt = nullptr;
  int rc = sqlite3_prepare_v2(db, "PRAGMA schema_version", -1, &stmt, nullptr);
  if (rc == SQLITE_OK) rc = sqlite3_step(stmt);
  sqlite3_finalize(stmt);
  const int primary = rc & 0xff;
  return primary == SQLITE_READONLY || primary == SQLITE_CANTOPEN;
}

// "file:<path>?immutable=1", the path percent-encoded where a URI would read it otherwise.
std::string immutable_uri(const std::string& path) {
  std::string uri = "file:";
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '.' || c == '-' || c == '_') {
      uri += static_cast<char>(c);
    } else {
      static constexpr char digits[] = "0123456789ABCDEF";
      uri += '%';
      uri += digits[c >> 4];
      uri += digits[c & 0xf];
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

Database::Database(const std::string& path, std::chrono::milliseconds busy_timeout, OpenMode mode) : path_(path) {
  sqlite3* raw = nullptr;
  const int flags = (mode == OpenMode::read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) |
                    SQLITE_OPEN_FULLMUTEX;
  int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  db_.reset(raw);  // sqlite3_open_v2 hands back a handle even on failure; it must still be closed
  // A store in a folder this process cannot write (a read-only mount, another user's folder), with
  // no -wal file left beside it: every write is checkpointed into the file, so the file alone is the
  // whole database, and SQLite reads it as immutable (no locks, no -shm index to create).
  std::error_code ec;
  if (rc == SQLITE_OK && mode == OpenMode::read_only && first_read_refused(raw) &&
      !std::filesystem::exists(path + "-wal", ec)) {
    db_.reset();
    raw = nullptr;
    rc = sqlite3_open_v2(immutable_uri(path).c_str(), &raw, flags | SQLITE_OPEN_URI, nullptr);
    db_.reset(raw);
  }
  if (rc != SQLITE_OK) {
    const std::string message = raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc);
    if (is_damage(rc)) throw StoreDamaged(path + ": cannot open database: " + message);
    throw StoreError(path + ": cannot open database: " + message);
  }
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, static_cast<int>(busy_timeout.count()));
}

void Database::fail(std::string_view what, int rc) const {
  std::string message = sqlite3_errmsg(db_.get());
  if (message.empty() || message == "not an error") message = sqlite3_errstr(rc);
  if (is_damage(rc)) throw StoreDamaged(path_ + ": " + std::string(what) + ": " + message);
  throw StoreError(path_ + ": " + std::string(what) + ": " + message);
}

void Database::exec_script(std::string_view sql) {
  const char* next = sql.data();
  const char* const end = sql.data() + sql.size();
  while (next < end) {
    sqlite3_stmt* raw = nullptr;
    const char* tail = nullptr;
    const int rc = sqlite3_prepare_v2(db_.get(), next, static_cast<int>(end - next), &raw, &tail);
    std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)> stmt(raw, &sqlite3_finalize);
    if (rc != SQLITE_OK) fail("prepare", rc);
    next = tail;
    if (!raw) continue;  // only whitespace or a comment was left
    int step_rc;
    while ((step_rc = sqlite3_step(raw)) == SQLITE_ROW) {}
    if (step_rc != SQLITE_DONE) fail(sqlite3_sql(raw), step_rc);
  }
}

Statement::Statement(Database& db, std::string_view sql) : db_(&db) {
  sqlite3_stmt* raw = nullptr;
  const int rc = sqlite3_prepare_v2(db.handle(), sql.data(), static_cast<int>(sql.size()), &raw, nullptr);
  stmt_.reset(raw);
  if (rc != SQLITE_OK) db.fail("prepare", rc);
}

Statement& Statement::bind(int index, std::nullptr_t) {
  const int rc = sqlite3_bind_null(stmt_.get(), index);
  if (rc != SQLITE_OK) db_->fail("bind", rc);
  return *this;
}

Statement& Statement::bind(int index, std::int64_t value) {
  const int rc = sqlite3_bind_int64(stmt_.get(), index, value);
  if (rc != SQLITE_OK) db_->fail("bind", rc);
  return *this;
}

Statement& Statement::bind(int index, double value) {
  const int rc = sqlite3_bind_double(stmt_.get(), index, value);
  if (rc != SQLITE_OK) db_->fail("bind", rc);
  return *this;
}

Statement& Statement::bind(int index, std::string_view text) {
  const int rc = sqlite3_bind_text64(stmt_.get(), index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK) db_->fail("bind", rc);
  return *this;
}

Statement& Statement::bind(int index, const std::optional<double>& value) {
  return value ? bind(index, *value) : bind(index, nullptr);
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_->fail(sqlite3_sql(stmt_.get()), rc);
}

void Statement::run() {
  while (step()) {}
}

bool Statement::is_null(int column) const { return sqlite3_column_type(stmt_.get(), column) == SQLITE_NULL; }

std::int64_t Statement::column_int(int column) const { return sqlite3_column_int64(stmt_.get(), column); }

double Statement::column_double(int column) const { return sqlite3_column_double(stmt_.get(), column); }

std::optional<double> Statement::column_optional_double(int column) const {
  if (is_null(column)) return std::nullopt;
  return column_double(column);
}

std::string Statement::column_text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_.get(), column));
  if (!text) return {};
  return std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), column)));
}

Transaction::Transaction(Database& db) : db_(db) { db_.exec_script("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  // A failed statement may already have rolled SQLite back; then this ROLLBACK errors harmlessly.
  if (open_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  db_.exec_script("COMMIT");
  open_ = false;
}

}  // namespace hvi
