// docs/REPRODUCTION.md from the study's results (study_results.hpp): for each claim of the
// paper, the paper's value, ours with σ and a verdict — agrees within 2σ, or differs by so
// many σ — with the preset's measured systematic error beside it.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace granlab::client {

// `command`: the command line that produced the results, printed in the report.
// `figures`: PNG names in reproduction/ beside the report (study_figures.hpp), shown at its end.
std::string study_report_markdown(const nlohmann::json& results, const std::string& command,
                                  const std::vector<std::string>& figures);

}  // namespace granlab::client
