// Who may do what (docs/security.md): the address needs a token unless it is loopback, the
// token file must be its owner's alone, reads may be public but writes never, and a job over
// the server's limits is refused before anything is stored.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "api_call.hpp"
#include "daemon_config.hpp"
#include "daemon_test_support.hpp"
#include "http/api_handler.hpp"
#include "http/token_file.hpp"
#include "http/web_assets.hpp"
#include "scene/field_error.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

std::vector<FieldError> config_errors(const DaemonConfig& c) {
  try {
    check_config(c);
  } catch (const InvalidInput& e) {
    return e.errors();
  }
  return {};
}

TEST(AccessControl, AnAddressOtherMachinesReachNeedsAToken) {
  DaemonConfig c;
  for (const char* open : {"0.0.0.0", "192.168.1.20", "::", "2001:db8::1"}) {
    c.bind = open;
    const auto errors = config_errors(c);
    ASSERT_EQ(errors.size(), 1u) << open;
    EXPECT_EQ(errors[0].path, "bind");
    EXPECT_EQ(errors[0].value, std::string("\"") + open + "\"");
    EXPECT_NE(errors[0].allowed.find("unless token_file is set"), std::string::npos);
  }
  c.token_file = "/etc/granlab/token";
  EXPECT_TRUE(config_errors(c).empty());
  c.token_file.clear();
  for (const char* loop : {"127.0.0.1", "127.3.4.5", "::1", "localhost"}) {
    c.bind = loop;
    EXPECT_TRUE(config_errors(c).empty()) << loop;
  }
  c.public_reads = true;  // public reads of a server without a token: meaningless
  const auto errors = config_errors(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "public_reads");
}

TEST(AccessControl, PublicReadsComeFromTheConfigTheEnvironmentAndTheirSpelling) {
  DaemonConfig c;
  apply_config_json(c, {{"public_reads", true}, {"token_file", "/t"}}, "granlabd.json");
  EXPECT_TRUE(c.public_reads);
  apply_environment(
      c, [](const char* n) { return std::string(n) == "GRANLAB_PUBLIC_READS" ? "0" : nullptr; });
  EXPECT_FALSE(c.public_reads);
  try {
    apply_environment(c, [](const char* n) {
      return std::string(n) == "GRANLAB_PUBLIC_READS" ? "yes" : nullptr;
    });
    FAIL() << "\"yes\" taken";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors().at(0).path, "GRANLAB_PUBLIC_READS");
    EXPECT_EQ(e.errors().at(0).value, "\"yes\"");
  }
}

class TokenFile : public ::testing::Test {
 protected:
  test::TempDatabase dir;  // a private directory
  std::string path = dir.path() + ".token";
  void write(const std::string& text, mode_t mode) {
    std::ofstream(path) << text;
    ASSERT_EQ(::chmod(path.c_str(), mode), 0);
  }
  std::string refusal() {
    try {
      read_token_file(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(TokenFile, OwnersOnlyIsReadFirstLineTrimmed) {
  write("lab-secret-42 \r\nsecond line\n", 0600);
  EXPECT_EQ(read_token_file(path), "lab-secret-42");
  write("lab-secret-42\n", 0400);
  EXPECT_EQ(read_token_file(path), "lab-secret-42");
}

TEST_F(TokenFile, ReadableByGroupOrOthersIsRefusedWithTheModeAndNeverTheToken) {
  for (mode_t mode : {0644, 0640, 0604, 0620}) {
    write("lab-secret-42\n", mode);
    const std::string why = refusal();
    char octal[8];
    std::snprintf(octal, sizeof octal, "%04o", unsigned(mode));
    EXPECT_NE(why.find(std::string("mode ") + octal), std::string::npos) << why;
    EXPECT_NE(why.find("chmod 600 " + path), std::string::npos) << why;
    EXPECT_EQ(why.find("lab-secret-42"), std::string::npos) << why;
  }
}

TEST_F(TokenFile, MissingOrEmptyIsRefusedNamingTheFile) {
  EXPECT_NE(refusal().find("token_file " + path + ": No such file"), std::string::npos);
  write("\n", 0600);
  EXPECT_NE(refusal().find("is empty"), std::string::npos);
}

struct Server {
  test::TempDatabase tmp;
  Database db{tmp.path()};
  JobStore jobs{db};
  SeriesStore series{db};
  JobService service;
  ApiHandler api;
  Server(ApiInfo info, JobLimits limits = {})
      : service{jobs, series, pool_executor(1), limits},
        api{service, jobs, series, db, std::move(info)} {}

  HttpResponse call(const std::string& method, const std::string& target,
                    const std::string& token = "", const json& body = nullptr) {
    return test::api_call(api, method, target, token, body);
  }
};

TEST(AccessControl, PublicReadsServeGetsButSubmissionsAndCancelsNeedTheToken) {
  Server s({"test", "db", "s3cret", true});
  EXPECT_EQ(s.call("GET", "/v1/jobs").status, 200);
  EXPECT_EQ(s.call("GET", "/v1/presets").status, 200);
  EXPECT_EQ(s.call("GET", "/metrics").status, 200);
  const json job = {{"kind", "run"}, {"scene", test::small_scene()}};
  const HttpResponse refused = s.call("POST", "/v1/jobs", "", job);
  EXPECT_EQ(refused.status, 401);
  EXPECT_EQ(s.call("POST", "/v1/jobs", "wrong", job).status, 401);
  EXPECT_EQ(s.call("POST", "/v1/jobs/1/cancel").status, 401);
  EXPECT_TRUE(s.jobs.jobs({}).empty());  // nothing stored by the refused ones
  EXPECT_EQ(s.call("POST", "/v1/jobs", "s3cret", job).status, 202);
  EXPECT_EQ(s.call("POST", "/v1/jobs/1/cancel", "s3cret").status, 200);
  // Without public reads, a read needs the token too; the 401 never echoes what was sent.
  Server closed({"test", "db", "s3cret", false});
  const HttpResponse r = closed.call("GET", "/v1/jobs", "guess-s3cret-x");
  EXPECT_EQ(r.status, 401);
  EXPECT_EQ(r.body.find("guess"), std::string::npos) << r.body;
  EXPECT_EQ(r.body.find("s3cret"), std::string::npos) << r.body;
}

const FieldError* find_field(const json& problem, const std::string& field) {
  static FieldError out;
  for (const auto& e : problem["errors"])
    if (e["path"] == field) {
      out = {e["path"], e["value"], e["allowed"]};
      return &out;
    }
  return nullptr;
}

TEST(JobLimits, AJobOverALimitIsRefusedUpFrontTheLimitNamed) {
  JobLimits l;
  l.max_grains = 50;
  l.max_steps_per_run = 1e5;
  l.max_samples_per_run = 10;
  l.max_runs_per_job = 3;
  Server s({"test", "db", ""}, l);
  const HttpResponse r =
      s.call("POST", "/v1/jobs", "", {{"kind", "run"}, {"scene", test::small_scene()}});
  ASSERT_EQ(r.status, 422) << r.body;
  const json p = json::parse(r.body);
  const FieldError* grains = find_field(p, "scene.grains.count");
  ASSERT_NE(grains, nullptr) << r.body;
  EXPECT_EQ(grains->value, "60");
  EXPECT_EQ(grains->allowed, "at most 50 grains (the server's limits.grains)");
  const FieldError* steps = find_field(p, "scene.run");
  ASSERT_NE(steps, nullptr) << r.body;
  EXPECT_NE(steps->allowed.find("limits.steps_per_run"), std::string::npos);
  const FieldError* samples = find_field(p, "scene.run.samples_per_cycle");
  ASSERT_NE(samples, nullptr) << r.body;
  EXPECT_NE(samples->allowed.find("limits.samples_per_run"), std::string::npos);
  const HttpResponse sweep = s.call("POST", "/v1/jobs", "",
                                    {{"kind", "sweep"},
                                     {"scene", test::small_scene()},
                                     {"amplitudes", {0.03}},
                                     {"frequencies", {2.0, 2.1, 2.2, 2.3}}});
  ASSERT_EQ(sweep.status, 422);
  EXPECT_NE(sweep.body.find("at most 3 runs per job"), std::string::npos) << sweep.body;
  EXPECT_TRUE(s.jobs.jobs({}).empty());
}

TEST(JobLimits, AFullQueueAnswers429WithRetryAfterAndStoresNothing) {
  JobLimits l;
  l.max_queued_runs = 3;
  Server s({"test", "db", ""}, l);  // one worker
  json slow = test::small_scene();
  slow["run"]["measured_cycles"] = 20;  // seconds per run: the queue stays as it is
  const auto sweep = [&](std::vector<double> f) {
    return json{{"kind", "sweep"}, {"scene", slow}, {"amplitudes", {0.03}}, {"frequencies", f}};
  };
  ASSERT_EQ(s.call("POST", "/v1/jobs", "", sweep({2.0, 2.1, 2.2})).status, 202);
  ASSERT_TRUE(test::eventually([&] { return s.jobs.count_runs_by_state()["queued"] == 2; }));
  const HttpResponse r = s.call("POST", "/v1/jobs", "", sweep({2.3, 2.4}));
  EXPECT_EQ(r.status, 429) << r.body;
  EXPECT_EQ(r.content_type, "application/problem+json");
  ASSERT_FALSE(r.headers.empty());
  EXPECT_EQ(r.headers.back().first, "Retry-After");
  EXPECT_EQ(r.headers.back().second, "60");
  EXPECT_NE(r.body.find("holds 2 runs; this job's 2 would pass the server's limit of 3 queued "
                        "runs (limits.queued_runs)"),
            std::string::npos)
      << r.body;
  EXPECT_EQ(s.jobs.jobs({}).size(), 1u);
  EXPECT_EQ(s.call("POST", "/v1/jobs", "", sweep({2.3})).status, 202);  // 2 + 1 fits
}

TEST(JobLimits, ARunPastTheWallTimeLimitIsStoppedAndFailedWithTheLimitNamed) {
  JobLimits l;
  l.max_run_wall_seconds = 1;
  Server s({"test", "db", ""}, l);
  json slow = test::small_scene();
  slow["run"]["measured_cycles"] = 400;  // a minute or more
  ASSERT_EQ(s.call("POST", "/v1/jobs", "", {{"kind", "run"}, {"scene", slow}}).status, 202);
  ASSERT_TRUE(test::eventually([&] { return is_terminal(s.jobs.job(1)->state); }, 60));
  const RunRecord run = s.jobs.runs(1).at(0);
  EXPECT_EQ(run.state, RunState::failed);
  EXPECT_EQ(run.error,
            "stopped at the server's limit of 1 s of wall time per run (limits.run_wall_seconds)");
  EXPECT_LT(run.wall_seconds, 30);
}

TEST(JobLimits, TheConfigsLimitsObjectIsReadStrictly) {
  DaemonConfig c;
  apply_config_json(
      c, {{"limits", {{"grains", 5000}, {"queued_runs", 100}, {"run_wall_seconds", 3600}}}},
      "g.json");
  EXPECT_EQ(c.limits.max_grains, 5000);
  EXPECT_EQ(c.limits.max_run_wall_seconds, 3600);
  EXPECT_EQ(c.limits.max_queued_runs, 100);
  EXPECT_EQ(c.limits.max_runs_per_job, JobLimits{}.max_runs_per_job);
  try {
    apply_config_json(c, {{"limits", {{"grains", -1}, {"cpus", 4}, {"steps_per_run", 1.5}}}},
                      "g.json");
    FAIL() << "bad limits taken";
  } catch (const InvalidInput& e) {
    ASSERT_EQ(e.errors().size(), 3u);
    EXPECT_EQ(e.errors()[0].path, "limits.grains");
    EXPECT_EQ(e.errors()[1].path, "limits.steps_per_run");
    EXPECT_EQ(e.errors()[2].path, "limits.cpus");
    EXPECT_NE(e.errors()[2].allowed.find("in g.json"), std::string::npos);
  }
}

// The dashboard (docs/dashboard.md): its files hold no data, so they are served without the
// token, while what the page then reads still needs it; only GET; the page may load nothing
// from elsewhere; and every file a page file names is one the server has.
TEST(AccessControl, TheDashboardsFilesNeedNoTokenButTheDataTheyReadDoes) {
  Server s({"test", "db", "s3cret", false});
  const HttpResponse page = s.call("GET", "/");
  ASSERT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_NE(page.body.find("<script type=\"module\" src=\"/ui/dashboard.js\">"), std::string::npos);
  bool csp = false;
  for (const auto& [name, value] : page.headers)
    if (name == "Content-Security-Policy") csp = value.rfind("default-src 'self';", 0) == 0;
  EXPECT_TRUE(csp);
  EXPECT_EQ(s.call("GET", "/v1/jobs").status, 401);
  EXPECT_EQ(s.call("POST", "/").status, 405);
  // Only the files are open: any other path is the API's, token first.
  EXPECT_EQ(s.call("GET", "/ui/no-such.js").status, 401);
  EXPECT_EQ(s.call("GET", "/ui/no-such.js", "s3cret").status, 404);
  EXPECT_EQ(s.call("GET", "/ui/../v1/jobs", "s3cret").status, 404);
  for (const WebAsset& a : web_assets()) {
    const std::string body(a.body);
    for (const std::string ref : {"from \"./", "href=\"/ui/", "src=\"/ui/"}) {
      for (std::size_t at = body.find(ref); at != std::string::npos; at = body.find(ref, at + 1)) {
        const std::size_t start = at + ref.size();
        const std::string name = body.substr(start, body.find('"', start) - start);
        EXPECT_NE(find_web_asset("/ui/" + name), nullptr) << a.path << " names " << name;
        EXPECT_EQ(s.call("GET", "/ui/" + name).status, 200) << name;
      }
    }
    // Nothing from elsewhere: no address but SVG's namespace name (which is never fetched).
    std::string text = body;
    for (std::size_t at; (at = text.find("http://www.w3.org/2000/svg")) != std::string::npos;)
      text.erase(at, 26);
    EXPECT_EQ(text.find("http://"), std::string::npos) << a.path;
    EXPECT_EQ(text.find("https://"), std::string::npos) << a.path;
  }
}

}  // namespace
}  // namespace granlab::daemon
