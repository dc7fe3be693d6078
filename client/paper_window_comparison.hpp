// f_c at 3 and 7 cm compared like with like with the paper: its fig. 4b points read by the
// same estimator as ours (the join rule), and our points of that amplitude (the search's and
// the exponent runs') fitted over the window the paper's line covers. T_gran is convex near
// onset, so f_c from different windows differ by more than their σ (docs/REPRODUCTION.md).
#pragma once

#include <nlohmann/json.hpp>

#include "study_driver.hpp"

namespace granlab::client {

// {"A0=3cm": {"paper": {value, sigma, window_hz: [lo, hi], points}, "ours": {...},
// "difference": {value, sigma}}, "A0=7cm": ...}; an amplitude without an ended job is left
// out. Not the join rule on all our points: with the exponent runs up to ε = 3 it would
// reach into the curved part of T_gran(f) that the paper's points do not cover.
nlohmann::json paper_window_comparison(const StudyStatus& status);

}  // namespace granlab::client
