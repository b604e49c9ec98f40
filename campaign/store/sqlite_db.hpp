#pragma once
// A thin RAII wrapper over the SQLite C API for the campaign store. Every
// failure throws SqliteError with SQLite's own message, the extended result
// code, the database path and (for statements) the SQL text.
#include <chrono>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/error.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace campaign {

// Its category follows SQLite's primary code: files that cannot be opened, read,
// written or are not databases are I/O; a statement SQLite rejects (syntax, a refused
// or interrupted query) is bad input; misuse of this API is internal.
class SqliteError : public wheelsoil::Error {
 public:
  SqliteError(const std::string& what, int extended_code, std::string path, std::string sql);
  [[nodiscard]] int extended_code() const { return extended_code_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& sql() const { return sql_; }

 private:
  int extended_code_;
  std::string path_;
  std::string sql_;
};

enum class OpenMode {
  ReadWrite,  // creates the file; WAL journal, foreign keys on, busy timeout
  ReadOnly,   // SQLITE_OPEN_READONLY: every write fails
};

class SqliteDb;

// Integers other than int64 that fit in one, so bind(1, 42) is not ambiguous
// between the int64 and double overloads.
template <class I>
concept NarrowerInteger =
    std::integral<I> && !std::same_as<I, bool> && !std::same_as<I, std::int64_t> &&
    (std::is_signed_v<I> || sizeof(I) < sizeof(std::int64_t));

// A prepared statement. Must not outlive the SqliteDb it came from.
class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Parameters are 1-based, as in SQLite. Names include their prefix (":slip");
  // a bare name ("slip") is looked up as ":slip".
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, std::nullptr_t);
  Statement& bind(int index, std::span<const std::byte> blob);
  template <NarrowerInteger I>
  Statement& bind(int index, I value) {
    return bind(index, static_cast<std::int64_t>(value));
  }
  template <class V>
  Statement& bind(std::string_view name, V&& value) {
    return bind(parameter_index(name), std::forward<V>(value));
  }

  // Advances: true if a row is available, false when done.
  bool step();
  // Steps to completion, for statements that return no rows.
  void run();
  // Makes the statement ready to run again; bindings are kept unless cleared.
  void reset();
  void clear_bindings();

  // Columns are 0-based, as in SQLite. NULL reads as 0, 0.0, "" or an empty blob.
  [[nodiscard]] int column_count() const;
  [[nodiscard]] std::string column_name(int index) const;
  [[nodiscard]] bool column_is_null(int index) const;
  [[nodiscard]] std::int64_t column_int64(int index) const;
  [[nodiscard]] double column_double(int index) const;
  [[nodiscard]] std::string column_text(int index) const;
  [[nodiscard]] std::vector<std::byte> column_blob(int index) const;

  [[nodiscard]] const std::string& sql() const { return sql_; }
  // sqlite3_stmt_readonly: true when stepping it cannot change the database file.
  [[nodiscard]] bool is_readonly() const;

  // Row iteration: for (Statement& row : stmt.rows()) { row.column_int64(0); }
  class RowIterator {
   public:
    using value_type = Statement;
    using difference_type = std::ptrdiff_t;
    RowIterator() = default;
    explicit RowIterator(Statement* statement) : statement_(statement) { ++*this; }
    Statement& operator*() const { return *statement_; }
    RowIterator& operator++() {
      if (!statement_->step()) statement_ = nullptr;
      return *this;
    }
    void operator++(int) { ++*this; }
    bool operator==(std::default_sentinel_t) const { return statement_ == nullptr; }

   private:
    Statement* statement_ = nullptr;
  };
  struct Rows {
    Statement* statement;
    [[nodiscard]] RowIterator begin() const { return RowIterator(statement); }
    [[nodiscard]] std::default_sentinel_t end() const { return {}; }
  };
  [[nodiscard]] Rows rows() { return Rows{this}; }

 private:
  friend class SqliteDb;
  Statement(sqlite3* db, sqlite3_stmt* statement, std::string path, std::string sql)
      : db_(db), statement_(statement), path_(std::move(path)), sql_(std::move(sql)) {}
  [[nodiscard]] int parameter_index(std::string_view name) const;
  void check_bind(int rc, int index);
  [[noreturn]] void fail(const std::string& what, int code) const;

  sqlite3* db_ = nullptr;
  sqlite3_stmt* statement_ = nullptr;
  std::string path_;
  std::string sql_;
};

class SqliteDb {
 public:
  static SqliteDb open(const std::filesystem::path& path, OpenMode mode = OpenMode::ReadWrite,
                       std::chrono::milliseconds busy_timeout = std::chrono::seconds(10));
  // Opens an SQLite URI ("file:x.db?mode=ro&immutable=1") with the flags it names;
  // `path` is what messages call it.
  static SqliteDb open_uri(const std::string& uri, const std::string& path);
  SqliteDb(SqliteDb&& other) noexcept;
  SqliteDb& operator=(SqliteDb&& other) noexcept;
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;
  ~SqliteDb();

  // Runs one or more ;-separated statements that return no rows of interest.
  void exec(std::string_view sql);
  [[nodiscard]] Statement prepare(std::string_view sql);

  // Statements stepped after this fail with SQLITE_INTERRUPT once `limit` has passed
  // (checked every few thousand virtual-machine steps); 0 removes the limit.
  void set_time_limit(std::chrono::milliseconds limit);
  // Statements that ATTACH or DETACH a database fail to prepare ("not authorized").
  void forbid_attach();

  [[nodiscard]] std::int64_t last_insert_rowid() const;
  [[nodiscard]] std::int64_t changes() const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] sqlite3* handle() const { return db_; }

 private:
  SqliteDb(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_ = nullptr;
  std::string path_;
  // heap-held so the progress handler's pointer survives moves of the SqliteDb
  std::unique_ptr<std::chrono::steady_clock::time_point> deadline_;
};

// BEGIN IMMEDIATE on construction (takes the write lock up front, so a busy
// database fails here rather than half-way through); rolls back on destruction
// unless commit() was called.
class Transaction {
 public:
  explicit Transaction(SqliteDb& db);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  SqliteDb& db_;
  bool active_ = true;
};

struct Migration {
  int version;           // > 0, strictly increasing across the list
  std::string_view sql;  // may hold several statements
};

// Brings the schema to the last migration's version, recorded in PRAGMA
// user_version: applies the missing migrations in order, each in its own
// transaction. Throws SqliteError if the database is newer than `migrations`
// knows. Returns the schema version afterwards.
int migrate(SqliteDb& db, std::span<const Migration> migrations);
[[nodiscard]] int schema_version(SqliteDb& db);

}  // namespace campaign
