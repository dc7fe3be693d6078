// Bumped whenever a change can alter any number the engine produces: stored results are
// reused only for the same canonical scene and the same engine version.
#pragma once

namespace granlab {
inline constexpr int kEngineVersion = 1;
}  // namespace granlab
