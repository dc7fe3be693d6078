#include "analysis/student_t.hpp"

#include <cmath>
#include <stdexcept>

namespace granlab {
namespace {

constexpr double kPi = 3.14159265358979323846;

// P(0 <= T <= t) by Simpson's rule on the density; the density is smooth and t is moderate
// (quantiles up to 99.99 %), so 2000 intervals give ~1e-10 absolute accuracy.
double t_central_mass(double t, int dof) {
  const double nu = dof;
  const double log_norm =
      std::lgamma(0.5 * (nu + 1.0)) - std::lgamma(0.5 * nu) - 0.5 * std::log(nu * kPi);
  auto density = [&](double x) {
    return std::exp(log_norm - 0.5 * (nu + 1.0) * std::log1p(x * x / nu));
  };
  const int n = 2000;
  const double h = t / n;
  double sum = density(0.0) + density(t);
  for (int i = 1; i < n; ++i) sum += density(i * h) * (i % 2 ? 4.0 : 2.0);
  return sum * h / 3.0;
}

template <class Cdf>
double invert(double p, Cdf cdf, double hi) {
  double lo = 0.0;
  while (cdf(hi) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normal_quantile: p outside (0, 1)");
  if (p < 0.5) return -normal_quantile(1.0 - p);
  auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  return invert(p, cdf, 4.0);
}

double student_t_quantile(double p, int dof) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("student_t_quantile: p outside (0, 1)");
  if (dof < 1) throw std::invalid_argument("student_t_quantile: dof < 1");
  if (p < 0.5) return -student_t_quantile(1.0 - p, dof);
  if (dof > 1000) return normal_quantile(p);
  auto cdf = [dof](double x) { return 0.5 + t_central_mass(x, dof); };
  return invert(p, cdf, 4.0);
}

}  // namespace granlab
