// Chained sweeps ("chain": true): the runs go one at a time in the order of the frequencies,
// each from the previous run's end state — bit for bit the engine's own run from that state
// — and the same chain again is served from the store run by run, while an unchained sweep
// of the same points is not served from it. A run whose predecessor failed fails, saying why.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>

#include "daemon_test_support.hpp"
#include "engine/engine_run.hpp"
#include "engine/feasible_scene.hpp"
#include "jobs/job_service.hpp"
#include "pool/run_pool.hpp"
#include "scene/field_error.hpp"
#include "scene/scene_json.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

const std::vector<double> kUp = {1.5, 2.0, 2.5};

json chain_request(bool chain = true) {
  json r = {{"kind", "sweep"},
            {"scene", test::small_scene()},
            {"amplitudes", {0.03}},
            {"frequencies", kUp}};
  if (chain) r["chain"] = true;
  return r;
}

struct Recorded final : SampleSink {
  std::vector<Sample> samples;
  void on_sample(const Sample& s) override { samples.push_back(s); }
};

struct Service {
  explicit Service(const std::string& path)
      : db(path), jobs(db), series(db), service(jobs, series, pool_executor(2)) {
    service.start();
  }
  std::vector<RunRecord> finished(std::int64_t job) {
    EXPECT_TRUE(test::eventually([&] { return is_terminal(jobs.job(job)->state); }, 120));
    return jobs.runs(job);
  }
  Database db;
  JobStore jobs;
  SeriesStore series;
  JobService service;
};

TEST(ChainedSweep, EachRunStartsFromThePreviousRunsEndStateBitForBit) {
  test::TempDatabase tmp;
  Service s(tmp.path());
  const auto job = s.service.submit(chain_request()).id;
  const auto runs = s.finished(job);
  ASSERT_EQ(runs.size(), kUp.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].state, RunState::succeeded) << runs[k].error;
    EXPECT_TRUE(runs[k].chained);
    EXPECT_EQ(runs[k].frequency, kUp[k]);
    if (k > 0) {
      EXPECT_GE(runs[k].started_seconds, runs[k - 1].finished_seconds) << "one at a time";
      EXPECT_EQ(runs[k].summary["settle_steps"], 0) << "a chained run does not settle";
    }
  }
  // The engine itself, chained by hand: run k from run k-1's end state in the lab frame.
  std::optional<std::vector<GrainInit>> start;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    json scene = test::small_scene(kUp[k]);
    Recorded sink;
    RunControl ctl;
    std::vector<GrainInit> end;
    ctl.on_finished = [&](const GrainState& g) { end = grains_of(g); };
    if (start) {
      ctl.initial_state = *start;
      ctl.settle_initial_state = false;
    }
    run_scene(parse_scene(scene), sink, ctl);
    const SeriesTable stored = s.series.read({runs[k].id, {"e_kin", "t_gran"}, 1});
    ASSERT_EQ(stored.rows.size(), sink.samples.size()) << "run " << k;
    for (std::size_t i = 0; i < sink.samples.size(); ++i) {
      EXPECT_EQ(std::memcmp(&stored.rows[i][1], &sink.samples[i].e_kin, sizeof(double)), 0)
          << "run " << k << " sample " << i;
      EXPECT_EQ(std::memcmp(&stored.rows[i][2], &sink.samples[i].t_gran, sizeof(double)), 0)
          << "run " << k << " sample " << i;
    }
    start = end;
  }
}

TEST(ChainedSweep, TheSameChainIsServedFromTheStoreAndAnUnchainedSweepIsNot) {
  test::TempDatabase tmp;
  Service s(tmp.path());
  const auto first = s.finished(s.service.submit(chain_request()).id);
  const auto again = s.finished(s.service.submit(chain_request()).id);
  const auto plain = s.finished(s.service.submit(chain_request(false)).id);
  for (std::size_t k = 0; k < kUp.size(); ++k) {
    EXPECT_EQ(again[k].cached_from, first[k].id) << k;
    EXPECT_EQ(again[k].t_gran.value, first[k].t_gran.value) << k;
    EXPECT_NE(plain[k].scene_hash, first[k].scene_hash) << k;
    EXPECT_FALSE(plain[k].chained);
  }
  // The first of the chain starts from the settled layer as the unchained run does: the same
  // physics under another identity.
  EXPECT_FALSE(plain[0].cached_from.has_value());
  EXPECT_EQ(plain[0].t_gran.value, first[0].t_gran.value);
  // Later runs start from another state, so they are other runs.
  EXPECT_NE(plain[2].t_gran.value, first[2].t_gran.value);
}

TEST(ChainedSweep, ARunAfterAFailedOneFailsNamingIt) {
  test::TempDatabase tmp;
  std::int64_t job = 0, first = 0;
  {
    Database db(tmp.path());
    JobStore jobs(db);
    const JobRequest req = parse_job_request(chain_request());
    std::vector<NewRun> runs;
    for (double f : {1.5, 2.0}) {
      NewRun n = plan_run(req, 0.03, f, RunPurpose::point);
      n.chained = true;
      n.scene_hash += "-chained-" + std::to_string(f);
      runs.push_back(n);
    }
    const JobRecord j = jobs.create_job(JobKind::sweep, to_json(req), runs);
    job = j.id;
    first = jobs.runs(job)[0].id;
    ASSERT_TRUE(jobs.start_run(first));
    RunOutcome failed;
    failed.state = RunState::failed;
    failed.error = "stopped by the watchdog: (injected)";
    jobs.finish_run(first, failed);
  }
  Service s(tmp.path());
  const auto runs = s.finished(job);
  ASSERT_EQ(runs[1].state, RunState::failed);
  EXPECT_NE(runs[1].error.find("predecessor in the chain, run " + std::to_string(first) +
                               ", ended failed"),
            std::string::npos)
      << runs[1].error;
  EXPECT_EQ(s.jobs.job(job)->state, JobState::failed);
}

// The first error of refusing `request`, or none when it is accepted.
std::optional<FieldError> refusal(const json& request) {
  try {
    parse_job_request(request);
  } catch (const InvalidInput& e) {
    return e.errors().front();
  }
  return std::nullopt;
}

TEST(ChainedSweep, ChainIsRefusedOutsideASweep) {
  const auto on_a_run =
      refusal({{"kind", "run"}, {"scene", test::small_scene()}, {"chain", true}});
  ASSERT_TRUE(on_a_run) << "chain accepted on a run";
  EXPECT_EQ(on_a_run->path, "chain");
  json bad = chain_request();
  bad["chain"] = "yes";
  const auto a_string = refusal(bad);
  ASSERT_TRUE(a_string) << "a string accepted for chain";
  EXPECT_EQ(a_string->path, "chain");
  EXPECT_NE(a_string->allowed.find("true or false"), std::string::npos);
}

// A chained start carries the grains, not the contacts' tangential springs: refused for a
// spring scene, naming the field.
TEST(ChainedSweep, ChainIsRefusedForASpringScene) {
  json r = chain_request();
  r["scene"]["friction"] = {{"model", "spring"}};
  const auto spring = refusal(r);
  ASSERT_TRUE(spring) << "a chained spring sweep accepted";
  EXPECT_EQ(spring->path, "chain");
  EXPECT_NE(spring->allowed.find("spring"), std::string::npos);
  r.erase("chain");
  EXPECT_FALSE(refusal(r));
  // Without friction a spring scene has no springs: it chains as any other.
  r["chain"] = true;
  r["scene"]["friction"] = {{"model", "spring"}, {"mu", 0.0}, {"mu_wall", 0.0}};
  EXPECT_FALSE(refusal(r));
}

}  // namespace
}  // namespace granlab::daemon
