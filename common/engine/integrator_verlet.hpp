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

  double predict(GrainState& s, BodyAcceleration a) override { return kick_drift<false>(s, a); }

  double correct_and_predict(GrainState& s, BodyAcceleration a) override {
    return kick_drift<true>(s, a);
  }

  double correct(GrainState& s, BodyAcceleration a) override {
    const std::size_t n = s.size();
    double* __restrict vx = s.vx.data();
    double* __restrict vy = s.vy.data();
    const double* __restrict fx = s.fx.data();
    const double* __restrict fy = s.fy.data();
    const double* __restrict im = s.inv_mass.data();
    const double half = half_;
    for (std::size_t i = 0; i < n; ++i) {
      double ax = fx[i] * im[i], ay = fy[i] * im[i];
      if constexpr (BodyForce) {
        ax += a.ax;
        ay += a.ay;
      }
      vx[i] += half * ax;
      vy[i] += half * ay;
    }
    if constexpr (Rotation) spin_kick<false, false>(s);
    return 0.0;
  }

 private:
  // [half kick: the previous step's correct()] half kick, drift, zero the forces.
  template <bool FinishPrevious>
  double kick_drift(GrainState& s, BodyAcceleration a) {
    const std::size_t n = s.size();
    double* __restrict x = s.x.data();
    double* __restrict y = s.y.data();
    double* __restrict vx = s.vx.data();
    double* __restrict vy = s.vy.data();
    double* __restrict fx = s.fx.data();
    double* __restrict fy = s.fy.data();
    const double* __restrict im = s.inv_mass.data();
    const double half = half_, dt = dt_;  // locals: stores to the arrays cannot alias them
    // An OpenMP simd reduction (-fopenmp-simd, no runtime): GCC vectorises a floating-point
    // max only when told that the order of the comparisons does not matter.
    double max_v2 = 0.0;
#pragma omp simd reduction(max : max_v2)
    for (std::size_t i = 0; i < n; ++i) {
      double ax = fx[i] * im[i], ay = fy[i] * im[i];
      if constexpr (BodyForce) {
        ax += a.ax;
        ay += a.ay;
      }
      double ux = vx[i], uy = vy[i];
      if constexpr (FinishPrevious) {
        ux += half * ax;
        uy += half * ay;
      }
      ux += half * ax;
      uy += half * ay;
      vx[i] = ux;
      vy[i] = uy;
      fx[i] = 0.0;
      fy[i] = 0.0;
      x[i] += dt * ux;
      y[i] += dt * uy;
      const double v2 = ux * ux + uy * uy;
      max_v2 = max_v2 > v2 ? max_v2 : v2;
    }
    if constexpr (Rotation) spin_kick<FinishPrevious, true>(s);
    return dt * std::sqrt(max_v2);
  }

  template <bool Twice, bool Zero>
  void spin_kick(GrainState& s) const {
    const std::size_t n = s.size();
    double* __restrict w = s.w.data();
    double* __restrict tq = s.torque.data();
    const double* __restrict ii = s.inv_inertia.data();
    const double half = half_;
    for (std::size_t i = 0; i < n; ++i) {
      double wi = w[i];
      if constexpr (Twice) wi += half * tq[i] * ii[i];
      wi += half * tq[i] * ii[i];
      w[i] = wi;
      if constexpr (Zero) tq[i] = 0.0;
    }
  }

  double dt_, half_;
};

}  // namespace granlab
