// campaign query "<SQL>": any SELECT on the campaign database, opened read-only,
// so a query cannot change it.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <memory>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "report/table.hpp"
#include "store/campaign_store.hpp"

namespace campaign {

namespace {

struct QueryOptions {
  std::string sql, db = kDefaultDatabase;
  bool csv = false;
};

int query(const QueryOptions& o, const CliStreams& io) {
  if (!std::filesystem::exists(o.db)) {
    fmt::print(io.err, "campaign query: no database {} (run a study first, or pass --db)\n", o.db);
    return 2;
  }
  try {
    SqliteDb db = SqliteDb::open(o.db, OpenMode::ReadOnly);
    db.exec("PRAGMA query_only = ON");
    Statement q = db.prepare(o.sql);
    Table t;
    for (int c = 0; c < q.column_count(); ++c) t.header.push_back(q.column_name(c));
    for (Statement& row : q.rows()) {
      std::vector<std::string> cells;
      for (int c = 0; c < row.column_count(); ++c) cells.push_back(row.column_is_null(c) ? "NULL" : row.column_text(c));
      t.rows.push_back(std::move(cells));
    }
    t.print(io.out, o.csv ? TableFormat::kCsv : TableFormat::kText);
    if (!o.csv) fmt::print(io.out, "({} rows)\n", t.rows.size());
  } catch (const SqliteError& e) {
    fmt::print(io.err, "campaign query: {}\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace

Subcommand add_query_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand(
      "query", "Run an SQL query on the campaign database (read-only) and print the rows");
  auto o = std::make_shared<QueryOptions>();
  cmd->add_option("sql", o->sql, "the query, e.g. \"SELECT * FROM run_results\"")->required();
  add_store_options(*cmd, o->db);
  cmd->add_flag("--csv", o->csv, "print CSV instead of an aligned table");
  return {cmd, [o, &streams]() { return query(*o, streams); }};
}

}  // namespace campaign
