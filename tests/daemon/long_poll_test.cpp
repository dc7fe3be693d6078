// A long poll through the real HTTP server: while its job is idle it reads the store only
// when it starts and when its wait ends, and a change of the job answers it at once.
#include <gtest/gtest.h>

#include <chrono>
#include <future>

#include "daemon_test_support.hpp"
#include "http/api_handler.hpp"
#include "http/http_server.hpp"
#include "http_get.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Served {
  test::TempDatabase tmp;
  Database db{tmp.path()};
  JobStore jobs{db};
  SeriesStore series{db};
  JobService service{jobs, series,
                     pool_executor(1)};  // not started: nothing runs unless a test says so
  ApiHandler api{service, jobs, series, db, {"test", tmp.path(), ""}};
  HttpServer server{HttpServerOptions{"127.0.0.1", 0, 1},
                    [this](const HttpRequest& r) { return api.handle(r); }};
  Served() { server.start(); }
  ~Served() { server.stop(); }
  // A queued job no worker will touch: its only event is number 1, "accepted".
  std::int64_t idle_job() { return jobs.create_job(JobKind::run, json::object(), {}).id; }
};

TEST(LongPoll, AnIdleWaitReadsTheStoreOnlyAtItsStartAndItsEnd) {
  Served s;
  const std::int64_t id = s.idle_job();
  const std::int64_t reads_before = s.db.reads();
  const auto start = Clock::now();
  const auto reply =
      test::http_get(s.server.port(), "/v1/jobs/" + std::to_string(id) + "/events?after=1&wait=2");
  const double waited = seconds_since(start);
  const std::int64_t reads = s.db.reads() - reads_before;
  ASSERT_EQ(reply.status, 200) << reply.body;
  EXPECT_TRUE(json::parse(reply.body)["events"].empty());
  EXPECT_GE(waited, 1.9);
  EXPECT_LT(waited, 3.0);
  // Two evaluations: the first (job, events) and the one at the deadline (job, events, the
  // progress totals). Re-asking every 100 ms made 20 evaluations, ~40 reads.
  EXPECT_LE(reads, 5) << reads << " store reads in a " << waited << " s idle long poll";
  std::cout << "idle long poll, wait=2: " << reads << " store reads in " << waited << " s\n";
  EXPECT_EQ(s.jobs.changes().waiting(), 0u);
  const auto metrics = test::http_get(s.server.port(), "/metrics");
  EXPECT_NE(metrics.body.find("granlab_store_reads_total "), std::string::npos) << metrics.body;
}

TEST(LongPoll, AChangeOfTheJobAnswersAWaitingPollAtOnce) {
  Served s;
  const std::int64_t id = s.idle_job();
  auto reply = std::async(std::launch::async, [&] {
    return test::http_get(s.server.port(),
                          "/v1/jobs/" + std::to_string(id) + "/events?after=1&wait=20");
  });
  ASSERT_TRUE(test::eventually([&] { return s.jobs.changes().waiting() == 1; }, 5));
  const auto changed = Clock::now();
  s.jobs.set_job_state(id, JobState::running, "woken by a change");
  ASSERT_EQ(reply.wait_for(std::chrono::seconds(5)), std::future_status::ready);
  const double latency = seconds_since(changed);
  const auto r = reply.get();
  ASSERT_EQ(r.status, 200) << r.body;
  const json body = json::parse(r.body);
  ASSERT_EQ(body["events"].size(), 1u) << r.body;
  EXPECT_EQ(body["events"][0]["message"], "woken by a change");
  EXPECT_EQ(body["job"]["state"], "running");
  EXPECT_LT(latency, 1.0);
  std::cout << "change to answer: " << latency * 1000 << " ms\n";
}

}  // namespace
}  // namespace granlab::daemon
