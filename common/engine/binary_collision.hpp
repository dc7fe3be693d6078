// One head-on collision in free space, measured: the restitution coefficient (ratio of the
// normal relative speeds after and before) and the contact duration, with the contact's start
// and end interpolated between steps. Used to choose dt ("steps_per_contact": "auto") and by
// the tests that hold the contact law to its closed form.
#pragma once

#include "engine/run_parameters.hpp"
#include "scene/scene.hpp"

namespace granlab {

enum class CollisionPartner { grain, bottom };

struct CollisionMeasurement {
  double restitution = 0;
  double duration = 0;    // s; infinite when the grains never separate (e_n = 0)
  bool separated = false;
};

// The scene of one collision in free space: `base` without gravity or drive, with two grains
// (and no bottom) or one grain over the scene's bottom.
Scene collision_scene(const Scene& base, CollisionPartner partner);

// Two grains of `radius` (or one against the scene's bottom), everything else from `scene`
// (contact law, integrator, dt), without gravity or drive. v0: approach speed, m/s.
// `phase` in [0, 1) shifts the moment of first touch by that fraction of a step: the error
// of a fixed-step scheme depends on where within a step the contact begins.
CollisionMeasurement measure_collision(const Scene& scene, double radius, CollisionPartner partner,
                                       double phase = 0.0, double v0 = 0.1);

// The closed form of that collision: pair_contact() for the linear law; for hertz e_n and the
// Hertz-Tsuji contact time of that pair (R*, m*) at v0, which shortens as v0^{-1/5}.
PairContact expected_collision(const Scene& scene, double radius, CollisionPartner partner,
                               double v0 = 0.1);

// The impact speed at which the dt rule measures a scene's collisions: 0.1 m/s for the linear
// law (its e_n and t_c do not depend on it), the fastest expected one for hertz.
double calibration_speed(const Scene& scene);

}  // namespace granlab
