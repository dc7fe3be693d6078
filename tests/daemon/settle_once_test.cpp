// The daemon settles a layer once per settle key: a sweep's runs share one stored layer and
// drive exactly as runs that each settle in a fresh database; a stored layer that does not
// decode is settled again and replaced; a database from before the table keeps its jobs.
#include <gtest/gtest.h>

#include <cstring>

#include <SQLiteCpp/Database.h>

#include "daemon_test_support.hpp"
#include "engine/engine_version.hpp"
#include "jobs/job_service.hpp"
#include "pool/run_pool.hpp"
#include "spool/run_spool.hpp"
#include "store/schema.hpp"
#include "store/settled_layer_store.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

// The small scene with a transient cycle, so that a run has all three phases.
json scene_at(double f) {
  json s = test::small_scene(f);
  s["run"]["transient_cycles"] = 1;
  return s;
}

struct Daemon {
  test::TempDatabase tmp;
  Database db{tmp.path()};
  JobStore jobs{db};
  SeriesStore series{db};
  SettledLayerStore layers{db};
  JobService service;
  explicit Daemon(int workers) : service(jobs, series, pool_executor(workers)) { service.start(); }

  std::vector<RunRecord> finished_runs(const json& body) {
    const JobRecord job = service.submit(body);
    EXPECT_TRUE(test::eventually([&] { return is_terminal(jobs.job(job.id)->state); }, 120));
    EXPECT_EQ(jobs.job(job.id)->state, JobState::succeeded) << jobs.job(job.id)->error;
    return jobs.runs(job.id);
  }
  SeriesTable samples(std::int64_t run_id) { return series.read({run_id, series_columns(), 1}); }
};

std::vector<double> frequencies() {
  return {2.0, 2.5, 3.0};
}

TEST(SettleOnce, ASweepSettlesOnceAndDrivesAsFreshRuns) {
  Daemon d(2);
  const auto runs = d.finished_runs({{"kind", "sweep"},
                                     {"scene", scene_at(2.0)},
                                     {"amplitudes", {0.03}},
                                     {"frequencies", frequencies()}});
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(d.layers.count(), 1);
  int settled = 0, reused = 0;
  std::int64_t layer_steps = 0;
  std::string key;
  for (const RunRecord& r : runs) {
    const json& s = r.summary;
    ASSERT_TRUE(s.is_object()) << r.id;
    if (key.empty()) key = s["settle_key"];
    EXPECT_EQ(s["settle_key"], key);  // one key for the three frequencies
    if (s["settle_reused"].get<bool>()) {
      ++reused;
      EXPECT_EQ(s["settle_steps"], 0);
      EXPECT_EQ(s["phases"]["settle"]["steps"], 0);
      EXPECT_GT(s["reused_settle_steps"].get<std::int64_t>(), 0);
    } else {
      ++settled;
      layer_steps = s["settle_steps"];
      EXPECT_EQ(s["phases"]["settle"]["steps"], layer_steps);
    }
  }
  EXPECT_EQ(settled, 1);
  EXPECT_EQ(reused, 2);
  for (const RunRecord& r : runs)
    if (r.summary["settle_reused"].get<bool>()) {
      EXPECT_EQ(r.summary["reused_settle_steps"], layer_steps);
    }

  // Each frequency on its own, in a database of its own: it settles itself, and its series
  // is the sweep's run's, bit for bit.
  for (const RunRecord& r : runs) {
    Daemon fresh(1);
    const auto own = fresh.finished_runs({{"kind", "run"}, {"scene", scene_at(r.frequency)}});
    ASSERT_EQ(own.size(), 1u);
    EXPECT_FALSE(own[0].summary["settle_reused"].get<bool>());
    const SeriesTable a = d.samples(r.id), b = fresh.samples(own[0].id);
    ASSERT_GT(a.rows.size(), 100u);
    EXPECT_EQ(a.columns, b.columns);
    EXPECT_TRUE(a.rows == b.rows) << "f = " << r.frequency << " Hz: the series differ";
    EXPECT_EQ(r.summary["e_kin"], own[0].summary["e_kin"]);
    EXPECT_EQ(r.summary["t_gran"], own[0].summary["t_gran"]);
    EXPECT_EQ(r.summary["cycles"], own[0].summary["cycles"]);
  }
}

TEST(SettleOnce, AStoredLayerThatDoesNotDecodeIsSettledAgainAndReplaced) {
  Daemon d(1);
  const auto first = d.finished_runs({{"kind", "run"}, {"scene", scene_at(2.0)}});
  const std::string key = first.at(0).summary["settle_key"];
  ASSERT_TRUE(d.layers.find(key, kEngineVersion).layer);
  d.db.write([&](Connection& c) {
    c.db().exec("UPDATE settled_layers SET state = x'0001020304'");  // 5 bytes for 60 grains
  });
  const SettledLayerLookup broken = d.layers.find(key, kEngineVersion);
  EXPECT_FALSE(broken.layer);
  EXPECT_NE(broken.defect.find("5 bytes for 60 grains"), std::string::npos) << broken.defect;

  const auto second = d.finished_runs({{"kind", "run"}, {"scene", scene_at(2.5)}});
  EXPECT_FALSE(second.at(0).summary["settle_reused"].get<bool>());
  EXPECT_EQ(second.at(0).summary["settle_steps"], first.at(0).summary["settle_steps"]);
  const SettledLayerLookup replaced = d.layers.find(key, kEngineVersion);
  ASSERT_TRUE(replaced.layer);
  EXPECT_EQ(replaced.layer->grains.size(), 60u);
  EXPECT_EQ(d.layers.count(), 1);

  const auto third = d.finished_runs({{"kind", "run"}, {"scene", scene_at(3.0)}});
  EXPECT_TRUE(third.at(0).summary["settle_reused"].get<bool>());
}

TEST(SettledLayerStore, GrainsRoundTripAsExactDoubles) {
  std::vector<GrainInit> grains = {{0.1, 0.2, 3e-4, -1e-300, 5e-324, -0.0},
                                   {1.0 / 3.0, 2.0 / 7.0, 2.8e-4, 0.5, -0.25, 123.456}};
  const auto blob = encode_grains(grains);
  EXPECT_EQ(blob.size(), 2 * 6 * 8u);
  const auto back = decode_grains(blob, 2);
  ASSERT_TRUE(back);
  for (std::size_t i = 0; i < grains.size(); ++i)
    EXPECT_EQ(std::memcmp(&(*back)[i], &grains[i], sizeof(GrainInit)), 0) << i;
  EXPECT_FALSE(decode_grains(blob, 3));
  EXPECT_FALSE(decode_grains({blob.begin(), blob.end() - 1}, 2));
}

// A spring scene's layer keeps its springs through the store and the Slurm spool's JSON, bit
// for bit; a layer without springs is stored as NULL and read back without them.
TEST(SettledLayerStore, SpringsRoundTripThroughTheStoreAndTheSpool) {
  SettledLayer layer;
  layer.key = "k";
  layer.grains = {{0.1, 0.2, 3e-4, 0, 0, 0}, {0.3, 0.2, 3e-4, 0, 0, 0}};
  layer.springs.pair_keys = {contact_key(0, 1)};
  layer.springs.pair_force = {-1e-300};
  layer.springs.bottom_keys = {contact_key(0, 719), contact_key(1, 3)};
  layer.springs.bottom_force = {1.0 / 3.0, -0.0};
  const auto blob = encode_springs(layer.springs);
  const auto back = decode_springs(blob);
  ASSERT_TRUE(back);
  EXPECT_EQ(encode_springs(*back), blob);  // every bit, -0 and subnormals included
  EXPECT_FALSE(decode_springs({blob.begin(), blob.end() - 1}));
  EXPECT_FALSE(decode_springs({}));

  test::TempDatabase tmp;
  Database db(tmp.path());
  SettledLayerStore store(db);
  store.put(layer, 7);
  const auto found = store.find("k", 7);
  ASSERT_TRUE(found.layer) << found.defect;
  EXPECT_EQ(encode_springs(found.layer->springs), blob);
  SettledLayer bare = layer;
  bare.key = "bare";
  bare.springs = {};
  store.put(bare, 7);
  const auto plain = store.find("bare", 7);
  ASSERT_TRUE(plain.layer);
  EXPECT_TRUE(plain.layer->springs.empty());

  const SettledLayer spooled =
      spool::settled_layer_from_json(json::parse(spool::settled_layer_json(layer).dump()));
  EXPECT_EQ(encode_springs(spooled.springs), blob);
  EXPECT_FALSE(spool::settled_layer_json(bare).contains("springs"));
}

// A spring sweep settles once too, and its runs from the stored layer (with its springs) drive
// as the run that settled it: the second sweep of the same scenes is served from the store.
TEST(SettleOnce, ASpringSweepSettlesOnceAndReusesItsSprings) {
  Daemon d(1);
  json scene = scene_at(2.0);
  scene["friction"] = {{"model", "spring"}};
  const auto runs = d.finished_runs(
      {{"kind", "sweep"}, {"scene", scene}, {"amplitudes", {0.03}}, {"frequencies", {2.0, 2.5}}});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(d.layers.count(), 1);
  int reused = 0;
  for (const auto& r : runs) reused += r.summary["settle_reused"].get<bool>();
  EXPECT_EQ(reused, 1);
  const auto found =
      d.layers.find(runs[0].summary["settle_key"].get<std::string>(), kEngineVersion);
  ASSERT_TRUE(found.layer);
  EXPECT_GT(found.layer->springs.size(), 30u);
  // A fresh database settles at 2.5 Hz itself: the same samples as the reused run's.
  Daemon fresh(1);
  json at25 = scene;
  at25["drive"]["frequency"] = 2.5;
  const auto alone = fresh.finished_runs({{"kind", "run"}, {"scene", at25}});
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_FALSE(alone[0].summary["settle_reused"].get<bool>());
  const auto& reused_run = runs[0].summary["settle_reused"].get<bool>() ? runs[0] : runs[1];
  const SeriesTable a = d.samples(reused_run.id), b = fresh.samples(alone[0].id);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 10u);
  for (std::size_t k = 0; k < a.rows.size(); ++k) ASSERT_EQ(a.rows[k], b.rows[k]) << "sample " << k;
}

// A database written before settled layers existed (schema 1) gains the table and keeps
// every job it had.
TEST(Schema, AVersionOneDatabaseGainsSettledLayersAndKeepsItsJobs) {
  test::TempDatabase tmp;
  std::int64_t job_id = 0;
  {
    Database db(tmp.path());
    JobStore jobs(db);
    job_id = jobs.create_job(JobKind::run, {{"kind", "run"}}, {}).id;
  }
  {
    SQLite::Database raw(tmp.path(), SQLite::OPEN_READWRITE);
    raw.exec("DROP TABLE settled_layers");
    raw.exec("DROP TABLE run_checkpoints");  // schema 3
    raw.exec("DROP TABLE run_final_states");  // schema 4
    raw.exec("ALTER TABLE runs DROP COLUMN chained");
    raw.exec("DROP TABLE slurm_runs");  // schema 5
    raw.exec("DROP TABLE run_frames");  // schema 6
    raw.exec("ALTER TABLE runs DROP COLUMN started_ms");  // schema 8
    raw.exec("ALTER TABLE runs DROP COLUMN finished_ms");
    raw.exec("ALTER TABLE runs DROP COLUMN resolution");  // schema 9
    raw.exec("ALTER TABLE runs DROP COLUMN samples_pruned");  // schema 10
    raw.exec("DROP INDEX jobs_by_owner");                     // schema 11
    raw.exec("ALTER TABLE jobs DROP COLUMN owner");
    raw.exec("DROP TABLE audit_log");  // schema 12
    raw.exec("UPDATE schema_version SET version = 1");
  }
  Database db(tmp.path());
  SQLite::Database raw(tmp.path(), SQLite::OPEN_READONLY);
  EXPECT_EQ(schema_version(raw), schema_version_latest());
  EXPECT_GE(schema_version_latest(), 2);
  EXPECT_TRUE(raw.tableExists("settled_layers"));
  JobStore jobs(db);
  ASSERT_TRUE(jobs.job(job_id));
  EXPECT_EQ(SettledLayerStore(db).count(), 0);
}

}  // namespace
}  // namespace granlab::daemon
