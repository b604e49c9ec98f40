#pragma once
// What a database path must be before a command opens it, checked from the file's
// bytes and a read-only look, so a refusal changes nothing (no schema added, no
// journal or -wal/-shm file left behind, no folder made). Every refusal is a
// wheelsoil::BadInputError naming the path and what to do.
#include <filesystem>

#include "store/sqlite_db.hpp"

namespace campaign {

// For commands that only read (query, status, plan, export): the file exists, is a
// regular file and an SQLite database. Opens it read-only without creating any file:
// while no writer is active (no -wal file) the database is opened immutable, which
// takes no locks and makes no -shm; with a writer active, as an ordinary reader.
SqliteDb open_database_for_reading(const std::filesystem::path& path);

// For commands that write (run, plot's series backfill): a missing file in an existing
// folder is a new database; an existing one must be a campaign database (or an empty
// SQLite database) of a schema version this build knows, not truncated, not another
// program's. Refuses a missing folder, a directory, an empty file, garbage, a
// truncated or damaged database, another program's database and a newer schema.
void check_database_for_writing(const std::filesystem::path& path, int known_schema_version);

}  // namespace campaign
