// Grain states as CSV (x, y, radius, vx, vy, w; SI units): to start a run from a given state,
// e.g. the anchor's settled LAMMPS layer (bench/lammps_data_to_csv.py), and to save one.
#pragma once

#include <string>
#include <vector>

#include "engine/initial_packing.hpp"

namespace granlab {

// Throws InvalidInput naming the line and column of a bad value.
std::vector<GrainInit> read_grain_state_csv(const std::string& path);

}  // namespace granlab
