// The store's reads: each on a pooled reader connection, which WAL lets run beside the writer.
#include <limits>

#include "store/job_rows.hpp"
#include "store/job_store.hpp"
#include "store/settled_layer_store.hpp"

namespace granlab::daemon {

using rows::kJobColumns;
using rows::kRunColumns;
using rows::read_job;
using rows::read_run;

std::optional<JobRecord> JobStore::job(std::int64_t id) {
  return db_.read([&](Connection& c) -> std::optional<JobRecord> {
    auto& q = c.prepared(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
    q.bind(1, id);
    if (!q.executeStep()) return std::nullopt;
    return read_job(q);
  });
}

std::vector<JobRecord> JobStore::jobs(const JobFilter& f) {
  return db_.read([&](Connection& c) {
    std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id < ?";
    if (f.state) sql += " AND state = ?";
    if (f.owner) sql += " AND owner = ?";
    sql += " ORDER BY id DESC LIMIT ?";
    auto& q = c.prepared(sql);
    int k = 1;
    q.bind(k++, f.before_id > 0 ? f.before_id : std::numeric_limits<std::int64_t>::max());
    if (f.state) q.bind(k++, to_string(*f.state));
    if (f.owner) q.bind(k++, *f.owner);
    q.bind(k, f.limit);
    std::vector<JobRecord> out;
    while (q.executeStep()) out.push_back(read_job(q));
    return out;
  });
}

std::vector<JobRecord> JobStore::unfinished_jobs() {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE state IN " +
                         rows::sql_open() + " ORDER BY id");
    std::vector<JobRecord> out;
    while (q.executeStep()) out.push_back(read_job(q));
    return out;
  });
}

std::optional<RunRecord> JobStore::run(std::int64_t id) {
  return db_.read([&](Connection& c) -> std::optional<RunRecord> {
    auto& q = c.prepared(std::string("SELECT ") + kRunColumns + " FROM runs WHERE id = ?");
    q.bind(1, id);
    if (!q.executeStep()) return std::nullopt;
    return read_run(q);
  });
}

std::vector<RunRecord> JobStore::runs(std::int64_t job_id) {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared(std::string("SELECT ") + kRunColumns +
                         " FROM runs WHERE job_id = ? ORDER BY id");
    q.bind(1, job_id);
    std::vector<RunRecord> out;
    while (q.executeStep()) out.push_back(read_run(q));
    return out;
  });
}

std::optional<RunRecord> JobStore::cached_run(const std::string& hash, int engine_version) {
  return db_.read([&](Connection& c) -> std::optional<RunRecord> {
    auto& q =
        c.prepared(std::string("SELECT ") + kRunColumns +
                   " FROM runs WHERE scene_hash = ? AND engine_version = ? AND state = " +
                   rows::sql(RunState::succeeded) + " AND cached_from IS NULL ORDER BY id LIMIT 1");
    q.bind(1, hash);
    q.bind(2, engine_version);
    if (!q.executeStep()) return std::nullopt;
    return read_run(q);
  });
}

std::optional<RunRecord> JobStore::chain_predecessor(const RunRecord& run) {
  return db_.read([&](Connection& c) -> std::optional<RunRecord> {
    auto& q = c.prepared(std::string("SELECT ") + kRunColumns +
                         " FROM runs WHERE job_id = ? AND amplitude = ? AND chained = 1 AND id < ? "
                         "ORDER BY id DESC LIMIT 1");
    q.bind(1, run.job_id);
    q.bind(2, run.amplitude);
    q.bind(3, run.id);
    if (!q.executeStep()) return std::nullopt;
    RunRecord r = read_run(q);
    q.reset();
    return r;
  });
}

std::optional<std::vector<GrainInit>> JobStore::final_state(const RunRecord& run) {
  return db_.read([&](Connection& c) -> std::optional<std::vector<GrainInit>> {
    auto& q = c.prepared("SELECT grains, state FROM run_final_states WHERE run_id = ?");
    q.bind(1, run.cached_from.value_or(run.id));
    if (!q.executeStep()) return std::nullopt;
    const std::int64_t grains = q.getColumn(0).getInt64();
    const auto state = q.getColumn(1);
    const auto* bytes = static_cast<const unsigned char*>(state.getBlob());
    const std::vector<unsigned char> blob(bytes, bytes + state.getBytes());
    q.reset();
    return decode_grains(blob, grains);
  });
}

RunTotals JobStore::run_totals(std::int64_t job_id) {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared(
        "SELECT count(*), "
        "coalesce(sum(state IN " +
        rows::sql_ended() +
        "), 0), "
        "coalesce(sum(cached_from IS NOT NULL), 0), "
        "coalesce(sum(CASE WHEN state IN " +
        rows::sql_ended() +
        " THEN steps END), 0), "
        "coalesce(sum(CASE WHEN state IN " +
        rows::sql_open() +
        " THEN planned_steps END), 0) "
        "FROM runs WHERE job_id = ?");
    q.bind(1, job_id);
    q.executeStep();
    RunTotals t;
    t.runs = q.getColumn(0).getInt();
    t.ended = q.getColumn(1).getInt();
    t.cached = q.getColumn(2).getInt();
    t.steps_ended = q.getColumn(3).getInt64();
    t.steps_open = q.getColumn(4).getDouble();
    return t;
  });
}

std::vector<JobEvent> JobStore::events(std::int64_t job_id, std::int64_t after_id) {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared(
        "SELECT id, job_id, time, state, message FROM job_events WHERE job_id = ? AND id > ? "
        "ORDER BY id");
    q.bind(1, job_id);
    q.bind(2, after_id);
    std::vector<JobEvent> out;
    while (q.executeStep()) {
      JobEvent e;
      e.id = q.getColumn(0).getInt64();
      e.job_id = q.getColumn(1).getInt64();
      e.time = q.getColumn(2).getString();
      e.state = enum_from_stored<JobState>(q.getColumn(3).getText(), "job_events.state");
      e.message = q.getColumn(4).getString();
      out.push_back(std::move(e));
    }
    return out;
  });
}

std::optional<nlohmann::json> JobStore::result(std::int64_t job_id) {
  return db_.read([&](Connection& c) -> std::optional<nlohmann::json> {
    auto& q = c.prepared("SELECT result FROM results WHERE job_id = ?");
    q.bind(1, job_id);
    if (!q.executeStep()) return std::nullopt;
    return nlohmann::json::parse(q.getColumn(0).getString());
  });
}

namespace {
std::map<std::string, std::int64_t> count_by_state(Connection& c, const std::string& table) {
  auto& q = c.prepared("SELECT state, count(*) FROM " + table + " GROUP BY state");
  std::map<std::string, std::int64_t> out;
  for (const auto& [state, name] : EnumNames<JobState>::table) out[name] = 0;
  while (q.executeStep()) out[q.getColumn(0).getString()] = q.getColumn(1).getInt64();
  return out;
}
}  // namespace

std::map<std::string, std::int64_t> JobStore::count_runs_by_state() {
  return db_.read([&](Connection& c) { return count_by_state(c, "runs"); });
}
std::map<std::string, std::int64_t> JobStore::count_jobs_by_state() {
  return db_.read([&](Connection& c) { return count_by_state(c, "jobs"); });
}

}  // namespace granlab::daemon
