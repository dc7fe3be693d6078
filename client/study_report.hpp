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
// `beside`: another preset's results of the same study (its results.json), or null: the
// verdict table then has a column for each, and marks the verdicts that differ.
std::string study_report_markdown(const nlohmann::json& results, const std::string& command,
                                  const std::vector<std::string>& figures,
                                  const nlohmann::json& beside = nullptr);

}  // namespace granlab::client
