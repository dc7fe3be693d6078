// The daemon's enums are spelled by one table each: every value round-trips, and a bad name
// is refused with the field, the value and the table's list, from the API and from the store.
#include <gtest/gtest.h>

#include <SQLiteCpp/Database.h>

#include "daemon_test_support.hpp"
#include "http/api_handler.hpp"
#include "store_stack.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

template <NamedEnum E>
void expect_round_trip() {
  for (const auto& [value, name] : EnumNames<E>::table) {
    EXPECT_STREQ(to_string(value), name);
    ASSERT_TRUE(enum_from_name<E>(name).has_value()) << name;
    EXPECT_EQ(*enum_from_name<E>(name), value) << name;
    EXPECT_NE(enum_choices<E>().find(std::string("\"") + name + "\""), std::string::npos);
  }
  EXPECT_FALSE(enum_from_name<E>("").has_value());
  EXPECT_FALSE(enum_from_name<E>("Queued ").has_value());
}

TEST(JobEnumNames, EveryValueRoundTrips) {
  expect_round_trip<JobKind>();
  expect_round_trip<JobState>();
  expect_round_trip<RunPurpose>();
  EXPECT_STREQ(to_string(JobState::cancelled), "cancelled");
  EXPECT_STREQ(to_string(JobKind::fc_search), "fc_search");
  EXPECT_STREQ(to_string(RunPurpose::exponent), "exponent");
  EXPECT_EQ(enum_choices<JobKind>(), R"(one of "run", "sweep", "fc_search")");
}

TEST(JobEnumNames, BadNamesAreRefusedWithFieldValueAndList) {
  test::StoreStack store;
  JobService service{store.jobs, store.series, pool_executor(1)};
  ApiHandler api{service, store.jobs, store.series, store.db, {"test", store.tmp.path(), ""}};

  HttpRequest post{"POST", "/v1/jobs", "application/json", "",
                   json{{"kind", "scan"}, {"scene", test::small_scene()}}.dump()};
  auto r = api.handle(post);
  ASSERT_EQ(r.status, 422) << r.body;
  auto e = json::parse(r.body)["errors"].at(0);
  EXPECT_EQ(e["path"], "kind");
  EXPECT_NE(e["value"].get<std::string>().find("scan"), std::string::npos) << e;
  EXPECT_EQ(e["allowed"], enum_choices<JobKind>());

  r = api.handle({"GET", "/v1/jobs?state=sleeping", "", "", ""});
  ASSERT_EQ(r.status, 400) << r.body;
  e = json::parse(r.body)["errors"].at(0);
  EXPECT_EQ(e["path"], "state");
  EXPECT_EQ(e["value"], "\"sleeping\"");
  EXPECT_EQ(e["allowed"], enum_choices<JobState>());
}

TEST(JobEnumNames, AStoredNameOutsideTheTableIsAnErrorNotADefault) {
  test::TempDatabase tmp;
  Database db{tmp.path()};
  JobStore jobs{db};
  const JobRecord job = jobs.create_job(JobKind::run, json::object(), {});
  {
    // job_events.state has no CHECK constraint: a row written by hand can hold anything.
    SQLite::Database raw(tmp.path(), SQLite::OPEN_READWRITE);
    raw.exec("UPDATE job_events SET state = 'asleep'");
  }
  try {
    jobs.events(job.id);
    FAIL() << "an unknown stored state was read";
  } catch (const std::runtime_error& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("job_events.state"), std::string::npos) << what;
    EXPECT_NE(what.find("asleep"), std::string::npos) << what;
    EXPECT_NE(what.find(enum_choices<JobState>()), std::string::npos) << what;
  }
}

// The released schema spells the names in its CHECK constraints: the tables must agree with it.
TEST(JobEnumNames, TheSchemaAcceptsEveryNameInTheTables) {
  test::TempDatabase tmp;
  { Database db{tmp.path()}; }
  SQLite::Database raw(tmp.path(), SQLite::OPEN_READWRITE);
  for (const auto& [kind, kind_name] : EnumNames<JobKind>::table)
    for (const auto& [state, state_name] : EnumNames<JobState>::table)
      raw.exec(std::string("INSERT INTO jobs (kind, state, request, created, updated) VALUES ('") +
               kind_name + "', '" + state_name + "', '{}', '', '')");
  const auto job_id = raw.getLastInsertRowid();
  for (const auto& [purpose, purpose_name] : EnumNames<RunPurpose>::table)
    for (const auto& [state, state_name] : EnumNames<JobState>::table)
      raw.exec(
          "INSERT INTO runs (job_id, amplitude, frequency, purpose, state, scene, scene_hash, "
          "engine_version, planned_steps, created) VALUES (" +
          std::to_string(job_id) + ", 0.03, 2, '" + purpose_name + "', '" + state_name +
          "', '{}', 'h', 1, 1, '')");
  EXPECT_THROW(raw.exec("INSERT INTO jobs (kind, state, request, created, updated) VALUES "
                        "('run', 'asleep', '{}', '', '')"),
               SQLite::Exception);
}

}  // namespace
}  // namespace granlab::daemon
