// Databases written by every earlier schema version open, migrate in place and keep every row
// (issue 41). The files in tests/daemon/schema_fixtures/ were written by the granlabd of the
// commit that introduced each version (make_fixtures.sh: jobs of every kind that version took,
// a watchdog failure, a cancel and a run in flight at shutdown). For each: every value of every
// column the old file had is the same after the migration, the integrity check passes, the new
// columns hold their documented defaults, and the store reads every job, run and result.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "daemon_test_support.hpp"
#include "store/audit_log.hpp"
#include "store/checkpoint_store.hpp"
#include "store/job_store.hpp"
#include "store/schema.hpp"
#include "store/utc_time.hpp"

namespace granlab::daemon {
namespace {

namespace fs = std::filesystem;

std::string fixture_path(int version) {
  char name[32];
  std::snprintf(name, sizeof name, "schema-%02d.sqlite", version);
  return std::string(GRANLAB_SCHEMA_FIXTURES) + "/" + name;
}

// Every row of every table as text (SQLite's quote() of each column, so a REAL, a BLOB and a
// NULL compare exactly), sorted; columns as the old file had them.
using TableRows = std::map<std::string, std::vector<std::string>>;
using TableColumns = std::map<std::string, std::vector<std::string>>;

TableColumns columns_of(SQLite::Database& db) {
  TableColumns out;
  SQLite::Statement tables(db,
                           "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE "
                           "'sqlite_%' ORDER BY name");
  while (tables.executeStep()) {
    const std::string t = tables.getColumn(0).getString();
    SQLite::Statement cols(db, "SELECT name FROM pragma_table_info(?)");
    cols.bind(1, t);
    while (cols.executeStep()) out[t].push_back(cols.getColumn(0).getString());
  }
  return out;
}

TableRows rows_of(SQLite::Database& db, const TableColumns& columns) {
  TableRows out;
  for (const auto& [table, cols] : columns) {
    std::string expr;
    for (const auto& c : cols) expr += (expr.empty() ? "" : " || '|' || ") + ("quote(" + c + ")");
    SQLite::Statement q(db, "SELECT " + expr + " FROM " + table);
    auto& rows = out[table];
    while (q.executeStep()) rows.push_back(q.getColumn(0).getString());
    std::sort(rows.begin(), rows.end());
  }
  return out;
}

std::int64_t count(SQLite::Database& db, const std::string& sql) {
  SQLite::Statement q(db, sql);
  q.executeStep();
  return q.getColumn(0).getInt64();
}

TEST(SchemaFixtures, OneExistsForEveryEarlierVersion) {
  for (int v = 1; v < schema_version_latest(); ++v)
    EXPECT_TRUE(fs::exists(fixture_path(v)))
        << fixture_path(v) << " is missing: a new schema version needs the previous one's file "
        << "(tests/daemon/schema_fixtures/make_fixtures.sh " << v << ")";
}

class SchemaFixture : public testing::TestWithParam<int> {};

TEST_P(SchemaFixture, OpensMigratesInPlaceAndKeepsEveryRow) {
  const int version = GetParam();
  if (!fs::exists(fixture_path(version))) GTEST_SKIP() << "no fixture for schema " << version;
  test::TempDatabase tmp;
  fs::copy_file(fixture_path(version), tmp.path());
  TableColumns old_columns;
  TableRows before;
  {
    SQLite::Database raw(tmp.path(), SQLite::OPEN_READONLY);
    ASSERT_EQ(schema_version(raw), version);
    old_columns = columns_of(raw);
    before = rows_of(raw, old_columns);
  }
  // What the fixture holds: the tables of its version have rows.
  ASSERT_GE(before["jobs"].size(), 5u);
  ASSERT_GT(before["samples"].size(), 100u);
  if (version >= 2) EXPECT_FALSE(before["settled_layers"].empty());
  if (version >= 3) EXPECT_FALSE(before["run_checkpoints"].empty());
  if (version >= 4) EXPECT_FALSE(before["run_final_states"].empty());
  if (version >= 6) EXPECT_FALSE(before["run_frames"].empty());

  { Database db(tmp.path()); }  // migrates
  { Database db(tmp.path()); }  // and a second open changes nothing
  SQLite::Database raw(tmp.path(), SQLite::OPEN_READONLY);
  EXPECT_EQ(schema_version(raw), schema_version_latest());
  {
    SQLite::Statement check(raw, "PRAGMA integrity_check");
    ASSERT_TRUE(check.executeStep());
    EXPECT_EQ(check.getColumn(0).getString(), "ok");
  }
  const TableRows after = rows_of(raw, old_columns);
  for (const auto& [table, rows] : before) {
    if (table == "schema_version") continue;  // the one row a migration changes
    EXPECT_EQ(after.at(table).size(), rows.size()) << table;
    EXPECT_TRUE(after.at(table) == rows) << "a value of " << table << " changed";
  }

  // The columns added since hold their documented defaults.
  const auto had = [&](const char* table, const char* column) {
    const auto& c = old_columns[table];
    return std::find(c.begin(), c.end(), column) != c.end();
  };
  if (!had("jobs", "owner"))
    EXPECT_EQ(count(raw, "SELECT count(*) FROM jobs WHERE owner != ''"), 0);
  if (had("jobs", "owner"))
    EXPECT_GT(count(raw, "SELECT count(*) FROM jobs WHERE owner IN ('alice', 'bob')"), 0);
  if (!had("runs", "resolution"))
    EXPECT_EQ(count(raw, "SELECT count(*) FROM runs WHERE resolution != '{}'"), 0);
  if (!had("runs", "samples_pruned"))
    EXPECT_EQ(count(raw, "SELECT count(*) FROM runs WHERE samples_pruned != ''"), 0);
  if (!had("runs", "chained"))
    EXPECT_EQ(count(raw, "SELECT count(*) FROM runs WHERE chained != 0"), 0);
  if (version >= 7)
    EXPECT_GT(count(raw, "SELECT count(*) FROM settled_layers WHERE springs IS NOT NULL"), 0);
  EXPECT_EQ(count(raw, "SELECT count(*) FROM audit_log"), 0);

  Database db(tmp.path());
  JobStore store(db);
  // Milliseconds filled once from the texts of runs older than schema 8, equal to the parser's.
  for (const JobRecord& job : store.jobs({})) {
    ASSERT_TRUE(store.job(job.id));
    for (const RunRecord& run : store.runs(job.id)) {
      if (run.started.empty()) continue;
      EXPECT_NEAR(run.started_seconds, *parse_utc_ms(run.started) / 1e3, 1e-3) << run.id;
    }
    if (job.state == JobState::succeeded) {
      const auto result = store.result(job.id);
      ASSERT_TRUE(result) << "job " << job.id;
      EXPECT_TRUE(result->is_object());
    }
  }
  // The run in flight when its daemon stopped is still to be run, from its checkpoint.
  const auto open = store.unfinished_jobs();
  ASSERT_EQ(open.size(), 1u);
  if (version >= 3) {
    const auto runs = store.runs(open[0].id);
    ASSERT_EQ(runs.size(), 1u);
    const auto cp = CheckpointStore(db).find(runs[0].id);
    ASSERT_TRUE(cp);
    EXPECT_GT(cp->step, 0);
    EXPECT_FALSE(cp->bytes.empty());
  }
}

std::vector<int> earlier_versions() {
  std::vector<int> v;
  for (int i = 1; i < schema_version_latest(); ++i) v.push_back(i);
  return v;
}

INSTANTIATE_TEST_SUITE_P(EveryEarlierVersion, SchemaFixture, testing::ValuesIn(earlier_versions()),
                         [](const testing::TestParamInfo<int>& p) {
                           return "schema" + std::to_string(p.param);
                         });

}  // namespace
}  // namespace granlab::daemon
