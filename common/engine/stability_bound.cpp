#include "engine/stability_bound.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include <Eigen/Dense>

namespace granlab {

namespace {

// Gear's 6-value corrector coefficients for second-order equations whose force depends on
// the velocity (alpha_0 = 3/20 instead of 3/16; Gear 1966, Allen & Tildesley appendix E).
constexpr double kGear[6] = {3.0 / 20.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0};

double gear_radius(double a, double b) {
  // Nordsieck vector z = (x, h x', h^2/2 x'', ...). Predictor: Pascal matrix.
  Eigen::Matrix<double, 6, 6> p = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 6; ++i) {
    double binom = 1.0;
    for (int j = i; j < 6; ++j) {
      p(i, j) = binom;  // C(j, i)
      binom = binom * (j + 1) / (j + 1 - i);
    }
  }
  // Corrector: delta = h^2/2 a(z_p) - z_p2, with h^2/2 a = -(a^2/2) z_p0 - b z_p1.
  Eigen::Matrix<double, 1, 6> d = Eigen::Matrix<double, 1, 6>::Zero();
  d(0) = -0.5 * a * a;
  d(1) = -b;
  d(2) = -1.0;
  Eigen::Matrix<double, 6, 1> c;
  for (int i = 0; i < 6; ++i) c(i) = kGear[i];
  const Eigen::Matrix<double, 6, 6> m =
      (Eigen::Matrix<double, 6, 6>::Identity() + c * d) * p;
  return m.eigenvalues().cwiseAbs().maxCoeff();
}

double verlet_radius(double a, double b) {
  // State (x_n, h v_{n-1/2}); the dashpot sees the half-step velocity, as in LAMMPS nve/sphere.
  Eigen::Matrix2d m;
  m << 1.0 - a * a, 1.0 - 2.0 * b, -a * a, 1.0 - 2.0 * b;
  return m.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

double amplification_radius(IntegratorKind kind, double omega_h, double eta_h) {
  return kind == IntegratorKind::gear5 ? gear_radius(omega_h, eta_h)
                                       : verlet_radius(omega_h, eta_h);
}

bool stable_for_modes(IntegratorKind kind, double h, double omega_max, double eta_max,
                      double steps) {
  constexpr int kGrid = 64;
  // The eigen solver's round-off (1e-12) is not growth.
  const double allowed = std::max(std::log(2.0) / std::max(steps, 1.0), 1e-12);
  for (int i = 0; i <= kGrid; ++i) {
    const double s = double(i) / kGrid;
    const double radius = amplification_radius(kind, omega_max * h * s, eta_max * h * s * s);
    if (std::log(radius) > allowed) return false;
  }
  return true;
}

namespace {

// The bound in units of 1/scale, for modes normalised so that max(omega, eta) = 1.
double normalised_bound(IntegratorKind kind, double omega, double eta, double steps) {
  double lo = 0.0, hi = 1.0;
  while (stable_for_modes(kind, hi, omega, eta, steps)) {
    lo = hi;
    hi *= 2.0;
  }
  for (int it = 0; it < 40; ++it) {  // 2^-40: far below any meaningful digit of dt
    const double mid = 0.5 * (lo + hi);
    (stable_for_modes(kind, mid, omega, eta, steps) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

double max_stable_step(IntegratorKind kind, double omega_max, double eta_max, double steps) {
  const double scale = std::max(omega_max, eta_max);
  if (scale <= 0.0) return INFINITY;
  // Every scene of a sweep asks the same dimensionless question: remember the answers.
  using Key = std::tuple<int, double, double, double>;
  static std::mutex mutex;
  static std::map<Key, double> memo;
  const Key key{int(kind), omega_max / scale, eta_max / scale, steps};
  {
    std::lock_guard lock(mutex);
    if (auto it = memo.find(key); it != memo.end()) return it->second / scale;
  }
  const double bound = normalised_bound(kind, omega_max / scale, eta_max / scale, steps);
  std::lock_guard lock(mutex);
  if (memo.size() > 10000) memo.clear();
  memo.emplace(key, bound);
  return bound / scale;
}

double max_stable_damping(IntegratorKind kind) {
  // Pure damping: w = 0, gamma h / m = 2 eta h; no growth allowed at all.
  return 2.0 * max_stable_step(kind, 0.0, 1.0, 1e300);
}

}  // namespace granlab
