// Checkpointed runs in the daemon (store/checkpoint_store.hpp): a run interrupted by a stop or
// a crash continues from its last checkpoint, and its stored series and result are bit for bit
// those of a run that was never interrupted. A crash is the database as it was at one moment
// of the run (an online backup: every committed transaction up to then, nothing after). A
// checkpoint of another engine version or scene, or one whose samples are missing, is refused:
// the run starts again from its first step, and still ends with the same series. A run whose store
// fails (a read-only database, injected at every write) waits, the API refuses new work and
// says why, and once writes succeed the run goes on from its checkpoint: no restart.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include <SQLiteCpp/Database.h>

#include "daemon_test_support.hpp"
#include "engine/engine_version.hpp"
#include "http/api_handler.hpp"
#include "jobs/job_service.hpp"
#include "pool/run_pool.hpp"
#include "store/checkpoint_store.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

// Four cycles at 5 Hz: a second or two of engine time, several 0.1 s checkpoints.
json long_scene(const char* integrator = "verlet") {
  json s = test::small_scene(5.0);
  s["run"] = {{"transient_cycles", 1}, {"measured_cycles", 3}};
  s["integrator"] = {{"kind", integrator}};
  return s;
}

struct Daemon {
  explicit Daemon(const std::string& path, double checkpoint_seconds = 0.1)
      : db(path), jobs(db), series(db), service(jobs, series, pool_executor(1)) {
    service.set_checkpoint_interval(checkpoint_seconds);
    service.start();
  }
  bool ended(std::int64_t job) { return is_terminal(jobs.job(job)->state); }
  Database db;
  JobStore jobs;
  SeriesStore series;
  JobService service;
};

struct Finished {
  RunRecord run;
  SeriesTable series;
};

Finished finished(Daemon& d, std::int64_t job) {
  EXPECT_TRUE(test::eventually([&] { return d.ended(job); }, 120));
  Finished f;
  f.run = d.jobs.runs(job).at(0);
  f.series = d.series.read({f.run.id, series_columns(), 1});
  return f;
}

Finished uninterrupted(const json& scene) {
  test::TempDatabase tmp;
  Daemon d(tmp.path(), 0);
  const auto job = d.service.submit({{"kind", "run"}, {"scene", scene}}).id;
  return finished(d, job);
}

void expect_same(const Finished& a, const Finished& b) {
  ASSERT_EQ(a.run.state, RunState::succeeded);
  ASSERT_EQ(b.run.state, RunState::succeeded) << b.run.error;
  ASSERT_EQ(a.series.rows.size(), b.series.rows.size());
  ASSERT_GT(a.series.rows.size(), 100u);
  for (std::size_t k = 0; k < a.series.rows.size(); ++k)
    ASSERT_EQ(std::memcmp(a.series.rows[k].data(), b.series.rows[k].data(),
                          a.series.rows[k].size() * sizeof(double)),
              0)
        << "sample " << k;
  for (auto [x, y] : {std::pair{a.run.e_kin.value, b.run.e_kin.value},
                      {a.run.e_kin.sigma, b.run.e_kin.sigma},
                      {a.run.t_gran.value, b.run.t_gran.value},
                      {a.run.t_gran.sigma, b.run.t_gran.sigma}})
    EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << x << " vs " << y;
  // (The runs' steps differ by the settling where one started from a stored settled layer.)
  EXPECT_EQ(a.run.summary["drive_steps"], b.run.summary["drive_steps"]);
}

// The job's running run has a checkpoint with its time shown (GET /v1/jobs/{id}).
bool has_checkpoint(Daemon& d, std::int64_t job) {
  const json j = d.service.job_json(*d.jobs.job(job));
  return !j["running"].empty() && j["running"][0]["last_checkpoint"].is_object() &&
         j["running"][0]["last_checkpoint"]["time"].is_string();
}

TEST(RunCheckpoint, AStoppedDaemonsRunResumesFromItsLastCheckpointBitForBit) {
  for (const char* integrator : {"verlet", "gear5"}) {
    const Finished straight = uninterrupted(long_scene(integrator));
    test::TempDatabase tmp;
    std::int64_t job = 0, run = 0;
    {
      Daemon d(tmp.path());
      job = d.service.submit({{"kind", "run"}, {"scene", long_scene(integrator)}}).id;
      run = d.jobs.runs(job).at(0).id;
      ASSERT_TRUE(test::eventually([&] { return has_checkpoint(d, job); }, 60));
      d.service.shutdown();  // one last checkpoint, the run back to queued
      EXPECT_EQ(d.jobs.run(run)->state, RunState::queued);
      const auto stored = CheckpointStore(d.db).find(run);
      ASSERT_TRUE(stored);
      EXPECT_EQ(stored->engine_version, kEngineVersion);
      EXPECT_GT(stored->step, 0);
      EXPECT_EQ(d.series.count(run), stored->samples) << "the checkpoint has every sample";
    }
    Daemon again(tmp.path());
    const Finished resumed = finished(again, job);
    expect_same(straight, resumed);
    EXPECT_TRUE(resumed.run.summary.contains("resumed_at_step")) << integrator;
    EXPECT_FALSE(CheckpointStore(again.db).find(run)) << "an ended run keeps no checkpoint";
  }
}

// The database at a moment of the run: every transaction committed up to then, as after a
// kill -9 or a power cut.
void crash_copy(const std::string& from, const std::string& to) {
  SQLite::Database live(from, SQLite::OPEN_READONLY);
  live.backup(to.c_str(), SQLite::Database::Save);
}

TEST(RunCheckpoint, AfterACrashTheRunContinuesFromTheCheckpointTheDatabaseHad) {
  const Finished straight = uninterrupted(long_scene());
  test::TempDatabase running, crashed;
  std::int64_t job = 0, run = 0;
  StoredCheckpoint at_crash;
  {
    Daemon d(running.path());
    job = d.service.submit({{"kind", "run"}, {"scene", long_scene()}}).id;
    run = d.jobs.runs(job).at(0).id;
    ASSERT_TRUE(test::eventually([&] { return has_checkpoint(d, job); }, 60));
    crash_copy(running.path(), crashed.path());
  }
  {
    Database db(crashed.path());
    const auto stored = CheckpointStore(db).find(run);
    ASSERT_TRUE(stored);
    at_crash = *stored;
  }
  Daemon after(crashed.path());
  const Finished resumed = finished(after, job);
  expect_same(straight, resumed);
  EXPECT_EQ(resumed.run.summary["resumed_at_step"], at_crash.step);
}

TEST(RunCheckpoint, ACheckpointOfAnotherEngineOrWithoutItsSamplesIsRefusedAndTheRunStartsAgain) {
  const Finished straight = uninterrupted(long_scene());
  for (const char* damage : {"engine", "samples", "scene"}) {
    test::TempDatabase tmp;
    std::int64_t job = 0, run = 0;
    {
      Daemon d(tmp.path());
      job = d.service.submit({{"kind", "run"}, {"scene", long_scene()}}).id;
      run = d.jobs.runs(job).at(0).id;
      ASSERT_TRUE(test::eventually([&] { return has_checkpoint(d, job); }, 60));
      d.service.shutdown();
    }
    {
      Database db(tmp.path());
      auto stored = CheckpointStore(db).find(run);
      ASSERT_TRUE(stored);
      DriveCheckpoint c = decode_checkpoint(stored->bytes);
      db.write([&](Connection& conn) {
        if (std::string(damage) != "samples") {
          // "engine": as an older granlabd would have written it, its bytes say another
          // version (refused as it is read); "scene": of another scene (refused by the engine).
          if (std::string(damage) == "engine")
            c.engine_version = kEngineVersion - 1;
          else
            c.settle_key = std::string(64, '0');
          std::string bytes = encode_checkpoint(c);
          auto& q = conn.prepared("UPDATE run_checkpoints SET state = ? WHERE run_id = ?");
          q.bind(1, bytes.data(), int(bytes.size()));
          q.bind(2, run);
          q.exec();
        } else {
          conn.db().exec("DELETE FROM samples WHERE id = (SELECT max(id) FROM samples)");
        }
      });
    }
    Daemon again(tmp.path());
    const Finished restarted = finished(again, job);
    expect_same(straight, restarted);
    EXPECT_FALSE(restarted.run.summary.contains("resumed_at_step")) << damage;
    // The job's events say why its run started over: another engine version never continues
    // a run of this one.
    std::string said;
    for (const JobEvent& e : again.jobs.events(job)) said += e.message + "\n";
    EXPECT_NE(said.find("checkpoint"), std::string::npos) << said;
    EXPECT_NE(said.find("starts again from its first step"), std::string::npos) << said;
    if (std::string(damage) == "engine")
      EXPECT_NE(said.find("engine version " + std::to_string(kEngineVersion - 1)),
                std::string::npos)
          << said;
  }
}

TEST(RunCheckpoint, ARunWhoseStoreTurnsReadOnlyWaitsAndGoesOnWhenWritesSucceedAgain) {
  const Finished straight = uninterrupted(long_scene());
  test::TempDatabase tmp;
  Daemon d(tmp.path());
  ApiHandler api(d.service, d.jobs, d.series, d.db, {"test", tmp.path(), ""});
  const auto call = [&](const std::string& method, const std::string& target,
                        const json& body = nullptr) {
    HttpRequest r;
    r.method = method;
    r.target = target;
    if (!body.is_null()) r.body = body.dump();
    return api.handle(r);
  };
  const auto job = d.service.submit({{"kind", "run"}, {"scene", long_scene()}}).id;
  const auto run = d.jobs.runs(job).at(0).id;
  ASSERT_TRUE(test::eventually([&] { return has_checkpoint(d, job); }, 60));
  // What SQLite says when the file or its file system became read-only.
  d.db.set_fault_hook([](const char* point) {
    if (std::string(point) == "write:begin")
      throw SQLite::Exception("attempt to write a readonly database", SQLITE_READONLY);
  });
  ASSERT_TRUE(test::eventually([&] { return d.service.parked_runs() == 1; }, 60));
  const HttpResponse health = call("GET", "/v1/health");
  EXPECT_EQ(health.status, 503);
  const json h = json::parse(health.body);
  EXPECT_EQ(h["storage"], "degraded");
  EXPECT_EQ(h["storage_error"], "attempt to write a readonly database");
  EXPECT_EQ(h["runs_waiting_for_storage"], 1);
  const HttpResponse refused =
      call("POST", "/v1/jobs", {{"kind", "run"}, {"scene", test::small_scene()}});
  EXPECT_EQ(refused.status, 503);
  EXPECT_EQ(refused.content_type, "application/problem+json");
  EXPECT_NE(refused.body.find("readonly database"), std::string::npos) << refused.body;
  ASSERT_FALSE(refused.headers.empty());
  EXPECT_EQ(refused.headers.back().first, "Retry-After");
  EXPECT_EQ(call("POST", "/v1/jobs/1/cancel").status, 503);
  EXPECT_EQ(call("GET", "/v1/jobs/1").status, 200) << "what is stored stays readable";
  EXPECT_EQ(d.jobs.jobs({}).size(), 1u);
  EXPECT_EQ(d.jobs.run(run)->state, RunState::running) << "not failed: it waits";

  d.db.set_fault_hook({});  // writable again
  const Finished resumed = finished(d, job);
  expect_same(straight, resumed);
  EXPECT_TRUE(resumed.run.summary.contains("resumed_at_step"));
  const json after = json::parse(call("GET", "/v1/health").body);
  EXPECT_EQ(after["storage"], "ok");
  EXPECT_EQ(after["ready"], true);
  EXPECT_EQ(call("POST", "/v1/jobs", {{"kind", "run"}, {"scene", test::small_scene()}}).status,
            202);
}

}  // namespace
}  // namespace granlab::daemon
