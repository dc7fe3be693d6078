#include "analysis/amplitude_scaling.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/number_text.hpp"
#include "analysis/weighted_mean.hpp"
#include "scene/field_error.hpp"

namespace granlab {
namespace {

constexpr double kTwoPi = 6.283185307179586;

ConstantOverAmplitudes weighted_constant(std::vector<double> v, std::vector<double> s) {
  ConstantOverAmplitudes c;
  c.values = v;
  c.sigmas = s;
  c.dof = int(v.size()) - 1;
  if (std::all_of(s.begin(), s.end(), [](double x) { return x > 0.0; })) {
    std::vector<Estimate> e;
    for (size_t i = 0; i < v.size(); ++i) e.push_back({v[i], s[i], 1});
    const WeightedMean m = weighted_mean(e);
    c.mean = {m.mean.value, m.birge_sigma(), int(v.size())};
    c.chi2 = m.chi2;
    c.dof = m.dof;  // an infinite σ carries no weight
    return c;
  }
  // Without every σ: the plain mean, its error from the scatter.
  double sum = 0;
  for (const double x : v) sum += x;
  c.mean.value = sum / double(v.size());
  c.mean.count = int(v.size());
  double ss = 0;
  for (const double x : v) ss += (x - c.mean.value) * (x - c.mean.value);
  c.mean.sigma = c.dof > 0 ? std::sqrt(ss / c.dof / double(v.size()))
                           : std::numeric_limits<double>::quiet_NaN();
  return c;
}

// rms of ln(y_a/y_b) over every ordered pair of curves, y_b interpolated log-linearly in x.
std::pair<double, int> pairwise_log_rms(const std::vector<std::vector<double>>& xs,
                                        const std::vector<std::vector<double>>& ys) {
  double sum = 0;
  int count = 0;
  for (size_t a = 0; a < xs.size(); ++a)
    for (size_t b = 0; b < xs.size(); ++b) {
      if (a == b || xs[b].size() < 2) continue;
      for (size_t i = 0; i < xs[a].size(); ++i) {
        const double x = xs[a][i];
        if (!(ys[a][i] > 0.0)) continue;
        const auto hi = std::upper_bound(xs[b].begin(), xs[b].end(), x);
        if (hi == xs[b].begin() || hi == xs[b].end()) continue;
        const size_t j = size_t(hi - xs[b].begin());
        if (!(ys[b][j - 1] > 0.0 && ys[b][j] > 0.0)) continue;
        const double t = (x - xs[b][j - 1]) / (xs[b][j] - xs[b][j - 1]);
        const double ly = (1 - t) * std::log(ys[b][j - 1]) + t * std::log(ys[b][j]);
        const double d = std::log(ys[a][i]) - ly;
        sum += d * d;
        ++count;
      }
    }
  return {count ? std::sqrt(sum / count) : std::numeric_limits<double>::quiet_NaN(), count};
}

}  // namespace

double PocketGeometry::theta() const {
  return std::asin(bottom_diameter / (grain_diameter + bottom_diameter));
}

AmplitudeScaling amplitude_scaling(std::vector<AmplitudePoint> pts, const PocketGeometry& geo) {
  std::vector<FieldError> bad;
  size_t with_sigma = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const std::string at = "amplitudes[" + std::to_string(i) + "].";
    const AmplitudePoint& p = pts[i];
    if (!std::isfinite(p.a0) || p.a0 <= 0.0)
      bad.push_back({at + "a0", number_text(p.a0, 6), "a finite amplitude > 0 (m)"});
    if (!std::isfinite(p.fc) || p.fc <= 0.0)
      bad.push_back({at + "fc", number_text(p.fc, 6), "a finite critical frequency > 0 (Hz)"});
    if (!std::isfinite(p.fc_sigma) || p.fc_sigma < 0.0)
      bad.push_back(
          {at + "fc_sigma", number_text(p.fc_sigma, 6), "a finite standard error >= 0 (Hz)"});
    if (p.fc_sigma > 0.0) ++with_sigma;
  }
  if (with_sigma != 0 && with_sigma != pts.size())
    bad.push_back({"amplitudes[].fc_sigma",
                   std::to_string(with_sigma) + " of " + std::to_string(pts.size()) + " given",
                   "an error on every f_c or on none"});
  std::sort(pts.begin(), pts.end(),
            [](const AmplitudePoint& a, const AmplitudePoint& b) { return a.a0 < b.a0; });
  for (size_t i = 1; i < pts.size(); ++i)
    if (pts[i].a0 == pts[i - 1].a0)
      bad.push_back({"amplitudes[].a0", number_text(pts[i].a0, 6), "each amplitude once"});
  if (!bad.empty()) throw InvalidInput(std::move(bad));

  AmplitudeScaling r;
  r.points = pts;
  r.theta_deg = geo.theta() * 180.0 / 3.141592653589793;
  if (pts.empty()) {
    r.reason = "no amplitudes given";
    return r;
  }
  const bool weighted = with_sigma == pts.size();
  std::vector<double> x, y, sy, c, sc, gam, sgam;
  const double tan_theta = std::tan(geo.theta());
  for (const AmplitudePoint& p : pts) {
    x.push_back(std::log(p.a0));
    y.push_back(std::log(p.fc));
    if (weighted) sy.push_back(p.fc_sigma / p.fc);
    c.push_back(p.a0 * p.fc * p.fc);
    sc.push_back(2.0 * p.a0 * p.fc * p.fc_sigma);
    const double w = kTwoPi * p.fc;
    gam.push_back(p.a0 * w * w / (geo.g * tan_theta));
    sgam.push_back(gam.back() * 2.0 * p.fc_sigma / p.fc);
  }
  r.a0_fc2 = weighted_constant(c, sc);
  r.gamma_c = weighted_constant(gam, sgam);
  if (pts.size() < 3) {
    r.reason =
        "a slope with an error needs at least 3 amplitudes; got " + std::to_string(pts.size());
    return r;
  }
  r.line = fit_line(x, y, sy);
  r.log_residuals = residuals(r.line, x, y);
  r.slope = {r.line.slope, std::sqrt(r.line.cov(1, 1)), int(pts.size())};
  r.prefactor = {std::exp(r.line.intercept),
                 std::exp(r.line.intercept) * std::sqrt(r.line.cov(0, 0)), int(pts.size())};
  r.determinable = true;
  return r;
}

Collapse collapse_quality(const std::vector<AmplitudeCurve>& curves, const PocketGeometry& geo) {
  std::vector<std::vector<double>> xs, ys, fs, es;
  const double tan_theta = std::tan(geo.theta());
  for (const AmplitudeCurve& c : curves) {
    std::vector<size_t> order(c.f.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return c.f[a] < c.f[b]; });
    std::vector<double> x, y, f, e;
    for (size_t i : order) {
      const double w = kTwoPi * c.f[i];
      x.push_back(c.a0 * w * w / (geo.g * tan_theta));
      y.push_back(c.e_kin[i] / c.a0);
      f.push_back(c.f[i]);
      e.push_back(c.e_kin[i]);
    }
    xs.push_back(x);
    ys.push_back(y);
    fs.push_back(f);
    es.push_back(e);
  }
  Collapse out;
  std::tie(out.rms_log_ratio, out.compared_points) = pairwise_log_rms(xs, ys);
  std::tie(out.unscaled_rms_log_ratio, out.unscaled_compared_points) = pairwise_log_rms(fs, es);
  return out;
}

}  // namespace granlab
