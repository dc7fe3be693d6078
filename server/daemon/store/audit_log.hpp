// The audit log: who did what to the server's shared data, kept for good. One row per submit,
// cancel, prune and backup, refused ones included (a 403 is who tried), written by the API
// handler right after the action (http/api_audit.cpp). The table is append-only: SQLite
// triggers refuse every UPDATE and DELETE of it (schema 12), so no endpoint and no bug of
// ours can rewrite the record. Tokens never reach it, only the names the token file gives.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/database.hpp"

namespace granlab::daemon {

struct AuditEntry {
  std::int64_t id = 0;  // set by the store
  std::string time;     // UTC, ISO 8601; set by the store when empty
  std::string user;     // the token file's name; "local" without tokens
  std::string role;     // read, submit, admin
  std::string action;   // submit, cancel, prune, backup
  std::string target;   // "job 12", "runs ended before 2026-09-26T…", "database"
  int status = 0;       // the HTTP status the caller was given
  std::string detail;   // a JSON object: what the action did, or why it was refused
};

struct AuditFilter {
  std::int64_t before_id = 0;  // entries older than this one (0: from the newest)
  int limit = 100;
  std::optional<std::string> user, action;
};

class AuditLog {
 public:
  explicit AuditLog(Database& db) : db_(db) {}
  // Appends the entry in its own write transaction; its id.
  std::int64_t append(AuditEntry entry);
  // Newest first.
  std::vector<AuditEntry> entries(const AuditFilter& filter);

 private:
  Database& db_;
};

}  // namespace granlab::daemon
