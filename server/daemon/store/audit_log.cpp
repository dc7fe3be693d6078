#include "store/audit_log.hpp"

#include <limits>

#include "store/utc_time.hpp"

namespace granlab::daemon {

std::int64_t AuditLog::append(AuditEntry e) {
  if (e.time.empty()) e.time = utc_now();
  return db_.write([&](Connection& c) {
    c.execute(
        "INSERT INTO audit_log (time, user, role, action, target, status, detail) "
        "VALUES (?, ?, ?, ?, ?, ?, ?)",
        e.time, e.user, e.role, e.action, e.target, e.status, e.detail);
    return c.db().getLastInsertRowid();
  });
}

std::vector<AuditEntry> AuditLog::entries(const AuditFilter& f) {
  return db_.read([&](Connection& c) {
    std::string sql =
        "SELECT id, time, user, role, action, target, status, detail FROM audit_log WHERE id < ?";
    if (f.user) sql += " AND user = ?";
    if (f.action) sql += " AND action = ?";
    sql += " ORDER BY id DESC LIMIT ?";
    auto& q = c.prepared(sql);
    int k = 1;
    q.bind(k++, f.before_id > 0 ? f.before_id : std::numeric_limits<std::int64_t>::max());
    if (f.user) q.bind(k++, *f.user);
    if (f.action) q.bind(k++, *f.action);
    q.bind(k, f.limit);
    std::vector<AuditEntry> out;
    while (q.executeStep())
      out.push_back({q.getColumn(0).getInt64(), q.getColumn(1).getString(),
                     q.getColumn(2).getString(), q.getColumn(3).getString(),
                     q.getColumn(4).getString(), q.getColumn(5).getString(),
                     q.getColumn(6).getInt(), q.getColumn(7).getString()});
    return out;
  });
}

}  // namespace granlab::daemon
