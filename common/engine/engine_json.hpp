// The engine's results as JSON, for granlab-sim's summary, the daemon's store and API: the one
// place the engine renders its types as JSON, so the other engine headers stay free of
// nlohmann-json (as analysis_json.hpp does for the analysis).
#pragma once

#include <optional>

#include <nlohmann/json.hpp>

#include "engine/effect_set.hpp"
#include "engine/engine_run.hpp"
#include "engine/estimate.hpp"
#include "engine/watchdog.hpp"

namespace granlab {

// {"value", "sigma"}, each null when not finite: the one rendering of a number with its error
// that every layer above uses (run results, fits, the API's job results).
nlohmann::json value_sigma_json(double value, double sigma);
// value_sigma_json plus "count", the independent pieces it was estimated from.
nlohmann::json to_json(const Estimate& e);
// The one reader of that rendering: none unless "value" is a number; sigma NaN when null or
// absent (not determinable), count 0 when absent.
std::optional<Estimate> estimate_from_json(const nlohmann::json& j);

nlohmann::json to_json(const EffectSet& effects);
nlohmann::json to_json(const WatchdogDiagnostic& d);
nlohmann::json to_json(const RunResult& r);
// The time step and what bounds it (dt, its stable bound, t_c, steps per contact, γ_s with its
// cap), for a run's summary and `granlab scene check`: one spelling of each key.
nlohmann::json time_step_json(const RunParameters& p);
// The tangential spring's derived constants (docs/model.md#tangential-spring), for a run's
// summary and `granlab scene check`; null without a spring.
nlohmann::json spring_json(const RunParameters& p);

}  // namespace granlab
