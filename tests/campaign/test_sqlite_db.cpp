#include <sqlite3.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "store/sqlite_db.hpp"

using campaign::Migration;
using campaign::OpenMode;
using campaign::SqliteDb;
using campaign::SqliteError;
using campaign::Statement;
using campaign::Transaction;
using Catch::Matchers::Contains;

namespace {

// A fresh database per test (with its WAL side files): ctest runs tests in parallel.
std::filesystem::path temp_db(const std::string& name) {
  const std::filesystem::path dir = WHEELSOIL_TEST_TMP;
  std::filesystem::create_directories(dir);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(dir / (name + suffix));
  return dir / name;
}

template <class Action>
SqliteError sqlite_error_from(Action&& action) {
  try {
    action();
  } catch (const SqliteError& e) {
    return e;
  }
  FAIL("expected campaign::SqliteError");
  throw std::logic_error("unreachable");
}

std::int64_t count_rows(SqliteDb& db, const std::string& table) {
  Statement query = db.prepare("SELECT count(*) FROM " + table);
  REQUIRE(query.step());
  return query.column_int64(0);
}

std::vector<std::int64_t> log_entries(SqliteDb& db) {
  std::vector<std::int64_t> entries;
  Statement query = db.prepare("SELECT step FROM migration_log ORDER BY rowid");
  for (Statement& row : query.rows()) entries.push_back(row.column_int64(0));
  return entries;
}

// Each migration leaves a trace, so re-applying one would show.
constexpr std::array kMigrations{
    Migration{1, "CREATE TABLE migration_log(step INTEGER); INSERT INTO migration_log VALUES (1);"},
    Migration{2,
              "CREATE TABLE runs(id INTEGER PRIMARY KEY, slip REAL NOT NULL);"
              "INSERT INTO migration_log VALUES (2);"},
    Migration{3, "ALTER TABLE runs ADD COLUMN status TEXT; INSERT INTO migration_log VALUES (3);"},
};

}  // namespace

TEST_CASE("opening read-write turns on WAL, foreign keys and the busy timeout", "[sqlite]") {
  SqliteDb db = SqliteDb::open(temp_db("pragmas.sqlite"), OpenMode::ReadWrite,
                               std::chrono::milliseconds(1234));
  const auto pragma = [&](const char* sql) {
    Statement query = db.prepare(sql);
    REQUIRE(query.step());
    return query.column_text(0);
  };
  CHECK(pragma("PRAGMA journal_mode") == "wal");
  CHECK(pragma("PRAGMA foreign_keys") == "1");
  CHECK(pragma("PRAGMA busy_timeout") == "1234");
}

TEST_CASE("foreign keys are enforced", "[sqlite]") {
  SqliteDb db = SqliteDb::open(temp_db("foreign_keys.sqlite"));
  db.exec(
      "CREATE TABLE study(id INTEGER PRIMARY KEY);"
      "CREATE TABLE run(id INTEGER PRIMARY KEY, study INTEGER NOT NULL REFERENCES study(id));");
  const SqliteError e = sqlite_error_from([&] { db.exec("INSERT INTO run VALUES (1, 99)"); });
  CHECK(e.extended_code() == SQLITE_CONSTRAINT_FOREIGNKEY);
  CHECK_THAT(e.what(), Contains("FOREIGN KEY constraint failed"));
}

TEST_CASE("migrations apply once, in order, and re-running them is a no-op", "[sqlite]") {
  const auto path = temp_db("migrate.sqlite");
  {
    SqliteDb db = SqliteDb::open(path);
    CHECK(campaign::schema_version(db) == 0);
    CHECK(campaign::migrate(db, std::span(kMigrations).first(2)) == 2);
    CHECK(log_entries(db) == std::vector<std::int64_t>{1, 2});
    CHECK(campaign::migrate(db, std::span(kMigrations).first(2)) == 2);
    CHECK(log_entries(db) == std::vector<std::int64_t>{1, 2});
  }
  SqliteDb db = SqliteDb::open(path);  // a later build knows one more migration
  CHECK(campaign::migrate(db, kMigrations) == 3);
  CHECK(campaign::migrate(db, kMigrations) == 3);
  CHECK(log_entries(db) == std::vector<std::int64_t>{1, 2, 3});
  db.exec("INSERT INTO runs(slip, status) VALUES (0.2, 'done')");  // the v3 column exists
}

TEST_CASE("a database newer than the code knows is refused, untouched", "[sqlite]") {
  SqliteDb db = SqliteDb::open(temp_db("too_new.sqlite"));
  db.exec("PRAGMA user_version = 7");
  const SqliteError e = sqlite_error_from([&] { campaign::migrate(db, kMigrations); });
  CHECK_THAT(e.what(), Contains("schema version 7 is newer") && Contains("up to 3"));
  CHECK(campaign::schema_version(db) == 7);
  CHECK(count_rows(db, "sqlite_master") == 0);
}

TEST_CASE("a failing migration keeps the earlier ones and nothing of itself", "[sqlite]") {
  SqliteDb db = SqliteDb::open(temp_db("bad_migration.sqlite"));
  const std::array migrations{
      kMigrations[0],
      Migration{2, "CREATE TABLE half_done(x); INSERT INTO no_such_table VALUES (1);"},
  };
  const SqliteError e = sqlite_error_from([&] { campaign::migrate(db, migrations); });
  CHECK_THAT(e.what(),
             Contains("migration to schema version 2") && Contains("no such table: no_such_table"));
  CHECK(campaign::schema_version(db) == 1);
  CHECK(count_rows(db, "sqlite_master WHERE name = 'half_done'") == 0);
}

TEST_CASE("migration versions must increase", "[sqlite]") {
  SqliteDb db = SqliteDb::open(temp_db("bad_versions.sqlite"));
  const std::array unordered{Migration{2, "SELECT 1"}, Migration{1, "SELECT 1"}};
  CHECK_THROWS_AS(campaign::migrate(db, unordered), std::invalid_argument);
}

TEST_CASE("a transaction rolls back when left by an exception, and keeps what it commits",
          "[sqlite]") {
  SqliteDb db = SqliteDb::open(temp_db("transaction.sqlite"));
  db.exec("CREATE TABLE t(x INTEGER)");
  try {
    Transaction transaction(db);
    db.exec("INSERT INTO t VALUES (1); INSERT INTO t VALUES (2)");
    throw std::runtime_error("simulated failure mid-transaction");
  } catch (const std::runtime_error&) {
  }
  CHECK(count_rows(db, "t") == 0);
  {
    Transaction transaction(db);
    db.exec("INSERT INTO t VALUES (3)");
    transaction.commit();
  }
  CHECK(count_rows(db, "t") == 1);
}

TEST_CASE("a read-only database refuses writes with SQLite's own message", "[sqlite]") {
  const auto path = temp_db("readonly.sqlite");
  SqliteDb::open(path).exec("CREATE TABLE t(x INTEGER); INSERT INTO t VALUES (1)");
  SqliteDb db = SqliteDb::open(path, OpenMode::ReadOnly);
  CHECK(count_rows(db, "t") == 1);  // reading works

  Statement insert = db.prepare("INSERT INTO t VALUES (2)");
  const SqliteError e = sqlite_error_from([&] { insert.run(); });
  CHECK_THAT(e.what(), Contains("readonly") && Contains(path.string()) &&
                           Contains("INSERT INTO t VALUES (2)"));
  CHECK((e.extended_code() & 0xff) == SQLITE_READONLY);
  CHECK(e.path() == path.string());
  CHECK(e.sql() == "INSERT INTO t VALUES (2)");
}

TEST_CASE("opening a missing database read-only names the path", "[sqlite]") {
  const auto path = temp_db("missing.sqlite");
  const SqliteError e = sqlite_error_from([&] { (void)SqliteDb::open(path, OpenMode::ReadOnly); });
  CHECK_THAT(e.what(), Contains(path.string()) && Contains("unable to open database file"));
  CHECK((e.extended_code() & 0xff) == SQLITE_CANTOPEN);
}

TEST_CASE("bound values round trip by index and by name", "[sqlite]") {
  SqliteDb db = SqliteDb::open(temp_db("binding.sqlite"));
  db.exec("CREATE TABLE v(i INTEGER, d REAL, t TEXT, b BLOB, n TEXT, e TEXT, eb BLOB)");
  const std::string text("slip \xC3\xA9t\xC3\xA9\0tail", 15);  // UTF-8 with an embedded NUL
  const std::vector<std::byte> blob{std::byte{0x00}, std::byte{0xff}, std::byte{0x7f}};

  Statement insert = db.prepare("INSERT INTO v VALUES (?1, ?2, :t, :b, @n, $e, :eb)");
  insert.bind(1, std::numeric_limits<std::int64_t>::min())
      .bind(2, 0.1)
      .bind(":t", text)
      .bind("b", std::span<const std::byte>(blob))  // a bare name means ":b"
      .bind("@n", nullptr)
      .bind("$e", "")
      .bind(":eb", std::span<const std::byte>());
  insert.run();
  CHECK(db.changes() == 1);
  CHECK(db.last_insert_rowid() == 1);

  Statement select = db.prepare("SELECT i, d, t, b, n, e, eb FROM v");
  REQUIRE(select.step());
  CHECK(select.column_count() == 7);
  CHECK(select.column_name(2) == "t");
  CHECK(select.column_int64(0) == std::numeric_limits<std::int64_t>::min());
  CHECK(select.column_double(1) == 0.1);
  CHECK(select.column_text(2) == text);
  CHECK(select.column_blob(3) == blob);
  CHECK(select.column_is_null(4));
  CHECK_FALSE(select.column_is_null(5));  // an empty string is not NULL
  CHECK(select.column_text(5).empty());
  CHECK_FALSE(select.column_is_null(6));  // nor is an empty blob
  CHECK_FALSE(select.step());
}

TEST_CASE("a statement is reused with reset, and rows() visits every row in order", "[sqlite]") {
  SqliteDb db = SqliteDb::open(temp_db("rows.sqlite"));
  db.exec("CREATE TABLE r(k INTEGER, label TEXT)");
  Statement insert = db.prepare("INSERT INTO r VALUES (?, ?)");
  for (int k = 1; k <= 5; ++k) {
    insert.bind(1, k).bind(2, "row " + std::to_string(k));
    insert.run();
    insert.reset();
  }
  Statement select = db.prepare("SELECT k, label FROM r ORDER BY k DESC");
  std::vector<std::string> labels;
  for (Statement& row : select.rows()) labels.push_back(row.column_text(1));
  CHECK(labels == std::vector<std::string>{"row 5", "row 4", "row 3", "row 2", "row 1"});
}

TEST_CASE("errors carry the SQL, SQLite's message and the extended code", "[sqlite]") {
  const auto path = temp_db("errors.sqlite");
  SqliteDb db = SqliteDb::open(path);

  SECTION("syntax error in a prepared statement") {
    const SqliteError e = sqlite_error_from([&] { (void)db.prepare("SELEC 1"); });
    CHECK_THAT(e.what(),
               Contains("syntax error") && Contains("SQL: SELEC 1") && Contains(path.string()));
    CHECK(e.sql() == "SELEC 1");
    CHECK(e.extended_code() == SQLITE_ERROR);
  }
  SECTION("syntax error in exec") {
    const SqliteError e = sqlite_error_from([&] { db.exec("CREATE TABLE ("); });
    CHECK_THAT(e.what(), Contains("syntax error") && Contains("CREATE TABLE ("));
  }
  SECTION("constraint violation reports the extended code") {
    db.exec("CREATE TABLE p(id INTEGER PRIMARY KEY); INSERT INTO p VALUES (1)");
    const SqliteError e = sqlite_error_from([&] { db.exec("INSERT INTO p VALUES (1)"); });
    CHECK(e.extended_code() == SQLITE_CONSTRAINT_PRIMARYKEY);
    CHECK_THAT(e.what(), Contains("UNIQUE constraint failed: p.id"));
  }
  SECTION("unknown parameter, out-of-range index, several statements, no current row") {
    Statement select = db.prepare("SELECT :a");
    CHECK_THAT(sqlite_error_from([&] { select.bind(":b", 1); }).what(),
               Contains("no parameter named ':b'"));
    CHECK_THAT(sqlite_error_from([&] { select.bind(2, 1); }).what(),
               Contains("cannot bind parameter 2") && Contains("SELECT :a"));
    CHECK_THAT(sqlite_error_from([&] { (void)db.prepare("SELECT 1; SELECT 2"); }).what(),
               Contains("one SQL statement at a time"));
    CHECK_THAT(sqlite_error_from([&] { (void)select.column_int64(0); }).what(),
               Contains("no column 0 in the current row"));
  }
}
