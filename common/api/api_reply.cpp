#include <stdexcept>

#include "api/job_result.hpp"
#include "api/run_reply.hpp"
#include "engine/engine_json.hpp"

namespace granlab::api {

namespace {

using nlohmann::json;

const json& field(const json& j, const char* name, const char* where) {
  if (!j.is_object() || !j.contains(name))
    throw std::runtime_error(std::string(where) + ": no field \"" + name + "\" in the reply");
  return j[name];
}

template <class T>
T number(const json& j, const char* name, const char* where) {
  const json& v = field(j, name, where);
  if (!v.is_number())
    throw std::runtime_error(std::string(where) + "." + name + ": not a number: " + v.dump());
  return v.get<T>();
}

std::string text(const json& j, const char* name, const char* where) {
  const json& v = field(j, name, where);
  if (!v.is_string())
    throw std::runtime_error(std::string(where) + "." + name + ": not a string: " + v.dump());
  return v.get<std::string>();
}

std::optional<Estimate> estimate(const json& j, const char* name) {
  return j.is_object() && j.contains(name) ? estimate_from_json(j[name]) : std::nullopt;
}

std::vector<double> numbers(const json& list) {
  std::vector<double> v;
  for (const json& x : list) v.push_back(x.is_number() ? x.get<double>() : NAN);
  return v;
}

}  // namespace

RunReply run_reply_from_json(const json& j) {
  RunReply r;
  r.id = number<std::int64_t>(j, "id", "run");
  r.job_id = number<std::int64_t>(j, "job_id", "run");
  r.amplitude = number<double>(j, "amplitude", "run");
  r.frequency = number<double>(j, "frequency", "run");
  r.purpose = text(j, "purpose", "run");
  r.state = text(j, "state", "run");
  r.error = j.value("error", "");
  r.created = j.value("created", "");
  r.cached = j.value("cached", false);
  if (j.contains("cached_from") && j["cached_from"].is_number())
    r.cached_from = j["cached_from"].get<std::int64_t>();
  r.e_kin = estimate(j, "e_kin");
  r.t_gran = estimate(j, "t_gran");
  if (const json& c = j.value("cost", json::object()); c.is_object()) {
    r.cpu_seconds = c.value("cpu_seconds", 0.0);
    r.wall_seconds = c.value("wall_seconds", 0.0);
    r.steps = c.value("steps", std::int64_t(0));
    if (const json& stop = c.value("solid_stop", json());
        stop.is_object() && stop["cycle"].is_number())
      r.solid_stop_cycle = stop["cycle"].get<int>();
  }
  if (j.contains("summary")) read_run_cycles(r, j);
  return r;
}

std::vector<RunReply> run_list_from_json(const json& body) {
  const json& list = field(body, "runs", "runs");
  if (!list.is_array()) throw std::runtime_error("runs: not a list: " + list.dump().substr(0, 80));
  std::vector<RunReply> runs;
  for (const json& r : list) runs.push_back(run_reply_from_json(r));
  return runs;
}

void read_run_cycles(RunReply& r, const json& body) {
  const json& s = body.value("summary", json());
  if (!s.is_object()) return;
  r.cycle_e_kin.clear();
  r.cycle_t_gran.clear();
  json e = json::array(), t = json::array();
  if (s.contains("cycles") && s["cycles"].is_array())
    for (const json& c : s["cycles"]) {
      e.push_back(c.value("e_kin", json()));
      t.push_back(c.value("t_gran", json()));
    }
  r.cycle_e_kin = numbers(e);
  r.cycle_t_gran = numbers(t);
}

JobResult job_result_from_json(const json& body) {
  JobResult r;
  r.body = body;
  r.kind = text(body, "kind", "result");
  r.job_id = body.value("job_id", std::int64_t(0));
  r.state = body.value("state", "");
  const json& c = field(body, "cost", "result");
  r.cost.cpu_seconds = number<double>(c, "cpu_seconds", "result.cost");
  r.cost.wall_seconds = number<double>(c, "wall_seconds", "result.cost");
  r.cost.steps = number<double>(c, "steps", "result.cost");
  r.cost.grain_steps = c.value("grain_steps", 0.0);
  r.cost.runs = number<std::int64_t>(c, "runs", "result.cost");
  r.cost.cached_runs = number<std::int64_t>(c, "cached_runs", "result.cost");
  r.cost.solid_stops = c.value("solid_stops", std::int64_t(0));
  r.cost.converged_stops = c.value("converged_stops", std::int64_t(0));
  if (body.contains("run")) {
    r.run_e_kin = estimate(body["run"], "e_kin");
    r.run_t_gran = estimate(body["run"], "t_gran");
  }
  if (body.contains("amplitudes") && body["amplitudes"].is_array())
    for (const json& a : body["amplitudes"]) {
      AmplitudeResult x;
      x.amplitude = number<double>(a, "amplitude", "result.amplitudes[]");
      x.points = number<int>(a, "points", "result.amplitudes[]");
      x.fc = estimate(a, "fc");
      x.exponents = a.value("exponents", json());
      x.lambda_e_kin = estimate(x.exponents, "e_kin");
      x.lambda_t_gran = estimate(x.exponents, "t_gran");
      x.analysis = a.value("analysis", json());
      r.amplitudes.push_back(std::move(x));
    }
  return r;
}

}  // namespace granlab::api
