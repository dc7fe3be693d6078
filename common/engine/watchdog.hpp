// Stops a run that has gone wrong, with a diagnostic that says where and how: a value that
// is not finite, an overlap beyond a fraction of a radius, a grain below the bottom, a speed
// no drive can give, energy rising without a drive, or a layer that never settles.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "engine/simulation.hpp"

namespace granlab {

struct WatchdogDiagnostic {
  std::string phase;  // "settle" or "drive"
  std::int64_t step = 0;
  double time = 0;
  long grain = -1;       // index of the grain concerned, -1 for the whole layer
  std::string quantity;  // "x", "vy", "overlap", "height", "speed", "energy", "kinetic_energy"
  double value = 0, limit = 0;
  std::string message;
};

class WatchdogTrip : public std::runtime_error {
 public:
  explicit WatchdogTrip(WatchdogDiagnostic d);
  const WatchdogDiagnostic& diagnostic() const { return d_; }

 private:
  WatchdogDiagnostic d_;
};

class Watchdog {
 public:
  // What a watchdog remembers between checks: its limits, taken from the state it started
  // from, and the fastest grain it has seen. A resumed run's watchdog continues from it.
  struct State {
    double energy_limit = 0;  // total energy allowed (undriven)
    double speed_limit = 0;   // m/s
    double start_speed = 0, peak_speed = 0;
  };

  // Takes the reference energy and speed scale from the simulation's current state.
  Watchdog(const Simulation& sim, bool driven, std::string phase);
  // Continues a watchdog of the same phase from its state (drive_checkpoint.hpp).
  Watchdog(bool driven, std::string phase, const State& state)
      : phase_(std::move(phase)), driven_(driven), s_(state) {}
  const State& state() const { return s_; }
  void check(Simulation& sim);  // throws WatchdogTrip

  // The speed limit of a scene's watchdog that starts at start_speed (its fastest grain).
  static double speed_limit(const Scene& scene, double start_speed);
  double start_speed() const { return s_.start_speed; }
  double peak_speed() const { return s_.peak_speed; }  // the largest speed check() has seen

  [[noreturn]] void trip(const Simulation& sim, long grain, std::string quantity, double value,
                         double limit, std::string message) const;

 private:
  std::string phase_;
  bool driven_;
  State s_;
};

}  // namespace granlab
