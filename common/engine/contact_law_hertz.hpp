// Hertz's normal law with a Tsuji dashpot:
//   F_n = k delta^{3/2} - c delta^{1/4} (v_ij . n),  k = (4/3) E* sqrt(R*),  c = alpha sqrt(m* k).
// The 2D discs are treated as spheres, as the linear law treats them (sphere masses and
// inertia): R* = r_i r_j / (r_i + r_j) is that of two spheres, not the logarithmic law of two
// cylinders. Both grains and the bottom are of one material: 1/E* = 2 (1 - nu^2) / E.
// The interface a law provides is described in contact_law_linear.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "engine/contact_law_linear.hpp"
#include "engine/run_parameters.hpp"
#include "scene/scene.hpp"

namespace granlab {

inline double hertz_effective_modulus(double youngs, double poisson) {
  return youngs / (2.0 * (1.0 - poisson * poisson));
}
inline double hertz_stiffness(double modulus, double r_eff) {  // k, N/m^{3/2}
  return 4.0 / 3.0 * modulus * std::sqrt(r_eff);
}
// R* of a grain against the bottom: a glued sphere of radius r_b, or the flat wall (r_b = 0).
inline double hertz_wall_radius(double r, double r_bottom) {
  return r_bottom > 0.0 ? r * r_bottom / (r + r_bottom) : r;
}

// Tsuji's dashpot makes e_n independent of the impact speed. Its coefficient for a given e_n,
// exactly: alpha = sqrt(5) (-ln e) / sqrt(pi^2 + ln^2 e) (Antypov & Elliott, EPL 94 (2011)
// 50004; Feng, arXiv:2603.27764, maps the law onto a linear oscillator of damping ratio
// alpha / sqrt(5)). tests/hertz_collision_test.cpp checks it against the collision ODE.
inline double tsuji_alpha(double restitution) {
  return std::sqrt(5.0) * damping_ratio_for(restitution);
}

// One head-on collision in units of the impact speed v and the length (m* v^2 / k)^{2/5}:
// X'' = -X^{3/2} - alpha X^{1/4} X', X(0) = 0, X'(0) = 1 (classic RK4, step h, the end of the
// contact interpolated). For alpha = 0 the duration is 3.2181: Hertz's 2.87 (m*^2/(R* E*^2
// v))^{1/5}.
struct HertzUnitCollision {
  double restitution = 0, duration = 0;
};
inline HertzUnitCollision hertz_unit_collision(double alpha, double h = 1e-4) {
  auto accel = [alpha](double x, double v) {
    const double root = std::sqrt(std::max(x, 0.0));
    return -x * root - alpha * std::sqrt(root) * v;
  };
  double x = 0.0, v = 1.0, t = 0.0;
  for (;;) {
    const double a1 = accel(x, v);
    const double x2 = x + 0.5 * h * v, v2 = v + 0.5 * h * a1, a2 = accel(x2, v2);
    const double x3 = x + 0.5 * h * v2, v3 = v + 0.5 * h * a2, a3 = accel(x3, v3);
    const double x4 = x + h * v3, v4 = v + h * a3, a4 = accel(x4, v4);
    const double xn = x + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
    const double vn = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if (t > 0.0 && xn <= 0.0) {
      const double f = x / (x - xn);
      return {-(v + f * (vn - v)), t + f * h};
    }
    x = xn;
    v = vn;
    t += h;
  }
}

// The unit duration for e_n (>= 0.01, scene_validate.cpp), computed once per e_n: a dt
// calibration asks for it hundreds of times.
inline double hertz_unit_duration(double restitution) {
  static std::mutex mutex;
  static std::map<double, double> memo;
  std::lock_guard lock(mutex);
  auto it = memo.find(restitution);
  if (it == memo.end()) {
    if (memo.size() > 1000) memo.clear();
    it = memo.emplace(restitution, hertz_unit_collision(tsuji_alpha(restitution)).duration).first;
  }
  return it->second;
}

// t_c of a pair (k, m*) at impact speed v; it shortens as v^{-1/5}.
inline double hertz_contact_time(double k, double m_eff, double v, double restitution) {
  return hertz_unit_duration(restitution) * std::pow(m_eff / k, 0.4) * std::pow(v, -0.2);
}
// The deepest overlap of an undamped impact, an upper bound with damping.
inline double hertz_max_overlap(double k, double m_eff, double v) {
  return std::pow(1.25 * m_eff * v * v / k, 0.4);
}

// The dt rule's impact speed: the fastest a scene expects, two grains meeting head-on each at
// the drive's and gravity's speed scale (the watchdog's, watchdog.cpp). Without drive and
// gravity (a gas, a collision test) the binary collision's default, 0.1 m/s.
inline constexpr double kHertzFreeImpactSpeed = 0.1;
inline double hertz_impact_speed(const Scene& s) {
  const double drive =
      s.drive.kind == DriveKind::none ? 0.0 : s.drive.amplitude * 2.0 * M_PI * s.drive.frequency;
  const double v = 2.0 * (drive + std::sqrt(s.gravity.g * s.grains.diameter));
  return v > 0.0 ? v : kHertzFreeImpactSpeed;
}

struct HertzTsuji {
  struct Params {
    double modulus = 0;  // E*, Pa
    double alpha = 0;    // Tsuji's coefficient for e_n

    static Params from_scene(const Scene& s, const RunParameters&) {
      return {hertz_effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio),
              tsuji_alpha(s.contact.restitution)};
    }
  };
  struct Pair {
    double k = 0;  // N/m^{3/2}
    double c = 0;  // N s/m^{5/4}
  };

  static Pair of(const Params& p, double r_eff, double m_eff) {
    const double k = hertz_stiffness(p.modulus, r_eff);
    return {k, p.alpha * std::sqrt(m_eff * k)};
  }
  static Pair pair(const Params& p, double inv_mass_sum, double ri, double rj) {
    return of(p, ri * rj / (ri + rj), 1.0 / inv_mass_sum);
  }
  static Pair wall(const Params& p, double mass, double r, double r_bottom) {
    return of(p, hertz_wall_radius(r, r_bottom), mass);
  }
  // R* < min(r_i, r_j) <= r_max and m* <= m_max for every pair and wall.
  static Pair strongest(const Params& p, double mass_max, double r_max) {
    return of(p, r_max, mass_max);
  }

  static double normal(const Params&, double overlap, double vn, const Pair& q) {
    const double root = std::sqrt(overlap);
    return q.k * overlap * root - q.c * std::sqrt(root) * vn;
  }
  // dF_n/d delta of the spring, 1.5 k sqrt(delta): Mindlin's k_t is a fixed ratio of it.
  static constexpr bool kConstantStiffness = false;
  static double stiffness(const Params&, double overlap, const Pair& q) {
    return 1.5 * q.k * std::sqrt(overlap);
  }
  static double normal_bound(const Params&, const Pair& q, double overlap, double v) {
    const double root = std::sqrt(overlap);
    return q.k * overlap * root + q.c * std::sqrt(root) * 2.0 * v;
  }
};

}  // namespace granlab
