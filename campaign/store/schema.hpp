#pragma once
// The campaign database schema, as migrations (PRAGMA user_version). Append a new
// migration for every change; never edit one that has shipped. Documented table
// by table in campaign/store/README.md.
#include <span>

#include "store/sqlite_db.hpp"

namespace campaign {

std::span<const Migration> schema_migrations();

}  // namespace campaign
