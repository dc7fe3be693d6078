#include "engine/spring_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>

#include "engine/contact_law_hertz.hpp"
#include "engine/run_parameters.hpp"

namespace granlab {

namespace {

// The largest zeta_t searched: beta0 is within 10^-3 of 0 well before it.
constexpr double kZetaMax = 50.0;

// One sticking impact in the normal contact's units: x the overlap, starting at 0 with unit
// speed, and the tangential motion as the engine has it: the spring's force g (times q), with
// g' = -k_t(x) u' (the incremental form, tangential_spring.hpp), and u'' = g - gamma_t u'.
// RK4 with step h, the end of the contact (x back to 0, or F_n to 0 when the normal force is
// clipped) interpolated. beta0 = -u'(end) / u'(0).
struct UnitImpact {
  bool hertz = false, clip = false;
  double zeta_n = 0, alpha = 0;  // the normal dashpot (linear; Tsuji)
  double w2 = 1;                 // q k_t / k: the tangential mode's stiffness in these units

  double beta(double zeta_t) const {
    const double h = hertz ? 2e-4 : 1e-3;
    const double root_w2 = std::sqrt(w2), root_hertz = std::sqrt(1.5 * w2);
    // z = (x, x', g, u'); d = z'.
    auto deriv = [&](const double* z, double* d) {
      const double x = std::max(z[0], 0.0);
      d[0] = z[1];
      if (hertz) {
        const double r = std::sqrt(x), q = std::sqrt(r);
        d[1] = -x * r - alpha * q * z[1];
        d[2] = -w2 * 1.5 * r * z[3];
        d[3] = z[2] - 2.0 * zeta_t * root_hertz * q * z[3];
      } else {
        d[1] = -x - 2.0 * zeta_n * z[1];
        d[2] = -w2 * z[3];
        d[3] = z[2] - 2.0 * zeta_t * root_w2 * z[3];
      }
    };
    auto normal_force = [&](const double* z) {
      if (!hertz) return z[0] + 2.0 * zeta_n * z[1];
      const double r = std::sqrt(std::max(z[0], 0.0));
      return z[0] * r + alpha * std::sqrt(r) * z[1];
    };
    double z[4] = {0.0, 1.0, 0.0, 1.0};
    for (double t = 0.0; t < 1e3; t += h) {
      double k[4][4], y[4];
      deriv(z, k[0]);
      for (int i = 0; i < 4; ++i) y[i] = z[i] + 0.5 * h * k[0][i];
      deriv(y, k[1]);
      for (int i = 0; i < 4; ++i) y[i] = z[i] + 0.5 * h * k[1][i];
      deriv(y, k[2]);
      for (int i = 0; i < 4; ++i) y[i] = z[i] + h * k[2][i];
      deriv(y, k[3]);
      double next[4];
      for (int i = 0; i < 4; ++i)
        next[i] = z[i] + h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
      const double before = clip ? normal_force(z) : z[0];
      const double after = clip ? normal_force(next) : next[0];
      if (t > 0.0 && after <= 0.0) {
        const double f = before / (before - after);
        return -(z[3] + f * (next[3] - z[3]));
      }
      std::copy(next, next + 4, z);
    }
    return std::numeric_limits<double>::quiet_NaN();  // never separates (e_n ~ 0)
  }
};

UnitImpact unit_impact(const Scene& s) {
  UnitImpact u;
  u.hertz = s.contact.law == ContactLawKind::hertz;
  u.clip = s.contact.clip_normal;
  u.zeta_n = damping_ratio_for(s.contact.restitution);
  u.alpha = u.hertz ? tsuji_alpha(s.contact.restitution) : 0.0;
  u.w2 = tangential_inertia_factor(s) * spring_stiffness_ratio(s);
  return u;
}

// A unit impact's answers for one more number x (zeta_t, or a beta0 to reach), remembered:
// every derivation of a scene's parameters asks for them, several times a run.
class UnitMemo {
 public:
  template <class Compute>
  double get(const UnitImpact& u, double x, Compute compute) {
    const Key key{u.hertz, u.clip, u.zeta_n, u.alpha, u.w2, x};
    {
      std::lock_guard lock(mutex_);
      if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    }
    const double value = compute();
    std::lock_guard lock(mutex_);
    if (memo_.size() > 10000) memo_.clear();
    memo_.emplace(key, value);
    return value;
  }

 private:
  using Key = std::tuple<bool, bool, double, double, double, double>;
  std::mutex mutex_;
  std::map<Key, double> memo_;
};

double memo_beta(const UnitImpact& u, double zeta_t) {
  static UnitMemo memo;
  return memo.get(u, zeta_t, [&] { return u.beta(zeta_t); });
}

// The first local maximum of beta0 over a grid of zeta_t (the linear law's is at 0).
double zeta_of_largest(const UnitImpact& u) {
  double best = 0.0, best_beta = memo_beta(u, 0.0);
  for (double z = 0.05; z <= kZetaMax; z *= 1.25) {
    const double b = memo_beta(u, z);
    if (!(b > best_beta)) break;
    best = z;
    best_beta = b;
  }
  return best;
}

double solve_zeta(const UnitImpact& u, double beta0);

}  // namespace

double tangential_inertia_factor(const Scene& s) {
  return s.rotation.enabled ? 3.5 : 1.0;
}

double spring_stiffness_ratio(const Scene& s) {
  if (s.contact.law == ContactLawKind::hertz) {
    const double nu = s.contact.poisson_ratio;
    return 2.0 * (1.0 - nu) / (2.0 - nu);
  }
  return s.friction.kt_over_kn.value_or(0.0);
}

double sticking_restitution(const Scene& s, double zeta_t) {
  return memo_beta(unit_impact(s), zeta_t);
}

SpringReach spring_reach(const Scene& s) {
  const UnitImpact u = unit_impact(s);
  const double undamped = memo_beta(u, 0.0);
  return {undamped, std::min(undamped, memo_beta(u, kZetaMax)), memo_beta(u, zeta_of_largest(u))};
}

double damping_ratio_for_beta0(const Scene& s, double beta0) {
  const UnitImpact u = unit_impact(s);
  static UnitMemo memo;
  return memo.get(u, beta0, [&] { return solve_zeta(u, beta0); });
}

namespace {

double solve_zeta(const UnitImpact& u, double beta0) {
  const double peak = zeta_of_largest(u);
  // beta0 falls from the peak towards 0 as zeta_t grows; below the peak (Hertz) it rises.
  double lo = 0.0, hi = peak;
  bool rising = true;
  const double b0 = memo_beta(u, 0.0), b_peak = memo_beta(u, peak);
  if (!(beta0 >= std::min(b0, b_peak) && beta0 <= b_peak)) {
    if (!(beta0 < b_peak && beta0 > memo_beta(u, kZetaMax)))
      return std::numeric_limits<double>::quiet_NaN();
    lo = peak;
    hi = kZetaMax;
    rising = false;
  }
  if (peak == 0.0) rising = false, lo = 0.0, hi = kZetaMax;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    const bool above = u.beta(mid) > beta0;  // not remembered: 60 one-off values
    ((above == rising) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

}  // namespace granlab
