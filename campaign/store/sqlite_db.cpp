#include "store/sqlite_db.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <limits>

namespace campaign {

namespace {

// Long migrations would drown the message; the start of the SQL identifies it.
std::string sql_excerpt(std::string_view sql) {
  constexpr std::size_t kMaxSql = 300;
  return sql.size() <= kMaxSql ? std::string(sql) : fmt::format("{}...", sql.substr(0, kMaxSql));
}

// "<path>: <what>: <sqlite message> (<code text>, extended code N); SQL: <sql>"
std::string describe(const std::string& path, const std::string& what, std::string_view message,
                     int code, std::string_view sql) {
  // sqlite3_errmsg() is often just the code's generic text; say it once.
  const std::string_view generic = sqlite3_errstr(code);
  std::string text =
      message == generic
          ? fmt::format("{}: {}: {} (extended code {})", path, what, message, code)
          : fmt::format("{}: {}: {} ({}, extended code {})", path, what, message, generic, code);
  if (!sql.empty()) text += fmt::format("; SQL: {}", sql_excerpt(sql));
  return text;
}

// Reads the connection's error now, before another call can overwrite it.
[[noreturn]] void fail(sqlite3* db, const std::string& path, const std::string& what,
                       std::string_view sql, int fallback_code) {
  const int code = db != nullptr ? sqlite3_extended_errcode(db) : fallback_code;
  const std::string message = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(fallback_code);
  throw SqliteError(describe(path, what, message, code, sql), code, path, std::string(sql));
}

bool only_whitespace_or_semicolons(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](char c) {
    return c == ';' || c == ' ' || c == '\n' || c == '\t' || c == '\r';
  });
}

}  // namespace

namespace {
wheelsoil::ErrorCategory category_of(int code) {
  switch (code & 0xff) {
    case SQLITE_IOERR: case SQLITE_CANTOPEN: case SQLITE_FULL: case SQLITE_CORRUPT: case SQLITE_NOTADB:
    case SQLITE_READONLY: case SQLITE_PERM: case SQLITE_BUSY: case SQLITE_LOCKED: case SQLITE_NOLFS:
    case SQLITE_PROTOCOL:
      return wheelsoil::ErrorCategory::kIo;
    case SQLITE_ERROR: case SQLITE_AUTH: case SQLITE_INTERRUPT: case SQLITE_TOOBIG:
      return wheelsoil::ErrorCategory::kBadInput;
    default:
      return wheelsoil::ErrorCategory::kInternal;
  }
}
}  // namespace

SqliteError::SqliteError(const std::string& what, int extended_code, std::string path,
                         std::string sql)
    : wheelsoil::Error(category_of(extended_code), what),
      extended_code_(extended_code),
      path_(std::move(path)),
      sql_(std::move(sql)) {}

// --- SqliteDb ------------------------------------------------------------------

SqliteDb SqliteDb::open(const std::filesystem::path& path, OpenMode mode,
                        std::chrono::milliseconds busy_timeout) {
  const std::string p = path.string();
  int flags = mode == OpenMode::ReadWrite ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE
                                          : SQLITE_OPEN_READONLY;
#ifdef SQLITE_OPEN_EXRESCODE
  flags |= SQLITE_OPEN_EXRESCODE;
#endif
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(p.c_str(), &raw, flags, nullptr);
  SqliteDb db(raw, p);  // owns the handle even when opening failed
  if (rc != SQLITE_OK) fail(raw, p, "cannot open database", "", rc);
  sqlite3_extended_result_codes(raw, 1);
  const auto timeout_ms = std::clamp<std::chrono::milliseconds::rep>(
      busy_timeout.count(), 0, std::numeric_limits<int>::max());
  sqlite3_busy_timeout(raw, static_cast<int>(timeout_ms));
  db.exec("PRAGMA foreign_keys = ON");
  if (mode == OpenMode::ReadWrite) {
    // WAL lets runners write while reports read. The pragma answers with the
    // mode actually in force; an in-memory database can only say "memory".
    Statement wal = db.prepare("PRAGMA journal_mode = WAL");
    const std::string journal = wal.step() ? wal.column_text(0) : "";
    if (journal != "wal" && !(p == ":memory:" && journal == "memory")) {
      throw SqliteError(fmt::format("{}: cannot enable WAL journal mode (got '{}')", p, journal),
                        SQLITE_ERROR, p, "PRAGMA journal_mode = WAL");
    }
  }
  return db;
}

SqliteDb SqliteDb::open_uri(const std::string& uri, const std::string& path) {
  int flags = SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
#ifdef SQLITE_OPEN_EXRESCODE
  flags |= SQLITE_OPEN_EXRESCODE;
#endif
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(uri.c_str(), &raw, flags, nullptr);
  SqliteDb db(raw, path);
  if (rc != SQLITE_OK) fail(raw, path, "cannot open database", "", rc);
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, 10000);
  return db;
}

SqliteDb::SqliteDb(SqliteDb&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)), deadline_(std::move(other.deadline_)) {}

SqliteDb& SqliteDb::operator=(SqliteDb&& other) noexcept {
  if (this != &other) {
    sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
    deadline_ = std::move(other.deadline_);
  }
  return *this;
}

SqliteDb::~SqliteDb() { sqlite3_close_v2(db_); }  // NULL is a harmless no-op

void SqliteDb::exec(std::string_view sql) {
  const std::string text(sql);  // sqlite3_exec needs a terminating NUL
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
    fail(db_, path_, "cannot execute SQL", sql, SQLITE_ERROR);
  }
}

Statement SqliteDb::prepare(std::string_view sql) {
  if (sql.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw SqliteError(fmt::format("{}: SQL text too long", path_), SQLITE_TOOBIG, path_,
                      sql_excerpt(sql));
  }
  sqlite3_stmt* raw = nullptr;
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &raw, &tail) != SQLITE_OK) {
    fail(db_, path_, "cannot prepare statement", sql, SQLITE_ERROR);
  }
  Statement statement(db_, raw, path_, std::string(sql));
  if (raw == nullptr) {
    throw SqliteError(
        fmt::format("{}: cannot prepare statement: no SQL in it; SQL: {}", path_, sql_excerpt(sql)),
        SQLITE_MISUSE, path_, std::string(sql));
  }
  const auto consumed = static_cast<std::size_t>(tail - sql.data());
  if (!only_whitespace_or_semicolons(sql.substr(consumed))) {
    throw SqliteError(fmt::format("{}: one SQL statement at a time; more follows '{}'", path_,
                                  sql_excerpt(sql.substr(0, consumed))),
                      SQLITE_ERROR, path_, std::string(sql));
  }
  return statement;
}

void SqliteDb::set_time_limit(std::chrono::milliseconds limit) {
  if (limit.count() <= 0) {
    sqlite3_progress_handler(db_, 0, nullptr, nullptr);
    deadline_.reset();
    return;
  }
  deadline_ = std::make_unique<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now() + limit);
  constexpr int kStepsBetweenChecks = 10000;
  sqlite3_progress_handler(
      db_, kStepsBetweenChecks,
      [](void* deadline) {
        return std::chrono::steady_clock::now() > *static_cast<std::chrono::steady_clock::time_point*>(deadline) ? 1 : 0;
      },
      deadline_.get());
}

void SqliteDb::forbid_attach() {
  sqlite3_set_authorizer(
      db_,
      [](void*, int action, const char*, const char*, const char*, const char*) {
        return action == SQLITE_ATTACH || action == SQLITE_DETACH ? SQLITE_DENY : SQLITE_OK;
      },
      nullptr);
}

std::int64_t SqliteDb::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }

std::int64_t SqliteDb::changes() const { return sqlite3_changes64(db_); }

// --- Statement -----------------------------------------------------------------

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_),
      statement_(std::exchange(other.statement_, nullptr)),
      path_(std::move(other.path_)),
      sql_(std::move(other.sql_)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(statement_);
    db_ = other.db_;
    statement_ = std::exchange(other.statement_, nullptr);
    path_ = std::move(other.path_);
    sql_ = std::move(other.sql_);
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(statement_); }

void Statement::fail(const std::string& what, int code) const {
  campaign::fail(db_, path_, what, sql_, code);
}

void Statement::check_bind(int rc, int index) {
  if (rc != SQLITE_OK) fail(fmt::format("cannot bind parameter {}", index), rc);
}

int Statement::parameter_index(std::string_view name) const {
  const bool has_prefix = !name.empty() && (name[0] == ':' || name[0] == '@' || name[0] == '$');
  const std::string full = has_prefix ? std::string(name) : fmt::format(":{}", name);
  const int index = sqlite3_bind_parameter_index(statement_, full.c_str());
  if (index == 0) {
    throw SqliteError(
        fmt::format("{}: no parameter named '{}'; SQL: {}", path_, full, sql_excerpt(sql_)),
        SQLITE_RANGE, path_, sql_);
  }
  return index;
}

Statement& Statement::bind(int index, std::int64_t value) {
  check_bind(sqlite3_bind_int64(statement_, index, value), index);
  return *this;
}

Statement& Statement::bind(int index, double value) {
  check_bind(sqlite3_bind_double(statement_, index, value), index);
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  // A null data pointer would bind SQL NULL instead of an empty string.
  const char* data = value.data() != nullptr ? value.data() : "";
  check_bind(
      sqlite3_bind_text64(statement_, index, data, value.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
      index);
  return *this;
}

Statement& Statement::bind(int index, std::nullptr_t) {
  check_bind(sqlite3_bind_null(statement_, index), index);
  return *this;
}

Statement& Statement::bind(int index, std::span<const std::byte> blob) {
  // Likewise, an empty span's null pointer would bind NULL, not an empty blob.
  check_bind(blob.empty() ? sqlite3_bind_zeroblob(statement_, index, 0)
                          : sqlite3_bind_blob64(statement_, index, blob.data(), blob.size(),
                                                SQLITE_TRANSIENT),
             index);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const std::string what = "cannot step statement";
  const int code = sqlite3_extended_errcode(db_);
  const std::string message = sqlite3_errmsg(db_);
  sqlite3_reset(statement_);  // so the statement can be retried
  throw SqliteError(describe(path_, what, message, code, sql_), code, path_, sql_);
}

void Statement::run() {
  while (step()) {
  }
}

bool Statement::is_readonly() const { return sqlite3_stmt_readonly(statement_) != 0; }

void Statement::reset() { sqlite3_reset(statement_); }  // errors were reported by step()

void Statement::clear_bindings() { sqlite3_clear_bindings(statement_); }

int Statement::column_count() const { return sqlite3_column_count(statement_); }

std::string Statement::column_name(int index) const {
  const char* name =
      index >= 0 && index < column_count() ? sqlite3_column_name(statement_, index) : nullptr;
  if (name == nullptr) fail(fmt::format("no column {}", index), SQLITE_RANGE);
  return name;
}

namespace {
// Column reads outside the current row are undefined behaviour in SQLite.
void check_column(sqlite3_stmt* statement, int index, const std::string& path,
                  const std::string& sql) {
  const int available = sqlite3_data_count(statement);
  if (index < 0 || index >= available) {
    throw SqliteError(fmt::format("{}: no column {} in the current row ({} columns); SQL: {}", path,
                                  index, available, sql_excerpt(sql)),
                      SQLITE_RANGE, path, sql);
  }
}
}  // namespace

bool Statement::column_is_null(int index) const {
  check_column(statement_, index, path_, sql_);
  return sqlite3_column_type(statement_, index) == SQLITE_NULL;
}

std::int64_t Statement::column_int64(int index) const {
  check_column(statement_, index, path_, sql_);
  return sqlite3_column_int64(statement_, index);
}

double Statement::column_double(int index) const {
  check_column(statement_, index, path_, sql_);
  return sqlite3_column_double(statement_, index);
}

std::string Statement::column_text(int index) const {
  check_column(statement_, index, path_, sql_);
  const auto* text = sqlite3_column_text(statement_, index);  // before _bytes, as documented
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(statement_, index));
  return text != nullptr ? std::string(reinterpret_cast<const char*>(text), size) : std::string();
}

std::vector<std::byte> Statement::column_blob(int index) const {
  check_column(statement_, index, path_, sql_);
  const auto* data = static_cast<const std::byte*>(sqlite3_column_blob(statement_, index));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(statement_, index));
  return data != nullptr ? std::vector<std::byte>(data, data + size) : std::vector<std::byte>();
}

// --- Transaction -----------------------------------------------------------------

Transaction::Transaction(SqliteDb& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  // SQLite may already have rolled back by itself (e.g. after SQLITE_FULL).
  if (active_ && sqlite3_get_autocommit(db_.handle()) == 0) {
    sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

void Transaction::commit() {
  db_.exec("COMMIT");
  active_ = false;
}

// --- migrations ------------------------------------------------------------------

int schema_version(SqliteDb& db) {
  Statement query = db.prepare("PRAGMA user_version");
  query.step();
  return static_cast<int>(query.column_int64(0));
}

int migrate(SqliteDb& db, std::span<const Migration> migrations) {
  for (std::size_t i = 0; i < migrations.size(); ++i) {
    if (migrations[i].version <= (i == 0 ? 0 : migrations[i - 1].version)) {
      throw std::invalid_argument(fmt::format(
          "migration versions must be positive and strictly increasing (entry {} has version {})",
          i, migrations[i].version));
    }
  }
  const int known = migrations.empty() ? 0 : migrations.back().version;
  const int current = schema_version(db);
  if (current > known) {
    throw SqliteError(fmt::format("{}: database schema version {} is newer than this program "
                                  "knows (up to {}); use a newer build",
                                  db.path(), current, known),
                      SQLITE_ERROR, db.path(), "PRAGMA user_version");
  }
  for (const Migration& migration : migrations) {
    if (migration.version <= current) continue;
    Transaction transaction(db);
    // Re-read under the write lock: another process may have migrated meanwhile.
    if (schema_version(db) < migration.version) {
      try {
        db.exec(migration.sql);
      } catch (const SqliteError& e) {
        throw SqliteError(
            fmt::format("migration to schema version {} failed: {}", migration.version, e.what()),
            e.extended_code(), e.path(), e.sql());
      }
      db.exec(fmt::format("PRAGMA user_version = {}", migration.version));
    }
    transaction.commit();
  }
  return schema_version(db);
}

}  // namespace campaign
