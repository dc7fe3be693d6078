#include "analysis/next_frequency.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "scene/field_error.hpp"

namespace granlab {
namespace {

bool far_from(const std::vector<double>& measured, double f, double spacing) {
  return std::none_of(measured.begin(), measured.end(),
                      [&](double m) { return std::abs(m - f) < spacing * m; });
}

// Points spread evenly (in log f) over [lo, hi], skipping what is measured.
std::vector<FrequencySuggestion> spread(const std::vector<double>& measured, double lo, double hi,
                                        int count, double spacing, const std::string& why) {
  std::vector<FrequencySuggestion> out;
  std::vector<double> taken = measured;
  for (int slots = count; int(out.size()) < count && slots <= 8 * count + 8; ++slots) {
    out.clear();
    taken = measured;
    for (int i = 0; i < slots && int(out.size()) < count; ++i) {
      const double f =
          slots == 1 ? std::sqrt(lo * hi) : lo * std::pow(hi / lo, double(i) / double(slots - 1));
      if (far_from(taken, f, spacing)) {
        out.push_back({f, 0.0, why});
        taken.push_back(f);
      }
    }
  }
  return out;
}

double fc_sigma_with(const Eigen::Matrix2d& fisher, double scale, double intercept, double slope) {
  const Eigen::Matrix2d cov = fisher.inverse() * scale;
  const double x0 = -intercept / slope;
  const double v = (cov(0, 0) + 2 * x0 * cov(0, 1) + x0 * x0 * cov(1, 1)) / (slope * slope);
  return std::sqrt(std::max(0.0, v));
}

// Greedy: the frequencies in [lo, hi] whose new points, predicted on the line through the
// points from first_above_onset up with the median weight, most reduce σ of its root.
std::vector<FrequencySuggestion> sigma_reducing(const CriticalFrequency& r,
                                                std::vector<double> measured, double lo, double hi,
                                                int count, double spacing, double sigma_now) {
  // Fisher matrix of the current line in units where the points' variance is 1 (scatter
  // estimated) or their σ² (given), so a new point carries the typical weight.
  const FrequencySeries& s = r.series;
  Eigen::Matrix2d fisher = Eigen::Matrix2d::Zero();
  std::vector<double> weights;
  for (size_t i = size_t(r.first_above_onset); i < size_t(r.window_end); ++i) {
    const double w = s.has_sigma() ? 1.0 / (s.points[i].sigma * s.points[i].sigma) : 1.0;
    const Eigen::Vector2d row(1.0, s.points[i].f);
    fisher += w * row * row.transpose();
    weights.push_back(w);
  }
  std::vector<FrequencySuggestion> out;
  if (weights.empty() || !(hi > lo)) return out;
  std::nth_element(weights.begin(), weights.begin() + long(weights.size() / 2), weights.end());
  const double w_new = weights[weights.size() / 2];
  for (int k = 0; k < count; ++k) {
    double best_f = 0, best_sigma = INFINITY;
    for (int i = 0; i <= 400; ++i) {
      const double f = lo + (hi - lo) * i / 400.0;
      if (!far_from(measured, f, spacing)) continue;
      const Eigen::Vector2d row(1.0, f);
      const double sig = fc_sigma_with(fisher + w_new * row * row.transpose(), r.line.scale,
                                       r.line.intercept, r.line.slope);
      if (sig < best_sigma) {
        best_sigma = sig;
        best_f = f;
      }
    }
    if (!std::isfinite(best_sigma)) break;
    const Eigen::Vector2d row(1.0, best_f);
    fisher += w_new * row * row.transpose();
    measured.push_back(best_f);
    std::ostringstream why;
    why.precision(3);
    why << "reduces σ(f_c) from " << (out.empty() ? sigma_now : out.back().predicted_sigma)
        << " to " << best_sigma << " Hz (predicted)";
    out.push_back({best_f, best_sigma, why.str()});
  }
  return out;
}

}  // namespace

std::vector<FrequencySuggestion> next_frequencies(const CriticalFrequency& r,
                                                  const SearchRange& range, int count) {
  if (!(range.f_low > 0.0 && range.f_high > range.f_low && std::isfinite(range.f_high)))
    throw InvalidInput({{"range", std::to_string(range.f_low) + ".." + std::to_string(range.f_high),
                         "0 < f_low < f_high (Hz)"}});
  std::vector<double> measured;
  for (const FrequencyPoint& p : r.series.points) measured.push_back(p.f);
  const double sp = range.min_spacing;
  if (count <= 0) return {};

  if (!r.determinable) {
    if (std::isfinite(r.above)) {  // no onset yet: go up
      const double lo = std::min(range.f_high, r.above * (1 + 2 * sp));
      return spread(measured, lo, range.f_high, count, sp,
                    "no onset below " + std::to_string(r.above) + " Hz: look higher");
    }
    if (std::isfinite(r.below)) {  // every point on the line: bracket f_c from below
      // One point below the extrapolated root is all the estimator needs (it cannot join the
      // line); a second would be one more solid run. It goes below the root by half the
      // distance up to the lowest point, or by 3 σ of the root if that is more. The rest of
      // the batch goes where it most reduces σ of the line's root, above the lowest point.
      const double root =
          std::isfinite(r.extrapolated) && r.extrapolated > 0 ? r.extrapolated : range.f_low;
      const double sigma_root = std::isfinite(r.line.root().sigma) ? r.line.root().sigma : 0.0;
      const double below_root = root - std::max(0.5 * (r.below - root), 3 * sigma_root);
      const double f = std::max(range.f_low, std::min(r.below * (1 - 2 * sp), below_root));
      std::vector<FrequencySuggestion> out{
          {f, 0.0, "every point above onset: one point below the root brackets f_c"}};
      measured.push_back(f);
      const double hi = std::min(range.f_high, root * (1.0 + range.epsilon_max));
      const double lo = std::max(r.below, root * (1.0 + range.epsilon_min));
      for (auto& s : sigma_reducing(r, measured, lo, hi, count - 1, sp, sigma_root))
        out.push_back(std::move(s));
      return out;
    }
    return spread(measured, range.f_low, range.f_high, count, sp,
                  "too few points for a line: cover the range");
  }

  // Below the highest point that does not join the line a new point can never join it (the
  // line grows from the top down and stops at the first point that fails), so it would add
  // one more solid or creeping point and nothing to σ(f_c).
  const double last_out = r.series.points[size_t(std::max(0, r.first_above_onset - 1))].f;
  const double lo = std::max({range.f_low, r.fc.value + 2.0 * r.sigma_total,
                              r.fc.value * (1.0 + range.epsilon_min), last_out * (1 + sp)});
  const double hi = std::min(range.f_high, r.fc.value * (1.0 + range.epsilon_max));
  return sigma_reducing(r, measured, lo, hi, count, sp, r.fc.sigma);
}

}  // namespace granlab
