// Particle frames (engine/snapshot.hpp) as files that open without conversion: ParaView's XML
// PolyData (.vtp, one vertex cell per grain, with Radius, Velocity, AngularVelocity, Mass and
// Contacts arrays; a .pvd collection of the frames in time), and LAMMPS's `dump custom` text,
// which OVITO reads, with a reader of our own for it.
#pragma once

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "engine/snapshot.hpp"

namespace granlab::snapshot {

void write_vtp(std::ostream& out, const SnapshotFrame& f);
// The bottom's glued spheres, once, as their own PolyData (none: an empty one).
void write_bottom_vtp(std::ostream& out, const SnapshotFrame& f);
// A .pvd data set: part 0 the grains, part 1 the bottom (a reader shows, for each part, the
// data set with the latest time at or before the one shown).
struct PvdEntry {
  double time = 0;
  int part = 0;
  std::string file;  // relative to the .pvd
};
void write_pvd(std::ostream& out, const std::vector<PvdEntry>& entries);

// One frame in `dump custom` layout: ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS pp ff pp /
// ATOMS id type x y z vx vy vz omegaz radius mass contacts (doubles to 17 digits, exact).
// `length`: the channel (the box's x extent), `height`: the box's y extent.
void write_dump(std::ostream& out, const SnapshotFrame& f, double length, double height);
// Every frame of a dump text; throws std::runtime_error naming the line it cannot read.
std::vector<SnapshotFrame> read_dump(std::istream& in);

}  // namespace granlab::snapshot
