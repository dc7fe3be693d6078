#include "jobs/fc_search_plan.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/amplitude_scaling.hpp"
#include "analysis/next_frequency.hpp"
#include "analysis/number_text.hpp"
#include "jobs/job_analysis.hpp"
#include "scene/field_error.hpp"

namespace granlab::daemon {

namespace {
constexpr double kPi = 3.141592653589793;

bool near_measured(double f, const std::vector<RunRecord>& runs, double rel) {
  return std::any_of(runs.begin(), runs.end(),
                     [&](const RunRecord& r) { return std::abs(r.frequency - f) <= rel * f; });
}
}  // namespace

double force_balance_frequency(const Scene& s, double amplitude) {
  double tan_theta = 0;
  if (s.bottom.kind == BottomKind::glued_row) {
    PocketGeometry geo;
    geo.grain_diameter = s.grains.diameter;
    geo.bottom_diameter = s.bottom.diameter;
    tan_theta = std::tan(geo.theta());
  } else if (s.bottom.kind == BottomKind::flat) {
    tan_theta = s.friction.mu_wall;
  }
  if (s.bottom.kind == BottomKind::none)
    throw InvalidInput({{"scene.bottom.kind", "\"none\"",
                         "\"glued_row\" or \"flat\": an f_c search needs a bottom to shake the "
                         "layer"}});
  if (!(tan_theta > 0))
    throw InvalidInput({{"scene.friction.mu_wall", number_text(s.friction.mu_wall),
                         "a value > 0 on a flat bottom: without wall friction the layer never "
                         "locks to the bottom, so there is no onset to search"}});
  if (!(s.gravity.g > 0))
    throw InvalidInput({{"scene.gravity.g", number_text(s.gravity.g),
                         "a value > 0: the onset balances the drive against gravity"}});
  return std::sqrt(s.gravity.g * tan_theta / amplitude) / (2 * kPi);
}

std::vector<double> initial_frequencies(double f0, bool solid_runs_stop) {
  // The line's estimator needs one point that does not join it; every point below onset costs
  // the most (a run's steps go as 1/f, and a dense layer steps slowest), so there is one.
  // Where it stands changes no f_c: a point below the line's onset never joins it
  // (docs/PERFORMANCE.md, "The bracket at 0.6 f0"). Its cost decides:
  // - Solid runs stopped (run.stop_when_solid): at 0.6 f0, where the layer goes cold in the
  //   second window of one period (the first holds the drive's start), 1.25 periods. At
  //   0.8 f0 it cooled later: at 3 cm, standard preset, after the windows from 0.5 (k_n = 1e5),
  //   1.5 and 2.0 (k_n = 1e6, Verlet) and 3.25 periods (Gear), against 0.25 at 0.6 f0 in each,
  //   and at k_n = 1e4 from 1.0. At k_n = 1e6: 3.78e7 drive steps against 5.64e7 (Verlet),
  //   6.04e7 against 1.53e8 (Gear).
  // - Every run to its end (the paper preset, or runs too short to stop early): as high as
  //   the layer is still solid, 0.8 f0, since a run's steps go as 1/f. Just below f0 it would not
  //   be: the bottom layer is locked (the largest grains, d = 0.60 mm, can leave their shallower
  //   pockets from 0.97 f0) but the top layer creeps over it; at 3 cm, k_n = 1e4, 0.9 f0 crept
  //   (T_gran 1.8e-12 J).
  std::vector<double> f{(solid_runs_stop ? 0.6 : 0.8) * f0};
  // Seven points spread evenly over the rising branch, where T_gran is a line: from 1.4 f0
  // (ε ≥ 0.24) to 2.0 f0 (ε ≤ 0.88). The quick preset's 23 runs at 3 cm (0.8-4.5 f0) put the
  // line's lowest point at 1.39 f0: below it the rounded onset lifts T_gran above the line
  // (at 1.3 f0 by 13 σ); at 2.56 f0 T_gran lies 4 % below it. 1 + 7 runs: whole batches for
  // 1, 2, 4 or 8 workers.
  for (int i = 0; i < 7; ++i) f.push_back((1.4 + 0.1 * i) * f0);
  return f;
}

FcSearchStep next_fc_search_step(const JobRequest& req, const std::vector<RunRecord>& runs,
                                 int batch) {
  FcSearchStep step;
  const int failed = int(std::count_if(
      runs.begin(), runs.end(), [](const RunRecord& r) { return r.state == RunState::failed; }));
  const bool exponent_phase = std::any_of(runs.begin(), runs.end(), [](const RunRecord& r) {
    return r.purpose == RunPurpose::exponent;
  });
  const AmplitudeAnalysis a = analyze_amplitude(runs, req.amplitude);
  const CriticalFrequency& cf = a.fc;
  const double rel = cf.determinable ? cf.sigma_total / cf.fc.value : INFINITY;
  step.converged = cf.determinable && rel <= req.tolerance;

  if (exponent_phase) {
    step.finished = true;
    step.message = "f_c = " + number_text(cf.fc.value) + " ± " + number_text(cf.sigma_total) +
                   " Hz (" + number_text(100 * rel) + " %); exponent points done";
    return step;
  }
  if (step.converged) {
    // Points above f_c, log-spaced in ε from where ε stops being mostly σ(f_c) up to 3.
    const double fc = cf.fc.value;
    const double eps_lo = std::max(0.05, 2.5 * rel);
    const int n = req.exponent_points;
    for (int i = 0; i < n; ++i) {
      const double eps = n == 1 ? 3.0 : eps_lo * std::pow(3.0 / eps_lo, double(i) / (n - 1));
      const double f = fc * (1 + eps);
      if (!near_measured(f, runs, 0.03)) step.frequencies.push_back(f);
    }
    step.purpose = RunPurpose::exponent;
    step.message = "f_c = " + number_text(fc) + " ± " + number_text(cf.sigma_total) + " Hz (" +
                   number_text(100 * rel) + " %), within the tolerance; adding " +
                   std::to_string(step.frequencies.size()) + " points for the exponents";
    if (step.frequencies.empty()) step.finished = true;
    return step;
  }
  const int remaining = req.max_runs - int(runs.size());
  if (remaining <= 0) {
    step.finished = true;
    step.message = "stopped after " + std::to_string(runs.size()) + " runs (max_runs) " +
                   (cf.determinable ? "at σ(f_c)/f_c = " + number_text(100 * rel) + " %"
                                    : std::string("without a determinable f_c: ") + cf.reason);
    return step;
  }
  SearchRange range;
  double lo = INFINITY, hi = 0, solid = 0;
  for (const RunRecord& r : runs) {
    lo = std::min(lo, r.frequency), hi = std::max(hi, r.frequency);
    if (r.state == RunState::succeeded && r.summary.is_object() && r.summary.contains("solid_stop"))
      solid = std::max(solid, r.frequency);
  }
  // A layer that stopped as solid at f is solid at every lower f: a point below it would be
  // one more solid point, and the fit needs only one.
  range.f_low = std::max(lo / 3, solid);
  range.f_high = hi * 3;
  // The line holds over ε ~ 0.2-1 (the first batch's comment): a point below would lie above
  // it and end it, one above would start it low (the quick preset's T_gran at ε = 1.3 lies
  // 4 %, 13 σ, below the line through ε = 0.24-0.8 at 3 cm).
  range.epsilon_min = 0.2;
  range.epsilon_max = 1.0;
  const auto suggestions = next_frequencies(cf, range, std::min(batch, remaining));
  for (const auto& s : suggestions)
    if (!near_measured(s.f, runs, 0.005)) step.frequencies.push_back(s.f);
  if (step.frequencies.empty()) {
    step.finished = true;
    step.message = "no frequency left that would reduce σ(f_c)" +
                   (cf.determinable ? " (at " + number_text(100 * rel) + " %)" : std::string());
    return step;
  }
  step.message =
      (cf.determinable ? "f_c = " + number_text(cf.fc.value) + " ± " + number_text(cf.sigma_total) +
                             " Hz (" + number_text(100 * rel) + " %)"
                       : "f_c not yet determinable (" + cf.reason + ")") +
      "; adding " + std::to_string(step.frequencies.size()) + " runs" +
      (failed ? " (" + std::to_string(failed) + " failed so far)" : "");
  return step;
}

}  // namespace granlab::daemon
