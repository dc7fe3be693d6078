#include "jobs/job_request.hpp"

#include <algorithm>
#include <cmath>

#include "engine/resolved_scene.hpp"
#include "engine/scene_hash.hpp"
#include "scene/accuracy_presets.hpp"
#include "scene/field_error.hpp"
#include "scene/json_object_reader.hpp"
#include "scene/scene_canonical.hpp"
#include "scene/scene_json.hpp"

namespace granlab::daemon {

namespace {

std::vector<FieldError> prefixed(const InvalidInput& e, const std::string& prefix,
                                 const std::string& where) {
  std::vector<FieldError> out;
  for (FieldError fe : e.errors()) {
    fe.path = fe.path.empty() ? prefix.substr(0, prefix.size() - 1) : prefix + fe.path;
    if (!where.empty()) fe.allowed += " (" + where + ")";
    out.push_back(std::move(fe));
  }
  return out;
}

// A list of positive numbers (m or Hz), at least one, no repeats.
std::vector<double> positive_list(const nlohmann::json& body, const char* key, const char* unit,
                                  int max_size, std::vector<FieldError>& errors) {
  std::vector<double> out;
  const std::string allowed = std::string("a non-empty array of distinct numbers > 0 (") + unit +
                              "), at most " + std::to_string(max_size);
  if (!body.contains(key)) {
    errors.push_back({key, "missing", allowed});
    return out;
  }
  const auto& a = body[key];
  if (!a.is_array() || a.empty() || int(a.size()) > max_size) {
    errors.push_back({key, JsonObjectReader::describe(a), allowed});
    return out;
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string path = std::string(key) + "[" + std::to_string(i) + "]";
    if (!a[i].is_number() || !std::isfinite(a[i].get<double>()) || a[i].get<double>() <= 0) {
      errors.push_back(
          {path, JsonObjectReader::describe(a[i]), std::string("a number > 0 (") + unit + ")"});
      continue;
    }
    const double v = a[i].get<double>();
    for (double prev : out)
      if (prev == v) errors.push_back({path, a[i].dump(), "a value not already in the list"});
    out.push_back(v);
  }
  return out;
}

}  // namespace

JobRequest parse_job_request(const nlohmann::json& body, const JobLimits& limits,
                             RequestRuns runs) {
  std::vector<FieldError> errors;
  JobRequest r;
  if (!body.is_object())
    throw InvalidInput({{"", JsonObjectReader::describe(body), "a JSON object"}});
  JsonObjectReader top(body, "", errors);
  const auto kind = body.find("kind");
  const auto known = kind != body.end() && kind->is_string()
                         ? enum_from_name<JobKind>(kind->get_ref<const std::string&>())
                         : std::nullopt;
  if (!known)  // the other fields depend on the kind
    throw InvalidInput({{"kind", kind == body.end() ? "missing" : JsonObjectReader::describe(*kind),
                         enum_choices<JobKind>()}});
  r.kind = *known;

  // The scene: read by the scene parser (its own reader, so `top` does not see inside it).
  if (!body.contains("scene")) {
    errors.push_back({"scene", "missing",
                      "a scene object (see docs/scene.md), e.g. {\"preset\": \"ristow1997\"}"});
  } else {
    try {
      // A sweep or a search sets the drive itself, so its scene may leave amplitude and
      // frequency out. Fixed stand-ins (3 cm, 1 Hz) let the scene parse; plan_run then checks
      // every planned point with its real values and reports a bad one once, by its own name.
      nlohmann::json scene = body["scene"];
      if (r.kind != JobKind::run && scene.is_object()) {
        auto& drive = scene["drive"];
        if (!drive.is_object()) drive = nlohmann::json::object();
        if (!drive.contains("amplitude")) drive["amplitude"] = 0.03;
        if (!drive.contains("frequency")) drive["frequency"] = 1.0;
      }
      // Fields only: plan_run checks each planned run's feasibility with its own drive.
      const Scene parsed = parse_scene_fields(scene);
      r.scene = scene_to_json(parsed);
      r.preset = parsed.preset;
      // An accuracy preset sets the search's default tolerance too (an explicit one wins).
      if (!parsed.accuracy.empty()) r.tolerance = accuracy_preset(parsed.accuracy).fc_tolerance;
    } catch (const InvalidInput& e) {
      for (auto& fe : prefixed(e, "scene.", "")) errors.push_back(fe);
    }
  }
  std::optional<double> tolerance;
  double max_runs = r.max_runs, exponent_points = r.exponent_points;
  switch (r.kind) {
    case JobKind::run:
      break;
    case JobKind::sweep:
      r.amplitudes = positive_list(body, "amplitudes", "m", 100, errors);
      r.frequencies = positive_list(body, "frequencies", "Hz", 1000, errors);
      if (top.has("chain")) top.boolean("chain", r.chain);
      // A chained run starts from the grains the run before it left, not its tangential
      // springs: it would not continue that run bit for bit, so a spring scene is not chained.
      if (r.chain && r.scene.is_object() && r.scene.contains("friction") &&
          r.scene["friction"].value("model", "viscous") == "spring" &&
          (r.scene["friction"].value("mu", 0.0) > 0.0 ||
           (r.scene["friction"].value("mu_wall", 0.0) > 0.0 &&
            r.scene["bottom"].value("kind", "none") != "none")))
        errors.push_back({"chain", "true",
                          "false with scene.friction.model \"spring\": a chained start carries the "
                          "grains, not the contacts' tangential springs"});
      if (!r.amplitudes.empty() && !r.frequencies.empty() &&
          double(r.amplitudes.size()) * double(r.frequencies.size()) > limits.max_runs_per_job)
        errors.push_back({"frequencies",
                          std::to_string(r.frequencies.size()) + " frequencies x " +
                              std::to_string(r.amplitudes.size()) + " amplitudes",
                          "at most " + std::to_string(limits.max_runs_per_job) + " runs per job"});
      break;
    case JobKind::fc_search:
      top.number("amplitude", r.amplitude, "m");
      top.optional_number("tolerance", tolerance, "relative");
      if (top.has("max_runs")) top.number("max_runs", max_runs, "runs");
      if (top.has("exponent_points")) top.number("exponent_points", exponent_points, "runs");
      if (body.contains("amplitude") && body["amplitude"].is_number() && !(r.amplitude > 0))
        errors.push_back({"amplitude", body["amplitude"].dump(), "a number > 0 (m)"});
      if (tolerance) {
        if (!(*tolerance > 0 && *tolerance < 0.5))
          errors.push_back({"tolerance", nlohmann::json(*tolerance).dump(),
                            "a relative uncertainty of f_c, 0 < tolerance < 0.5 (0.02 = 2 %)"});
        r.tolerance = *tolerance;
      }
      if (max_runs != std::floor(max_runs) || max_runs < 8 || max_runs > limits.max_runs_per_job)
        errors.push_back({"max_runs", nlohmann::json(max_runs).dump(),
                          "an integer from 8 to " + std::to_string(limits.max_runs_per_job)});
      if (exponent_points != std::floor(exponent_points) || exponent_points < 0 ||
          exponent_points > 20)
        errors.push_back(
            {"exponent_points", nlohmann::json(exponent_points).dump(), "an integer from 0 to 20"});
      if (errors.empty()) {  // converted only once known to be in range
        r.max_runs = int(max_runs);
        r.exponent_points = int(exponent_points);
      }
      break;
  }
  // Fields the kind does not take are refused by name rather than silently ignored.
  for (const auto& [key, value] : body.items()) {
    // "preset" is what to_json() stores beside the scene; a stored request reads back.
    static const std::vector<std::string> common = {"kind", "scene", "preset"};
    std::vector<std::string> allowed = common;
    if (r.kind == JobKind::sweep)
      allowed.insert(allowed.end(), {"amplitudes", "frequencies", "chain"});
    if (r.kind == JobKind::fc_search)
      allowed.insert(allowed.end(), {"amplitude", "tolerance", "max_runs", "exponent_points"});
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string names;
      for (const auto& a : allowed) names += (names.empty() ? "" : ", ") + a;
      errors.push_back({key, value.dump(),
                        std::string("not a field of a ") + to_string(r.kind) +
                            " job (its fields: " + names + ")"});
    }
  }
  if (!errors.empty()) throw InvalidInput(errors);

  // Every run the request implies must be feasible: refuse now, not hours later.
  if (runs == RequestRuns::stored) {
    // Accepted and planned when it was submitted.
  } else if (r.kind == JobKind::run) {
    r.runs.push_back(plan_run(r, r.scene["drive"]["amplitude"], r.scene["drive"]["frequency"],
                              RunPurpose::point, limits));
  } else if (r.kind == JobKind::sweep) {
    for (std::size_t a = 0; a < r.amplitudes.size(); ++a)
      for (std::size_t f = 0; f < r.frequencies.size(); ++f) {
        try {
          r.runs.push_back(
              plan_run(r, r.amplitudes[a], r.frequencies[f], RunPurpose::point, limits));
        } catch (const InvalidInput& e) {
          for (auto& fe : prefixed(e, "",
                                   "at amplitudes[" + std::to_string(a) +
                                       "] = " + nlohmann::json(r.amplitudes[a]).dump() +
                                       " m, frequencies[" + std::to_string(f) +
                                       "] = " + nlohmann::json(r.frequencies[f]).dump() + " Hz"))
            errors.push_back(fe);
        }
      }
  }
  if (!errors.empty()) throw InvalidInput(errors);
  return r;
}

nlohmann::json to_json(const JobRequest& r) {
  nlohmann::json j = {{"kind", to_string(r.kind)}, {"scene", r.scene}, {"preset", r.preset}};
  if (r.kind == JobKind::sweep) {
    j["amplitudes"] = r.amplitudes;
    j["frequencies"] = r.frequencies;
    if (r.chain) j["chain"] = true;  // absent when false: earlier stored requests read the same
  }
  if (r.kind == JobKind::fc_search) {
    j["amplitude"] = r.amplitude;
    j["tolerance"] = r.tolerance;
    j["max_runs"] = r.max_runs;
    j["exponent_points"] = r.exponent_points;
  }
  return j;
}

NewRun plan_run(const JobRequest& r, double amplitude, double frequency, RunPurpose purpose,
                const JobLimits& limits, const std::string& prefix) {
  nlohmann::json user = r.scene;
  user["drive"]["amplitude"] = amplitude;
  user["drive"]["frequency"] = frequency;
  ResolvedScene resolved;
  try {
    // Fields, then feasibility, and the run parameters derived ("auto" dt calibrated): once
    // per planned run, kept with it for whichever executor runs it.
    resolved = resolve_scene(parse_scene_fields(user));
  } catch (const InvalidInput& e) {
    throw InvalidInput(prefixed(e, prefix, ""));
  }
  const Scene& scene = resolved.scene;
  NewRun n;
  n.amplitude = amplitude;
  n.frequency = frequency;
  n.purpose = purpose;
  n.scene = canonical_text(scene);
  n.scene_hash = scene_hash(scene);
  n.resolution = resolution_json(resolved).dump();
  const RunParameters& p = resolved.params;
  n.planned_steps = p.planned_steps;
  const double samples =
      p.sample_interval > 0 ? double(p.drive_steps / p.sample_interval + 1) : 0.0;
  const auto over = check_run_limits(scene.grains.count, p.planned_steps, samples, limits, prefix);
  if (!over.empty()) throw InvalidInput(over);
  return n;
}

}  // namespace granlab::daemon
