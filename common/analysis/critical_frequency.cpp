#include "analysis/critical_frequency.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "analysis/number_text.hpp"
#include "analysis/student_t.hpp"
#include "scene/field_error.hpp"

namespace granlab {
namespace {

struct Columns {
  std::vector<double> f, y, sigma;
};

Columns columns(const FrequencySeries& s, int first, int last) {  // points [first, last)
  Columns c;
  for (int i = first; i < last; ++i) {
    c.f.push_back(s.points[size_t(i)].f);
    c.y.push_back(s.points[size_t(i)].value);
    if (s.has_sigma()) c.sigma.push_back(s.points[size_t(i)].sigma);
  }
  return c;
}

LineFit fit_range(const FrequencySeries& s, int first, int last) {
  const Columns c = columns(s, first, last);
  return fit_line(c.f, c.y, c.sigma);
}

// Whether point k is consistent with the line through the points above it.
bool joins(const FrequencySeries& s, int k, const LineFit& line, double probability) {
  const FrequencyPoint& p = s.points[size_t(k)];
  if (!(p.f > line.root().value)) return false;  // below the line's own onset: solid branch
  const double point_var = s.has_sigma() ? p.sigma * p.sigma * line.scale : line.scale;
  const double spread = std::sqrt(point_var + std::pow(line.sigma_at(p.f), 2));
  const double tail = 0.5 * (1.0 + probability);
  const double q = line.scatter_estimated ? student_t_quantile(tail, std::max(1, line.dof))
                                          : normal_quantile(tail);
  return std::abs(p.value - line.at(p.f)) <= q * spread;
}

bool rises(const LineFit& line) {
  return line.slope > 0.0 && line.slope > 2.0 * std::sqrt(line.cov(1, 1));
}

// The points [first, last) of the caller's window; throws for a window that is no interval.
std::pair<int, int> window_points(const FrequencySeries& s, const OnsetOptions& opt) {
  const double lo = std::isnan(opt.window_low) ? -HUGE_VAL : opt.window_low;
  const double hi = std::isnan(opt.window_high) ? HUGE_VAL : opt.window_high;
  if (!(lo < hi))
    throw InvalidInput({{"window", number_text(opt.window_low) + ":" + number_text(opt.window_high),
                         "low < high, in Hz (either end may be left open)"}});
  int first = 0, last = int(s.points.size());
  while (first < last && s.points[size_t(first)].f < lo) ++first;
  while (last > first && s.points[size_t(last - 1)].f > hi) --last;
  return {first, last};
}

std::string window_text(const OnsetOptions& opt) {
  auto end = [](double f) { return std::isnan(f) ? std::string("open") : number_text(f); };
  return "the window " + end(opt.window_low) + " to " + end(opt.window_high) + " Hz";
}

void add_variation(CriticalFrequency& r, const char* change, int first, int last, bool below) {
  if (last - first < 3) return;
  const LineFit line = fit_range(r.series, first, last);
  OnsetVariation v{change, last - first, line.root().value, 0.0, below};
  v.shift = v.fc - r.fc.value;
  r.variations.push_back(v);
}

}  // namespace

CriticalFrequency critical_frequency(const FrequencySeries& input, const OnsetOptions& opt) {
  CriticalFrequency r;
  r.series = validated(input);
  r.quantity = r.series.quantity;
  const FrequencySeries& s = r.series;
  const int n = int(s.points.size());
  const int need = std::max(3, opt.min_points);
  if (n < need) {
    r.reason = "a line above onset needs at least " + std::to_string(need) + " points; got " +
               std::to_string(n);
    return r;
  }
  int first = 0, last = n;
  if (opt.fixed_window()) {
    std::tie(first, last) = window_points(s, opt);
    r.window_fixed = true;
    if (last - first < need) {
      r.reason = "a line above onset needs at least " + std::to_string(need) + " points; " +
                 window_text(opt) + " holds " + std::to_string(last - first);
      return r;
    }
  } else {
    // Without error bars the scatter comes from the residuals: start with 4 points (2 dof).
    first = n - std::min(n, s.has_sigma() ? need : std::max(need, 4));
  }
  r.line = fit_range(s, first, last);
  if (!rises(r.line)) {
    r.reason = "no onset: " + r.quantity + " does not rise with f over " +
               (r.window_fixed ? window_text(opt)
                               : "the highest " + std::to_string(n - first) + " points") +
               " (slope " + number_text(r.line.slope) + " ± " +
               number_text(std::sqrt(r.line.cov(1, 1))) + " per Hz); measure at higher frequencies";
    r.above = s.points[size_t(last - 1)].f;
    return r;
  }
  while (!r.window_fixed && first > 0 && joins(s, first - 1, r.line, opt.join_probability)) {
    --first;
    r.line = fit_range(s, first, n);
  }
  r.first_above_onset = first;
  r.window_end = last;
  r.residuals.clear();
  for (const FrequencyPoint& p : s.points) r.residuals.push_back(p.value - r.line.at(p.f));
  r.fc = r.line.root();
  if (first == 0) {
    r.reason =
        std::string(r.window_fixed ? "no point lies below the window"
                                   : "every point lies on the rising line, none below onset") +
        ", so f_c is not bracketed: the line extrapolates to " + number_text(r.fc.value) +
        " Hz; measure below " + number_text(s.points.front().f) + " Hz";
    r.extrapolated = r.fc.value;
    r.below = s.points.front().f;
    r.fc = Estimate{};
    return r;
  }
  if (!(r.fc.value > 0.0) || !std::isfinite(r.fc.sigma)) {
    r.reason = "the line through the points above onset does not cross zero at f > 0 (root " +
               number_text(r.fc.value) + " Hz)";
    r.fc = Estimate{};
    return r;
  }
  r.determinable = true;
  add_variation(r, "without the lowest point above onset", first + 1, last, false);
  add_variation(r, "without the highest point", first, last - 1, false);
  add_variation(r, "with the highest point judged below onset", first - 1, last, true);
  r.selection_shift = 0.0;
  for (const OnsetVariation& v : r.variations)
    if (!v.adds_point_below_onset)
      r.selection_shift = std::max(r.selection_shift, std::abs(v.shift));
  r.sigma_total = std::hypot(r.fc.sigma, r.selection_shift);
  const double half = r.line.quantile95() * r.fc.sigma;
  r.ci95_low = r.fc.value - half;
  r.ci95_high = r.fc.value + half;
  return r;
}

}  // namespace granlab
