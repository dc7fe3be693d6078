// A scene as a run runs it: the parsed scene (its canonical text and hash unchanged), its run
// parameters derived once with "steps_per_contact": "auto" measured into a number, the
// effects it calls for and its settle key. Made once per run, when the job is planned, and
// kept with the run (its calibrated steps per contact: resolution_json), so that whichever
// executor runs it, now or after a restart, starts from the same numbers without deriving or
// calibrating again.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "engine/effect_set.hpp"
#include "engine/run_parameters.hpp"
#include "scene/scene.hpp"

namespace granlab {

struct ResolvedScene {
  Scene scene;
  RunParameters params;
  EffectSet effects;
  std::string settle_key;  // settle_key(scene, params)
  // The number "auto" was resolved to (steps per contact of the dt rule), when it was "auto".
  std::optional<double> calibrated_steps;
};

// Derives and checks (check_feasible: InvalidInput naming the field): the one place a run's
// parameters are derived; with "auto" it calibrates dt (about 0.1 s).
ResolvedScene resolve_scene(const Scene& scene);
// The same without the feasibility check, for run_scene(const Scene&) as tools and tests call
// it: they may run a scene the planner refuses (dt past its bound, to see the watchdog trip).
ResolvedScene resolve_unchecked(const Scene& scene);
// Parses a scene's JSON text (parse_scene_fields) and resolves it.
ResolvedScene resolve_scene_text(std::string_view text);

// The same resolution again from the scene and its calibrated number: no calibration, the
// same parameters bit for bit. Without a number (a run stored before resolutions were kept),
// resolves the scene afresh.
ResolvedScene resolved_again(const Scene& scene, std::optional<double> calibrated_steps);

// From a stored run: the scene's canonical text and its resolution_json text (field errors as
// InvalidInput, JSON syntax as well).
ResolvedScene resolved_from_texts(std::string_view scene_text, std::string_view resolution_text);

// What a store or a spool keeps beside the scene's text: {"steps_per_contact": x} for "auto",
// else {}.
nlohmann::json resolution_json(const ResolvedScene& r);
// Reads it back (InvalidInput on a malformed one).
std::optional<double> calibrated_steps_from_json(const nlohmann::json& resolution);

}  // namespace granlab
