// Velocity Verlet in the form of LAMMPS's fix nve/sphere: half kick, drift, forces (whose
// dashpots see the half-step velocity), half kick. Second order for smooth forces; with
// dashpots the onset of each contact makes it first order (docs/model.md#integrators).
#pragma once

#include "engine/simd_target.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "engine/integrator.hpp"

namespace granlab {
GRANLAB_SIMD_NAMESPACE_BEGIN

template <bool Rotation, bool BodyForce>
class VelocityVerlet final : public Integrator {
 public:
  VelocityVerlet(double dt, bool long_layer, bool free_flights)
      : dt_(dt), half_(0.5 * dt), clean_(long_layer), free_(free_flights) {}

  void prime(GrainState&, BodyAcceleration) override {}

  double predict(GrainState& s, BodyAcceleration a) override {
    TravelParts moved{};
    if (clean_) {
      kick_drift<false, true>(s, a, 0, s.size(), moved);
      std::fill(s.pushed.begin(), s.pushed.end(), 0);
    } else {
      kick_drift<false, false>(s, a, 0, s.size(), moved);
    }
    return travel(moved);
  }

  void correct_and_predict_grains(GrainState& s, BodyAcceleration a, std::size_t begin,
                                  std::size_t end, TravelParts& moved) override {
    if (free_)
      kick_drift_sparse(s, a, begin, end, moved);
    else
      kick_drift<true, false>(s, a, begin, end, moved);
  }

  // moved[0]: the largest |v|^2 after the drift's kick.
  double travel(const TravelParts& moved) const override { return dt_ * std::sqrt(moved[0]); }

  void correct_grains(GrainState& s, BodyAcceleration a, std::size_t begin, std::size_t end,
                      TravelParts&) override {
    double* __restrict vx = s.vx.data();
    double* __restrict vy = s.vy.data();
    const double* __restrict fx = s.fx.data();
    const double* __restrict fy = s.fy.data();
    const double* __restrict im = s.inv_mass.data();
    const double half = half_;
    for (std::size_t i = begin; i < end; ++i) {
      double ax = fx[i] * im[i], ay = fy[i] * im[i];
      if constexpr (BodyForce) {
        ax += a.ax;
        ay += a.ay;
      }
      vx[i] += half * ax;
      vy[i] += half * ay;
    }
    if constexpr (Rotation) {
      if (clean_)
        spin_kick<false, false, true>(s, begin, end);
      else
        spin_kick<false, false, false>(s, begin, end);
    }
  }

 private:
  // [half kick: the previous step's correct()] half kick, drift, zero the forces.
  template <bool FinishPrevious, bool Clean>
  void kick_drift(GrainState& s, BodyAcceleration a, std::size_t begin, std::size_t end,
                  TravelParts& moved) {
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
    double max_v2 = moved[0];
#pragma omp simd reduction(max : max_v2)
    for (std::size_t i = begin; i < end; ++i) {
      double ax, ay;
      if constexpr (Clean) {  // a masked load: 1/m is fetched only for grains in contact
        const bool pushed = fx[i] != 0.0 || fy[i] != 0.0;
        ax = pushed ? fx[i] * im[i] : 0.0;  // 0 · (1/m) is +0 too: the same bits
        ay = pushed ? fy[i] * im[i] : 0.0;
      } else {
        ax = fx[i] * im[i];
        ay = fy[i] * im[i];
      }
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
      if constexpr (Clean) {  // most grains touch nothing: their forces are already zero
        if (fx[i] != 0.0) fx[i] = 0.0;
        if (fy[i] != 0.0) fy[i] = 0.0;
      } else {
        fx[i] = 0.0;
        fy[i] = 0.0;
      }
      x[i] += dt * ux;
      y[i] += dt * uy;
      const double v2 = ux * ux + uy * uy;
      max_v2 = max_v2 > v2 ? max_v2 : v2;
    }
    moved[0] = max_v2;
    if constexpr (Rotation) spin_kick<FinishPrevious, true, Clean>(s, begin, end);
  }

  // In a gas most grains touch nothing. Runs of 8 grains none of which the kernel
  // pushed fly freely (body force only) without their forces, spins and masses being read. The
  // others take the plain path and lose their flags: the kernel has dirtied their force lines
  // anyway, and the clean path's masked stores are slow (docs/PERFORMANCE.md). The same bits as
  // kick_drift<true, false> over all grains: unpushed forces are zero.
  void kick_drift_sparse(GrainState& s, BodyAcceleration a, std::size_t begin, std::size_t end,
                         TravelParts& moved) {
    std::uint8_t* flag = s.pushed.data();
    std::size_t i = begin;
    while (i < end) {  // alternate runs: idle chunks of 8, then chunks with a flag (and the tail)
      std::size_t j = i;
      while (j + 8 <= end && !any_of_8(flag + j)) j += 8;
      if (j > i) free_flight(s, a, i, j, moved);
      std::size_t k = j;
      while (k < end && (k + 8 > end || any_of_8(flag + k))) k = std::min(end, k + 8);
      if (k > j) {
        kick_drift<true, false>(s, a, j, k, moved);
        std::fill(flag + j, flag + k, std::uint8_t{0});
      }
      i = k;
    }
  }

  static bool any_of_8(const std::uint8_t* f) {
    std::uint64_t word;
    std::memcpy(&word, f, sizeof word);
    return word != 0;
  }

  // kick_drift<true, true> for grains with zero force and torque, in the same operations.
  void free_flight(GrainState& s, BodyAcceleration a, std::size_t begin, std::size_t end,
                   TravelParts& moved) const {
    double* __restrict x = s.x.data();
    double* __restrict y = s.y.data();
    double* __restrict vx = s.vx.data();
    double* __restrict vy = s.vy.data();
    double ax = 0.0, ay = 0.0;
    if constexpr (BodyForce) {
      ax += a.ax;
      ay += a.ay;
    }
    const double kx = half_ * ax, ky = half_ * ay, dt = dt_;
    double max_v2 = moved[0];
#pragma omp simd reduction(max : max_v2)
    for (std::size_t i = begin; i < end; ++i) {
      double ux = vx[i], uy = vy[i];
      ux += kx;
      uy += ky;
      ux += kx;
      uy += ky;
      vx[i] = ux;
      vy[i] = uy;
      x[i] += dt * ux;
      y[i] += dt * uy;
      const double v2 = ux * ux + uy * uy;
      max_v2 = max_v2 > v2 ? max_v2 : v2;
    }
    moved[0] = max_v2;
  }

  template <bool Twice, bool Zero, bool Clean>
  void spin_kick(GrainState& s, std::size_t begin, std::size_t end) const {
    double* __restrict w = s.w.data();
    double* __restrict tq = s.torque.data();
    const double* __restrict ii = s.inv_inertia.data();
    const double half = half_;
#pragma omp simd
    for (std::size_t i = begin; i < end; ++i) {
      if constexpr (Clean)
        if (tq[i] == 0.0) continue;  // no contact, no change: leave the lines clean
      double wi = w[i];
      if constexpr (Twice) wi += half * tq[i] * ii[i];
      wi += half * tq[i] * ii[i];
      w[i] = wi;
      if constexpr (Zero) tq[i] = 0.0;
    }
  }

  double dt_, half_;
  bool clean_;  // a long layer: clean stores
  bool free_;   // sparse kicks (at every size: in a gas they save more than they cost)
};

GRANLAB_SIMD_NAMESPACE_END
}  // namespace granlab
