// The contact force loop, written once and compiled for each effect set (HOOMD-style: the
// contact law is a type parameter, each effect a compile-time switch, so an effect that is
// off leaves no instruction in the loop). Instances are made in force_kernel_dispatch.cpp.
#pragma once

#include <cstdint>
#include <memory>

#include "engine/contact_law_linear.hpp"
#include "engine/effect_set.hpp"
#include "engine/grain_state.hpp"
#include "engine/neighbor_list.hpp"

namespace granlab {

struct ForceParams {
  LinearContactParams law;
  double mu = 0, mu_wall = 0;  // Coulomb coefficients, grain-grain and grain-bottom
  double gamma_s = 0;          // tangential dashpot, N s/m
  double bottom_radius = 0, bottom_spacing = 0;
  double overlap_limit = 0.2;  // fraction of the smaller radius (watchdog)
};

// What one force evaluation saw, for samples and watchdogs.
struct ContactTally {
  std::int64_t contacts = 0;
  // max over contacts of overlap - limit * min(r_i, r_j); > 0 means the watchdog must stop.
  double overlap_excess = -1.0;
};

class ForceKernel {
 public:
  virtual ~ForceKernel() = default;
  // Overwrites fx, fy (and torque when rotation is on) with the contact forces.
  virtual void compute(GrainState& s, const NeighborList& nl, ContactTally& tally) const = 0;
};

std::unique_ptr<ForceKernel> make_force_kernel(const EffectSet& effects, const ForceParams& p);

template <class Law, bool FrictionGrain, bool FrictionBottom, bool Rotation, BottomKind Bottom,
          bool Clip>
class ContactForceKernel final : public ForceKernel {
 public:
  explicit ContactForceKernel(const ForceParams& p) : p_(p) {}

  void compute(GrainState& s, const NeighborList& nl, ContactTally& tally) const override {
    const std::size_t n = s.size();
    std::fill(s.fx.begin(), s.fx.end(), 0.0);
    std::fill(s.fy.begin(), s.fy.end(), 0.0);
    if constexpr (Rotation) std::fill(s.torque.begin(), s.torque.end(), 0.0);
    std::int64_t contacts = 0;
    double excess = tally.overlap_excess;

    const double* x = s.x.data();
    const double* y = s.y.data();
    const double* vx = s.vx.data();
    const double* vy = s.vy.data();
    [[maybe_unused]] const double* w = s.w.data();
    const double* r = s.radius.data();
    [[maybe_unused]] const double* im = s.inv_mass.data();
    double* fx = s.fx.data();
    double* fy = s.fy.data();
    [[maybe_unused]] double* tq = s.torque.data();

    for (std::size_t i = 0; i < n; ++i) {
      const double xi = x[i], yi = y[i], ri = r[i];
      double fxi = 0.0, fyi = 0.0;
      [[maybe_unused]] double tqi = 0.0;
      for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k) {
        const std::uint32_t j = nl.partner[k];
        const double dx = xi - x[j] + nl.shift[k];
        const double dy = yi - y[j];
        const double rs = ri + r[j];
        const double d2 = dx * dx + dy * dy;
        if (d2 >= rs * rs) continue;
        ++contacts;
        const double dist = std::sqrt(d2);
        const double nx = dx / dist, ny = dy / dist;
        const double overlap = rs - dist;
        excess = std::max(excess, overlap - p_.overlap_limit * std::min(ri, r[j]));
        const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j];
        const double vn = dvx * nx + dvy * ny;
        double fn = Law::normal(p_.law, overlap, vn, Law::pair_damping(p_.law, im[i] + im[j]));
        if constexpr (Clip) fn = std::max(fn, 0.0);
        double cx = fn * nx, cy = fn * ny;
        if constexpr (FrictionGrain) {
          // Tangent s = z x n; contact-point velocity includes the spins (SPEC section 3).
          double vs = -dvx * ny + dvy * nx;
          if constexpr (Rotation) vs -= ri * w[i] + r[j] * w[j];
          const double ft = Law::tangential(vs, fn, p_.mu, p_.gamma_s);
          cx -= ft * ny;
          cy += ft * nx;
          if constexpr (Rotation) {
            tqi -= ri * ft;
            tq[j] -= r[j] * ft;
          }
        }
        fxi += cx;
        fyi += cy;
        fx[j] -= cx;
        fy[j] -= cy;
      }
      fx[i] += fxi;
      fy[i] += fyi;
      if constexpr (Rotation) tq[i] += tqi;
    }
    if constexpr (Bottom != BottomKind::none) contacts += bottom_contacts(s, excess);
    tally.contacts = contacts;
    tally.overlap_excess = excess;
  }

 private:
  // The bottom is at rest in the container frame and never moves: a glued sphere k sits at
  // ((k + 1/2) spacing, 0) for every integer k, so no wrapping and no list is needed.
  std::int64_t bottom_contacts(GrainState& s, double& excess) const {
    std::int64_t contacts = 0;
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double ri = s.radius[i];
      if constexpr (Bottom == BottomKind::glued_row) {
        const double reach = ri + p_.bottom_radius;
        if (s.y[i] >= reach) continue;
        const double xi = s.x[i];
        const double k_lo = std::ceil((xi - reach) / p_.bottom_spacing - 0.5);
        const double k_hi = std::floor((xi + reach) / p_.bottom_spacing - 0.5);
        for (double k = k_lo; k <= k_hi; k += 1.0) {
          const double dx = xi - (k + 0.5) * p_.bottom_spacing;
          const double dy = s.y[i];
          const double d2 = dx * dx + dy * dy;
          if (d2 >= reach * reach) continue;
          const double dist = std::sqrt(d2);
          contacts += wall_contact(s, i, dx / dist, dy / dist, reach - dist,
                                   std::min(ri, p_.bottom_radius), excess);
        }
      } else {  // flat wall at y = 0
        if (s.y[i] >= ri) continue;
        contacts += wall_contact(s, i, 0.0, 1.0, ri - s.y[i], ri, excess);
      }
    }
    return contacts;
  }

  int wall_contact(GrainState& s, std::size_t i, double nx, double ny, double overlap,
                   double r_small, double& excess) const {
    excess = std::max(excess, overlap - p_.overlap_limit * r_small);
    const double vn = s.vx[i] * nx + s.vy[i] * ny;
    double fn = Law::normal(p_.law, overlap, vn, s.gamma_n_bottom[i]);
    if constexpr (Clip) fn = std::max(fn, 0.0);
    double cx = fn * nx, cy = fn * ny;
    if constexpr (FrictionBottom) {
      double vs = -s.vx[i] * ny + s.vy[i] * nx;
      if constexpr (Rotation) vs -= s.radius[i] * s.w[i];
      const double ft = Law::tangential(vs, fn, p_.mu_wall, p_.gamma_s);
      cx -= ft * ny;
      cy += ft * nx;
      if constexpr (Rotation) s.torque[i] -= s.radius[i] * ft;
    }
    s.fx[i] += cx;
    s.fy[i] += cy;
    return 1;
  }

  ForceParams p_;
};

}  // namespace granlab
