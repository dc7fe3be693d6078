// Small systems for engine tests: a scene without gravity, drive or bottom unless asked, and
// the observables the physics tests compare against theory.
#pragma once

#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"
#include "scene/scene_json.hpp"

namespace granlab::test {

// A scene of `count` grains on the ristow1997 preset, free space unless the patch says more.
inline Scene free_scene(int count, const nlohmann::json& patch = nullptr) {
  nlohmann::json j = {{"preset", "ristow1997"},
                      {"grains", {{"count", count}}},
                      {"gravity", {{"g", 0.0}}},
                      {"bottom", {{"kind", "none"}}},
                      {"drive", {{"kind", "none"}, {"frequency", 100.0}}},
                      {"run", {{"transient_cycles", 0}, {"measured_cycles", 1}}},
                      {"settle", {{"max_time", 0.01}}}};
  if (!patch.is_null()) j.merge_patch(patch);
  return parse_scene(j);
}

inline double kinetic_energy(const GrainState& s) {
  double e = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    e += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    if (s.inv_inertia[i] > 0) e += 0.5 * s.w[i] * s.w[i] / s.inv_inertia[i];
  }
  return e;
}

// Elastic energy stored in grain-grain springs (nearest periodic image), J.
inline double spring_energy(const GrainState& s, double kn, double length) {
  double e = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      double dx = s.x[i] - s.x[j];
      dx -= length * std::round(dx / length);
      const double dy = s.y[i] - s.y[j];
      const double overlap = s.radius[i] + s.radius[j] - std::hypot(dx, dy);
      if (overlap > 0) e += 0.5 * kn * overlap * overlap;
    }
  return e;
}

}  // namespace granlab::test

namespace granlab::test {

// A small shaken layer (60 grains, 2.016 cm channel) that settles in a few thousand steps
// of soft springs: the full engine path at unit-test cost.
inline Scene small_layer(const nlohmann::json& patch = nullptr) {
  nlohmann::json j = {{"preset", "ristow1997"},
                      {"grains", {{"count", 60}}},
                      {"channel", {{"length", 0.02016}}},
                      {"contact", {{"kn", 1e4}}},
                      {"integrator", {{"kind", "verlet"}}},
                      {"drive", {{"amplitude", 0.03}, {"frequency", 2.0}}},
                      {"run", {{"transient_cycles", 0}, {"measured_cycles", 1}}}};
  if (!patch.is_null()) j.merge_patch(patch);
  return parse_scene(j);
}

}  // namespace granlab::test
