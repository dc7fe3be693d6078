// Bumped whenever a change can alter any number the engine produces: stored results are
// reused only for the same canonical scene and the same engine version.
//   2: grains generated column by column (initial_packing.cpp); every run's bits changed.
#pragma once

namespace granlab {
inline constexpr int kEngineVersion = 2;
}  // namespace granlab
