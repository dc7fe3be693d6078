// The API's route table and the dispatch that reads it: a path is matched against the
// patterns in order, the method then picks the route (405 with Allow when only the method is
// wrong), and the token is checked first unless the route is open.
#include <algorithm>

#include "http/api_handler.hpp"
#include "http/problem_response.hpp"
#include "http/web_assets.hpp"

namespace granlab::daemon {

namespace {

using Call = ApiHandler::Call;

bool parse_id(const std::string& s, std::int64_t& out) {
  return parse_integer(s, out) && out > 0;
}

// A route's answer with the exceptions handle() would turn into problems turned here, so that
// an audited route's refusal is recorded as the caller sees it.
HttpResponse answer(const ApiHandler::Route& route, ApiHandler& a, const Call& call) {
  try {
    return route.handler(a, call);
  } catch (...) {
    return problem_for_exception(std::current_exception());
  }
}

}  // namespace

const std::vector<ApiHandler::Route>& ApiHandler::routes() {
  using A = ApiHandler;
  static const std::vector<Route> r = {
      {"GET", "/v1/health", [](A& a, const Call&) { return a.health(); }, true},
      {"GET", "/metrics", [](A& a, const Call&) { return a.metrics(); }},
      {"GET", "/v1/openapi.json", [](A& a, const Call&) { return a.openapi(); }, true},
      {"GET", "/v1/presets", [](A& a, const Call&) { return a.presets(); }},
      {"POST", "/v1/jobs", [](A& a, const Call& c) { return a.submit(c.request, c.caller); }, false,
       std::nullopt, "submit"},
      {"GET", "/v1/jobs", [](A& a, const Call& c) { return a.list_jobs(c.target, c.caller); }},
      {"GET", "/v1/jobs/{id}", [](A& a, const Call& c) { return a.get_job(c.id); }},
      {"POST", "/v1/jobs/{id}/cancel",
       [](A& a, const Call& c) { return a.cancel_job(c.id, c.caller); }, false, std::nullopt,
       "cancel"},
      {"GET", "/v1/jobs/{id}/result", [](A& a, const Call& c) { return a.job_result(c.id); }},
      {"GET", "/v1/jobs/{id}/runs", [](A& a, const Call& c) { return a.job_runs(c.id); }},
      {"GET", "/v1/jobs/{id}/events",
       [](A& a, const Call& c) { return a.job_events(c.id, c.target, c.request.wait_expired); }},
      {"GET", "/v1/runs/{id}", [](A& a, const Call& c) { return a.get_run(c.id); }},
      {"GET", "/v1/runs/{id}/series",
       [](A& a, const Call& c) { return a.run_series(c.id, c.target); }},
      {"GET", "/v1/runs/{id}/frames", [](A& a, const Call& c) { return a.run_frames(c.id); }},
      {"GET", "/v1/runs/{id}/frames/{k}",
       [](A& a, const Call& c) { return a.run_frame(c.id, c.k, c.target); }},
      {"POST", "/v1/admin/backup", [](A& a, const Call&) { return a.backup(); }, false, Role::admin,
       "backup"},
      {"POST", "/v1/admin/prune", [](A& a, const Call& c) { return a.prune(c.request); }, false,
       Role::admin, "prune"},
      {"GET", "/v1/admin/audit", [](A& a, const Call& c) { return a.audit_entries(c.target); },
       false, Role::admin},
  };
  return r;
}

HttpResponse ApiHandler::dispatch(const HttpRequest& req, const RequestTarget& t) {
  // The dashboard's files hold no data (the page reads the API, with the token), so they are
  // served without the token, outside the API's route table.
  if (const WebAsset* asset = find_web_asset(t.path)) return serve_web_asset(req, *asset);
  const auto& table = routes();
  const bool open = std::any_of(table.begin(), table.end(),
                                [&](const Route& r) { return r.open && t.path == r.pattern; });
  // Who asks: without tokens everyone is the local admin; with them, the bearer's name and
  // role. Reads may be public; what changes the server (submit, cancel) always needs a token.
  Caller caller{"local", Role::admin};
  if (!access_.open() && !open) {
    const std::string prefix = "Bearer ";
    const bool given = req.authorization.rfind(prefix, 0) == 0;
    const auto found = given ? access_.find(req.authorization.substr(prefix.size())) : std::nullopt;
    if (found) {
      caller = *found;
    } else if (!given && info_.public_reads && req.method == "GET") {
      caller = Caller{"anonymous", Role::read};
    } else {
      HttpResponse r = problem(401, "unauthorized",
                               given ? "the bearer token is not this server's"
                                     : "this server needs \"Authorization: Bearer <token>\" "
                                       "(granlab: --token-file or GRANLAB_TOKEN_FILE)");
      r.headers.emplace_back("WWW-Authenticate", "Bearer");
      return r;
    }
  }
  std::vector<const char*> allowed;
  for (const Route& route : table) {
    const RequestTarget pattern = parse_target(route.pattern);
    if (pattern.segments.size() != t.segments.size()) continue;
    std::int64_t id = 0, k = 0;
    bool match = true;
    for (std::size_t i = 0; i < t.segments.size() && match; ++i) {
      if (pattern.segments[i] == "{k}") {
        if (!parse_integer(t.segments[i], k) || k < 0)
          return problem(
              404, "not found",
              "'" + t.segments[i] + "' in " + t.path + " is not a frame index (an integer from 0)");
      } else if (pattern.segments[i] == "{id}") {
        if (!parse_id(t.segments[i], id))
          return problem(
              404, "not found",
              "'" + t.segments[i] + "' in " + t.path + " is not an id (a positive integer)");
      } else {
        match = pattern.segments[i] == t.segments[i];
      }
    }
    if (!match) continue;
    if (req.method != route.method) {
      allowed.push_back(route.method);
      continue;
    }
    const Role needs = route.needs                          ? *route.needs
                       : std::string(route.method) == "GET" ? Role::read
                                                            : Role::submit;
    const Call call{req, t, caller, id, k};
    if (!route.open && !caller.may(needs)) {
      HttpResponse r = problem(403, "forbidden",
                               req.method + " " + t.path + " needs the " + to_string(needs) +
                                   " role; " + caller.name + " has " + to_string(caller.role));
      if (route.audit) record(route.audit, call, r);
      return r;
    }
    if (!route.audit) return route.handler(*this, call);
    HttpResponse r = answer(route, *this, call);
    record(route.audit, call, r);
    return r;
  }
  if (!allowed.empty()) {
    std::string list;
    for (const char* m : allowed) list += (list.empty() ? "" : ", ") + std::string(m);
    HttpResponse r = problem(405, "method not allowed",
                             req.method + " " + t.path + " is not served; allowed: " + list);
    r.headers.emplace_back("Allow", list);
    return r;
  }
  return problem(404, "not found", "no endpoint " + t.path + " (see GET /v1/openapi.json)");
}

}  // namespace granlab::daemon
