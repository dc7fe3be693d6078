#include "store/job_rows.hpp"

#include <cmath>
#include <limits>

#include <SQLiteCpp/Column.h>

namespace granlab::daemon::rows {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Estimate read_estimate(SQLite::Statement& q, int col) {
  Estimate e;
  e.count = q.getColumn(col + 2).getInt();
  e.value = q.getColumn(col).isNull() ? 0 : q.getColumn(col).getDouble();
  e.sigma = q.getColumn(col + 1).isNull() ? kNaN : q.getColumn(col + 1).getDouble();
  return e;
}

}  // namespace

JobRecord read_job(SQLite::Statement& q) {
  JobRecord j;
  j.id = q.getColumn(0).getInt64();
  j.kind = enum_from_stored<JobKind>(q.getColumn(1).getText(), "jobs.kind");
  j.state = enum_from_stored<JobState>(q.getColumn(2).getText(), "jobs.state");
  j.request = q.getColumn(3).getString();
  j.error = q.getColumn(4).getString();
  j.created = q.getColumn(5).getString();
  j.updated = q.getColumn(6).getString();
  j.owner = q.getColumn(7).getString();
  return j;
}

RunRecord read_run(SQLite::Statement& q) {
  RunRecord r;
  r.id = q.getColumn(0).getInt64();
  r.job_id = q.getColumn(1).getInt64();
  r.amplitude = q.getColumn(2).getDouble();
  r.frequency = q.getColumn(3).getDouble();
  r.purpose = enum_from_stored<RunPurpose>(q.getColumn(4).getText(), "runs.purpose");
  r.state = enum_from_stored<JobState>(q.getColumn(5).getText(), "runs.state");
  r.error = q.getColumn(6).getString();
  r.scene = q.getColumn(7).getString();
  r.scene_hash = q.getColumn(8).getString();
  r.engine_version = q.getColumn(9).getInt();
  if (!q.getColumn(10).isNull()) r.cached_from = q.getColumn(10).getInt64();
  r.e_kin = read_estimate(q, 11);
  r.t_gran = read_estimate(q, 14);
  r.steps = q.getColumn(17).getInt64();
  r.planned_steps = q.getColumn(18).getDouble();
  r.cpu_seconds = q.getColumn(19).getDouble();
  r.wall_seconds = q.getColumn(20).getDouble();
  if (!q.getColumn(21).isNull()) r.summary = nlohmann::json::parse(q.getColumn(21).getString());
  r.created = q.getColumn(22).getString();
  r.started = q.getColumn(23).getString();
  r.finished = q.getColumn(24).getString();
  if (!q.getColumn(25).isNull()) r.started_seconds = double(q.getColumn(25).getInt64()) / 1e3;
  if (!q.getColumn(26).isNull()) r.finished_seconds = double(q.getColumn(26).getInt64()) / 1e3;
  r.chained = q.getColumn(27).getInt() != 0;
  r.resolution = q.getColumn(28).getString();
  r.samples_pruned = q.getColumn(29).getString();
  return r;
}

void bind_estimate(SQLite::Statement& q, int col, const Estimate& e) {
  if (e.count > 0)
    q.bind(col, e.value);
  else
    q.bind(col);
  if (e.count > 0 && std::isfinite(e.sigma))
    q.bind(col + 1, e.sigma);
  else
    q.bind(col + 1);
  q.bind(col + 2, e.count);
}

}  // namespace granlab::daemon::rows
