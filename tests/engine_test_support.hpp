// Small systems for engine tests: a scene without gravity, drive or bottom unless asked, and
// the observables the physics tests compare against theory.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/engine_run.hpp"
#include "engine/feasible_scene.hpp"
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

// Random velocities up to 0.5 m/s per component and a 5 Hz, 3 cm horizontal drive: a hot,
// shaken layer with collisions within a few thousand steps (then restart()ed).
inline void heat_and_shake(Simulation& sim, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (std::size_t i = 0; i < sim.state().size(); ++i) {
    sim.state().vx[i] = u(rng);
    sim.state().vy[i] = u(rng);
  }
  const double omega = 2.0 * 3.14159 * 5.0;
  sim.set_body_force({0.0, -9.81, 0.03 * omega * omega, 0.0, omega});
  sim.restart();
}

// Positions and velocities (and spins, if asked) bit for bit: -0 is not +0 here.
inline void expect_same_bits(const GrainState& a, const GrainState& b, bool spins = true) {
  ASSERT_EQ(a.size(), b.size());
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(bits(a.x[i]), bits(b.x[i])) << "grain " << i << ": " << a.x[i] << ", " << b.x[i];
    ASSERT_EQ(bits(a.y[i]), bits(b.y[i])) << "grain " << i << ": " << a.y[i] << ", " << b.y[i];
    ASSERT_EQ(bits(a.vx[i]), bits(b.vx[i])) << "grain " << i << ": " << a.vx[i] << ", " << b.vx[i];
    ASSERT_EQ(bits(a.vy[i]), bits(b.vy[i])) << "grain " << i << ": " << a.vy[i] << ", " << b.vy[i];
    if (spins) {
      ASSERT_EQ(bits(a.w[i]), bits(b.w[i])) << "grain " << i << ": " << a.w[i] << ", " << b.w[i];
    }
  }
}

// The samples of a run's first 40,000 driven steps (after its settling), with these knobs.
inline std::vector<Sample> drive_samples(const Scene& scene, EngineTuning tuning = {}) {
  struct Recorder final : SampleSink {
    std::vector<Sample> samples;
    void on_sample(const Sample& x) override { samples.push_back(x); }
  } rec;
  RunControl ctl;
  ctl.drive_steps = 40000;
  ctl.tuning = tuning;
  const RunResult r = run_scene(scene, rec, ctl);
  EXPECT_EQ(r.status, RunStatus::completed);
  return rec.samples;
}

// Two series bit for bit: time, e_kin, t_gran, e_rot, y_mean and the contact count.
inline bool same_samples(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double va[] = {a[i].time, a[i].e_kin, a[i].t_gran, a[i].e_rot, a[i].y_mean};
    const double vb[] = {b[i].time, b[i].e_kin, b[i].t_gran, b[i].e_rot, b[i].y_mean};
    if (std::memcmp(va, vb, sizeof va) != 0 || a[i].contacts != b[i].contacts) return false;
  }
  return true;
}

}  // namespace granlab::test
