#include "engine/resolved_scene.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/dt_calibration.hpp"
#include "engine/settle_key.hpp"
#include "scene/field_error.hpp"
#include "scene/scene_json.hpp"

namespace granlab {

namespace {

// As derive_run_parameters decides: neither dt nor its steps per contact given.
bool calibrates(const Scene& s) {
  return !s.integrator.dt && !s.integrator.steps_per_contact;
}

ResolvedScene resolved_with(const Scene& scene, std::optional<double> steps, bool check) {
  ResolvedScene r;
  r.scene = scene;
  r.calibrated_steps = steps;
  r.params = derive_run_parameters(scene, steps);  // steps: nullopt only where none calibrates
  if (check) check_feasible(scene, r.params);
  r.effects = effects_for(scene);
  r.settle_key = settle_key(scene, r.params);
  return r;
}

std::optional<double> calibrated_if_auto(const Scene& scene) {
  // NaN when no rung qualifies: check_feasible then names the field.
  return calibrates(scene) ? std::optional(calibrated_steps_per_contact(scene)) : std::nullopt;
}

}  // namespace

ResolvedScene resolve_unchecked(const Scene& scene) {
  return resolved_with(scene, calibrated_if_auto(scene), false);
}

ResolvedScene resolve_scene(const Scene& scene) {
  return resolved_with(scene, calibrated_if_auto(scene), true);
}

ResolvedScene resolve_scene_text(std::string_view text) {
  return resolve_scene(parse_scene_fields(parse_json_text(text)));
}

ResolvedScene resolved_again(const Scene& scene, std::optional<double> calibrated_steps) {
  if (calibrates(scene) && !calibrated_steps) return resolve_scene(scene);
  return resolved_with(scene, calibrates(scene) ? calibrated_steps : std::nullopt, true);
}

ResolvedScene resolved_from_texts(std::string_view scene_text, std::string_view resolution_text) {
  return resolved_again(parse_scene_fields(parse_json_text(scene_text)),
                        calibrated_steps_from_json(parse_json_text(resolution_text)));
}

nlohmann::json resolution_json(const ResolvedScene& r) {
  nlohmann::json j = nlohmann::json::object();
  if (r.calibrated_steps) j["steps_per_contact"] = *r.calibrated_steps;
  return j;
}

std::optional<double> calibrated_steps_from_json(const nlohmann::json& j) {
  if (!j.is_object())
    throw InvalidInput({{"resolution", j.dump(), "an object, {} or {\"steps_per_contact\": x}"}});
  if (!j.contains("steps_per_contact")) return std::nullopt;
  const nlohmann::json& v = j["steps_per_contact"];
  if (!v.is_number() || !(v.get<double>() > 0.0) || !std::isfinite(v.get<double>()))
    throw InvalidInput({{"resolution.steps_per_contact", v.dump(),
                         "a positive number of steps per contact, as a calibration chose it"}});
  return v.get<double>();
}

}  // namespace granlab
