#include "analysis/power_law_onset.hpp"

#include <cmath>
#include <vector>

namespace granlab {
namespace {

struct Profile {
  std::vector<double> f, y, sigma;  // y = log h, sigma = error of log h (empty: unknown)
  double rss(double fc, double* slope = nullptr) const {
    std::vector<double> x;
    for (double fi : f) x.push_back(std::log(fi - fc));
    const LineFit l = fit_line(x, y, sigma);
    if (slope) *slope = l.slope;
    return l.chi2;
  }
};

// Golden-section minimum of a unimodal function on [a, b].
template <class F>
double minimise(F fn, double a, double b) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = fn(c), fd = fn(d);
  for (int i = 0; i < 200 && b - a > 1e-12 * std::abs(b); ++i) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = fn(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = fn(d);
    }
  }
  return 0.5 * (a + b);
}

// The x in [a, b] where fn crosses level, fn(a) on one side and fn(b) on the other.
template <class F>
double crossing(F fn, double level, double a, double b) {
  const bool a_below = fn(a) < level;
  for (int i = 0; i < 200 && std::abs(b - a) > 1e-12 * std::abs(b); ++i) {
    const double m = 0.5 * (a + b);
    ((fn(m) < level) == a_below ? a : b) = m;
  }
  return 0.5 * (a + b);
}

}  // namespace

PowerLawOnset power_law_onset(const FrequencySeries& input, double f_from, double f_to) {
  const FrequencySeries s = validated(input);
  PowerLawOnset r;
  r.quantity = s.quantity;
  r.f_from = f_from;
  r.f_to = f_to;
  Profile p;
  for (const FrequencyPoint& q : s.points)
    if (q.f >= f_from && q.f <= f_to && q.value > 0.0) {
      p.f.push_back(q.f);
      p.y.push_back(std::log(q.value));
      if (s.has_sigma()) p.sigma.push_back(q.sigma / q.value);
    }
  r.points = int(p.f.size());
  if (r.points < 4) {
    r.reason = "a power-law onset (3 parameters) needs at least 4 points with " + r.quantity +
               " > 0 in the range; got " + std::to_string(r.points);
    return r;
  }
  const double f_min = p.f.front();
  const double span = p.f.back() - f_min;
  // f_c between far below the data (λ → large) and just below the lowest point.
  const double lo = std::max(0.0, f_min - 2.0 * span), hi = f_min - 1e-9 * f_min;
  auto rss = [&](double fc) { return p.rss(fc); };
  const double best = minimise(rss, lo, hi);
  const double rss_min = rss(best);
  const int dof = r.points - 3;
  if (best - lo < 1e-6 * span || hi - best < 1e-6 * span) {
    r.reason = "the best onset lies at the edge of the search range (" + std::to_string(best) +
               " Hz): the points do not fix f_c";
    return r;
  }
  const double level = p.sigma.empty() ? rss_min * (1.0 + 1.0 / dof) : rss_min + 1.0;
  if (rss(lo) < level) {
    r.reason = "the fit does not bound f_c from below";
    return r;
  }
  r.fc_low = crossing(rss, level, lo, best);
  r.fc_high = rss(hi) > level ? crossing(rss, level, best, hi) : hi;
  r.fc = {best, 0.5 * (r.fc_high - r.fc_low), r.points};
  p.rss(best, &r.exponent);
  r.determinable = true;
  return r;
}

}  // namespace granlab
