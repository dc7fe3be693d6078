// The body of POST /v1/jobs, read strictly: every problem is a FieldError with its path
// ("scene.drive.frequency", "frequencies[2]"), and the scene is checked by the engine's own
// validator and feasibility rules (resolve_scene, check_feasible), not by a second copy here.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/job_limits.hpp"
#include "scene/scene.hpp"
#include "store/job_types.hpp"

namespace granlab::daemon {

struct JobRequest {
  JobKind kind = JobKind::run;
  nlohmann::json scene;  // canonical JSON of the scene as given (drive fields are overridden)
  std::string preset;    // the preset the scene started from (not part of its identity)
  // sweep
  std::vector<double> amplitudes, frequencies;
  // Run the frequencies in the order given, each from the previous run's end state (at each
  // amplitude; the first from the settled layer): f up against f down for hysteresis.
  bool chain = false;
  // fc_search
  double amplitude = 0;
  double tolerance = 0.02;  // relative σ(f_c)/f_c to reach
  int max_runs = 40;
  int exponent_points = 6;  // runs added above f_c for the exponent fit
  // run and sweep: every run the request implies, planned (its scene resolved) as the request
  // was read; a sweep's by amplitude, then frequency. Not part of the stored request.
  std::vector<NewRun> runs;
};

// A request read again from the store needs no runs planned: they are stored already.
enum class RequestRuns { planned, stored };
JobRequest parse_job_request(const nlohmann::json& body, const JobLimits& limits = {},
                             RequestRuns runs = RequestRuns::planned);
nlohmann::json to_json(const JobRequest& r);  // the stored, canonical form of the request

// The scene of one run: the job's scene driven at (amplitude, frequency), checked for
// feasibility and against the per-run limits. Throws InvalidInput with paths under
// `path_prefix`.
NewRun plan_run(const JobRequest& r, double amplitude, double frequency, RunPurpose purpose,
                const JobLimits& limits = {}, const std::string& path_prefix = "scene.");

}  // namespace granlab::daemon
