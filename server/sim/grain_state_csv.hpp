// Grain states as CSV (x, y, radius, vx, vy, w; SI units): to start a run from a given state,
// e.g. the anchor's settled LAMMPS layer (bench/lammps_data_to_csv.py), and to save one.
#pragma once

#include <string>
#include <vector>

#include "engine/grain_state.hpp"
#include "engine/initial_packing.hpp"

namespace granlab {

// Throws InvalidInput naming the line and column of a bad value.
std::vector<GrainInit> read_grain_state_csv(const std::string& path);

// Full precision; positions wrapped into [0, length). Throws std::runtime_error.
void write_grain_state_csv(const std::string& path, const GrainState& state, double length);

}  // namespace granlab
