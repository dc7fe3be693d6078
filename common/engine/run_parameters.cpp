#include "engine/run_parameters.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/contact_law_hertz.hpp"
#include "engine/dt_calibration.hpp"
#include "engine/effect_set.hpp"
#include "engine/spring_parameters.hpp"
#include "engine/stability_bound.hpp"
#include "scene/field_error.hpp"

namespace granlab {

namespace {

constexpr double kPi = std::numbers::pi;

double sphere_mass(double diameter, double density) {
  return density * kPi * diameter * diameter * diameter / 6.0;
}

// The most contacts one grain can have: as many of the smallest disks as fit around the
// largest (six for equal disks), and never more than the other grains plus the bottom offers.
double max_contacts(const Scene& s, double r_min, double r_max) {
  const double half_angle = std::asin(r_min / (r_max + r_min));
  const double geometric = std::max(kMaxContactsPerGrain, std::floor(kPi / half_angle));
  const double bottom = s.bottom.kind == BottomKind::glued_row ? 2.0
                        : s.bottom.kind == BottomKind::flat    ? 1.0
                                                               : 0.0;
  return std::min(geometric, double(s.grains.count - 1) + bottom);
}

std::string num(double x) { return nlohmann::json(x).dump(); }

// The tangential spring's constants (spring_parameters.hpp), where the scene has one and
// friction to carry it: zeta_t from beta0 (NaN when beta0 is out of reach: check_feasible),
// or beta0 from the given gamma_t.
void derive_spring(const Scene& s, RunParameters& p) {
  p.spring = effects_for(s).tangential == TangentialModel::spring;
  if (!p.spring) return;
  const double q = tangential_inertia_factor(s);
  p.tangential_inertia_factor = q;
  p.kt_over_kn = spring_stiffness_ratio(s);
  p.t_contact_tangential = p.t_contact / std::sqrt(q * p.kt_over_kn);
  const double m_t = 0.5 * p.mass_mean / q;  // two mean grains
  if (s.friction.gamma_t) {
    p.gamma_t_mean = *s.friction.gamma_t;
    p.tangential_damping_ratio =
        p.gamma_t_mean / (2.0 * std::sqrt(p.kt_over_kn * s.contact.kn * m_t));
    p.beta0 = sticking_restitution(s, p.tangential_damping_ratio);
  } else if (!s.friction.beta0) {
    // Hertz without beta0 (the linear law always has one: scene_json.cpp fills it): the
    // dashpot of the normal law's damping ratio, Tsuji's alpha / sqrt(5); glass's beta0 is out
    // of Mindlin's reach (docs/model.md#tangential-spring).
    p.tangential_damping_ratio = p.damping_ratio;
    p.beta0 = sticking_restitution(s, p.tangential_damping_ratio);
  } else {
    p.beta0 = *s.friction.beta0;
    p.tangential_damping_ratio = damping_ratio_for_beta0(s, p.beta0);
    if (s.contact.law == ContactLawKind::linear)
      p.gamma_t_mean =
          2.0 * p.tangential_damping_ratio * std::sqrt(p.kt_over_kn * s.contact.kn * m_t);
  }
}

}  // namespace

double contact_time(double kn, double zeta, double m_eff) {
  const double w0 = std::sqrt(kn / m_eff);
  return zeta < 1.0 ? kPi / (w0 * std::sqrt(1.0 - zeta * zeta)) : kPi / w0;
}

PairContact pair_contact(const Scene& s, double m_eff) {
  const double kn = s.contact.kn;
  const double zeta = damping_ratio_for(s.contact.restitution);
  if (s.contact.damping == DampingModel::per_pair)
    return {s.contact.restitution, contact_time(kn, zeta, m_eff)};
  const double m_mean = s.grains.density * kPi * std::pow(s.grains.diameter, 3) / 6.0;
  const double gamma = 2.0 * zeta * std::sqrt(kn * 0.5 * m_mean);
  const double w0 = std::sqrt(kn / m_eff), eta = gamma / (2.0 * m_eff);
  if (eta >= w0) return {0.0, kPi / w0};
  const double t_c = kPi / std::sqrt(w0 * w0 - eta * eta);
  return {std::exp(-eta * t_c), t_c};
}

double damping_ratio_for(double e) {
  if (e <= 0.0) return 1.0;
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

RunParameters derive_run_parameters(const Scene& s) {
  return derive_run_parameters(s, std::nullopt);
}

RunParameters derive_run_parameters(const Scene& s, std::optional<double> calibrated_steps) {
  RunParameters p;
  const double d_min = s.grains.diameter - s.grains.diameter_spread;
  const double d_max = s.grains.diameter + s.grains.diameter_spread;
  p.mass_mean = sphere_mass(s.grains.diameter, s.grains.density);
  p.mass_min = sphere_mass(d_min, s.grains.density);
  p.radius_max = 0.5 * d_max;
  const double kn = s.contact.kn;
  const double zeta = damping_ratio_for(s.contact.restitution);
  p.damping_ratio = zeta;

  const double m_eff_mean = 0.5 * p.mass_mean;
  // The stiffest single contact and its damping ratio, for the stability bound below.
  double k_mode = kn, zeta_mode = zeta;
  if (s.contact.law == ContactLawKind::hertz) {
    const double modulus =
        hertz_effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio);
    const double r = 0.5 * s.grains.diameter;
    const double rb = s.bottom.kind == BottomKind::glued_row ? 0.5 * s.bottom.diameter : 0.0;
    const double v = hertz_impact_speed(s), e = s.contact.restitution;
    const double k_pair = hertz_stiffness(modulus, 0.5 * r);
    p.impact_speed = v;
    p.t_contact = hertz_contact_time(k_pair, m_eff_mean, v, e);
    p.t_contact_bottom =
        hertz_contact_time(hertz_stiffness(modulus, hertz_wall_radius(r, rb)), p.mass_mean, v, e);
    p.omega0_mean = kPi / hertz_contact_time(k_pair, m_eff_mean, v, 1.0);
    // Linearised at the deepest overlap of the fastest impact, bounded from above (R* < r_min
    // and m* <= m_min for any contact of the smallest grain): dF/d delta = 1.5 k sqrt(delta),
    // and Tsuji's dashpot is then a linear one of ratio sqrt(5/6) zeta.
    const double k_small = hertz_stiffness(modulus, 0.5 * d_min);
    k_mode = 1.5 * k_small * std::sqrt(hertz_max_overlap(k_small, p.mass_min, v));
    zeta_mode = std::sqrt(5.0 / 6.0) * zeta;
  } else {
    p.omega0_mean = std::sqrt(kn / m_eff_mean);
    p.t_contact = contact_time(kn, zeta, m_eff_mean);
    p.t_contact_bottom = contact_time(kn, zeta, p.mass_mean);
    p.gamma_n_mean = 2.0 * zeta * std::sqrt(kn * m_eff_mean);
  }

  derive_spring(s, p);
  // The dt rule's duration: the contact's, or the sticking spring's when that is shorter.
  const double t_rule = p.spring ? std::min(p.t_contact, p.t_contact_tangential) : p.t_contact;
  if (s.integrator.dt) {
    p.dt = *s.integrator.dt;
  } else if (s.integrator.steps_per_contact) {
    p.dt = t_rule / *s.integrator.steps_per_contact;
  } else {
    // NaN when nothing qualifies.
    p.dt = t_rule / (calibrated_steps ? *calibrated_steps : calibrated_steps_per_contact(s));
    p.dt_calibrated = true;
  }
  p.steps_per_contact = t_rule / p.dt;

  p.period = 1.0 / s.drive.frequency;
  // A step count past int64 (a frequency of 1e-300 Hz) must not wrap to a small or negative
  // one: it saturates, and planned_steps keeps the real figure for the max_steps check.
  const auto steps = [](double x) {
    return x < 9e18 ? std::int64_t(std::llround(x)) : std::numeric_limits<std::int64_t>::max();
  };
  const double settle = std::ceil(s.settle.max_time / p.dt);
  const double drive = (s.run.transient_cycles + s.run.measured_cycles) * p.period / p.dt;
  p.settle_max_steps = steps(settle);
  p.drive_steps = steps(drive);
  p.transient_steps = steps(s.run.transient_cycles * p.period / p.dt);
  p.sample_interval =
      std::max<std::int64_t>(1, steps(std::floor(p.period / (p.dt * s.run.samples_per_cycle))));
  p.planned_steps = (settle < 9e18 ? double(p.settle_max_steps) : settle) +
                    (drive < 9e18 ? double(p.drive_steps) : drive);

  // Stiffest collective mode (Gershgorin over the contacts of the smallest grain).
  const double z = std::max(1.0, max_contacts(s, 0.5 * d_min, 0.5 * d_max));
  const double omega_max = std::sqrt(2.0 * z * k_mode / p.mass_min);
  const double eta_max = s.contact.damping == DampingModel::per_pair
                             ? 2.0 * z * zeta_mode * std::sqrt(k_mode / p.mass_min)
                             : z * p.gamma_n_mean / p.mass_min;
  p.dt_stable = max_stable_step(s.integrator.kind, omega_max, eta_max, p.planned_steps);
  if (p.spring) {
    // The springs add their mode to each contact's: q k_t beside k (translation and spin of
    // both grains; m_t = m_eff / q), and their dashpot likewise (one_gamma: the one gamma_t
    // on the lightest grain, as the mean-pair gamma_n above).
    const double q = p.tangential_inertia_factor, k_t = p.kt_over_kn * k_mode;
    const double omega = std::sqrt(2.0 * z * (k_mode + q * k_t) / p.mass_min);
    const bool one_gamma = s.contact.law == ContactLawKind::linear &&
                           (s.friction.gamma_t || s.contact.damping == DampingModel::mean_pair);
    const double eta_t =
        one_gamma ? z * q * p.gamma_t_mean / p.mass_min
                  : 2.0 * z * p.tangential_damping_ratio * std::sqrt(q * k_t / p.mass_min);
    p.dt_stable_without_spring = p.dt_stable;
    p.dt_stable_undamped_spring =
        max_stable_step(s.integrator.kind, omega, eta_max, p.planned_steps);
    p.dt_stable = max_stable_step(s.integrator.kind, omega, eta_max + eta_t, p.planned_steps);
  }

  // Tangential dashpot: d v_s/dt = -gamma_s v_s / m_t, 1/m_t = (1 + r^2 m/I)(1/m_i + 1/m_j);
  // capped so that even a grain with z such contacts stays within the integrator's bound.
  const double inertia_factor = s.rotation.enabled ? 3.5 : 1.0;  // 1 + r^2 m / I, I = 2/5 m r^2
  const double m_t_min = p.mass_min / (2.0 * inertia_factor);
  p.gamma_s_cap = max_stable_damping(s.integrator.kind) / z * m_t_min / p.dt;
  if (!s.friction.gamma_s || *s.friction.gamma_s >= p.gamma_s_cap) {
    p.gamma_s = p.gamma_s_cap;
    p.gamma_s_capped = true;
  } else {
    p.gamma_s = *s.friction.gamma_s;
  }

  if (s.bottom.kind == BottomKind::glued_row) {
    p.bottom_spheres = int(std::lround(s.channel.length / s.bottom.diameter));
    p.bottom_spacing = s.channel.length / p.bottom_spheres;
  }
  return p;
}

void check_feasible(const Scene& s) {
  check_feasible(s, derive_run_parameters(s));
}

void check_feasible(const Scene& s, const RunParameters& p) {
  std::vector<FieldError> errors;
  const char* dt_field = s.integrator.dt ? "integrator.dt" : "integrator.steps_per_contact";
  const std::string dt_value = s.integrator.dt                  ? num(*s.integrator.dt)
                               : s.integrator.steps_per_contact ? num(*s.integrator.steps_per_contact)
                                                                : "\"auto\"";
  if (p.dt_calibrated && !std::isfinite(p.dt)) {
    std::ostringstream a;
    a << "a number: no dt with up to " << kCalibrationMaxSteps << " steps per contact both "
      << "reproduces e_n = " << s.contact.restitution << " within 1% and t_c within 2% and "
      << "is stable for " << to_string(s.integrator.kind) << "; give steps_per_contact or dt";
    errors.push_back({dt_field, dt_value, a.str()});
    throw InvalidInput(std::move(errors));
  }
  if (p.spring && !std::isfinite(p.tangential_damping_ratio)) {
    const SpringReach reach = spring_reach(s);
    std::ostringstream a;
    if (!std::isfinite(reach.largest)) {
      a << "a contact that ends: with contact.restitution = " << s.contact.restitution
        << " and no clipping a sticking impact never separates, so it has no beta0; "
           "raise contact.restitution or set contact.clip_normal";
      errors.push_back({"friction.beta0", num(p.beta0), a.str()});
      throw InvalidInput(std::move(errors));
    }
    a << "a tangential restitution this contact law's spring can give a sticking impact: from "
      << reach.smallest << " to " << reach.largest;
    if (s.contact.law == ContactLawKind::hertz)
      a << "; with Mindlin's k_t the sticking contact swings through most of a period, so "
           "it leaves the contact point's tangential velocity nearly as it came";
    errors.push_back({"friction.beta0", num(p.beta0), a.str()});
    throw InvalidInput(std::move(errors));
  }
  if (p.spring && p.dt <= p.dt_stable_without_spring && !(p.dt <= p.dt_stable)) {
    // The springs make dt unstable: their stiffness, or their dashpot.
    const bool stiffness = !(p.dt <= p.dt_stable_undamped_spring);
    std::ostringstream a;
    a << "a tangential spring stable at dt = " << p.dt << " s (" << to_string(s.integrator.kind)
      << ", six contacts on the smallest grain): its "
      << (stiffness ? "stiffness k_t" : "dashpot gamma_t")
      << " needs dt <= " << (stiffness ? p.dt_stable_undamped_spring : p.dt_stable)
      << " s; allowed: ";
    if (stiffness && s.contact.law == ContactLawKind::linear)
      a << "a smaller friction.kt_over_kn, or a smaller dt";
    else if (stiffness)
      a << "a smaller dt (Mindlin's k_t is fixed by the material)";
    else if (s.friction.gamma_t)
      a << "a smaller friction.gamma_t, or a smaller dt";
    else
      a << "a larger friction.beta0 (a weaker dashpot), or a smaller dt";
    const char* field =
        stiffness ? (s.contact.law == ContactLawKind::linear ? "friction.kt_over_kn" : dt_field)
        : s.friction.gamma_t ? "friction.gamma_t"
                             : "friction.beta0";
    const std::string value =
        stiffness
            ? (s.contact.law == ContactLawKind::linear ? num(*s.friction.kt_over_kn) : dt_value)
        : s.friction.gamma_t ? num(*s.friction.gamma_t)
                             : num(p.beta0);
    errors.push_back({field, value, a.str()});
  } else if (!(p.dt <= p.dt_stable)) {
    std::ostringstream a;
    a << "dt = " << p.dt << " s is above the stability bound " << p.dt_stable << " s of "
      << to_string(s.integrator.kind) << " for this scene's stiffest mode (";
    if (s.contact.law == ContactLawKind::hertz)
      a << "Hertz, E = " << s.contact.youngs_modulus << " Pa at " << p.impact_speed << " m/s";
    else
      a << "k_n = " << s.contact.kn << " N/m";
    a << ", e_n = " << s.contact.restitution
      << ", smallest grain, up to 6 contacts); allowed: dt <= " << p.dt_stable
      << " s, i.e. steps_per_contact >= " << p.t_contact / p.dt_stable;
    errors.push_back({dt_field, dt_value, a.str()});
  }
  if (s.gravity.g > 0.0 && s.bottom.kind != BottomKind::none &&
      s.contact.law == ContactLawKind::hertz) {
    const double weight = s.grains.layers * p.mass_mean * s.gravity.g;
    const double r = 0.5 * s.grains.diameter;
    const double rb = s.bottom.kind == BottomKind::glued_row ? 0.5 * s.bottom.diameter : 0.0;
    const double r_eff = hertz_wall_radius(r, rb);
    const double modulus =
        hertz_effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio);
    const double overlap = std::pow(weight / hertz_stiffness(modulus, r_eff), 2.0 / 3.0);
    const double r_small = rb > 0.0 ? rb : 0.5 * (s.grains.diameter - s.grains.diameter_spread);
    const double limit = s.watchdog.max_overlap * r_small;
    if (overlap >= limit) {
      // F = (4/3) E* sqrt(R*) delta^{3/2} < weight at delta = limit, solved for E.
      const double e_min = weight / (4.0 / 3.0 * std::sqrt(r_eff) * std::pow(limit, 1.5)) * 2.0 *
                           (1.0 - s.contact.poisson_ratio * s.contact.poisson_ratio);
      std::ostringstream a;
      a << "a stiffer material: the layers' weight would press grains " << overlap
        << " m into the bottom, beyond watchdog.max_overlap x radius = " << limit
        << " m; allowed: youngs_modulus > " << e_min << " Pa";
      errors.push_back({"contact.youngs_modulus", num(s.contact.youngs_modulus), a.str()});
    }
  } else if (s.gravity.g > 0.0 && s.bottom.kind != BottomKind::none) {
    // A bottom-layer grain carries the layers above it.
    const double overlap = s.grains.layers * p.mass_mean * s.gravity.g / s.contact.kn;
    const double r_small = s.bottom.kind == BottomKind::glued_row
                               ? 0.5 * s.bottom.diameter
                               : 0.5 * (s.grains.diameter - s.grains.diameter_spread);
    if (overlap >= s.watchdog.max_overlap * r_small) {
      std::ostringstream a;
      a << "a stiffer spring: the layers' weight would press grains " << overlap
        << " m into the bottom, beyond watchdog.max_overlap x radius = "
        << s.watchdog.max_overlap * r_small << " m; allowed: k_n > "
        << s.grains.layers * p.mass_mean * s.gravity.g / (s.watchdog.max_overlap * r_small)
        << " N/m";
      errors.push_back({"contact.kn", num(s.contact.kn), a.str()});
    }
  }
  if (p.planned_steps > s.run.max_steps) {
    std::ostringstream a;
    a << "a run of at most run.max_steps = " << s.run.max_steps << " steps; this scene plans "
      << p.planned_steps << " (" << p.drive_steps << " driven + up to " << p.settle_max_steps
      << " settling, dt = " << p.dt << " s): fewer cycles, a larger dt or a higher run.max_steps";
    errors.push_back({"run.max_steps", num(s.run.max_steps), a.str()});
  }
  if (p.period / p.dt < s.run.samples_per_cycle) {
    std::ostringstream a;
    a << "at most one sample per step: " << std::floor(p.period / p.dt) << " steps per cycle";
    errors.push_back({"run.samples_per_cycle", std::to_string(s.run.samples_per_cycle), a.str()});
  }
  if (!errors.empty()) throw InvalidInput(std::move(errors));
}

}  // namespace granlab
