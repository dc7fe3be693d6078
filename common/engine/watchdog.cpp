#include "engine/watchdog.hpp"

#include <cmath>
#include <sstream>

#include "engine/measurement.hpp"

namespace granlab {

WatchdogTrip::WatchdogTrip(WatchdogDiagnostic d)
    : std::runtime_error("watchdog: " + d.message), d_(std::move(d)) {}

Watchdog::Watchdog(const Simulation& sim, bool driven, std::string phase)
    : phase_(std::move(phase)), driven_(driven) {
  const Scene& sc = sim.scene();
  const GrainState& s = sim.state();
  const double g = sc.gravity.g;
  for (std::size_t i = 0; i < s.size(); ++i)
    s_.start_speed = std::max(s_.start_speed, std::hypot(s.vx[i], s.vy[i]));
  s_.speed_limit = speed_limit(sc, s_.start_speed);
  const double scale = double(s.size()) * sim.parameters().mass_mean * g * sc.grains.diameter +
                       total_energy(s, 0.0);
  s_.energy_limit = total_energy(s, g) + sc.watchdog.energy_growth * scale;
}

double Watchdog::speed_limit(const Scene& sc, double v0) {
  const double omega = 2.0 * M_PI * sc.drive.frequency;
  const double drive_speed = sc.drive.kind == DriveKind::none ? 0.0 : sc.drive.amplitude * omega;
  return sc.watchdog.speed_factor *
         (drive_speed + std::sqrt(sc.gravity.g * sc.grains.diameter) + v0);
}

void Watchdog::trip(const Simulation& sim, long grain, std::string quantity, double value,
                    double limit, std::string message) const {
  WatchdogDiagnostic d;
  d.phase = phase_;
  d.step = sim.step();
  d.time = sim.time();
  d.grain = grain;
  d.quantity = std::move(quantity);
  d.value = value;
  d.limit = limit;
  std::ostringstream m;
  m << phase_ << " phase, step " << d.step << " (t = " << d.time << " s)";
  if (grain >= 0) m << ", grain " << grain;
  m << ": " << message;
  d.message = m.str();
  throw WatchdogTrip(std::move(d));
}

void Watchdog::check(Simulation& sim) {
  const GrainState& s = sim.state();
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double v[5] = {s.x[i], s.y[i], s.vx[i], s.vy[i], s.w[i]};
    static const char* const names[5] = {"x", "y", "vx", "vy", "w"};
    for (int k = 0; k < 5; ++k)
      if (!std::isfinite(v[k]))
        trip(sim, long(i), names[k], v[k], 0.0, std::string(names[k]) + " is not finite");
  }
  const double excess = sim.take_overlap_excess();
  if (excess > 0.0) {
    std::ostringstream m;
    m << "an overlap exceeded watchdog.max_overlap = " << sim.scene().watchdog.max_overlap
      << " of the smaller radius by " << excess
      << " m (springs too soft for the impact speeds, or dt too large)";
    trip(sim, -1, "overlap", excess, 0.0, m.str());
  }
  if (sim.effects().bottom != BottomKind::none) {
    for (std::size_t i = 0; i < n; ++i)
      if (s.y[i] < 0.0)
        trip(sim, long(i), "height", s.y[i], 0.0, "grain centre below the bottom (tunnelled)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double v = std::hypot(s.vx[i], s.vy[i]);
    s_.peak_speed = std::max(s_.peak_speed, v);
    if (v > s_.speed_limit) {
      std::ostringstream m;
      m << "speed " << v << " m/s above the limit " << s_.speed_limit
        << " m/s (watchdog.speed_factor x the drive's and gravity's speed scale)";
      trip(sim, long(i), "speed", v, s_.speed_limit, m.str());
    }
  }
  if (!driven_) {
    const double e = total_energy(s, sim.scene().gravity.g);
    if (e > s_.energy_limit) {
      std::ostringstream m;
      m << "total energy " << e << " J rose above " << s_.energy_limit
        << " J without a drive (numerical instability)";
      trip(sim, -1, "energy", e, s_.energy_limit, m.str());
    }
  }
}

}  // namespace granlab
