// Backup and restore (store/database_backup.hpp, POST /v1/admin/backup, granlabd --restore):
// a backup taken while a sweep is running and storing samples and checkpoints passes
// integrity_check, holds every sample and result the database had at that moment unchanged,
// and a daemon restored from it finishes the sweep, the run that was in flight continuing
// from its checkpoint, with the series an uninterrupted daemon stored, bit for bit. A restore
// never overwrites a database, and the backup needs the token.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include <SQLiteCpp/Database.h>

#include "daemon_test_support.hpp"
#include "http/api_handler.hpp"
#include "jobs/job_service.hpp"
#include "pool/run_pool.hpp"
#include "store/checkpoint_store.hpp"
#include "store/database_backup.hpp"
#include "store/schema.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct BackupDaemon {
  explicit BackupDaemon(const std::string& path, const std::string& token = "")
      : db(path),
        jobs(db),
        series(db),
        service(jobs, series, pool_executor(1)),
        api(service, jobs, series, db, {"test", path, token}) {
    service.set_checkpoint_interval(0.1);
    service.start();
  }
  bool ended(std::int64_t job) { return is_terminal(jobs.job(job)->state); }
  Database db;
  JobStore jobs;
  SeriesStore series;
  JobService service;
  ApiHandler api;
};

HttpResponse admin_post(ApiHandler& api, const std::string& target, const std::string& token = "") {
  HttpRequest r;
  r.method = "POST";
  r.target = target;
  if (!token.empty()) r.authorization = "Bearer " + token;
  return api.handle(r);
}

// Every sample row by id (run * 2^32 + index), as its stored bytes.
std::map<std::int64_t, std::string> sample_rows(const std::string& path) {
  SQLite::Database db(path, SQLite::OPEN_READONLY);
  SQLite::Statement q(db, "SELECT * FROM samples ORDER BY id");
  std::map<std::int64_t, std::string> rows;
  while (q.executeStep()) {
    std::string row;
    for (int c = 1; c < q.getColumnCount(); ++c) row += q.getColumn(c).getString() + "|";
    rows[q.getColumn(0).getInt64()] = row;
  }
  return rows;
}

std::map<std::int64_t, std::string> result_rows(const std::string& path) {
  SQLite::Database db(path, SQLite::OPEN_READONLY);
  SQLite::Statement q(db, "SELECT job_id, result FROM results");
  std::map<std::int64_t, std::string> rows;
  while (q.executeStep()) rows[q.getColumn(0).getInt64()] = q.getColumn(1).getString();
  return rows;
}

json sweep_request() {
  json scene = test::small_scene(5.0);
  scene["run"] = {{"transient_cycles", 1}, {"measured_cycles", 3}};
  return {{"kind", "sweep"},
          {"scene", scene},
          {"amplitudes", {0.03}},
          {"frequencies", {4.0, 5.0, 6.0}}};
}

TEST(BackupRestore, ABackupMidSweepRestoresAndTheSweepEndsAsIfUninterrupted) {
  test::TempDatabase live_file, restored_file;
  const std::string backup = live_file.path() + ".test-backup.sqlite";
  std::int64_t done_job = 0, sweep = 0;
  std::map<std::int64_t, std::string> samples_at_backup, results_at_backup;
  std::vector<RunRecord> live_runs;
  std::map<std::int64_t, SeriesTable> live_series;
  {
    BackupDaemon live(live_file.path());
    done_job = live.service.submit({{"kind", "run"}, {"scene", test::small_scene()}}).id;
    ASSERT_TRUE(test::eventually([&] { return live.ended(done_job); }, 120));
    sweep = live.service.submit(sweep_request()).id;
    // In flight: a run with a checkpoint stored, samples being written.
    ASSERT_TRUE(test::eventually(
        [&] {
          for (const auto& r : live.jobs.runs(sweep))
            if (r.state == RunState::running && CheckpointStore(live.db).find(r.id)) return true;
          return false;
        },
        120));
    const HttpResponse res = admin_post(live.api, "/v1/admin/backup");
    ASSERT_EQ(res.status, 200) << res.body;
    EXPECT_EQ(res.content_type, "application/vnd.sqlite3");
    ASSERT_FALSE(res.body_file.empty());
    fs::rename(res.body_file, backup);  // as the server would stream it and remove its name
    EXPECT_FALSE(live.ended(sweep)) << "the backup was taken while the sweep ran";
    ASSERT_TRUE(test::eventually([&] { return live.ended(sweep); }, 240));
    live_runs = live.jobs.runs(sweep);
    for (const auto& r : live_runs)
      live_series[r.id] = live.series.read({r.id, series_columns(), 1});
  }
  // The backup: whole, this schema, and every row it holds as the live database kept it.
  EXPECT_EQ(check_backup(backup), schema_version_latest());
  samples_at_backup = sample_rows(backup);
  results_at_backup = result_rows(backup);
  EXPECT_GT(samples_at_backup.size(), 100u);
  ASSERT_EQ(results_at_backup.count(done_job), 1u);
  const auto samples_now = sample_rows(live_file.path());
  const auto results_now = result_rows(live_file.path());
  for (const auto& [id, row] : samples_at_backup) {
    const auto it = samples_now.find(id);
    ASSERT_TRUE(it != samples_now.end()) << "sample " << id;
    ASSERT_EQ(it->second, row) << "sample " << id;
  }
  EXPECT_EQ(results_at_backup.at(done_job), results_now.at(done_job));

  // Restored into a fresh daemon: the sweep goes on and ends with the live daemon's series.
  fs::remove(restored_file.path());
  EXPECT_THROW(restore_database(backup, live_file.path()), std::runtime_error)
      << "a restore never overwrites a database";
  restore_database(backup, restored_file.path());
  BackupDaemon again(restored_file.path());
  ASSERT_TRUE(test::eventually([&] { return again.ended(sweep); }, 240));
  EXPECT_EQ(again.jobs.job(sweep)->state, JobState::succeeded);
  const auto runs = again.jobs.runs(sweep);
  ASSERT_EQ(runs.size(), live_runs.size());
  int resumed = 0;
  for (const auto& r : runs) {
    ASSERT_EQ(r.state, RunState::succeeded) << r.error;
    if (r.summary.contains("resumed_at_step")) ++resumed;
    const SeriesTable s = again.series.read({r.id, series_columns(), 1});
    const SeriesTable& want = live_series.at(r.id);
    ASSERT_EQ(s.rows.size(), want.rows.size()) << "run " << r.id;
    for (std::size_t k = 0; k < s.rows.size(); ++k)
      ASSERT_EQ(
          std::memcmp(s.rows[k].data(), want.rows[k].data(), s.rows[k].size() * sizeof(double)), 0)
          << "run " << r.id << " sample " << k;
  }
  EXPECT_EQ(resumed, 1) << "the run in flight at the backup continued from its checkpoint";
  fs::remove(backup);
}

TEST(BackupRestore, TheBackupNeedsTheTokenAndABadFileIsNotRestored) {
  test::TempDatabase file, target;
  BackupDaemon d(file.path(), "s3cret");
  EXPECT_EQ(admin_post(d.api, "/v1/admin/backup").status, 401);
  const HttpResponse ok = admin_post(d.api, "/v1/admin/backup", "s3cret");
  ASSERT_EQ(ok.status, 200) << ok.body;
  fs::remove(ok.body_file);
  const std::string junk = file.path() + ".junk";
  { std::ofstream(junk) << "not a database"; }
  fs::remove(target.path());
  try {
    restore_database(junk, target.path());
    ADD_FAILURE() << "a file that is no database was restored";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(junk), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(target.path()));
  fs::remove(junk);
}

}  // namespace
}  // namespace granlab::daemon
