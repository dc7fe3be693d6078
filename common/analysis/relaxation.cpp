#include "analysis/relaxation.hpp"

#include <algorithm>
#include <cmath>

#include "scene/field_error.hpp"

namespace granlab {

namespace {

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += v[i];
  return s / double(to - from);
}

}  // namespace

Estimate mean_and_standard_error(const std::vector<double>& v) {
  Estimate e;
  e.count = int(v.size());
  if (v.empty()) return e;
  e.value = mean(v, 0, v.size());
  if (v.size() < 2) return e;
  double ss = 0;
  for (double x : v) ss += (x - e.value) * (x - e.value);
  e.sigma = std::sqrt(ss / double(v.size() - 1) / double(v.size()));
  return e;
}

double window_mean(const std::vector<double>& values, int start, int width) {
  if (width <= 0 || values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t w = std::min<std::size_t>(std::size_t(width), values.size());
  std::size_t from = std::size_t(std::max(start, 0));
  if (from + w > values.size()) from = values.size() - w;
  return mean(values, from, from + w);
}

Relaxation relaxation_time(const std::vector<double>& c, int block, int tail_blocks) {
  if (block < 1 || tail_blocks < 1)
    throw InvalidInput({{"block", std::to_string(block) + ", " + std::to_string(tail_blocks),
                         "block ≥ 1 cycle and tail ≥ 1 block"}});
  Relaxation r;
  const int blocks = int(c.size()) / block;
  if (blocks < tail_blocks + 1) return r;
  const std::size_t tail_from = std::size_t((blocks - tail_blocks) * block);
  const std::size_t end = std::size_t(blocks * block);
  r.level = mean(c, tail_from, end);
  double ss = 0;
  for (std::size_t i = tail_from; i < end; ++i) ss += (c[i] - r.level) * (c[i] - r.level);
  r.noise = std::sqrt(ss / double(end - tail_from - 1));
  const double band = 3 * r.noise / std::sqrt(double(block));
  // The last block outside the band, scanning back from the tail's start.
  int first_inside = 0;
  for (int k = blocks - tail_blocks - 1; k >= 0; --k) {
    const double b = mean(c, std::size_t(k * block), std::size_t((k + 1) * block));
    if (std::fabs(b - r.level) > band) {
      first_inside = k + 1;
      break;
    }
  }
  r.cycles = first_inside * block;
  r.steady = first_inside < blocks - tail_blocks;
  return r;
}

double loop_log_width(const RampPair& p) {
  if (p.f.empty() || p.up.size() != p.f.size() || p.down.size() != p.f.size())
    throw InvalidInput({{"ramp pair", std::to_string(p.f.size()) + " frequencies",
                         "at least one, with one up and one down value each"}});
  double s = 0;
  for (std::size_t i = 0; i < p.f.size(); ++i) {
    if (!(p.up[i] > 0) || !(p.down[i] > 0))
      throw InvalidInput({{"ramp pair", "a value ≤ 0 at f = " + std::to_string(p.f[i]) + " Hz",
                           "positive T_gran (or E_kin) in both directions"}});
    s += std::log(p.down[i] / p.up[i]);
  }
  return s / double(p.f.size());
}

LoopAgainstWait loop_against_wait(const std::vector<int>& waits,
                                  const std::vector<std::vector<double>>& per_seed) {
  LoopAgainstWait out;
  out.waits = waits;
  out.per_seed = per_seed;
  for (const auto& s : per_seed)
    if (s.size() != waits.size())
      throw InvalidInput({{"loop widths", std::to_string(s.size()) + " values for a seed",
                           "one per waiting time (" + std::to_string(waits.size()) + ")"}});
  for (std::size_t w = 0; w < waits.size(); ++w) {
    std::vector<double> v;
    for (const auto& s : per_seed) v.push_back(s[w]);
    out.width.push_back(mean_and_standard_error(v));
  }
  if (per_seed.size() < 2) {
    out.reason = "one packing: no seed-to-seed error to weigh the waiting times by";
    return out;
  }
  if (waits.size() < 3) {
    out.reason = "fewer than 3 waiting times";
    return out;
  }
  std::vector<double> x, y;
  for (const auto& s : per_seed)
    for (std::size_t w = 0; w < waits.size(); ++w) {
      x.push_back(1.0 / (waits[w] + 2.0));
      y.push_back(s[w]);
    }
  const LineFit line = fit_line(x, y, {});
  out.infinite_wait = {line.intercept, std::sqrt(line.cov(0, 0)), int(x.size())};
  out.determinable = std::isfinite(out.infinite_wait.sigma);
  if (!out.determinable) out.reason = "the fit has no finite error";
  return out;
}

}  // namespace granlab
