// The database schema and its migrations. Version n of the schema is the first n entries of
// the migration list, applied in order, each in its own transaction; `schema_version` holds n.
// A file from a newer granlabd is refused rather than guessed at.
#pragma once

#include <string>

#include <SQLiteCpp/Database.h>

namespace granlab::daemon {

int schema_version_latest();
int schema_version(SQLite::Database& db);  // 0 for a new file
void migrate(SQLite::Database& db, const std::string& path_for_errors);

}  // namespace granlab::daemon
