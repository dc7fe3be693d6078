// What the study cost, and where (issue 37): CPU per part of the study from its runs' measured
// costs, the part that cannot run in parallel (the 3 cm search everything at 3 cm waits for,
// then the longest chain, whose runs follow one another), and from both the wall time on 2
// cores and on a 64-core allocation.
#pragma once

#include <ostream>

#include <nlohmann/json.hpp>

#include "study_driver.hpp"

namespace granlab::client {

// {"cpu_seconds", "runs", "cached_runs", "by_part": {part: {"cpu_seconds", "runs"}},
//  "serial_seconds", "wall_seconds": {"2": s, "64": s}}. A run served from the store counts
// what it cost when it was computed: the study's cost, not this call's.
nlohmann::json study_cost(const StudyStatus& status);

// The report's section: the table of parts, the wall estimates, and another preset's beside
// it when given (its results.json "cost").
void study_cost_markdown(std::ostream& out, const nlohmann::json& results,
                         const nlohmann::json& beside);

}  // namespace granlab::client
