// The API's two sides agree: what the daemon writes for a job's result and runs (the API
// handler's replies) reads into the client's types (common/api) with the same numbers, and a
// reply without a field the API always sends is refused naming it.
#include <gtest/gtest.h>

#include <stdexcept>

#include "api/job_result.hpp"
#include "api/run_reply.hpp"
#include "daemon_test_support.hpp"
#include "http/api_handler.hpp"
#include "jobs/job_service.hpp"
#include "pool/run_pool.hpp"
#include "store_stack.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

TEST(ApiReply, ASweepsResultAndRunsReadIntoTheClientsTypes) {
  test::StoreStack store;
  JobService service{store.jobs, store.series, pool_executor(2)};
  service.start();
  ApiHandler api(service, store.jobs, store.series, store.db, {"test", "", ""});
  const auto get = [&](const std::string& target) {
    HttpRequest r;
    r.method = "GET";
    r.target = target;
    const HttpResponse out = api.handle(r);
    EXPECT_EQ(out.status, 200) << target << ": " << out.body;
    return json::parse(out.body);
  };
  const JobRecord job = service.submit({{"kind", "sweep"},
                                        {"scene", test::small_scene()},
                                        {"amplitudes", {0.03}},
                                        {"frequencies", {2.0, 2.5, 3.0}}});
  ASSERT_TRUE(test::eventually([&] { return is_terminal(store.jobs.job(job.id)->state); }, 120));
  const std::string base = "/v1/jobs/" + std::to_string(job.id);
  const json result_body = get(base + "/result");
  const api::JobResult result = api::job_result_from_json(result_body);
  EXPECT_EQ(result.job_id, job.id);
  EXPECT_EQ(result.kind, "sweep");
  EXPECT_EQ(result.state, "succeeded");
  EXPECT_EQ(result.cost.runs, 3);
  EXPECT_EQ(result.cost.cpu_seconds, result_body["cost"]["cpu_seconds"].get<double>());
  ASSERT_EQ(result.amplitudes.size(), 1u);
  EXPECT_EQ(result.amplitudes[0].amplitude, 0.03);
  EXPECT_EQ(result.amplitudes[0].points, 3);
  EXPECT_EQ(result.amplitudes[0].fc.has_value(), result_body["amplitudes"][0]["fc"].is_object());

  const std::vector<api::RunReply> runs = api::run_list_from_json(get(base + "/runs"));
  ASSERT_EQ(runs.size(), 3u);
  for (const api::RunReply& r : runs) {
    const RunRecord stored = *store.jobs.run(r.id);
    EXPECT_TRUE(r.succeeded()) << r.error;
    EXPECT_EQ(r.job_id, job.id);
    EXPECT_EQ(r.frequency, stored.frequency);
    ASSERT_TRUE(r.e_kin && r.t_gran);
    EXPECT_EQ(r.t_gran->value, stored.t_gran.value);
    EXPECT_EQ(r.e_kin->value, stored.e_kin.value);
    EXPECT_EQ(sigma_or_zero(*r.e_kin), sigma_or_zero(stored.e_kin));  // one cycle: none
    EXPECT_EQ(r.cpu_seconds, stored.cpu_seconds);
    EXPECT_EQ(r.created, stored.created);
    EXPECT_TRUE(r.cycle_t_gran.empty()) << "a job's list carries no per-cycle means";
    api::RunReply one = r;
    api::read_run_cycles(one, get("/v1/runs/" + std::to_string(r.id)));
    ASSERT_EQ(one.cycle_t_gran.size(), stored.summary["cycles"].size());
    ASSERT_FALSE(one.cycle_t_gran.empty());
    EXPECT_EQ(one.cycle_t_gran.back(), stored.summary["cycles"].back()["t_gran"].get<double>());
  }
}

TEST(ApiReply, AReplyWithoutAFieldTheApiAlwaysSendsIsRefusedNamingIt) {
  const auto what = [](auto read) {
    try {
      read();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(what([] {
              api::run_reply_from_json(json{{"id", 1}});
            }),
            "run: no field \"job_id\" in the reply");
  EXPECT_EQ(what([] {
              api::job_result_from_json({{"kind", "sweep"}, {"cost", {{"cpu_seconds", "lots"}}}});
            }),
            "result.cost.cpu_seconds: not a number: \"lots\"");
  EXPECT_EQ(what([] { api::run_list_from_json(json::object()); }),
            "runs: no field \"runs\" in the reply");
}

}  // namespace
}  // namespace granlab::daemon
