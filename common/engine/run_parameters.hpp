// What the engine derives from a scene before it runs: time step, contact time, damping
// coefficients, the tangential-damping cap, the step counts of each phase. Pure functions of
// the scene, so the validator, the engine and the daemon's planner agree on them.
#pragma once

#include <cstdint>
#include <optional>

#include "scene/scene.hpp"

namespace granlab {

// z_max: a disk touches at most six disks at least as large as itself. Gershgorin's theorem
// then bounds the stiffest collective mode of a packing by six times a single contact.
inline constexpr double kMaxContactsPerGrain = 6.0;

struct RunParameters {
  // Grains.
  double mass_mean = 0;  // kg, grain of the mean diameter
  double mass_min = 0;   // kg, smallest grain
  double radius_max = 0;
  // Contact: damping ratio zeta = eta / w0, the same for every pair (per_pair model; for
  // hertz that of the linear oscillator Tsuji's dashpot maps onto, alpha / sqrt(5)).
  double damping_ratio = 0;
  double omega0_mean = 0;  // rad/s, two mean grains (hertz: pi / their undamped t_c)
  double t_contact = 0;    // s, two mean grains (docs/model.md#normal-damping); pi/w0 when e_n = 0
  double t_contact_bottom = 0;  // s, a mean grain on a glued sphere (or flat wall)
  double gamma_n_mean = 0;      // N s/m, mean pair (used by the mean_pair model; linear law only)
  // hertz: the fastest expected impact (contact_law_hertz.hpp); its contacts are the
  // shortest, and both t_contact and the stability bound are taken there. 0 for linear.
  double impact_speed = 0;
  // Time step and its bound.
  double dt = 0;
  double dt_stable = 0;       // the largest stable dt for this scene's stiffest modes
  double steps_per_contact = 0;  // t_contact / dt
  bool dt_calibrated = false;     // chosen by "steps_per_contact": "auto"
  // Tangential spring (friction.model "spring" where there is friction; zeros otherwise).
  bool spring = false;
  double kt_over_kn = 0;  // k_t / (dF_n/d delta): linear k_t / k_n; hertz Mindlin's ratio
  double tangential_inertia_factor = 1;  // q = 1 + r^2 m / I: 1/m_t = q (1/m_i + 1/m_j)
  double tangential_damping_ratio = 0;   // zeta_t: gamma_t = 2 zeta_t sqrt(k_t m_t)
  double beta0 = 0;         // a sticking impact's tangential restitution (given, or of gamma_t)
  double gamma_t_mean = 0;  // N s/m: two mean grains' (linear law), or the scene's gamma_t
  // The tangential period's share of the dt rule: t_contact / sqrt(q k_t / k), two mean
  // grains. dt = min(t_contact, it) / steps_per_contact (equal with the default k_t / k_n).
  double t_contact_tangential = 0;
  // The stability bound without the springs' dashpot, and without the springs at all: which
  // setting is to blame when dt is above dt_stable (check_feasible).
  double dt_stable_undamped_spring = 0, dt_stable_without_spring = 0;
  // Tangential damping.
  double gamma_s = 0;          // the value used, N s/m
  double gamma_s_cap = 0;      // the largest stable value
  bool gamma_s_capped = false;  // the scene asked for more (or "max")
  // Bottom.
  int bottom_spheres = 0;
  double bottom_spacing = 0;  // m; centres at (k + 1/2) spacing, y = 0
  // Phases.
  double period = 0;  // 1 / f
  std::int64_t settle_max_steps = 0;
  std::int64_t transient_steps = 0;  // steps of the drive phase before measuring
  std::int64_t drive_steps = 0;      // all steps of the drive phase
  std::int64_t sample_interval = 0;  // steps between samples
  double planned_steps = 0;          // settle_max_steps + drive_steps
};

// For "steps_per_contact": "auto" this measures dt by simulated collisions (dt_calibration.hpp,
// about 0.1 s): a run derives its parameters once, in resolve_scene (resolved_scene.hpp).
RunParameters derive_run_parameters(const Scene& scene);
// The same with "auto" taken as `calibrated_steps_per_contact`, as a calibration chose it
// (NaN: none qualified): the same bits, without calibrating again; nullopt calibrates. Ignored
// for a scene that gives dt or its steps.
RunParameters derive_run_parameters(const Scene& scene,
                                    std::optional<double> calibrated_steps_per_contact);

// Refuses (InvalidInput) a scene the engine cannot run faithfully: dt above the stability
// bound, springs so soft the layer sinks into the bottom, more steps than run.max_steps.
void check_feasible(const Scene& scene);
void check_feasible(const Scene& scene, const RunParameters& derived);

// Duration of a contact of effective mass m_eff: pi / sqrt(w0^2 - eta^2), pi / w0 when e_n = 0.
double contact_time(double kn, double damping_ratio, double m_eff);

// What the scene's linear contact law gives a pair of effective mass m_eff (m_i against the
// bottom): e_n itself with per-pair damping; with one mean-pair gamma_n, the pair's own
// restitution. For either law, expected_collision() (binary_collision.hpp).
struct PairContact {
  double restitution = 0;
  double duration = 0;  // s
};
PairContact pair_contact(const Scene& scene, double m_eff);

// e_n -> zeta = -ln e / sqrt(pi^2 + ln^2 e); e_n = 0 is the critically damped limit zeta = 1.
double damping_ratio_for(double restitution);

}  // namespace granlab
