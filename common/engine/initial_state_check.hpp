// A layer given from outside (granlab-sim --initial-state, a saved settled state) is checked
// before it runs, like a scene: grains that overlap beyond what the overlap watchdog allows
// would trip it at step 0 or blow apart, so they are refused, never silently pushed apart.
#pragma once

#include <vector>

#include "engine/initial_packing.hpp"
#include "scene/scene.hpp"

namespace granlab {

// Throws InvalidInput naming "initial_state[i]" (and the partner) for: a count other than
// grains.count, a non-finite value, radius <= 0, a centre below the bottom (y < 0), or an
// overlap with another grain or the bottom above watchdog.max_overlap x the smaller radius.
// Overlaps within that limit are legal: a settled layer under gravity has them.
void check_initial_state(const Scene& scene, const std::vector<GrainInit>& grains);

}  // namespace granlab
