// Retention (store/sample_pruning.hpp, POST /v1/admin/prune): the samples of runs that ended
// before the cut go, in short write transactions; those of later and of open runs stay, as do
// every run's results, cycle means and cost; a pruned run's series answers 410 and its body
// says when; the freed pages are given back (the file shrinks); a second prune finds nothing.
#include <gtest/gtest.h>

#include <SQLiteCpp/Database.h>

#include "daemon_test_support.hpp"
#include "http/api_handler.hpp"
#include "jobs/job_service.hpp"
#include "pool/run_pool.hpp"
#include "store/sample_pruning.hpp"
#include "store_stack.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

NewRun planned(double f) {
  return test::planned_run(f, "prune-");
}

std::vector<Sample> samples(int n, double scale) {
  std::vector<Sample> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    out[std::size_t(i)].step = i;
    out[std::size_t(i)].e_kin = scale * (i + 1);
    out[std::size_t(i)].t_gran = 0.5 * scale * (i + 1);
  }
  return out;
}

std::int64_t count(Database& db, const std::string& sql) {
  return db.read([&](Connection& c) { return c.db().execAndGet(sql).getInt64(); });
}

TEST(SamplePruning, OldEndedRunsLoseTheirSamplesAndKeepEverythingElse) {
  test::StoreStack s;
  const JobRecord job =
      s.jobs.create_job(JobKind::sweep, json::object(), {planned(1.0), planned(2.0), planned(3.0)});
  const auto runs = s.jobs.runs(job.id);
  const int n = 30000;  // two steps of 20,000 rows for each old run
  for (const auto& r : runs) {
    ASSERT_TRUE(s.jobs.start_run(r.id));
    s.series.append(r.id, 0, samples(n, r.frequency));
  }
  RunOutcome done;
  done.e_kin = {1e-9, 1e-11, 3};
  done.cycles = {{0, 100, 1e-9, 5e-10}, {1, 100, 2e-9, 6e-10}};
  done.cpu_seconds = 12.5;
  for (std::size_t k = 0; k < 2; ++k) ASSERT_TRUE(s.jobs.finish_run(runs[k].id, done));
  // Run 0 ended a year ago, run 1 a minute ago, run 2 still runs.
  s.db.write([&](Connection& c) {
    c.execute("UPDATE runs SET finished_ms = finished_ms - 31536000000 WHERE id = ?", runs[0].id);
  });
  const std::int64_t pages_before = count(s.db, "PRAGMA page_count");
  PruneOptions o;
  o.finished_before_ms = utc_instant_now().ms - 86400000;  // a day
  const PruneReport rep = prune_samples(s.db, o);
  EXPECT_EQ(rep.runs, 1);
  EXPECT_EQ(rep.samples, n);
  EXPECT_GE(rep.steps, 3);  // two deletes and the mark, then the vacuum's
  EXPECT_LT(rep.longest_step_seconds, 1.0);
  EXPECT_LT(rep.bytes_after, rep.bytes_before);
  EXPECT_LT(count(s.db, "PRAGMA page_count"), pages_before) << "the pages go back";
  EXPECT_EQ(count(s.db, "PRAGMA freelist_count"), 0);
  EXPECT_EQ(s.series.count(runs[0].id), 0);
  EXPECT_EQ(s.series.count(runs[1].id), n);
  EXPECT_EQ(s.series.count(runs[2].id), n);
  const RunRecord pruned = *s.jobs.run(runs[0].id);
  EXPECT_FALSE(pruned.samples_pruned.empty());
  EXPECT_EQ(pruned.e_kin.value, 1e-9);
  EXPECT_EQ(pruned.cpu_seconds, 12.5);
  EXPECT_EQ(count(s.db, "SELECT count(*) FROM cycle_averages WHERE run_id = " +
                            std::to_string(runs[0].id)),
            2);
  EXPECT_TRUE(to_json(pruned)["samples_pruned"].is_string());
  EXPECT_TRUE(to_json(*s.jobs.run(runs[1].id))["samples_pruned"].is_null());
  const PruneReport again = prune_samples(s.db, o);
  EXPECT_EQ(again.runs, 0);
  EXPECT_EQ(again.samples, 0);
}

TEST(SamplePruning, TheApiPrunesForTheTokenAndAPrunedSeriesIsGone) {
  test::StoreStack s;
  JobService service{s.jobs, s.series, pool_executor(1)};
  service.start();
  ApiHandler api(service, s.jobs, s.series, s.db, {"test", s.tmp.path(), "tok"});
  const auto call = [&](const std::string& method, const std::string& target, const json& body,
                        bool token = true) {
    HttpRequest r;
    r.method = method;
    r.target = target;
    if (!body.is_null()) r.body = body.dump();
    if (token) r.authorization = "Bearer tok";
    return api.handle(r);
  };
  const JobRecord job = service.submit({{"kind", "run"}, {"scene", test::small_scene()}});
  ASSERT_TRUE(test::eventually([&] { return is_terminal(s.jobs.job(job.id)->state); }, 120));
  const std::int64_t run = s.jobs.runs(job.id).at(0).id;
  const std::string series = "/v1/runs/" + std::to_string(run) + "/series";
  EXPECT_EQ(call("GET", series, nullptr).status, 200);
  EXPECT_EQ(call("POST", "/v1/admin/prune", {{"samples_older_than_seconds", 0}}, false).status,
            401);
  const HttpResponse bad = call("POST", "/v1/admin/prune", {{"samples_older_than_days", 90}});
  EXPECT_EQ(bad.status, 422);
  EXPECT_NE(bad.body.find("samples_older_than_seconds"), std::string::npos) << bad.body;
  const HttpResponse kept = call("POST", "/v1/admin/prune", {{"samples_older_than_seconds", 3600}});
  ASSERT_EQ(kept.status, 200) << kept.body;
  EXPECT_EQ(json::parse(kept.body)["runs"], 0) << "it ended less than an hour ago";
  const HttpResponse ok = call("POST", "/v1/admin/prune", {{"samples_older_than_seconds", 0}});
  ASSERT_EQ(ok.status, 200) << ok.body;
  EXPECT_EQ(json::parse(ok.body)["runs"], 1);
  const HttpResponse gone = call("GET", series, nullptr);
  EXPECT_EQ(gone.status, 410);
  EXPECT_NE(gone.body.find("pruned"), std::string::npos) << gone.body;
  const json body = json::parse(call("GET", "/v1/runs/" + std::to_string(run), nullptr).body);
  EXPECT_TRUE(body["samples_pruned"].is_string());
  EXPECT_TRUE(body["e_kin"].is_object()) << "its results stay";
  EXPECT_EQ(call("GET", "/v1/jobs/" + std::to_string(job.id) + "/result", nullptr).status, 200);
}

}  // namespace
}  // namespace granlab::daemon
