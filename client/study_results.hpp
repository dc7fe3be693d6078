// The study's numbers from its ended jobs (docs/reproduction/results.json): f_c and the
// exponents at each amplitude, the amplitude scaling, the exponents' means over amplitudes,
// the E_kin/A0 against Γ' collapse and its zero crossing (both readings of Γ'), the high-ε
// exponent at 3 cm, and each sensitivity shift of f_c, every one as {value, sigma}.
#pragma once

#include <nlohmann/json.hpp>

#include "study_driver.hpp"

namespace granlab::client {

nlohmann::json study_results(const StudyPlan& plan, const StudyStatus& status);

}  // namespace granlab::client
