// The store's invariants: every state change has its event; a result and its final state
// commit together; a failed transaction leaves nothing behind; restarts requeue.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include <SQLiteCpp/Database.h>

#include "daemon_test_support.hpp"
#include "jobs/job_analysis.hpp"
#include "store/job_store.hpp"
#include "store/schema.hpp"
#include "store/series_store.hpp"
#include "store/utc_time.hpp"

namespace granlab::daemon {
namespace {

NewRun new_run(double f) {
  return test::planned_run(f);
}

// Invariant: a job's state is the state of its newest event, and results exist exactly for
// jobs that ended with one.
void expect_consistent(JobStore& store, Database& db) {
  for (const auto& j : store.jobs({})) {
    const auto events = store.events(j.id);
    ASSERT_FALSE(events.empty()) << "job " << j.id;
    EXPECT_EQ(events.back().state, j.state) << "job " << j.id;
    if (j.state == JobState::succeeded) {
      EXPECT_TRUE(store.result(j.id)) << "job " << j.id;
    }
  }
  (void)db;
}

TEST(JobStore, CreateStartFinishWritesOneEventPerChange) {
  test::TempDatabase tmp;
  Database db(tmp.path());
  JobStore store(db);
  const JobRecord job =
      store.create_job(JobKind::sweep, {{"kind", "sweep"}}, {new_run(1), new_run(2)});
  auto runs = store.runs(job.id);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(store.job(job.id)->state, JobState::queued);
  store.start_run(runs[0].id);
  EXPECT_EQ(store.job(job.id)->state, JobState::running);
  store.start_run(runs[1].id);  // the job is already running: no second "running" event
  RunOutcome o;
  o.e_kin = {1e-9, 1e-10, 3};
  o.t_gran = {2e-10, 0, 1};
  o.steps = 500;
  o.cycles = {{0, 10, 1e-9, 2e-10}, {1, 10, 1.1e-9, 2.1e-10}};
  store.finish_run(runs[0].id, o);
  store.finish_run(runs[1].id, o);
  store.finish_job(job.id, JobState::succeeded, "", nlohmann::json{{"answer", 42}});
  const auto events = store.events(job.id);
  // queued, running (first run started), one per run ended, succeeded.
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0].state, JobState::queued);
  EXPECT_EQ(events[1].state, JobState::running);
  EXPECT_EQ(events[2].message.substr(0, 6), "run " + std::to_string(runs[0].id) + " ");
  EXPECT_NE(events[2].message.find("succeeded: T_gran = "), std::string::npos) << events[2].message;
  EXPECT_EQ(events[4].state, JobState::succeeded);
  EXPECT_EQ((*store.result(job.id))["answer"], 42);
  const auto r0 = *store.run(runs[0].id);
  EXPECT_EQ(r0.state, RunState::succeeded);
  EXPECT_DOUBLE_EQ(r0.e_kin.value, 1e-9);
  EXPECT_DOUBLE_EQ(r0.e_kin.sigma, 1e-10);
  EXPECT_EQ(r0.e_kin.count, 3);
  EXPECT_EQ(r0.steps, 500);
  const RunTotals t = store.run_totals(job.id);
  EXPECT_EQ(t.runs, 2);
  EXPECT_EQ(t.ended, 2);
  EXPECT_EQ(t.steps_ended, 1000);
  expect_consistent(store, db);
}

TEST(JobStore, FailedTransactionsLeaveNothingHalfWritten) {
  test::TempDatabase tmp;
  Database db(tmp.path());
  JobStore store(db);
  const JobRecord kept = store.create_job(JobKind::run, {{"kind", "run"}}, {new_run(1)});
  // A fault after the job row is written: neither the job nor its runs may remain.
  db.set_fault_hook([](const char* p) {
    if (std::string(p) == "create_job:inserted") throw std::runtime_error("injected");
  });
  EXPECT_THROW(store.create_job(JobKind::run, {{"kind", "run"}}, {new_run(2)}), std::runtime_error);
  EXPECT_EQ(store.jobs({}).size(), 1u);
  // A fault between writing the result and the state: the job stays as it was, no result.
  db.set_fault_hook([](const char* p) {
    if (std::string(p) == "finish_job:result_written") throw std::runtime_error("injected");
  });
  EXPECT_THROW(store.finish_job(kept.id, JobState::succeeded, "", nlohmann::json{{"x", 1}}),
               std::runtime_error);
  EXPECT_EQ(store.job(kept.id)->state, JobState::queued);
  EXPECT_FALSE(store.result(kept.id));
  // A fault after the run's row is updated: its cycle averages must not appear either.
  const auto run = store.runs(kept.id)[0];
  store.start_run(run.id);
  db.set_fault_hook([](const char* p) {
    if (std::string(p) == "finish_run:updated") throw std::runtime_error("injected");
  });
  RunOutcome o;
  o.cycles = {{0, 5, 1, 1}};
  EXPECT_THROW(store.finish_run(run.id, o), std::runtime_error);
  EXPECT_EQ(store.run(run.id)->state, RunState::running);
  db.set_fault_hook({});
  // Nothing stored before the faults was lost, and the store still works.
  store.finish_run(run.id, o);
  store.finish_job(kept.id, JobState::succeeded, "", nlohmann::json{{"x", 2}});
  EXPECT_EQ((*store.result(kept.id))["x"], 2);
  expect_consistent(store, db);
}

TEST(JobStore, RestartRequeuesRunningRunsAndJobs) {
  test::TempDatabase tmp;
  std::int64_t job_id = 0, run_id = 0;
  {
    Database db(tmp.path());
    JobStore store(db);
    job_id = store.create_job(JobKind::run, {{"kind", "run"}}, {new_run(1)}).id;
    run_id = store.runs(job_id)[0].id;
    store.start_run(run_id);
    SeriesStore series(db);
    series.append(run_id, 0, std::vector<Sample>{{1, 0.1, 0, 1, 1, 0, 0, 0, 0, 3}});
  }  // the "process" ends with the run running
  Database db(tmp.path());
  JobStore store(db);
  EXPECT_EQ(store.requeue_interrupted(), 1);
  EXPECT_EQ(store.job(job_id)->state, JobState::queued);
  EXPECT_EQ(store.run(run_id)->state, RunState::queued);
  EXPECT_EQ(store.events(job_id).back().message, "requeued: granlabd restarted while it ran");
  // The restarted run starts from scratch: the interrupted attempt's samples are dropped.
  store.start_run(run_id);
  SeriesStore series(db);
  EXPECT_EQ(series.count(run_id), 0);
  expect_consistent(store, db);
}

TEST(JobStore, CancelEndsQueuedAndRunningRunsOnce) {
  test::TempDatabase tmp;
  Database db(tmp.path());
  JobStore store(db);
  const auto id =
      store.create_job(JobKind::sweep, {{"kind", "sweep"}}, {new_run(1), new_run(2)}).id;
  store.start_run(store.runs(id)[0].id);
  EXPECT_TRUE(store.cancel_job(id, "cancelled by request"));
  EXPECT_FALSE(store.cancel_job(id, "again"));
  for (const auto& r : store.runs(id)) EXPECT_EQ(r.state, RunState::cancelled);
  EXPECT_EQ(store.job(id)->state, JobState::cancelled);
  expect_consistent(store, db);
}

TEST(JobStore, CacheFindsOnlySucceededOriginalRuns) {
  test::TempDatabase tmp;
  Database db(tmp.path());
  JobStore store(db);
  const auto id = store.create_job(JobKind::run, {{"kind", "run"}}, {new_run(1)}).id;
  const auto run = store.runs(id)[0];
  EXPECT_FALSE(store.cached_run(run.scene_hash, run.engine_version));
  store.start_run(run.id);
  RunOutcome o;
  o.e_kin = {3, 0.1, 4};
  store.finish_run(run.id, o);
  const auto hit = store.cached_run(run.scene_hash, run.engine_version);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->id, run.id);
  EXPECT_FALSE(store.cached_run(run.scene_hash, run.engine_version + 1));
  const auto id2 = store.create_job(JobKind::run, {{"kind", "run"}}, {new_run(1)}).id;
  const auto copy = store.runs(id2)[0];
  ASSERT_TRUE(store.reuse_run(copy.id, *hit));
  const auto reused = *store.run(copy.id);
  EXPECT_EQ(reused.cached_from, run.id);
  EXPECT_DOUBLE_EQ(reused.e_kin.value, 3);
  EXPECT_EQ(store.cached_run(run.scene_hash, run.engine_version)->id, run.id);
}

// The cost's wall time comes from SQLite's reading of the stored texts, not a parser of ours.
TEST(JobStore, RunTimesOfAnOlderSchemaAreFilledOnceByItsMigration) {
  test::TempDatabase tmp;
  std::vector<RunRecord> runs;
  {
    Database db(tmp.path());
    JobStore store(db);
    const JobRecord job = store.create_job(JobKind::sweep, nlohmann::json::object(),
                                           {new_run(1.0), new_run(2.0), new_run(3.0)});
    runs = store.runs(job.id);
    EXPECT_TRUE(std::isnan(runs[0].started_seconds));  // not started: no time
  }
  {
    // As schema 7 wrote them: the texts alone.
    SQLite::Database raw(tmp.path(), SQLite::OPEN_READWRITE);
    raw.exec(
        "UPDATE runs SET started = '2026-12-14T19:02:03.123Z', "
        "finished = '2026-12-14T19:03:04.623Z' WHERE id = " +
        std::to_string(runs[0].id));
    raw.exec(
        "UPDATE runs SET started = '2026-12-14T19:02:59.999Z', "
        "finished = '2026-12-14T19:05:00.000Z' WHERE id = " +
        std::to_string(runs[1].id));
    raw.exec("ALTER TABLE runs DROP COLUMN started_ms");
    raw.exec("ALTER TABLE runs DROP COLUMN finished_ms");
    raw.exec("ALTER TABLE runs DROP COLUMN resolution");  // schema 9's
    raw.exec("ALTER TABLE runs DROP COLUMN samples_pruned");  // schema 10's
    raw.exec("DROP INDEX jobs_by_owner");                     // schema 11's
    raw.exec("ALTER TABLE jobs DROP COLUMN owner");
    raw.exec("DROP TABLE audit_log");  // schema 12
    raw.exec("UPDATE schema_version SET version = 7");
  }
  Database db(tmp.path());  // migrates to the latest schema
  JobStore store(db);
  const JobRecord job = *store.job(runs[0].job_id);
  const auto read = store.runs(job.id);
  // date -u -d 2026-12-14T19:02:03Z +%s = 1797274923
  EXPECT_NEAR(read[0].started_seconds, 1797274923.123, 1e-6);
  EXPECT_NEAR(read[0].finished_seconds - read[0].started_seconds, 61.5, 1e-6);
  EXPECT_NEAR(read[1].started_seconds, 1797274979.999, 1e-6);
  EXPECT_TRUE(std::isnan(read[2].finished_seconds));
  // First start to last finish: 19:02:03.123 to 19:05:00.000.
  EXPECT_NEAR(job_cost(read, 60)["wall_seconds"].get<double>(), 176.877, 1e-6);

  ASSERT_TRUE(store.start_run(read[2].id));
  RunOutcome done;
  store.finish_run(read[2].id, done);
  const auto now = store.run(read[2].id);
  const double clock =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(now->finished_seconds, clock, 5.0);
  EXPECT_GE(now->finished_seconds, now->started_seconds);
}

// Schema 9 keeps a run's resolution (resolved_scene.hpp); an earlier run has none ('{}'), and
// every row of it stays.
TEST(JobStore, RunsOfSchema8KeepEveryRowAndHaveAnEmptyResolution) {
  test::TempDatabase tmp;
  std::int64_t job_id = 0;
  {
    Database db(tmp.path());
    JobStore store(db);
    NewRun resolved = new_run(2.0);
    resolved.resolution = R"({"steps_per_contact":25.0})";
    job_id =
        store.create_job(JobKind::sweep, nlohmann::json::object(), {new_run(1.0), resolved}).id;
    EXPECT_EQ(store.runs(job_id).at(1).resolution, resolved.resolution);
  }
  {
    SQLite::Database raw(tmp.path(), SQLite::OPEN_READWRITE);
    raw.exec("ALTER TABLE runs DROP COLUMN resolution");
    raw.exec("ALTER TABLE runs DROP COLUMN samples_pruned");  // schema 10's
    raw.exec("DROP INDEX jobs_by_owner");                     // schema 11's
    raw.exec("ALTER TABLE jobs DROP COLUMN owner");
    raw.exec("DROP TABLE audit_log");  // schema 12
    raw.exec("UPDATE schema_version SET version = 8");
  }
  Database db(tmp.path());
  JobStore store(db);
  const auto runs = store.runs(job_id);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].resolution, "{}");
  EXPECT_EQ(runs[1].resolution, "{}");
  EXPECT_EQ(runs[1].frequency, 2.0);
  EXPECT_EQ(runs[1].scene_hash, "hash-2.000000");
}

TEST(UtcTime, OneParserForTheStoredTexts) {
  // date -u -d 2026-12-14T19:02:03Z +%s = 1797274923
  EXPECT_EQ(parse_utc_ms("2026-12-14T19:02:03.123Z"), 1797274923123);
  EXPECT_EQ(parse_utc_ms("1970-01-01T00:00:01Z"), 1000);
  EXPECT_EQ(parse_utc_ms("2024-02-29T00:00:00.000Z"), 1709164800000);  // a leap day
  for (const char* bad :
       {"", "2026-12-14 19:02:03Z", "2026-13-01T00:00:00Z", "2026-02-30T00:00:00Z",
        "2026-12-14T25:00:00Z", "2026-12-14T19:02:03.1Z", "2026-12-14T19:02:03.123",
        "x026-12-14T19:02:03Z", "2026-01-01T-1:00:00Z", "-026-01-01T00:00:00Z"})
    EXPECT_FALSE(parse_utc_ms(bad)) << bad;
  const UtcInstant now = utc_instant_now();
  EXPECT_EQ(parse_utc_ms(now.text), now.ms) << now.text;
  EXPECT_EQ(now.text.size(), 24u);
}

TEST(Schema, NewerDatabaseIsRefusedWithItsVersion) {
  test::TempDatabase tmp;
  { Database db(tmp.path()); }
  {
    SQLite::Database raw(tmp.path(), SQLite::OPEN_READWRITE);
    EXPECT_EQ(schema_version(raw), schema_version_latest());
    raw.exec("UPDATE schema_version SET version = 99");
  }
  try {
    Database db(tmp.path());
    FAIL() << "a newer schema was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 99"), std::string::npos) << e.what();
  }
}

TEST(SeriesStore, AppendsInBatchesAndReadsEveryNth) {
  test::TempDatabase tmp;
  Database db(tmp.path());
  JobStore store(db);
  SeriesStore series(db);
  const auto id = store.create_job(JobKind::run, {{"kind", "run"}}, {new_run(1)}).id;
  const auto run_id = store.runs(id)[0].id;
  {
    StoreSampleSink sink(series, run_id, 7);
    for (int i = 0; i < 50; ++i) {
      Sample s;
      s.step = i * 10;
      s.e_kin = i;
      s.t_gran = 2.0 * i;
      sink.on_sample(s);
    }
    sink.flush();
  }
  EXPECT_EQ(series.count(run_id), 50);
  const SeriesTable t = series.read({run_id, {"t_gran"}, 5});
  ASSERT_EQ(t.columns, (std::vector<std::string>{"step", "t_gran"}));
  ASSERT_EQ(t.rows.size(), 10u);
  EXPECT_DOUBLE_EQ(t.rows[3][0], 150);
  EXPECT_DOUBLE_EQ(t.rows[3][1], 30);
  EXPECT_THROW(series.read({run_id, {"e_kin; DROP TABLE runs"}, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace granlab::daemon
