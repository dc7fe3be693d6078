// The paper's study as a list of jobs (`granlab reproduce ristow1997`): one f_c search per
// amplitude of the paper (0.5 to 9 cm), the sensitivity searches at 3 cm (μ = 0 and 1,
// another e_n, L = 7.56 and 15.12 cm), and, once the 3 cm search has its f_c, a sweep at
// ε = 3 to 10 there for the high-ε exponent and two chained sweeps through f_c, f up and f
// down, each run from the previous one's end state, for hysteresis; and the same slowly (64
// cycles per step) over three packings, to tell hysteresis from slow relaxation. Plain data: the
// driver submits the requests, the daemon caches their runs, so planning the same study again costs
// nothing.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/job_result.hpp"

#include "study_keys.hpp"

namespace granlab::client {

struct StudyItem {
  std::string key;         // stable: the study's state file and results name items by it
  std::string claim;       // what of the paper it measures
  nlohmann::json request;  // the job body; null until `after` has its result
  // For an item planned from another's result: that item's key, and the request from its
  // job's result.
  std::string after;
  std::function<nlohmann::json(const api::JobResult& result)> plan_after;
};

struct StudyOptions {
  std::string accuracy = "standard";
  // Field overrides for every scene (KEY=VALUE as `--set`): e.g. a smaller layer for a test.
  std::vector<std::pair<std::string, nlohmann::json>> sets;
  std::vector<double> amplitudes = paper_amplitudes();
  bool sensitivity = true;
  bool causes = true;  // the candidate-cause searches at 3 cm (with sensitivity only)
  // The slow up/down chains at 3 cm (with sensitivity only): packings, and the longest
  // waiting time after each step in f (cycles).
  int hysteresis_seeds = 3;
  int hysteresis_wait_cycles = 64;
};

// The slow chains' window: cycles averaged at each waiting time.
inline constexpr int kSlowWindowCycles = 4;

struct StudyPlan {
  std::string name;  // "ristow1997"
  StudyOptions options;
  std::vector<StudyItem> items;
  const StudyItem* find(const std::string& key) const;
};

// Throws InvalidInput for an unknown study or accuracy preset.
StudyPlan study_plan(const std::string& name, const StudyOptions& options);

}  // namespace granlab::client
