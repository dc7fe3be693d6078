// The job service reads a job's stored request once per job and process, however many
// decisions the job takes: kept from submit(), or parsed at the first decision after a restart.
#include <gtest/gtest.h>

#include "daemon_test_support.hpp"
#include "jobs/job_service.hpp"
#include "pool/run_pool.hpp"
#include "store_stack.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

// A run that fails at once: its scene is not JSON.
NewRun failing_run(double f) {
  NewRun n = test::planned_run(f, "not-a-scene-", "not a scene", 1);
  n.purpose = RunPurpose::search;
  return n;
}

TEST(JobService, StoredRequestIsParsedOncePerJob) {
  test::StoreStack store;
  JobStore& jobs = store.jobs;
  SeriesStore& series = store.series;
  // An f_c search a previous granlabd accepted and stopped in: six runs that fail at once.
  // The first decision adds two (the ends of the range, 20/3 and 90 Hz: quick runs), the
  // second finds max_runs reached and ends the job.
  const JobRequest req = parse_job_request({{"kind", "fc_search"},
                                            {"scene", test::small_scene()},
                                            {"amplitude", 0.03},
                                            {"max_runs", 8},
                                            {"exponent_points", 0}});
  const JobRecord resumed = jobs.create_job(JobKind::fc_search, to_json(req),
                                            {failing_run(20), failing_run(22), failing_run(24),
                                             failing_run(26), failing_run(28), failing_run(30)});

  JobService service{jobs, series, pool_executor(2)};
  service.start();
  ASSERT_TRUE(test::eventually([&] { return is_terminal(jobs.job(resumed.id)->state); }, 120));
  const ServiceCounters after_resume = service.counters();
  EXPECT_EQ(after_resume.job_decisions, 2);  // planned more runs once, then ended
  EXPECT_EQ(jobs.runs(resumed.id).size(), 8u);
  EXPECT_EQ(after_resume.request_parses, 1);

  // A job submitted to this process keeps the request submit() parsed: none read back.
  const JobRecord submitted = service.submit({{"kind", "run"}, {"scene", test::small_scene()}});
  ASSERT_TRUE(test::eventually([&] { return is_terminal(jobs.job(submitted.id)->state); }));
  EXPECT_EQ(jobs.job(submitted.id)->state, JobState::succeeded);
  EXPECT_GT(service.counters().job_decisions, after_resume.job_decisions);
  EXPECT_EQ(service.counters().request_parses, 1);
}

// A run's scene is resolved once, when it is planned ("auto" calibrated into a number kept
// with the run), and the executor runs that resolution: given another number, the run takes
// that one, not a calibration of its own.
TEST(JobService, ARunExecutesTheResolutionPlannedWithIt) {
  test::StoreStack store;
  JobStore& jobs = store.jobs;
  SeriesStore& series = store.series;
  const JobRequest req = parse_job_request({{"kind", "sweep"},
                                            {"scene", test::small_scene()},
                                            {"amplitudes", {0.03}},
                                            {"frequencies", {2.0, 2.5}}});
  ASSERT_EQ(req.runs.size(), 2u);
  const double calibrated = json::parse(req.runs[0].resolution).at("steps_per_contact");
  EXPECT_GE(calibrated, 20.0);
  NewRun other = req.runs[1];
  other.resolution = json{{"steps_per_contact", calibrated + 7.0}}.dump();
  const JobRecord job = jobs.create_job(JobKind::sweep, to_json(req), {req.runs[0], other});
  JobService service{jobs, series, pool_executor(2)};
  service.start();
  ASSERT_TRUE(test::eventually([&] { return is_terminal(jobs.job(job.id)->state); }, 120));
  const auto runs = jobs.runs(job.id);
  ASSERT_EQ(runs.at(0).state, RunState::succeeded) << runs[0].error;
  ASSERT_EQ(runs.at(1).state, RunState::succeeded) << runs[1].error;
  EXPECT_NEAR(runs[0].summary["steps_per_contact"].get<double>(), calibrated, 1e-9 * calibrated);
  EXPECT_NEAR(runs[1].summary["steps_per_contact"].get<double>(), calibrated + 7.0,
              1e-9 * calibrated);
}

// A sweep with one failing point ends failed, with a result for the points it has and the
// failed one listed under `missing` with its error.
TEST(JobService, ASweepsFailedPointIsListedAsMissingWithItsError) {
  test::StoreStack store;
  JobStore& jobs = store.jobs;
  SeriesStore& series = store.series;
  const JobRequest req = parse_job_request({{"kind", "sweep"},
                                            {"scene", test::small_scene()},
                                            {"amplitudes", {0.03}},
                                            {"frequencies", {2.0, 2.5}}});
  const JobRecord job =
      jobs.create_job(JobKind::sweep, to_json(req),
                      {plan_run(req, 0.03, 2.0, RunPurpose::point), failing_run(2.5)});
  JobService service{jobs, series, pool_executor(2)};
  service.start();
  ASSERT_TRUE(test::eventually([&] { return is_terminal(jobs.job(job.id)->state); }, 120));
  EXPECT_EQ(jobs.job(job.id)->state, JobState::failed);
  const auto result = jobs.result(job.id);
  ASSERT_TRUE(result.has_value());
  const json& r = *result;
  ASSERT_EQ(r["missing"].size(), 1u) << r.dump();
  EXPECT_EQ(r["missing"][0]["frequency"], 2.5);
  EXPECT_EQ(r["missing"][0]["state"], "failed");
  EXPECT_NE(r["missing"][0]["error"].get<std::string>().find("engine error"), std::string::npos);
  EXPECT_EQ(r["amplitudes"][0]["points"], 1);
}

// A job whose runs are all stored ends inside its submission, even with every worker busy:
// it neither waits behind the engines nor keeps its parsed request in memory meanwhile.
TEST(JobService, AJobOfStoredRunsEndsAtSubmissionWhileWorkersAreBusy) {
  test::StoreStack store;
  JobStore& jobs = store.jobs;
  SeriesStore& series = store.series;
  JobService service{jobs, series, pool_executor(1)};
  service.start();
  const json run = {{"kind", "run"}, {"scene", test::small_scene()}};
  const JobRecord first = service.submit(run);
  ASSERT_TRUE(test::eventually([&] { return is_terminal(jobs.job(first.id)->state); }, 120));
  ASSERT_EQ(jobs.job(first.id)->state, JobState::succeeded);

  json long_scene = test::small_scene(2.5);
  long_scene["run"]["measured_cycles"] = 1000;  // hours: cancelled below
  const JobRecord busy = service.submit({{"kind", "run"}, {"scene", long_scene}});
  // The worker counts itself busy before it marks the job running: wait for both (a
  // sanitizer build once checked in between).
  ASSERT_TRUE(test::eventually([&] {
    return service.counters().busy_workers == 1 && jobs.job(busy.id)->state == JobState::running;
  }));

  const JobRecord again = service.submit(run);
  EXPECT_EQ(again.state, JobState::succeeded);
  const auto runs = jobs.runs(again.id);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].cached_from, jobs.runs(first.id)[0].id);
  EXPECT_EQ(jobs.job(busy.id)->state, JobState::running);
  EXPECT_EQ(service.counters().queued_runs, 0u);
  service.cancel(busy.id);
}

}  // namespace
}  // namespace granlab::daemon
