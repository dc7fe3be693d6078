// The slow up/down chains at 3 cm read cycle by cycle (issue 37): the loop's width ln(down/up)
// at each waiting time after a step in f, per packing, extrapolated to an infinitely slow
// ramp; the packings' own scatter beside it; and each step's relaxation time against ε. A loop
// that shrinks as the ramp slows is relaxation; one that remains is hysteresis.
#pragma once

#include <ostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "study_driver.hpp"

namespace granlab::client {

// The waiting times the loop is read at (cycles after the step; each window 4 cycles), up to
// the plan's own longest.
inline const std::vector<int>& slow_hysteresis_waits() {
  static const std::vector<int> w = {0, 8, 16, 32, 64};
  return w;
}

// {"computed": false, "reason"} without slow chains; else {"fc", "seeds", "waits", "width",
// "infinite_wait", "packing_scatter", "verdict", "hysteretic", "curves", "relaxation"}.
nlohmann::json slow_hysteresis(const StudyPlan& plan, const StudyStatus& status);

// The report's section on it (nothing when not computed).
void slow_hysteresis_markdown(std::ostream& out, const nlohmann::json& slow);

}  // namespace granlab::client
