// campaign query "<SQL>": one read-only statement on the campaign database. The
// database is opened read-only without creating any file (store/database_file.hpp),
// the statement is prepared and refused unless SQLite calls it read-only
// (sqlite3_stmt_readonly) before it is stepped, so it cannot write anything (VACUUM
// INTO, ATTACH of a new file, any change), and it is stopped after --timeout seconds.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <memory>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "report/table.hpp"
#include "store/campaign_store.hpp"
#include "store/database_file.hpp"

namespace campaign {

namespace {

constexpr double kDefaultQueryTimeout = 60.0;  // s: any query of the campaign's own tables takes far less

struct QueryOptions {
  std::string sql, db = kDefaultDatabase;
  bool csv = false;
  double timeout = kDefaultQueryTimeout;
};

bool is_interrupt(const SqliteError& e) { return (e.extended_code() & 0xff) == 9; }  // SQLITE_INTERRUPT

int query(const QueryOptions& o, const CliStreams& io) {
  SqliteDb db = open_database_for_reading(o.db);
  db.forbid_attach();  // ATTACH counts as read-only to SQLite, yet it opens another file
  Statement q = db.prepare(o.sql);  // refuses a second statement
  if (!q.is_readonly()) {
    fmt::print(io.err, "campaign query: refused: the statement could change a file; query only reads (SELECT, "
                       "WITH ... SELECT, read-only PRAGMA). SQL: {}\n", o.sql);
    return kExitBadInput;
  }
  db.set_time_limit(std::chrono::milliseconds(static_cast<long long>(o.timeout * 1000)));
  Table t;
  for (int c = 0; c < q.column_count(); ++c) t.header.push_back(q.column_name(c));
  try {
    for (Statement& row : q.rows()) {
      std::vector<std::string> cells;
      for (int c = 0; c < row.column_count(); ++c) cells.push_back(row.column_is_null(c) ? "NULL" : row.column_text(c));
      t.rows.push_back(std::move(cells));
    }
  } catch (const SqliteError& e) {
    if (!is_interrupt(e)) throw;
    fmt::print(io.err, "campaign query: stopped after {:g} s without finishing (--timeout {:g}; 0: no limit); {} "
                       "rows so far were not printed\n", o.timeout, o.timeout, t.rows.size());
    return kExitBadInput;
  }
  t.print(io.out, o.csv ? TableFormat::kCsv : TableFormat::kText);
  if (!o.csv) fmt::print(io.out, "({} rows)\n", t.rows.size());
  return kExitOk;
}

}  // namespace

Subcommand add_query_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand(
      "query", "Run one read-only SQL statement on the campaign database and print the rows");
  auto o = std::make_shared<QueryOptions>();
  cmd->add_option("sql", o->sql, "the query, e.g. \"SELECT * FROM run_results\"")->required();
  add_store_options(*cmd, o->db);
  cmd->add_flag("--csv", o->csv, "print CSV instead of an aligned table");
  cmd->add_option("--timeout", o->timeout, "seconds the query may run (0: no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  return {cmd, [o, &streams]() { return query(*o, streams); }};
}

}  // namespace campaign
