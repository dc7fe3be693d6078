#include "engine/snapshot.hpp"

#include <cmath>
#include <numbers>

#include "engine/simulation.hpp"

namespace granlab {

bool snapshot_due(const SnapshotSpec& spec, std::int64_t step, std::int64_t steps_per_sample,
                  double dt, double frequency, int* cycle) {
  // Periods elapsed at this sample and at the one before it; a target c + p in (before, now]
  // is this sample's. The step before the first sample is -k: phase 0 of cycle 0 is step 0's.
  // The same rounded quantity, floor(u - p), at both samples: monotone in the step, so each
  // target is taken exactly once even when it falls on a sample (0.1 is not exact in binary).
  const double now = double(step) * dt * frequency;
  const double before = double(step - steps_per_sample) * dt * frequency;
  for (const double p : spec.phases) {
    const double hi = std::floor(now - p), lo = std::floor(before - p);
    for (double c = hi; c > lo && c >= 0.0; c -= 1.0) {
      const auto whole = static_cast<long long>(c);
      if (whole % spec.every_cycles != 0) continue;
      if (cycle) *cycle = int(whole);
      return true;
    }
  }
  return false;
}

namespace {

// Each grain's contacts with grains and the bottom, by the force kernel's own test (a pair
// touches when its distance is below the sum of the radii), from the current candidate lists.
std::vector<int> contact_counts(const Simulation& sim) {
  const GrainState& s = sim.state();
  const NeighborList& nl = sim.neighbors();
  const Scene& sc = sim.scene();
  std::vector<int> n(s.size(), 0);
  for (std::size_t k = 0; k < nl.pair_count(); ++k) {
    const std::uint32_t i = nl.pair_i[k], j = nl.pair_j[k];
    const double dx = s.x[i] - s.x[j] + double(nl.pair_image[k]) * nl.length();
    const double dy = s.y[i] - s.y[j];
    const double reach = s.radius[i] + s.radius[j];
    if (dx * dx + dy * dy < reach * reach) ++n[i], ++n[j];
  }
  const double rb = 0.5 * sc.bottom.diameter;
  for (std::size_t k = 0; k < nl.bottom_pair_count(); ++k) {
    const std::uint32_t i = nl.bottom_i[k];
    if (sc.bottom.kind == BottomKind::glued_row) {
      const double dx = s.x[i] - nl.bottom_x[k], dy = s.y[i], reach = s.radius[i] + rb;
      if (dx * dx + dy * dy < reach * reach) ++n[i];
    } else if (sc.bottom.kind == BottomKind::flat && s.y[i] < s.radius[i]) {
      ++n[i];
    }
  }
  return n;
}

}  // namespace

SnapshotFrame take_snapshot(const Simulation& sim, const SnapshotSpec& spec, double dt, int cycle) {
  const Scene& sc = sim.scene();
  const GrainState& s = sim.state();
  SnapshotFrame f;
  f.step = sim.step();
  f.time = sim.time();
  const double periods = double(f.step) * dt * sc.drive.frequency;
  f.cycle = cycle;  // the target's, which a phase near 1 may take in the next cycle's samples
  f.phase = periods - double(cycle);
  f.lab_frame = spec.frame == SnapshotFrameKind::lab;
  if (sc.drive.kind == DriveKind::horizontal) {
    const double omega = 2.0 * std::numbers::pi * sc.drive.frequency;
    f.container_x = sc.drive.amplitude * std::sin(omega * f.time);
    f.container_vx = sc.drive.amplitude * omega * std::cos(omega * f.time);
  }
  const double length = sc.channel.length;
  const std::size_t n = s.size();
  f.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double wrapped = s.x[i] - length * std::floor(s.x[i] / length);
    f.x[i] = f.lab_frame ? wrapped + f.container_x : wrapped;
  }
  f.y = s.y;
  f.vx = s.vx;
  if (f.lab_frame)
    for (double& v : f.vx) v += f.container_vx;
  f.vy = s.vy;
  f.w = s.w;
  f.radius = s.radius;
  f.mass = s.mass;
  f.contacts = contact_counts(sim);
  if (sc.bottom.kind == BottomKind::glued_row) {
    const double spacing = sim.parameters().bottom_spacing;
    f.bottom_radius = 0.5 * sc.bottom.diameter;
    for (double x = 0.5 * spacing; x < length; x += spacing) f.bottom_x.push_back(x);
  }
  return f;
}

}  // namespace granlab
