#include "store/database_backup.hpp"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>

#include "store/schema.hpp"

namespace granlab::daemon {

namespace fs = std::filesystem;

BackupInfo backup_database(const std::string& database, const std::string& to) {
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  if (fs::exists(to, ec))
    throw std::runtime_error("backup: " + to + " exists; a backup never replaces a file");
  try {
    SQLite::Database source(database, SQLite::OPEN_READONLY);
    source.setBusyTimeout(10000);
    SQLite::Statement q(source, "VACUUM INTO ?");
    q.bind(1, to);
    q.exec();
  } catch (const std::exception& e) {
    fs::remove(to, ec);
    throw std::runtime_error("backup of " + database + " into " + to + " failed: " + e.what());
  }
  BackupInfo info;
  info.path = to;
  info.schema_version = check_backup(to);
  info.bytes = fs::file_size(to);
  info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return info;
}

int check_backup(const std::string& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw std::runtime_error(file + ": no such backup file");
  try {
    SQLite::Database db(file, SQLite::OPEN_READONLY);
    SQLite::Statement check(db, "PRAGMA integrity_check");
    std::string verdict;
    while (check.executeStep())
      verdict += (verdict.empty() ? "" : "; ") + check.getColumn(0).getString();
    if (verdict != "ok") throw std::runtime_error("integrity_check says: " + verdict);
    const int version = schema_version(db);
    if (version < 1) throw std::runtime_error("it holds no granlab schema");
    if (version > schema_version_latest())
      throw std::runtime_error("its schema version " + std::to_string(version) +
                               " is newer than this granlabd's " +
                               std::to_string(schema_version_latest()));
    return version;
  } catch (const SQLite::Exception& e) {
    throw std::runtime_error(file + " is not a granlab database: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file + " is not a backup granlabd can restore: " + e.what());
  }
}

void restore_database(const std::string& file, const std::string& database) {
  std::error_code ec;
  for (const std::string& p : {database, database + "-wal", database + "-journal"})
    if (fs::exists(p, ec))
      throw std::runtime_error("--restore: " + p + " exists; move it aside first (a restore " +
                               "never overwrites a database)");
  check_backup(file);
  const std::string tmp = database + ".restoring";
  fs::remove(tmp, ec);
  if (!fs::copy_file(file, tmp, ec) || ec)
    throw std::runtime_error("--restore: cannot copy " + file + " to " + tmp + ": " + ec.message());
  fs::rename(tmp, database, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw std::runtime_error("--restore: cannot move " + tmp + " to " + database + ": " + why);
  }
}

}  // namespace granlab::daemon
