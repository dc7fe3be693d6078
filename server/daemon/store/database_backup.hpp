// A consistent copy of the daemon's database while it runs: `VACUUM INTO` on a reader
// connection of its own, one read transaction (WAL lets the writer go on meanwhile: runs keep
// storing samples and checkpoints), so the copy is the database at one moment, as a crash
// would have left it, compacted. Checked before it is handed out: integrity_check and its
// schema version.
#pragma once

#include <cstdint>
#include <string>

namespace granlab::daemon {

struct BackupInfo {
  std::string path;
  std::uintmax_t bytes = 0;
  int schema_version = 0;
  double seconds = 0;
};

// Writes the copy to `to`, which must not exist (std::runtime_error naming both paths and
// SQLite's reason otherwise; a partial file is removed).
BackupInfo backup_database(const std::string& database, const std::string& to);

// What `granlabd --restore FILE` checks before the file becomes the database: an SQLite file
// that passes integrity_check, with a schema this granlabd can open. Returns its schema
// version; std::runtime_error naming the file and what is wrong.
int check_backup(const std::string& file);

// --restore: copies `file` to `database` (through a temporary beside it, renamed into place),
// refusing when `database` exists: nothing stored is overwritten.
void restore_database(const std::string& file, const std::string& database);

}  // namespace granlab::daemon
