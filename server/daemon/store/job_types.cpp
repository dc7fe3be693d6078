#include "store/job_types.hpp"

#include "engine/engine_json.hpp"
#include "scene/accuracy_presets.hpp"
#include "scene/scene_json.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace granlab::daemon {

namespace {
nlohmann::json estimate_json(const Estimate& e) {
  return e.count == 0 ? nlohmann::json(nullptr) : value_sigma_json(e.value, e.sigma);
}
}  // namespace

bool is_terminal(JobState s) {
  return s == JobState::succeeded || s == JobState::failed || s == JobState::cancelled;
}

// What a run cost and which shortcuts it took against the paper (docs/model.md#parameters).
nlohmann::json run_cost(const RunRecord& r) {
  nlohmann::json c = {{"steps", r.steps},
                      {"planned_steps", r.planned_steps},
                      {"cpu_seconds", r.cpu_seconds},
                      {"wall_seconds", r.wall_seconds}};
  try {
    const Scene scene = parse_scene_fields(nlohmann::json::parse(r.scene));
    c["grain_steps"] = double(r.steps) * scene.grains.count;
    c["shortcuts"] = shortcuts_of(scene);
  } catch (const std::exception&) {  // a record without its scene: the figures above only
  }
  if (r.summary.is_object() && r.summary.contains("solid_stop"))
    c["solid_stop"] = r.summary["solid_stop"];
  if (r.summary.is_object() && r.summary.contains("converged_stop"))
    c["converged_stop"] = r.summary["converged_stop"];
  return c;
}

nlohmann::json to_json(const RunRecord& r) {
  nlohmann::json j = {
      {"id", r.id},
      {"job_id", r.job_id},
      {"amplitude", r.amplitude},
      {"frequency", r.frequency},
      {"purpose", to_string(r.purpose)},
      {"state", to_string(r.state)},
      {"scene_hash", r.scene_hash},
      {"engine_version", r.engine_version},
      {"cached", r.cached_from.has_value()},
      {"cached_from", r.cached_from ? nlohmann::json(*r.cached_from) : nullptr},
      {"e_kin", estimate_json(r.e_kin)},
      {"t_gran", estimate_json(r.t_gran)},
      {"cost", run_cost(r)},
      {"created", r.created},
      {"started", r.started.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.started)},
      {"finished", r.finished.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.finished)}};
  if (!r.error.empty()) j["error"] = r.error;
  j["samples_pruned"] =
      r.samples_pruned.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.samples_pruned);
  return j;
}

nlohmann::json to_json(const JobEvent& e) {
  return {{"id", e.id},
          {"job_id", e.job_id},
          {"time", e.time},
          {"state", to_string(e.state)},
          {"message", e.message}};
}

}  // namespace granlab::daemon
