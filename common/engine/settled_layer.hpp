// A layer at rest after the engine's settling phase, as a store keeps it (the daemon's
// settled_layers table) to start later runs of the same settle key from: settling depends only
// on the scene without its drive (settle_key.hpp), and a run started from the layer drives
// exactly as one that settled it itself (tests/settle_reuse_test.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/contact_history.hpp"
#include "engine/initial_packing.hpp"

namespace granlab {

struct SettledLayer {
  std::string key;                // settle_key() of the scenes it serves
  std::vector<GrainInit> grains;  // in storage order, as settling left them (exact doubles)
  // The tangential springs of its contacts at the last step of settling (empty without a
  // spring law): a spring scene's layer drives bit for bit only with them.
  ContactHistory springs;
  std::int64_t settle_steps = 0;
  double settle_cpu_seconds = 0;  // thread CPU of the settling that made it
  // The settle watchdog's speed check is the one part of settling the drive enters (its limit
  // has A0 w in it): the largest grain speed it saw, and the speed it started from. A scene
  // whose limit is below the peak would have stopped settling, so it settles itself instead.
  double peak_speed = 0;   // m/s
  double start_speed = 0;  // m/s
};

}  // namespace granlab
