// The f_c search (one amplitude): the daemon picks the frequencies itself. It starts around
// the force-balance estimate (A0 ω² = g tan Θ, docs/model.md#motion-threshold), one point below
// it and seven above, then asks the analysis where a new point most reduces σ(f_c) until
// σ(f_c)/f_c is below the requested tolerance, then adds points above f_c, log-spaced in ε up
// to 3, for the exponent fit.
#pragma once

#include <string>
#include <vector>

#include "jobs/job_request.hpp"
#include "scene/scene.hpp"
#include "store/job_types.hpp"

namespace granlab::daemon {

// f at which A0 ω²/g = tan Θ: Θ the pocket angle between glued spheres, or atan(μ_wall) on a
// flat bottom. Throws InvalidInput when the scene has no such onset (no bottom, no gravity).
double force_balance_frequency(const Scene& scene, double amplitude);

// The first frequencies: one point below the estimate, where the layer cannot flow, to
// bracket f_c, and the rest spread over the rising branch above it, for the line.
// `solid_runs_stop`: whether the bracket's run can stop early as solid (run.stop_when_solid,
// with cycles to spare), which decides where it is cheapest.
std::vector<double> initial_frequencies(double f_estimate, bool solid_runs_stop = true);

struct FcSearchStep {
  bool finished = false;
  bool converged = false;  // σ(f_c)/f_c reached the tolerance
  std::string message;     // for the job's events
  std::vector<double> frequencies;
  RunPurpose purpose = RunPurpose::search;
};

// What to do once every run of the job so far has ended. `batch`: how many runs to add at a
// time (the number of workers keeps them all busy).
FcSearchStep next_fc_search_step(const JobRequest& request, const std::vector<RunRecord>& runs,
                                 int batch);

}  // namespace granlab::daemon
