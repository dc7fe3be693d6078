// One run state end to end: a run's end (RunStatus) goes through the spool's result.json by its
// name and becomes the store's state and error in one place (jobs/run_outcome.hpp), the same
// for the pool's workers and the spool's ingest. A status no version wrote is refused by name.
#include <gtest/gtest.h>

#include <stdexcept>

#include "jobs/run_outcome.hpp"
#include "spool/run_spool.hpp"

namespace granlab::daemon {
namespace {

RunEnd end_with(RunStatus status, const std::string& error) {
  RunEnd e;
  e.status = status;
  e.error = error;
  e.steps = 1234;
  e.cpu_seconds = 1.5;
  e.wall_seconds = 1.75;
  e.summary = {{"drive_steps", 1000}};
  e.cycles = {{0, 10, 1e-9, 2e-10}};
  e.e_kin = {1e-9, 1e-11, 10};
  e.final_state = {GrainInit{0.001, 0.002, 5e-4, 0.1, -0.2, 3.0}};
  return e;
}

TEST(RunOutcome, EveryStatusThroughTheSpoolGivesOneStateAndReason) {
  const struct {
    RunStatus status;
    const char* error;
    RunState state;
    const char* stored_error;
  } cases[] = {
      {RunStatus::completed, "", RunState::succeeded, ""},
      {RunStatus::watchdog, "overlap 0.3 of the radius", RunState::failed,
       "stopped by the watchdog: overlap 0.3 of the radius"},
      {RunStatus::failed, "engine error: no scene.json", RunState::failed,
       "engine error: no scene.json"},
      {RunStatus::cancelled, "", RunState::cancelled, ""},
  };
  for (const auto& c : cases) {
    const spool::SpoolResult written{end_with(c.status, c.error), 42};
    const spool::SpoolResult read = spool::spool_result_from_json(
        nlohmann::json::parse(spool::spool_result_json(written).dump()));
    EXPECT_EQ(read.end.status, c.status) << to_string(c.status);
    EXPECT_EQ(read.samples, 42);
    for (bool chained : {false, true}) {
      const RunOutcome out = outcome_of(read.end, chained);
      EXPECT_EQ(out.state, c.state) << to_string(c.status);
      EXPECT_EQ(out.error, c.stored_error);
      EXPECT_EQ(out.steps, 1234);
      EXPECT_EQ(out.wall_seconds, 1.75);
      EXPECT_EQ(out.summary["drive_steps"], 1000);
      ASSERT_EQ(out.cycles.size(), 1u);
      EXPECT_EQ(out.e_kin.value, 1e-9);
      EXPECT_EQ(out.final_state.size(), chained ? 1u : 0u) << "kept for a chain's next run only";
    }
  }
}

TEST(RunOutcome, AStatusNoVersionWroteIsRefusedByName) {
  nlohmann::json j = spool::spool_result_json({end_with(RunStatus::completed, ""), 1});
  j["status"] = "succeeded";  // the store's word, not the engine's
  try {
    spool::spool_result_from_json(j);
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("result.json status"), std::string::npos) << what;
    EXPECT_NE(what.find("\"succeeded\""), std::string::npos) << what;
    EXPECT_NE(what.find("\"stopped_by_watchdog\""), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace granlab::daemon
