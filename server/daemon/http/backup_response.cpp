// POST /v1/admin/backup: a consistent copy of the database while runs go on writing
// (store/database_backup.hpp), streamed as the response's body and removed as it is sent. It
// changes nothing, but it hands out everything: like every POST it needs the token.
#include <chrono>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "http/api_handler.hpp"
#include "http/problem_response.hpp"
#include "store/database_backup.hpp"
#include "store/utc_time.hpp"

namespace granlab::daemon {

HttpResponse ApiHandler::backup() {
  const UtcInstant now = utc_instant_now();
  // Beside the database: the same file system, so the space it needs is the database's own.
  const std::string to = db_.path() + ".backup-" + std::to_string(now.ms) + ".sqlite";
  BackupInfo info;
  try {
    info = backup_database(db_.path(), to);
  } catch (const std::exception& e) {
    spdlog::error("backup failed: {}", e.what());
    return problem(503, "backup failed", e.what());
  }
  spdlog::info("backup: {} bytes, schema {}, taken in {:.2f} s", info.bytes, info.schema_version,
               info.seconds);
  HttpResponse r;
  r.content_type = "application/vnd.sqlite3";
  r.body_file = info.path;
  std::string stamp = now.text;  // 2026-12-25T01:02:03.456Z -> 20261225T010203Z
  std::erase_if(stamp, [](char c) { return c == '-' || c == ':'; });
  stamp = stamp.substr(0, stamp.find('.')) + "Z";
  r.headers.emplace_back("Content-Disposition",
                         "attachment; filename=\"granlab-backup-" + stamp + ".sqlite\"");
  r.headers.emplace_back("X-Granlab-Schema-Version", std::to_string(info.schema_version));
  r.headers.emplace_back("X-Granlab-Backup-Seconds", std::to_string(info.seconds));
  return r;
}

}  // namespace granlab::daemon
