// Particle frames of a driven run, as the scene's output.snapshots asks: each taken at a
// sample's step with that sample's state, so a frame's kinetic energy is the sample's e_kin
// (container frame). The engine only hands frames over (RunControl::on_snapshot); files are
// written by their users (server/snapshot: ParaView .vtp/.pvd and LAMMPS dump text).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/sample.hpp"
#include "scene/scene.hpp"

namespace granlab {

class Simulation;

struct SnapshotFrame {
  std::int64_t step = 0;  // of the drive
  double time = 0;        // s
  int cycle = 0;
  double phase = 0;  // periods since the start of `cycle`, at this step
  bool lab_frame = false;
  double container_x = 0, container_vx = 0;           // X(t), V(t): the container's shift and speed
  std::vector<double> x, y, vx, vy, w, radius, mass;  // x in [0, L) in the container frame
  std::vector<int> contacts;                          // each grain's, grains and bottom
  // The bottom's glued spheres, centres at (bottom_x, 0) in the container frame (none for a
  // flat or no bottom): the same in every frame, written once by the files' writers.
  std::vector<double> bottom_x;
  double bottom_radius = 0;
};

// Whether the sample of drive step `step` (samples every `steps_per_sample` steps, dt, f) is
// the first at or after one of the spec's phases in a cycle c with c % every_cycles == 0.
// A function of the step alone: a run resumed from a checkpoint takes the same frames.
bool snapshot_due(const SnapshotSpec& spec, std::int64_t step, std::int64_t steps_per_sample,
                  double dt, double frequency, int* cycle = nullptr);

// `cycle`: the one snapshot_due named (the frame's phase is counted from its start).
SnapshotFrame take_snapshot(const Simulation& sim, const SnapshotSpec& spec, double dt, int cycle);

}  // namespace granlab
