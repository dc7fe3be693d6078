// Bumped whenever a change can alter any number the engine produces: stored results are
// reused only for the same canonical scene and the same engine version.
//   2: layers of 4,096 grains or more are packed in order of x (initial_packing.cpp), which
//      changes the order of their force sums and so their bits; smaller layers are unchanged.
#pragma once

namespace granlab {
inline constexpr int kEngineVersion = 2;
}  // namespace granlab
