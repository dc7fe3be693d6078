// The report's figures from the study's own data, in the style of the paper's (gnuplot, PNG):
// T_gran and E_kin against f at 7 and 3 cm with f_c; f_c against A0 (log–log) with the fit,
// the A0 f_c² = const. line and the force-balance line for Θ = 11.5°; E_kin/A0 against Γ'
// at 1, 3 and 7 cm; E_kin and T_gran against ε with the fitted exponents.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study_driver.hpp"

namespace granlab::client {

// Writes the PNGs into `dir` and returns their file names; throws std::runtime_error with
// gnuplot's message when it fails.
// `beside`: another preset's results.json of the study (or null): its f_c drawn in fig. 5.
std::vector<std::string> write_study_figures(const StudyStatus& status,
                                             const nlohmann::json& results,
                                             const std::filesystem::path& dir,
                                             const nlohmann::json& beside = nullptr);

}  // namespace granlab::client
