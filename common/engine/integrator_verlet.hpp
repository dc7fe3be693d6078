// Velocity Verlet in the form of LAMMPS's fix nve/sphere: half kick, drift, forces (whose
// dashpots see the half-step velocity), half kick. Second order for smooth forces; with
// dashpots the onset of each contact makes it first order (SPEC section 4).
#pragma once

#include <algorithm>
#include <cmath>

#include "engine/integrator.hpp"

namespace granlab {

template <bool Rotation, bool BodyForce>
class VelocityVerlet final : public Integrator {
 public:
  explicit VelocityVerlet(double dt) : dt_(dt), half_(0.5 * dt) {}

  void prime(GrainState&, BodyAcceleration) override {}

  double predict(GrainState& s, BodyAcceleration a) override {
    kick(s, a);
    double max_v2 = 0.0;
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
      s.x[i] += dt_ * s.vx[i];
      s.y[i] += dt_ * s.vy[i];
      max_v2 = std::max(max_v2, s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    }
    return dt_ * std::sqrt(max_v2);
  }

  double correct(GrainState& s, BodyAcceleration a) override {
    kick(s, a);
    return 0.0;
  }

 private:
  void kick(GrainState& s, BodyAcceleration a) const {
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
      double ax = s.fx[i] * s.inv_mass[i], ay = s.fy[i] * s.inv_mass[i];
      if constexpr (BodyForce) {
        ax += a.ax;
        ay += a.ay;
      }
      s.vx[i] += half_ * ax;
      s.vy[i] += half_ * ay;
    }
    if constexpr (Rotation)
      for (std::size_t i = 0; i < n; ++i) s.w[i] += half_ * s.torque[i] * s.inv_inertia[i];
  }

  double dt_, half_;
};

}  // namespace granlab
