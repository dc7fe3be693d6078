#include "http/api_handler.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <chrono>

#include "engine/engine_version.hpp"
#include "http/json_response.hpp"
#include "http/openapi_document.hpp"
#include "http/problem_response.hpp"
#include "scene/accuracy_presets.hpp"
#include "scene/json_bounded_parse.hpp"
#include "store/sample_pruning.hpp"
#include "store/schema.hpp"
#include "store/utc_time.hpp"

namespace granlab::daemon {

namespace {

// "application/json" with any parameters ("; charset=utf-8"), in any case; not
// "application/jsonp" or "text/json".
bool is_json_media_type(const std::string& content_type) {
  std::string type = content_type.substr(0, content_type.find(';'));
  while (!type.empty() && (type.back() == ' ' || type.back() == '\t')) type.pop_back();
  std::transform(type.begin(), type.end(), type.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return type == "application/json";
}

// 503 while writes fail (disk full, read-only file system): refused before anything is
// tried, so nothing is half-written; stored work stays readable meanwhile.
std::optional<HttpResponse> storage_refusal(Database& db, const char* what) {
  if (db.probe_storage()) return std::nullopt;
  const auto p = db.storage_problem();
  if (!p) return std::nullopt;
  HttpResponse r = problem(503, "storage unavailable",
                           std::string(what) + " refused: the database cannot be written (" +
                               p->error + ", since " + p->since +
                               "); stored jobs stay readable, and granlabd takes work again "
                               "by itself once writes succeed");
  r.headers.emplace_back("Retry-After", "30");
  return r;
}

HttpResponse no_such(const char* what, std::int64_t id) {
  return problem(404, std::string("no such ") + what,
                 std::string("there is no ") + what + " " + std::to_string(id));
}

}  // namespace

ApiHandler::ApiHandler(JobService& service, JobStore& jobs, SeriesStore& series, Database& db,
                       ApiInfo info)
    : service_(service),
      jobs_(jobs),
      series_(series),
      db_(db),
      info_(std::move(info)),
      access_(info_.access          ? *info_.access
              : info_.token.empty() ? AccessList()
                                    : AccessList::single(info_.token)),
      audit_(db) {}

std::array<std::int64_t, 6> ApiHandler::responses_by_class() const {
  std::array<std::int64_t, 6> out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = responses_[i].load();
  return out;
}

HttpResponse ApiHandler::handle(const HttpRequest& req) {
  HttpResponse r;
  try {
    r = dispatch(req, parse_target(req.target));
  } catch (...) {
    r = problem_for_exception(std::current_exception());
  }
  if (!r.retry_until) responses_[std::clamp(r.status / 100, 0, 5)]++;
  return r;
}

HttpResponse ApiHandler::health() {
  bool db_ok = true;
  std::string db_error;
  try {
    db_.read([](Connection& c) { c.prepared("SELECT 1").executeStep(); });
  } catch (const std::exception& e) {
    db_ok = false;
    db_error = e.what();
  }
  db_.probe_storage();  // a degraded database may be writable again
  const auto storage = db_.storage_problem();
  const bool ready = db_ok && !storage && service_.workers() > 0;
  nlohmann::json j = {{"live", true},
                      {"ready", ready},
                      {"version", info_.version},
                      {"engine_version", kEngineVersion},
                      {"schema_version", schema_version_latest()},
                      {"database", info_.database},
                      {"workers", service_.workers()},
                      {"executor", service_.executor_kind()}};
  if (!db_ok) j["database_error"] = db_error;
  j["storage"] = storage ? "degraded" : "ok";
  if (storage) {
    j["storage_error"] = storage->error;
    j["storage_error_since"] = storage->since;
  }
  j["runs_waiting_for_storage"] = service_.parked_runs();
  return json_response(ready ? 200 : 503, j);
}

HttpResponse ApiHandler::openapi() {
  return json_response(200, openapi_document());
}

// The accuracy presets with their knobs and the figures the accuracy study measured.
HttpResponse ApiHandler::presets() {
  nlohmann::json list = nlohmann::json::array();
  for (const AccuracyPreset& p : accuracy_presets()) list.push_back(to_json(p));
  return json_response(200, {{"presets", list}, {"study", "docs/ACCURACY.md"}});
}

HttpResponse ApiHandler::submit(const HttpRequest& req, const Caller& caller) {
  if (!req.content_type.empty() && !is_json_media_type(req.content_type))
    return problem(415, "unsupported media type",
                   "Content-Type is '" + req.content_type + "'; allowed: application/json");
  if (auto refused = storage_refusal(db_, "submission")) return *refused;
  nlohmann::json body;
  try {
    body = parse_json_bounded(req.body);
  } catch (const JsonTooDeep& e) {  // refused before anything recurses over it
    return validation_problem(400, "body nested too deep",
                              {{"", e.found(), JsonTooDeep::allowed()}});
  } catch (const nlohmann::json::exception& e) {
    return validation_problem(
        400, "body is not JSON",
        {{"", "text that is not JSON", std::string("a JSON object (") + e.what() + ")"}});
  }
  JobRecord job;
  try {
    job = service_.submit(body, access_.open() ? "" : caller.name);
  } catch (const QueueFull& e) {
    // The queue drains by itself, so a script may retry; a minute keeps it from spinning.
    HttpResponse busy = problem(429, "queue full", e.what());
    busy.headers.emplace_back("Retry-After", "60");
    return busy;
  }
  HttpResponse r = json_response(202, service_.job_json_full(job));
  r.headers.emplace_back("Location", "/v1/jobs/" + std::to_string(job.id));
  return r;
}

HttpResponse ApiHandler::list_jobs(const RequestTarget& t, const Caller& caller) {
  std::vector<FieldError> errors;
  JobFilter f;
  if (auto it = t.query.find("owner"); it != t.query.end()) f.owner = it->second;
  if (auto it = t.query.find("mine"); it != t.query.end()) {
    if (it->second != "true" && it->second != "1")
      errors.push_back({"mine", "\"" + it->second + "\"", "true (the caller's own jobs)"});
    f.owner = access_.open() ? "" : caller.name;
  }
  if (auto it = t.query.find("state"); it != t.query.end()) {
    f.state = enum_from_name<JobState>(it->second);
    if (!f.state) errors.push_back({"state", "\"" + it->second + "\"", enum_choices<JobState>()});
  }
  const auto limit = int_param(t, "limit", 1, 500, 50, errors);
  const auto before = int_param(t, "before", 1, INT64_MAX, 0, errors);
  for (const auto& [key, v] : t.query)
    if (key != "state" && key != "limit" && key != "before" && key != "owner" && key != "mine")
      errors.push_back(
          {key, "\"" + v + "\"", "not a parameter here (state, limit, before, owner, mine)"});
  if (!errors.empty()) return validation_problem(400, "bad query parameter", errors);
  f.limit = int(*limit);
  f.before_id = *before;
  nlohmann::json list = nlohmann::json::array();
  const auto jobs = jobs_.jobs(f);
  for (const auto& j : jobs) list.push_back(service_.job_json_full(j));
  nlohmann::json body = {{"jobs", list}};
  if (int(jobs.size()) == f.limit) {
    std::string next =
        "/v1/jobs?limit=" + std::to_string(f.limit) + "&before=" + std::to_string(jobs.back().id);
    if (f.state) next += std::string("&state=") + to_string(*f.state);
    if (f.owner) next += "&owner=" + *f.owner;
    body["next"] = next;
  } else {
    body["next"] = nullptr;
  }
  return json_response(200, body);
}

HttpResponse ApiHandler::get_job(std::int64_t id) {
  HttpResponse r;
  {
    std::lock_guard lock(ended_mutex_);
    if (const auto it = ended_jobs_.find(id); it != ended_jobs_.end()) {
      r.body = it->second;
      return r;
    }
  }
  const auto job = jobs_.job(id);
  if (!job) return no_such("job", id);
  r.body = service_.job_text(*job);
  if (is_terminal(job->state) && !service_.has_running_engine(id)) {
    // An ended job never changes again: its body is kept, up to a bound.
    std::lock_guard lock(ended_mutex_);
    if (ended_jobs_.size() >= kEndedJobsKept) ended_jobs_.clear();
    ended_jobs_.emplace(id, r.body);
  }
  return r;
}

HttpResponse ApiHandler::cancel_job(std::int64_t id, const Caller& caller) {
  if (auto refused = storage_refusal(db_, "cancel")) return *refused;
  // One's own jobs with submit; anyone's with admin.
  if (!caller.may(Role::admin)) {
    const auto mine = jobs_.job(id);
    if (mine && mine->owner != caller.name)
      return problem(403, "forbidden",
                     "job " + std::to_string(id) + " is " +
                         (mine->owner.empty() ? std::string("nobody's (submitted without a token)")
                                              : mine->owner + "'s") +
                         "; cancelling another's job needs the admin role, and " + caller.name +
                         " has " + to_string(caller.role));
  }
  const auto [job, cancelled_now] = service_.cancel(id);
  if (!job) return no_such("job", id);
  if (!cancelled_now)
    return problem(409, "job already ended",
                   "job " + std::to_string(id) + " is " + to_string(job->state) +
                       "; only queued or running jobs can be cancelled");
  return json_response(200, service_.job_json_full(*job));
}

HttpResponse ApiHandler::job_result(std::int64_t id) {
  const auto job = jobs_.job(id);
  if (!job) return no_such("job", id);
  const auto result = jobs_.result(id);
  if (!result)
    return problem(409, "no result",
                   "job " + std::to_string(id) + " is " + to_string(job->state) +
                       (job->error.empty() ? "" : " (" + job->error + ")") +
                       "; a result exists once its runs have been analysed");
  nlohmann::json body = *result;
  body["job_id"] = id;
  body["state"] = to_string(job->state);
  return json_response(200, body);
}

HttpResponse ApiHandler::job_runs(std::int64_t id) {
  if (!jobs_.job(id)) return no_such("job", id);
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : jobs_.runs(id)) list.push_back(to_json(r));
  return json_response(200, {{"job_id", id}, {"runs", list}});
}

HttpResponse ApiHandler::job_events(std::int64_t id, const RequestTarget& t, bool wait_expired) {
  std::vector<FieldError> errors;
  const auto after = int_param(t, "after", 0, INT64_MAX, 0, errors);
  const auto wait = int_param(t, "wait", 0, 60, 0, errors);
  for (const auto& [key, v] : t.query)
    if (key != "after" && key != "wait")
      errors.push_back({key, "\"" + v + "\"", "not a parameter here (after, wait)"});
  if (!errors.empty()) return validation_problem(400, "bad query parameter", errors);
  // The version is read before the job: a change committed after the reads below is then
  // seen by subscribe(), which wakes the poll at once.
  JobChanges& changes = jobs_.changes();
  const std::uint64_t seen = changes.version(id);
  const auto job = jobs_.job(id);
  if (!job) return no_such("job", id);
  const auto events = jobs_.events(id, *after);
  if (events.empty() && *wait > 0 && !wait_expired && !is_terminal(job->state)) {
    HttpResponse r;
    r.retry_until = std::chrono::steady_clock::now() + std::chrono::seconds(*wait);
    r.subscribe = [&changes, id, seen](HttpResponse::Wake wake) -> HttpResponse::Unsubscribe {
      const std::uint64_t s = changes.subscribe(id, seen, std::move(wake));
      return [&changes, s] { changes.forget(s); };
    };
    return r;
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : events) list.push_back(to_json(e));
  return json_response(200, {{"job", service_.job_json_full(*job)},
                             {"events", list},
                             {"last_event_id", events.empty() ? *after : events.back().id}});
}

HttpResponse ApiHandler::get_run(std::int64_t id) {
  const auto run = jobs_.run(id);
  if (!run) return no_such("run", id);
  nlohmann::json j = to_json(*run);
  j["scene"] = nlohmann::json::parse(run->scene);
  j["summary"] = run->summary;
  return json_response(200, j);
}

// POST /v1/admin/prune {"samples_older_than_seconds": N}: the samples of runs that ended more
// than N seconds ago go (store/sample_pruning.hpp); their results, cycle means, cost and
// frames stay, and their series answers 410 from then on. Like every POST it needs the token.
HttpResponse ApiHandler::prune(const HttpRequest& req) {
  if (auto refused = storage_refusal(db_, "prune")) return *refused;
  nlohmann::json body;
  try {
    body = parse_json_bounded(req.body);
  } catch (const std::exception& e) {
    return problem(400, "bad request", std::string("the body is not JSON: ") + e.what());
  }
  const nlohmann::json age = body.is_object()
                                 ? body.value("samples_older_than_seconds", nlohmann::json())
                                 : nlohmann::json();
  if (!age.is_number() || !(age.get<double>() >= 0) || !std::isfinite(age.get<double>()) ||
      (body.is_object() && body.size() != 1))
    return validation_problem(
        422, "invalid input",
        {{"samples_older_than_seconds", age.is_null() ? "missing" : age.dump(),
          "a number of seconds >= 0 (granlab prune --samples-older-than 90d), the only field"}});
  PruneOptions o;
  o.finished_before_ms = utc_instant_now().ms - std::int64_t(std::llround(1e3 * age.get<double>()));
  const PruneReport r = prune_samples(db_, o);
  spdlog::info("prune: {} runs, {} samples, {} -> {} bytes in {:.2f} s (longest step {:.3f} s)",
               r.runs, r.samples, r.bytes_before, r.bytes_after, r.seconds, r.longest_step_seconds);
  return json_response(200, {{"runs", r.runs},
                             {"samples", r.samples},
                             {"bytes_before", r.bytes_before},
                             {"bytes_after", r.bytes_after},
                             {"seconds", r.seconds},
                             {"steps", r.steps},
                             {"longest_step_seconds", r.longest_step_seconds}});
}

}  // namespace granlab::daemon
