// The JSON forms of the analysis results: one schema for the daemon's stored results, the
// client's `--json` output and scripts. Every fitted number is {"value", "sigma"}; a result
// that could not be determined has "determinable": false, a "reason" and no made-up numbers.
#pragma once

#include <nlohmann/json.hpp>

#include "analysis/amplitude_scaling.hpp"
#include "analysis/critical_exponent.hpp"
#include "analysis/critical_frequency.hpp"
#include "analysis/hysteresis.hpp"
#include "analysis/next_frequency.hpp"
#include "analysis/power_law_onset.hpp"

namespace granlab {

nlohmann::json to_json(const LineFit& fit);
nlohmann::json to_json(const CriticalFrequency& r);
nlohmann::json to_json(const CriticalExponent& r);
nlohmann::json to_json(const PowerLawOnset& r);
nlohmann::json to_json(const AmplitudeScaling& r);
nlohmann::json to_json(const Collapse& c);
nlohmann::json to_json(const Hysteresis& h);
nlohmann::json to_json(const std::vector<FrequencySuggestion>& s);

}  // namespace granlab
