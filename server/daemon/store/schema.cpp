#include "store/schema.hpp"

#include <stdexcept>

#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>

namespace granlab::daemon {

namespace {

// Never edit an entry once released: add a new one.
const char* const kMigrations[] = {
    // 1: jobs, their events, runs, series, cycle averages, results.
    R"sql(
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind IN ('run', 'sweep', 'fc_search')),
  state TEXT NOT NULL
    CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  request TEXT NOT NULL,
  error TEXT NOT NULL DEFAULT '',
  created TEXT NOT NULL,
  updated TEXT NOT NULL
);
CREATE INDEX jobs_by_state ON jobs (state, id);

CREATE TABLE job_events (
  id INTEGER PRIMARY KEY,
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  time TEXT NOT NULL,
  state TEXT NOT NULL,
  message TEXT NOT NULL
);
CREATE INDEX job_events_by_job ON job_events (job_id, id);

CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  amplitude REAL NOT NULL,
  frequency REAL NOT NULL,
  purpose TEXT NOT NULL CHECK (purpose IN ('point', 'search', 'exponent')),
  state TEXT NOT NULL
    CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  error TEXT NOT NULL DEFAULT '',
  scene TEXT NOT NULL,
  scene_hash TEXT NOT NULL,
  engine_version INTEGER NOT NULL,
  cached_from INTEGER REFERENCES runs (id),
  e_kin REAL, e_kin_sigma REAL, e_kin_count INTEGER NOT NULL DEFAULT 0,
  t_gran REAL, t_gran_sigma REAL, t_gran_count INTEGER NOT NULL DEFAULT 0,
  steps INTEGER NOT NULL DEFAULT 0,
  planned_steps REAL NOT NULL,
  cpu_seconds REAL NOT NULL DEFAULT 0,
  wall_seconds REAL NOT NULL DEFAULT 0,
  summary TEXT,
  created TEXT NOT NULL,
  started TEXT NOT NULL DEFAULT '',
  finished TEXT NOT NULL DEFAULT ''
);
CREATE INDEX runs_by_job ON runs (job_id, id);
CREATE INDEX runs_by_state ON runs (state, id);
CREATE INDEX runs_by_scene ON runs (scene_hash, engine_version, state);

-- One row per sample, as the engine wrote it: scripts query this table directly. The rowid
-- is run_id * 2^32 + the sample's index in its run, so a run's samples are one contiguous
-- range: appends are SQLite's fast rowid appends and reads are range scans. (No foreign
-- key: checking one per row cost a lookup per sample; runs are never deleted.)
CREATE TABLE samples (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL,
  step INTEGER NOT NULL,
  time REAL NOT NULL,
  cycle INTEGER NOT NULL,
  e_kin REAL NOT NULL,
  t_gran REAL NOT NULL,
  e_rot REAL NOT NULL,
  vx_mean REAL NOT NULL,
  vy_mean REAL NOT NULL,
  y_mean REAL NOT NULL,
  contacts INTEGER NOT NULL
);

CREATE TABLE cycle_averages (
  run_id INTEGER NOT NULL REFERENCES runs (id),
  cycle INTEGER NOT NULL,
  samples INTEGER NOT NULL,
  e_kin REAL NOT NULL,
  t_gran REAL NOT NULL,
  PRIMARY KEY (run_id, cycle)
) WITHOUT ROWID;

CREATE TABLE results (
  job_id INTEGER PRIMARY KEY REFERENCES jobs (id),
  result TEXT NOT NULL,
  created TEXT NOT NULL
);
)sql",
    // 2: settled layers, one per settle key and engine version (settled_layer_store.hpp).
    R"sql(
CREATE TABLE settled_layers (
  id INTEGER PRIMARY KEY,
  settle_key TEXT NOT NULL,
  engine_version INTEGER NOT NULL,
  grains INTEGER NOT NULL,
  state BLOB NOT NULL,
  settle_steps INTEGER NOT NULL,
  settle_cpu_seconds REAL NOT NULL,
  peak_speed REAL NOT NULL,
  start_speed REAL NOT NULL,
  created TEXT NOT NULL,
  UNIQUE (settle_key, engine_version)
);
)sql",
    // 3: the last checkpoint of each running run (checkpoint_store.hpp), stored in one
    // transaction with the samples up to it; dropped when the run ends.
    R"sql(
CREATE TABLE run_checkpoints (
  run_id INTEGER PRIMARY KEY REFERENCES runs (id),
  engine_version INTEGER NOT NULL,
  step INTEGER NOT NULL,
  samples INTEGER NOT NULL,
  state BLOB NOT NULL,
  created TEXT NOT NULL
);
)sql",
    // 4: chained sweeps (each run starts from the previous run's end state): the flag on their
    // runs, and the end state of each such run, in the settled layers' grain encoding.
    R"sql(
ALTER TABLE runs ADD COLUMN chained INTEGER NOT NULL DEFAULT 0;
CREATE TABLE run_final_states (
  run_id INTEGER PRIMARY KEY REFERENCES runs (id),
  grains INTEGER NOT NULL,
  state BLOB NOT NULL
);
)sql",
    // 5: runs sent to Slurm (slurm_run_store.hpp): the identity in the job's name, stored before
    // sbatch is called, and the Slurm job that carries it once sbatch has answered.
    R"sql(
CREATE TABLE slurm_runs (
  run_id INTEGER PRIMARY KEY REFERENCES runs (id),
  uuid TEXT NOT NULL UNIQUE,
  slurm_job_id INTEGER NOT NULL DEFAULT 0,
  attempt INTEGER NOT NULL,
  submitted TEXT NOT NULL,
  spool TEXT NOT NULL
);
)sql",
    // 6: particle frames of runs whose scene asks for them (frame_store.hpp), by drive step:
    // a run resumed from a checkpoint stores the frames after it again over the same rows.
    R"sql(
CREATE TABLE run_frames (
  run_id INTEGER NOT NULL REFERENCES runs (id),
  step INTEGER NOT NULL,
  time REAL NOT NULL,
  cycle INTEGER NOT NULL,
  phase REAL NOT NULL,
  grains INTEGER NOT NULL,
  frame BLOB NOT NULL,
  PRIMARY KEY (run_id, step)
) WITHOUT ROWID;
)sql",
    // 7: a spring scene's settled layer keeps its contacts' tangential springs
    // (settled_layer_store.hpp); NULL for the layers of every other scene.
    R"sql(
ALTER TABLE settled_layers ADD COLUMN springs BLOB;
)sql",
    // 8: a run's start and end as milliseconds since the epoch beside their texts
    // (store/utc_time.hpp), so that no row read parses a time; filled once here from the texts.
    R"sql(
ALTER TABLE runs ADD COLUMN started_ms INTEGER;
ALTER TABLE runs ADD COLUMN finished_ms INTEGER;
UPDATE runs SET started_ms = CAST(round(1000 * (unixepoch(started) +
    (strftime('%f', started) - strftime('%S', started)))) AS INTEGER) WHERE started != '';
UPDATE runs SET finished_ms = CAST(round(1000 * (unixepoch(finished) +
    (strftime('%f', finished) - strftime('%S', finished)))) AS INTEGER) WHERE finished != '';
)sql",
    // 9: a run's resolution (engine/resolved_scene.hpp: the steps per contact "auto" was
    // calibrated to when the run was planned), so that no executor calibrates it again. '{}'
    // for earlier runs: an "auto" one of them is resolved afresh when it runs.
    R"sql(
ALTER TABLE runs ADD COLUMN resolution TEXT NOT NULL DEFAULT '{}';
)sql",
    // 10: when an ended run's samples were pruned (store/sample_pruning.hpp: its results,
    // cycle means, cost and frames stay); '' while they are kept.
    R"sql(
ALTER TABLE runs ADD COLUMN samples_pruned TEXT NOT NULL DEFAULT '';
)sql",
    // 11: who submitted a job (the token file's name; http/access_list.hpp). '' for the jobs of
    // earlier versions and of a server without tokens.
    R"sql(
ALTER TABLE jobs ADD COLUMN owner TEXT NOT NULL DEFAULT '';
CREATE INDEX jobs_by_owner ON jobs (owner, id);
)sql",
    // 12: the audit log (store/audit_log.hpp): who submitted, cancelled, pruned and backed up
    // what, refusals included. Append-only: the triggers refuse every change to a written row.
    R"sql(
CREATE TABLE audit_log (
  id INTEGER PRIMARY KEY,
  time TEXT NOT NULL,
  user TEXT NOT NULL,
  role TEXT NOT NULL,
  action TEXT NOT NULL,
  target TEXT NOT NULL,
  status INTEGER NOT NULL,
  detail TEXT NOT NULL
);
CREATE INDEX audit_by_user ON audit_log (user, id);
CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
BEGIN SELECT RAISE(ABORT, 'the audit log is append-only'); END;
CREATE TRIGGER audit_log_no_delete BEFORE DELETE ON audit_log
BEGIN SELECT RAISE(ABORT, 'the audit log is append-only'); END;
)sql",
};

constexpr int kLatest = int(sizeof kMigrations / sizeof kMigrations[0]);

}  // namespace

int schema_version_latest() {
  return kLatest;
}

int schema_version(SQLite::Database& db) {
  if (!db.tableExists("schema_version")) return 0;
  SQLite::Statement q(db, "SELECT version FROM schema_version");
  return q.executeStep() ? q.getColumn(0).getInt() : 0;
}

void migrate(SQLite::Database& db, const std::string& path) {
  db.exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  const int have = schema_version(db);
  if (have > kLatest)
    throw std::runtime_error("database " + path + " has schema version " + std::to_string(have) +
                             ", newer than this granlabd's " + std::to_string(kLatest) +
                             ": run a newer granlabd, or give another --database");
  for (int v = have; v < kLatest; ++v) {
    SQLite::Transaction tx(db);
    db.exec(kMigrations[v]);
    db.exec("DELETE FROM schema_version");
    SQLite::Statement set(db, "INSERT INTO schema_version (version) VALUES (?)");
    set.bind(1, v + 1);
    set.exec();
    tx.commit();
  }
}

}  // namespace granlab::daemon
