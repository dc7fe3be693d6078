// A job's result as the API gives it (GET /v1/jobs/{id}/result; docs/api.md), read once into
// a type: per amplitude f_c and the two exponents as Estimates, the job's cost. The analysis
// details (fits, windows, scaling, the search's record) stay JSON: they are printed and
// plotted as they are, not computed with.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/estimate.hpp"

namespace granlab::api {

struct JobCost {
  double cpu_seconds = 0, wall_seconds = 0;
  double steps = 0, grain_steps = 0;
  std::int64_t runs = 0, cached_runs = 0, solid_stops = 0, converged_stops = 0;
};

struct AmplitudeResult {
  double amplitude = 0;
  int points = 0;                                       // runs with a measurement
  std::optional<Estimate> fc;                           // none when f_c is not determinable
  std::optional<Estimate> lambda_e_kin, lambda_t_gran;  // the critical exponents
  nlohmann::json exponents;  // both, as the reply has them (null where none)
  nlohmann::json analysis;   // the fits behind them
};

struct JobResult {
  std::int64_t job_id = 0;
  std::string kind, state;
  JobCost cost;
  std::vector<AmplitudeResult> amplitudes;        // a sweep's or a search's
  std::optional<Estimate> run_e_kin, run_t_gran;  // a job of one run
  nlohmann::json body;                            // the whole reply, for what is shown as it is

  const AmplitudeResult* first_amplitude() const {
    return amplitudes.empty() ? nullptr : &amplitudes.front();
  }
};

// std::runtime_error naming a missing or mistyped field.
JobResult job_result_from_json(const nlohmann::json& body);

}  // namespace granlab::api
