// The API without sockets: requests go straight to ApiHandler::handle, runs to a real
// engine pool on small scenes.
#include <gtest/gtest.h>

#include <set>

#include "daemon_test_support.hpp"
#include "engine/engine_run.hpp"
#include "http/api_handler.hpp"
#include "http/openapi_document.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

struct Api {
  test::TempDatabase tmp;
  Database db{tmp.path()};
  JobStore jobs{db};
  SeriesStore series{db};
  JobService service{jobs, series, pool_executor(2)};
  ApiHandler api;
  explicit Api(std::string token = "")
      : api{service, jobs, series, db, {"test", tmp.path(), std::move(token)}} {
    service.start();
  }

  HttpResponse call(const std::string& method, const std::string& target,
                    const json& body = nullptr) {
    HttpRequest r;
    r.method = method;
    r.target = target;
    if (!body.is_null()) {
      r.body = body.dump();
      r.content_type = "application/json";
    }
    r.wait_expired = true;  // never park a long poll in these tests
    return api.handle(r);
  }
  json get(const std::string& target) { return json::parse(call("GET", target).body); }
  std::int64_t submit(const json& body) {
    const auto r = call("POST", "/v1/jobs", body);
    EXPECT_EQ(r.status, 202) << r.body;
    return json::parse(r.body)["id"];
  }
  std::string state(std::int64_t id) { return get("/v1/jobs/" + std::to_string(id))["state"]; }
  bool ended(std::int64_t id) {
    const auto s = state(id);
    return s == "succeeded" || s == "failed" || s == "cancelled";
  }
};

TEST(OpenApi, DocumentsExactlyTheRoutesServed) {
  std::set<std::string> served, documented;
  for (const auto& r : ApiHandler::routes()) {
    std::string m = r.method;
    std::transform(m.begin(), m.end(), m.begin(), ::tolower);
    served.insert(m + " " + r.pattern);
  }
  for (const auto& [path, item] : openapi_document()["paths"].items())
    for (const auto& [method, op] : item.items()) {
      documented.insert(method + " " + path);
      EXPECT_TRUE(op.contains("responses")) << method << " " << path;
    }
  EXPECT_EQ(served, documented);
}

// The table is what dispatch reads: each of its routes reaches a handler (a missing id is that
// handler's "no such ..."), never the router's own 404 or 405.
TEST(OpenApi, EveryRouteInTheTableIsDispatched) {
  Api a;
  for (const auto& route : ApiHandler::routes()) {
    std::string target = route.pattern;
    if (const auto at = target.find("{id}"); at != std::string::npos) target.replace(at, 4, "99");
    if (const auto at = target.find("{k}"); at != std::string::npos) target.replace(at, 3, "0");
    const auto r = a.call(route.method, target);
    EXPECT_NE(r.status, 405) << route.method << " " << target << ": " << r.body;
    if (r.status == 404) {
      EXPECT_EQ(r.body.find("\"title\":\"not found\""), std::string::npos)
          << route.method << " " << target << ": " << r.body;
    }
  }
}

TEST(ApiHandler, RunJobLifecycle) {
  Api a;
  const auto post = a.call("POST", "/v1/jobs", {{"kind", "run"}, {"scene", test::small_scene()}});
  ASSERT_EQ(post.status, 202) << post.body;
  const json job = json::parse(post.body);
  ASSERT_EQ(post.headers.at(0).first, "Location");
  EXPECT_EQ(post.headers.at(0).second, "/v1/jobs/" + std::to_string(job["id"].get<int>()));
  // An idle worker may take the run before the answer is written: either state is honest.
  EXPECT_TRUE(job["state"] == "queued" || job["state"] == "running") << job["state"];
  EXPECT_EQ(job["progress"]["runs_planned"], 1);
  const std::int64_t id = job["id"];
  ASSERT_TRUE(test::eventually([&] { return a.ended(id); }));
  EXPECT_EQ(a.state(id), "succeeded");
  const json result = a.get("/v1/jobs/" + std::to_string(id) + "/result");
  EXPECT_GT(result["run"]["e_kin"]["value"].get<double>(), 0);
  EXPECT_GT(result["cost"]["steps"].get<double>(), 0);
  const json runs = a.get("/v1/jobs/" + std::to_string(id) + "/runs")["runs"];
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["cached"], false);
  const std::int64_t run = runs[0]["id"];
  const json series =
      a.get("/v1/runs/" + std::to_string(run) + "/series?quantity=e_kin,cycle&every=10");
  EXPECT_EQ(series["count"], series["columns"]["step"].size());
  EXPECT_GE(series["count"].get<int>(), 10);
  const auto csv = a.call("GET", "/v1/runs/" + std::to_string(run) + "/series?format=csv");
  EXPECT_EQ(csv.content_type, "text/csv");
  EXPECT_EQ(csv.body.substr(0, csv.body.find('\n')), "step,time,e_kin,t_gran");
  {  // Every CSV number reads back to the JSON reply's value, bit for bit.
    const json js = json::parse(
        a.call("GET", "/v1/runs/" + std::to_string(run) + "/series?quantity=time,e_kin,t_gran").body);
    std::istringstream lines(csv.body);
    std::string line;
    std::getline(lines, line);
    std::size_t k = 0;
    for (; std::getline(lines, line); ++k) {
      std::istringstream cells(line);
      std::string cell;
      for (const char* name : {"step", "time", "e_kin", "t_gran"}) {
        ASSERT_TRUE(std::getline(cells, cell, ','));
        EXPECT_EQ(std::stod(cell), js["columns"][name][k].get<double>()) << name << " row " << k;
      }
    }
    EXPECT_EQ(k, js["count"].get<std::size_t>());
  }
  const json events = a.get("/v1/jobs/" + std::to_string(id) + "/events?after=0");
  ASSERT_GE(events["events"].size(), 3u);
  EXPECT_EQ(events["events"].back()["state"], "succeeded");
  // Long poll after the last event of an ended job: answered at once, no new events.
  const json again = a.get("/v1/jobs/" + std::to_string(id) + "/events?after=" +
                           std::to_string(events["last_event_id"].get<int>()) + "&wait=5");
  EXPECT_TRUE(again["events"].empty());
}

// Every answer carries its cost: steps, grain-steps, CPU, and the shortcuts the scene took
// against the paper's settings; an accuracy preset names itself and its measured figures.
TEST(ApiHandler, RunsAndJobsCarryTheirCostAndShortcuts) {
  Api a;
  json scene = test::small_scene(2.5);
  scene["accuracy"] = "quick";
  scene["run"]["measured_cycles"] = 1;  // the user's own field wins over the preset's 3
  const auto id = a.submit({{"kind", "run"}, {"scene", scene}});
  ASSERT_TRUE(test::eventually([&] { return a.ended(id); }));
  const json result = a.get("/v1/jobs/" + std::to_string(id) + "/result");
  const json& cost = result["cost"];
  EXPECT_GT(cost["cpu_seconds"].get<double>(), 0);
  EXPECT_EQ(cost["grain_steps"].get<double>(), cost["steps"].get<double>() * 60);
  std::set<std::string> knobs;
  for (const auto& sc : cost["shortcuts"]) knobs.insert(sc["knob"]);
  EXPECT_EQ(knobs, (std::set<std::string>{"contact.kn", "integrator.kind",
                                          "integrator.steps_per_contact", "run.transient_cycles",
                                          "run.measured_cycles", "run.stop_when_solid"}));
  EXPECT_EQ(result["accuracy"]["preset"], "quick");
  EXPECT_NE(result["accuracy"]["summary"].get<std::string>().find("quick: "), std::string::npos);
  const json run = a.get("/v1/jobs/" + std::to_string(id) + "/runs")["runs"][0];
  EXPECT_EQ(run["cost"]["grain_steps"], cost["grain_steps"]);
  EXPECT_EQ(run["cost"]["shortcuts"], cost["shortcuts"]);
  const json stored = a.get("/v1/runs/" + std::to_string(run["id"].get<int>()));
  EXPECT_EQ(stored["scene"]["accuracy"], "quick");
  EXPECT_EQ(stored["scene"]["run"]["measured_cycles"], 1);
  EXPECT_EQ(stored["scene"]["run"]["stop_when_solid"], true);
}

TEST(ApiHandler, PresetsListTheirKnobsAndFigures) {
  Api a;
  const auto r = a.call("GET", "/v1/presets");
  ASSERT_EQ(r.status, 200);
  const json p = json::parse(r.body)["presets"];
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0]["name"], "quick");
  EXPECT_EQ(p[2]["name"], "stiff");
  EXPECT_EQ(p[2]["knobs"]["contact"]["kn"], 1e6);
  EXPECT_EQ(p[2]["knobs"]["integrator"]["kind"], "verlet");
  EXPECT_EQ(p[3]["name"], "paper");
  EXPECT_EQ(p[3]["knobs"]["contact"]["kn"], 1e6);
  EXPECT_EQ(p[3]["knobs"]["integrator"]["kind"], "gear5");
  for (const auto& x : p)
    EXPECT_EQ(x["summary"].get<std::string>().rfind(x["name"].get<std::string>() + ": ", 0), 0u);
  // A preset that does not exist is refused by name, with the ones that do.
  json scene = test::small_scene();
  scene["accuracy"] = "fast";
  const auto bad = a.call("POST", "/v1/jobs", {{"kind", "run"}, {"scene", scene}});
  EXPECT_EQ(bad.status, 422);
  EXPECT_NE(bad.body.find("scene.accuracy"), std::string::npos) << bad.body;
  EXPECT_NE(bad.body.find("\\\"standard\\\""), std::string::npos) << bad.body;
}

TEST(ApiHandler, IdenticalRunIsServedFromTheStore) {
  Api a;
  const json body = {{"kind", "run"}, {"scene", test::small_scene(2.5)}};
  const auto first = a.submit(body);
  const auto second = a.submit(body);  // submitted while the first may still be running
  ASSERT_TRUE(test::eventually([&] { return a.ended(first) && a.ended(second); }));
  json r1 = a.get("/v1/jobs/" + std::to_string(first) + "/runs")["runs"][0];
  json r2 = a.get("/v1/jobs/" + std::to_string(second) + "/runs")["runs"][0];
  // Two workers: either run may have started first; exactly one was simulated.
  if (r1["cached"] == true) std::swap(r1, r2);
  EXPECT_EQ(r1["cached"], false);
  EXPECT_EQ(r2["cached"], true);
  EXPECT_EQ(r2["cached_from"], r1["id"]);
  EXPECT_EQ(r2["e_kin"], r1["e_kin"]);
  EXPECT_EQ(r2["cost"]["steps"], 0);
  EXPECT_GT(r1["cost"]["steps"].get<double>(), 0);
  // The cached run's series is the original's.
  const auto s = a.call("GET", "/v1/runs/" + std::to_string(r2["id"].get<int>()) + "/series");
  EXPECT_EQ(json::parse(s.body)["source_run_id"], r1["id"]);
}

TEST(ApiHandler, SweepOfThreePointsSaysWhyItHasNoFc) {
  Api a;
  const auto id = a.submit({{"kind", "sweep"},
                            {"scene", test::small_scene()},
                            {"amplitudes", {0.03}},
                            {"frequencies", {1.5, 2.0, 2.5}}});
  ASSERT_TRUE(test::eventually([&] { return a.ended(id); }, 60));
  EXPECT_EQ(a.state(id), "succeeded");
  const json r = a.get("/v1/jobs/" + std::to_string(id) + "/result");
  ASSERT_EQ(r["amplitudes"].size(), 1u);
  const json& amp = r["amplitudes"][0];
  EXPECT_EQ(amp["points"], 3);
  // Three points cannot bracket f_c: the onset line starts from the 3 (or 4) highest points,
  // which leaves none below onset (critical_frequency.cpp). No number, and the reason why.
  EXPECT_TRUE(amp["fc"].is_null()) << amp;
  EXPECT_EQ(amp["analysis"]["fc"]["determinable"], false) << amp;
  EXPECT_FALSE(amp["analysis"]["fc"]["reason"].get<std::string>().empty()) << amp;
  EXPECT_EQ(r["cost"]["runs"], 3);
  EXPECT_TRUE(r["scaling"].is_null());
}

TEST(ApiHandler, BadBodiesNameTheField) {
  Api a;
  auto r = a.call("POST", "/v1/jobs",
                  {{"kind", "sweep"},
                   {"scene", test::small_scene()},
                   {"amplitudes", {0.03}},
                   {"frequencies", {1.0, -2.0}},
                   {"colour", "red"}});
  EXPECT_EQ(r.status, 422);
  EXPECT_EQ(r.content_type, "application/problem+json");
  json p = json::parse(r.body);
  std::set<std::string> paths;
  for (const auto& e : p["errors"]) paths.insert(e["path"]);
  EXPECT_TRUE(paths.count("frequencies[1]")) << r.body;
  EXPECT_TRUE(paths.count("colour")) << r.body;

  r = a.call(
      "POST", "/v1/jobs",
      {{"kind", "run"},
       {"scene", {{"preset", "ristow1997"}, {"drive", {{"amplitude", 0.03}, {"frequency", -1}}}}}});
  EXPECT_EQ(r.status, 422);
  EXPECT_NE(r.body.find("scene.drive.frequency"), std::string::npos) << r.body;

  r = a.call("POST", "/v1/jobs",
             {{"kind", "fc_search"},
              {"scene", test::small_scene()},
              {"amplitude", 0.03},
              {"tolerance", 2}});
  EXPECT_EQ(r.status, 422);
  EXPECT_NE(r.body.find("\"path\":\"tolerance\""), std::string::npos) << r.body;

  HttpRequest raw;
  raw.method = "POST";
  raw.target = "/v1/jobs";
  raw.body = "{not json";
  EXPECT_EQ(a.api.handle(raw).status, 400);
  raw.content_type = "text/plain";
  raw.body = "{}";
  EXPECT_EQ(a.api.handle(raw).status, 415);
  EXPECT_TRUE(a.jobs.jobs({}).empty());  // nothing refused was stored
}

// 100,000 levels of "[" once killed granlabd (dump() overflowed the HTTP thread's stack):
// every such body is a 400 naming the limit, and the handler keeps answering.
TEST(ApiHandler, DeeplyNestedBodiesAreRefusedAndTheServerGoesOn) {
  Api a;
  for (const std::size_t levels : {std::size_t(100000), std::size_t(1000000)}) {
    std::string objects;
    for (std::size_t i = 0; i < levels; ++i) objects += "{\"a\":";
    for (const std::string& body : {std::string(levels, '[') + std::string(levels, ']'),
                                    objects + "1" + std::string(levels, '}')}) {
      HttpRequest raw;
      raw.method = "POST";
      raw.target = "/v1/jobs";
      raw.content_type = "application/json";
      raw.body = body;
      const HttpResponse r = a.api.handle(raw);
      EXPECT_EQ(r.status, 400) << r.body.substr(0, 200);
      EXPECT_EQ(r.content_type, "application/problem+json");
      const json p = json::parse(r.body);
      EXPECT_EQ(p["title"], "body nested too deep");
      EXPECT_EQ(p["errors"][0]["value"], "JSON nested " + std::to_string(levels) +
                                             " levels deep (level 65 opens at byte " +
                                             std::to_string(body[0] == '[' ? 64 : 5 * 64) + ")");
      EXPECT_EQ(p["errors"][0]["allowed"], "at most 64 levels of nested arrays and objects");
    }
  }
  EXPECT_TRUE(a.jobs.jobs({}).empty());  // nothing refused was stored
  EXPECT_EQ(a.call("GET", "/v1/health").status, 200);
  EXPECT_GT(a.submit({{"kind", "run"}, {"scene", test::small_scene()}}), 0);
}

TEST(ApiHandler, UnknownPathsMethodsAndIds) {
  Api a;
  EXPECT_EQ(a.call("GET", "/v1/nothing").status, 404);
  EXPECT_EQ(a.call("GET", "/v1/jobs/77").status, 404);
  EXPECT_EQ(a.call("GET", "/v1/jobs/abc").status, 404);
  const auto r = a.call("DELETE", "/v1/jobs/1");
  EXPECT_EQ(r.status, 405);
  EXPECT_EQ(r.headers.at(0), (std::pair<std::string, std::string>{"Allow", "GET"}));
  EXPECT_EQ(a.call("GET", "/v1/jobs?state=sleeping").status, 400);
  EXPECT_EQ(a.call("GET", "/v1/jobs?limit=0").status, 400);
  EXPECT_EQ(a.call("GET", "/v1/runs/1/series?quantity=colour").status, 400);
  EXPECT_EQ(a.call("GET", "/v1/health").status, 200);
  const auto m = a.call("GET", "/metrics");
  EXPECT_NE(m.body.find("granlab_workers 2"), std::string::npos) << m.body;
  EXPECT_NE(m.body.find("granlab_queue_runs 0"), std::string::npos) << m.body;
}

TEST(ApiHandler, TokenIsRequiredWhenConfigured) {
  Api a("s3cret-token");
  EXPECT_EQ(a.call("GET", "/v1/health").status, 200);  // liveness stays open to probes
  EXPECT_EQ(a.call("GET", "/v1/openapi.json").status, 200);
  HttpResponse r = a.call("GET", "/v1/jobs");
  EXPECT_EQ(r.status, 401);
  EXPECT_EQ(r.headers.at(0), (std::pair<std::string, std::string>{"WWW-Authenticate", "Bearer"}));
  HttpRequest req;
  req.method = "GET";
  req.target = "/v1/jobs";
  req.authorization = "Bearer s3cret-tokeX";
  EXPECT_EQ(a.api.handle(req).status, 401);
  req.authorization = "Bearer s3cret-token";
  EXPECT_EQ(a.api.handle(req).status, 200);
  req.target = "/metrics";
  req.authorization = "";
  EXPECT_EQ(a.api.handle(req).status, 401);
}

TEST(ApiHandler, ListIsPaginatedNewestFirst) {
  Api a;
  for (int i = 0; i < 5; ++i)
    a.submit({{"kind", "run"}, {"scene", test::small_scene(2.0 + 0.1 * i)}});
  json page = a.get("/v1/jobs?limit=2");
  ASSERT_EQ(page["jobs"].size(), 2u);
  EXPECT_EQ(page["jobs"][0]["id"], 5);
  EXPECT_EQ(page["jobs"][1]["id"], 4);
  std::set<int> seen;
  for (;;) {
    for (const auto& j : page["jobs"]) EXPECT_TRUE(seen.insert(j["id"].get<int>()).second);
    if (page["next"].is_null()) break;
    page = a.get(page["next"]);
  }
  EXPECT_EQ(seen, (std::set<int>{1, 2, 3, 4, 5}));
}

TEST(ApiHandler, CancelStopsARunningEngineAtItsNextCheck) {
  Api a;
  json scene = test::small_scene();
  scene["run"]["measured_cycles"] = 400;  // minutes of work
  const auto id = a.submit({{"kind", "run"}, {"scene", scene}});
  // Running and past its first progress report, so the step count below is the engine's.
  ASSERT_TRUE(test::eventually([&] { return a.service.counters().steps_total > 0; }));
  const auto r = a.call("POST", "/v1/jobs/" + std::to_string(id) + "/cancel");
  ASSERT_EQ(r.status, 200) << r.body;
  // The engine's steps at its last progress report before the cancel (the only run here):
  // the check that sees the cancel reports nothing, so the count stays until the run ends.
  const std::int64_t at_cancel = a.service.counters().steps_total;
  ASSERT_TRUE(test::eventually([&] { return a.service.counters().busy_workers == 0; }, 60));
  EXPECT_EQ(a.state(id), "cancelled");
  const std::int64_t stopped =
      a.get("/v1/jobs/" + std::to_string(id) + "/runs")["runs"][0]["cost"]["steps"];
  EXPECT_GE(stopped, at_cancel);
  EXPECT_LE(stopped, at_cancel + kRunCheckInterval) << "the engine ran past its next check";
  EXPECT_EQ(a.call("POST", "/v1/jobs/" + std::to_string(id) + "/cancel").status, 409);
  const json run = a.get("/v1/jobs/" + std::to_string(id) + "/runs")["runs"][0];
  EXPECT_EQ(run["state"], "cancelled");
  EXPECT_EQ(a.call("GET", "/v1/jobs/" + std::to_string(id) + "/result").status, 409);
}

}  // namespace
}  // namespace granlab::daemon
