// From a job's finished runs to its result: per amplitude f_c (from T_gran,
// docs/model.md#critical-frequency) and the exponents of E_kin and T_gran, then the amplitude
// scaling when there are several amplitudes. The fits are the analysis library's; this file only
// gathers the points.
#pragma once

#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/critical_exponent.hpp"
#include "analysis/critical_frequency.hpp"
#include "scene/scene.hpp"
#include "store/job_types.hpp"

namespace granlab::daemon {

struct AmplitudeAnalysis {
  double amplitude = 0;
  int runs = 0;
  CriticalFrequency fc;
  std::optional<CriticalExponent> e_kin, t_gran;  // when f_c is determinable
};

// The succeeded runs of one amplitude (others ignored) as the T_gran or E_kin series. Error
// bars are used only when every run has one (a run of one measured cycle has none).
// `exponent_points`: include the runs an f_c search added for the exponent fit.
FrequencySeries series_of(const std::vector<RunRecord>& runs, double amplitude, bool t_gran,
                          bool exponent_points = true);

// f_c is fitted to every run but those added for the exponents: the f_c a search reports is
// the one whose tolerance it checked. The exponents use all runs.
AmplitudeAnalysis analyze_amplitude(const std::vector<RunRecord>& runs, double amplitude);

// The whole result body: {"amplitudes": [...], "scaling": ..., "cost": ...}.
nlohmann::json job_result(JobKind kind, const Scene& scene, const std::vector<RunRecord>& runs);

// {"cpu_seconds", "wall_seconds", "steps", "runs", "cached_runs"}; wall is first start to
// last finish, so it shows what the pool's parallelism bought.
nlohmann::json job_cost(const std::vector<RunRecord>& runs, int grains);  // grains per run

}  // namespace granlab::daemon
