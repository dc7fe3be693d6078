#include "store/job_store.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/engine_version.hpp"
#include "store/checkpoint_store.hpp"
#include "store/job_rows.hpp"
#include "store/series_store.hpp"
#include "store/settled_layer_store.hpp"

namespace granlab::daemon {

using rows::sql;
using rows::sql_open;

namespace {

void add_event(Connection& c, std::int64_t job_id, JobState state, const std::string& message,
               const std::string& time) {
  c.execute("INSERT INTO job_events (job_id, time, state, message) VALUES (?, ?, ?, ?)", job_id,
            time, std::string(to_string(state)), message);
}

void update_job(Connection& c, std::int64_t job_id, JobState state, const std::string& error,
                const std::string& time) {
  auto& q = c.prepared("UPDATE jobs SET state = ?, error = ?, updated = ? WHERE id = ?");
  q.bind(1, to_string(state));
  q.bind(2, error);
  q.bind(3, time);
  q.bind(4, job_id);
  if (q.exec() != 1) throw std::runtime_error("no job " + std::to_string(job_id));
}

std::vector<RunRecord> insert_runs(Connection& c, std::int64_t job_id,
                                   const std::vector<NewRun>& runs, const std::string& now) {
  std::vector<RunRecord> out;
  for (const NewRun& n : runs) {
    auto& q = c.prepared(
        "INSERT INTO runs (job_id, amplitude, frequency, purpose, state, scene, scene_hash, "
        "engine_version, planned_steps, created, chained, resolution) VALUES (?, ?, ?, ?, " +
        sql(RunState::queued) + ", ?, ?, ?, ?, ?, ?, ?)");
    q.bind(1, job_id);
    q.bind(2, n.amplitude);
    q.bind(3, n.frequency);
    q.bind(4, to_string(n.purpose));
    q.bind(5, n.scene);
    q.bind(6, n.scene_hash);
    q.bind(7, kEngineVersion);
    q.bind(8, n.planned_steps);
    q.bind(9, now);
    q.bind(10, n.chained ? 1 : 0);
    q.bind(11, n.resolution);
    q.exec();
    RunRecord r;
    r.id = c.db().getLastInsertRowid();
    r.job_id = job_id;
    r.amplitude = n.amplitude;
    r.frequency = n.frequency;
    r.purpose = n.purpose;
    r.scene = n.scene;
    r.scene_hash = n.scene_hash;
    r.engine_version = kEngineVersion;
    r.planned_steps = n.planned_steps;
    r.created = now;
    r.chained = n.chained;
    r.resolution = n.resolution;
    out.push_back(std::move(r));
  }
  return out;
}

std::optional<JobState> job_state_of(Connection& c, std::int64_t job_id) {
  auto& q = c.prepared("SELECT state FROM jobs WHERE id = ?");
  q.bind(1, job_id);
  if (!q.executeStep()) return std::nullopt;
  return enum_from_stored<JobState>(q.getColumn(0).getText(), "jobs.state");
}

}  // namespace

JobRecord JobStore::create_job(JobKind kind, const nlohmann::json& request,
                               const std::vector<NewRun>& runs, const std::string& owner) {
  JobRecord job = db_.write([&](Connection& c) {
    JobRecord j;
    j.kind = kind;
    j.request = request.dump();
    j.created = j.updated = utc_now();
    j.owner = owner;
    auto& q =
        c.prepared("INSERT INTO jobs (kind, state, request, created, updated, owner) VALUES (?, " +
                   sql(JobState::queued) + ", ?, ?, ?, ?)");
    q.bind(1, to_string(kind));
    q.bind(2, j.request);
    q.bind(3, j.created);
    q.bind(4, j.updated);
    q.bind(5, owner);
    q.exec();
    j.id = c.db().getLastInsertRowid();
    db_.fault_point("create_job:inserted");
    insert_runs(c, j.id, runs, j.created);
    add_event(c, j.id, JobState::queued, "accepted with " + std::to_string(runs.size()) + " runs",
              j.created);
    return j;
  });
  changes_.notify(job.id);
  return job;
}

std::vector<RunRecord> JobStore::add_runs(std::int64_t job_id, const std::vector<NewRun>& runs,
                                          const std::string& why) {
  auto out = db_.write([&](Connection& c) {
    const std::string now = utc_now();
    auto added = insert_runs(c, job_id, runs, now);
    const auto state = job_state_of(c, job_id).value_or(JobState::running);
    add_event(c, job_id, state, why, now);
    return added;
  });
  changes_.notify(job_id);
  return out;
}

bool JobStore::run_is_running(Connection& c, std::int64_t run_id) {
  auto& q = c.prepared("SELECT state = " + sql(RunState::running) + " FROM runs WHERE id = ?");
  q.bind(1, run_id);
  const bool running = q.executeStep() && q.getColumn(0).getInt() != 0;
  q.reset();
  return running;
}

bool JobStore::start_run(std::int64_t run_id, std::int64_t keep_samples) {
  std::int64_t job_id = 0;
  const bool started = db_.write([&](Connection& c) {
    const UtcInstant at = utc_instant_now();
    const std::string& now = at.text;
    auto& q = c.prepared("UPDATE runs SET state = " + sql(RunState::running) +
                         ", started = ?, started_ms = ? WHERE id = ? AND state = " +
                         sql(RunState::queued) + " RETURNING job_id");
    q.bind(1, now);
    q.bind(2, at.ms);
    q.bind(3, run_id);
    if (!q.executeStep()) return false;
    job_id = q.getColumn(0).getInt64();
    while (q.executeStep()) {
    }
    // An interrupted earlier attempt may have left samples: those past its checkpoint (all
    // of them without one) go, and the run emits them again.
    auto& del = c.prepared("DELETE FROM samples WHERE id BETWEEN ? AND ?");
    del.bind(1, sample_id(run_id, keep_samples));
    del.bind(2, sample_id(run_id, kMaxSamplesPerRun - 1));
    del.exec();
    if (keep_samples == 0) {  // from its first step: no frame of an earlier attempt stays
      CheckpointStore::drop(c, run_id);
      auto& frames = c.prepared("DELETE FROM run_frames WHERE run_id = ?");
      frames.bind(1, run_id);
      frames.exec();
    }
    auto& del2 = c.prepared("DELETE FROM cycle_averages WHERE run_id = ?");
    del2.bind(1, run_id);
    del2.exec();
    if (job_state_of(c, job_id) == JobState::queued) {
      update_job(c, job_id, JobState::running, "", now);
      add_event(c, job_id, JobState::running,
                "first run started (run " + std::to_string(run_id) + ")", now);
    }
    return true;
  });
  if (started) changes_.notify(job_id);
  return started;
}

bool JobStore::finish_run(std::int64_t run_id, const RunOutcome& o, bool only_if_running) {
  std::int64_t job_id = 0;
  const bool finished = db_.write([&](Connection& c) {
    auto& q = c.prepared(
        "UPDATE runs SET state = ?, error = ?, e_kin = ?, e_kin_sigma = ?, e_kin_count = ?, "
        "t_gran = ?, t_gran_sigma = ?, t_gran_count = ?, steps = ?, cpu_seconds = ?, "
        "wall_seconds = ?, summary = ?, finished = ?, finished_ms = ? WHERE id = ? " +
        std::string(only_if_running ? "AND state = " + sql(RunState::running) + " " : "") +
        "RETURNING job_id, frequency");
    q.bind(1, to_string(o.state));
    q.bind(2, o.error);
    rows::bind_estimate(q, 3, o.e_kin);
    rows::bind_estimate(q, 6, o.t_gran);
    q.bind(9, o.steps);
    q.bind(10, o.cpu_seconds);
    q.bind(11, o.wall_seconds);
    if (o.summary.is_null())
      q.bind(12);
    else
      q.bind(12, o.summary.dump());
    const UtcInstant now = utc_instant_now();
    q.bind(13, now.text);
    q.bind(14, now.ms);
    q.bind(15, run_id);
    if (!q.executeStep()) {
      if (only_if_running) return false;  // cancelled meanwhile: the cancel stands
      throw std::runtime_error("no run " + std::to_string(run_id));
    }
    job_id = q.getColumn(0).getInt64();
    const double frequency = q.getColumn(1).getDouble();
    while (q.executeStep()) {
    }
    db_.fault_point("finish_run:updated");
    CheckpointStore::drop(c, run_id);  // an ended run never resumes
    if (!o.final_state.empty()) {
      const std::vector<unsigned char> blob = encode_grains(o.final_state);
      auto& fin = c.prepared(
          "INSERT OR REPLACE INTO run_final_states (run_id, grains, state) VALUES (?, ?, ?)");
      fin.bind(1, run_id);
      fin.bind(2, std::int64_t(o.final_state.size()));
      fin.bind(3, blob.data(), int(blob.size()));
      fin.exec();
    }
    // The job's events tell each run's end too: what `granlab watch` shows as it happens.
    std::string what = "run " + std::to_string(run_id) +
                       " (f = " + nlohmann::json(frequency).dump() + " Hz) " + to_string(o.state);
    if (o.state == RunState::succeeded && o.t_gran.count > 0)
      what += ": T_gran = " + nlohmann::json(o.t_gran.value).dump() + " J";
    if (!o.error.empty()) what += ": " + o.error;
    add_event(c, job_id, job_state_of(c, job_id).value_or(JobState::running), what, utc_now());
    for (const CycleMean& m : o.cycles) {
      c.execute(
          "INSERT INTO cycle_averages (run_id, cycle, samples, e_kin, t_gran) VALUES (?, ?, ?, ?, ?)",
          run_id, m.cycle, m.samples, m.e_kin, m.t_gran);
    }
    return true;
  });
  if (finished) changes_.notify(job_id);
  return finished;
}

bool JobStore::reuse_run(std::int64_t run_id, const RunRecord& src) {
  RunOutcome o;
  o.state = RunState::succeeded;
  o.e_kin = src.e_kin;
  o.t_gran = src.t_gran;
  o.summary = src.summary;
  return db_.write([&](Connection& c) {
    const UtcInstant now = utc_instant_now();
    auto& q =
        c.prepared("UPDATE runs SET state = " + sql(RunState::succeeded) +
                   ", cached_from = ?, e_kin = ?, e_kin_sigma = ?, "
                   "e_kin_count = ?, t_gran = ?, t_gran_sigma = ?, t_gran_count = ?, summary = ?, "
                   "started = ?, finished = ?, started_ms = ?, finished_ms = ? WHERE id = ? AND "
                   "state = " +
                   sql(RunState::queued));
    q.bind(1, src.cached_from.value_or(src.id));
    rows::bind_estimate(q, 2, o.e_kin);
    rows::bind_estimate(q, 5, o.t_gran);
    q.bind(8, o.summary.dump());
    q.bind(9, now.text);
    q.bind(10, now.text);
    q.bind(11, now.ms);
    q.bind(12, now.ms);
    q.bind(13, run_id);
    return q.exec() == 1;
  });
}

bool JobStore::requeue_run(std::int64_t run_id, const std::string& why) {
  std::int64_t job_id = 0;
  db_.write([&](Connection& c) {
    auto& q = c.prepared("UPDATE runs SET state = " + sql(RunState::queued) +
                         ", started = '', started_ms = NULL, error = '' WHERE id = ? AND state = " +
                         sql(RunState::running) + " RETURNING job_id");
    q.bind(1, run_id);
    if (!q.executeStep()) return;
    job_id = q.getColumn(0).getInt64();
    while (q.executeStep()) {
    }
    const auto state = job_state_of(c, job_id).value_or(JobState::running);
    add_event(c, job_id, state, "run " + std::to_string(run_id) + " requeued: " + why, utc_now());
  });
  if (job_id) changes_.notify(job_id);
  return job_id != 0;
}

void JobStore::set_job_state(std::int64_t job_id, JobState state, const std::string& message) {
  db_.write([&](Connection& c) {
    const std::string now = utc_now();
    update_job(c, job_id, state, "", now);
    add_event(c, job_id, state, message, now);
  });
  changes_.notify(job_id);
}

void JobStore::note(std::int64_t job_id, const std::string& message) {
  const bool written = db_.write([&](Connection& c) {
    const auto state = job_state_of(c, job_id);
    if (state) add_event(c, job_id, *state, message, utc_now());
    return state.has_value();
  });
  if (written) changes_.notify(job_id);
}

void JobStore::finish_job(std::int64_t job_id, JobState state, const std::string& error,
                          const std::optional<nlohmann::json>& result, const std::string& message) {
  db_.write([&](Connection& c) {
    const std::string now = utc_now();
    if (result) {
      c.execute("INSERT OR REPLACE INTO results (job_id, result, created) VALUES (?, ?, ?)", job_id,
                result->dump(), now);
    }
    db_.fault_point("finish_job:result_written");
    update_job(c, job_id, state, error, now);
    add_event(c, job_id, state,
              !message.empty() ? message
              : error.empty()  ? std::string(to_string(state))
                               : error,
              now);
  });
  changes_.notify(job_id);
}

bool JobStore::cancel_job(std::int64_t job_id, const std::string& message) {
  const bool cancelled = db_.write([&](Connection& c) {
    const auto state = job_state_of(c, job_id);
    if (!state || is_terminal(*state)) return false;
    const UtcInstant at = utc_instant_now();
    const std::string& now = at.text;
    c.execute("UPDATE runs SET state = " + sql(RunState::cancelled) +
                  ", finished = ?, finished_ms = ? WHERE job_id = ? AND state IN " + sql_open(),
              now, at.ms, job_id);
    auto& drop = c.prepared(
        "DELETE FROM run_checkpoints WHERE run_id IN (SELECT id FROM runs WHERE job_id = ?)");
    drop.bind(1, job_id);
    drop.exec();
    update_job(c, job_id, JobState::cancelled, "", now);
    add_event(c, job_id, JobState::cancelled, message, now);
    return true;
  });
  if (cancelled) changes_.notify(job_id);
  return cancelled;
}

int JobStore::requeue_interrupted(bool keep_slurm_runs) {
  std::vector<std::int64_t> ids;
  const int n = db_.write([&](Connection& c) {
    const std::string now = utc_now();
    // Runs on Slurm go on without this process: the executor re-attaches to them. Without
    // it (granlabd now runs its engines itself) they are simulated here again.
    if (!keep_slurm_runs) c.prepared("DELETE FROM slurm_runs").exec();
    auto& runs =
        c.prepared("UPDATE runs SET state = " + sql(RunState::queued) +
                   ", started = '', started_ms = NULL WHERE state = " + sql(RunState::running) +
                   " AND id NOT IN (SELECT run_id FROM slurm_runs)");
    const int requeued = runs.exec();
    auto& find = c.prepared(
        "SELECT id FROM jobs WHERE state = " + sql(JobState::running) +
        " AND id NOT IN (SELECT r.job_id FROM runs r JOIN slurm_runs s ON s.run_id = r.id)"
        " ORDER BY id");
    while (find.executeStep()) ids.push_back(find.getColumn(0).getInt64());
    for (const auto id : ids) {
      update_job(c, id, JobState::queued, "", now);
      add_event(c, id, JobState::queued, "requeued: granlabd restarted while it ran", now);
    }
    return requeued;
  });
  for (const auto id : ids) changes_.notify(id);
  return n;
}

}  // namespace granlab::daemon
