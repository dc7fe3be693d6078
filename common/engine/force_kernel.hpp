// The contact force loop, written once and compiled for each effect set (HOOMD-style: the
// contact law is a type parameter, each effect a compile-time switch, so an effect that is
// off leaves no instruction in the loop). Instances are made in force_kernel_dispatch.cpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/contact_candidates.hpp"
#include "engine/effect_set.hpp"
#include "engine/grain_state.hpp"
#include "engine/neighbor_list.hpp"
#include "engine/run_parameters.hpp"

namespace granlab {

// What every contact law shares; each law's own constants are its Params (contact_law_*.hpp).
struct ForceParams {
  double mu = 0, mu_wall = 0;  // Coulomb coefficients, grain-grain and grain-bottom
  double gamma_s = 0;          // tangential dashpot, N s/m
  double bottom_radius = 0;    // glued spheres, m (0 for a flat wall or none)
  double overlap_limit = 0.2;  // fraction of the smaller radius (watchdog)
};

ForceParams force_params_for(const Scene& scene, const RunParameters& run);

// What one force evaluation saw, for samples and watchdogs.
struct ContactTally {
  std::int64_t contacts = 0;
  // max over contacts of overlap - limit * min(r_i, r_j); > 0 means the watchdog must stop.
  double overlap_excess = -1.0;
};

class ForceKernel {
 public:
  virtual ~ForceKernel() = default;
  // Adds the contact forces to fx, fy (and torque when rotation is on), which the caller has
  // zeroed (Integrator::predict does it in passing), and flags the grains it pushed in
  // `pushed`. tally.contacts counts this evaluation.
  void compute(GrainState& s, const NeighborList& nl, ContactTally& tally) const {
    tally.contacts = 0;
    compute_grains(s, nl, 0, s.size(), tally);
  }
  // Before a step's compute calls, at that step's positions: narrows the candidates to test to
  // those that can touch while every grain moves up to `ahead` more (the two-step sweep's
  // second step). Without it the calls test every candidate: the same sums, only slower.
  virtual void prepare(const GrainState& s, const NeighborList& nl, double ahead) const = 0;
  virtual NearCounts near_counts() const = 0;  // for tests and benchmarks
  // The contacts of the pairs whose first grain is in [begin, end) and of those grains with
  // the bottom; adds to tally.contacts. Since pairs have i < j, once the ranges below `end`
  // are done, the forces on grains [0, end) are final: Simulation integrates them at once,
  // while they are in cache, with the same sums in the same order as one whole pass.
  virtual void compute_grains(GrainState& s, const NeighborList& nl, std::size_t begin,
                              std::size_t end, ContactTally& tally) const = 0;
  // compute_grains() in two parts, for the two-step sweep (simulation_sweep.cpp): the pairs
  // whose second grain is below `split`, then (`upper`) the others and the bottom. A grain's
  // partners at or above `split` are its last ones, so the sums are those of one call.
  virtual void compute_grains_split(GrainState& s, const NeighborList& nl, std::size_t begin,
                                    std::size_t end, std::uint32_t split, bool upper,
                                    ContactTally& tally) const = 0;
  // The grains' coefficients against the bottom and the strongest contact's, from their
  // masses and radii: once, before the first compute (Simulation's constructor does it).
  virtual void set_grains(const GrainState& s) = 0;
  // A bound on |F_n| of any contact with this overlap and a relative speed up to 2 v.
  virtual double normal_force_bound(double overlap, double v) const = 0;
};

// The law is effects.law; its constants come from the scene (the law's Params::from_scene).
std::unique_ptr<ForceKernel> make_force_kernel(const EffectSet& effects, const Scene& scene,
                                               const RunParameters& run);

template <class Law, bool FrictionGrain, bool FrictionBottom, bool Rotation, BottomKind Bottom,
          bool Clip>
class ContactForceKernel final : public ForceKernel {
 public:
  using Pair = typename Law::Pair;
  using BottomRecord = typename ContactCandidates<Law, Bottom>::BottomRecord;

  ContactForceKernel(const ForceParams& p, const typename Law::Params& law) : p_(p), law_(law) {}

  void set_grains(const GrainState& s) override {
    double mass_max = 0.0, radius_max = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      mass_max = std::max(mass_max, s.mass[i]);
      radius_max = std::max(radius_max, s.radius[i]);
    }
    strongest_ = Law::strongest(law_, mass_max, radius_max);
    wall_.clear();
    if constexpr (Bottom != BottomKind::none) {
      wall_.resize(s.size());
      for (std::size_t i = 0; i < s.size(); ++i)
        wall_[i] = Law::wall(law_, s.mass[i], s.radius[i], p_.bottom_radius);
    }
  }

  double normal_force_bound(double overlap, double v) const override {
    return Law::normal_bound(law_, strongest_, overlap, v);
  }

  void prepare(const GrainState& s, const NeighborList& nl, double ahead) const override {
    candidates_.prepare(s, nl, law_, p_.bottom_radius, ahead);
  }
  NearCounts near_counts() const override { return candidates_.counts(); }

  void compute_grains(GrainState& s, const NeighborList& nl, std::size_t begin, std::size_t end,
                      ContactTally& tally) const override {
    pairs_and_bottom<Split::none>(s, nl, begin, end, 0, tally);
  }

  void compute_grains_split(GrainState& s, const NeighborList& nl, std::size_t begin,
                            std::size_t end, std::uint32_t split, bool upper,
                            ContactTally& tally) const override {
    if (upper)
      pairs_and_bottom<Split::upper>(s, nl, begin, end, split, tally);
    else
      pairs_and_bottom<Split::lower>(s, nl, begin, end, split, tally);
  }

 private:
  enum class Split { none, lower, upper };  // all pairs and the bottom; j < split; the rest

  template <Split Part>
  void pairs_and_bottom(GrainState& s, const NeighborList& nl, std::size_t begin, std::size_t end,
                        std::uint32_t split, ContactTally& tally) const {
    std::int64_t contacts = 0;
    double excess = tally.overlap_excess;

    const double* x = s.x.data();
    const double* y = s.y.data();
    const auto view = candidates_.view(s, nl, law_);
    const auto* c = view.pairs;
    const std::size_t first = view.pair_start[begin], last = view.pair_start[end];
    const Operands o = operands(s);
    // The touching pairs first, in order; then their distances and normals (Touching::normals);
    // then the contacts in the same order, so the same sums.
    Touching& t = touching_;
    if (t.k.size() < last - first) t.resize(last - first);
    std::size_t m = 0;
    for (std::size_t k = first; k < last; ++k) {
      const std::uint32_t i = c[k].i, j = c[k].j;
      if constexpr (Part == Split::lower)
        if (j >= split) continue;
      if constexpr (Part == Split::upper)
        if (j < split) continue;
      const double dx = x[i] - x[j] + c[k].shift;
      const double dy = y[i] - y[j];
      const double d2 = dx * dx + dy * dy;
      if (d2 < c[k].reach2) {
        t.k[m] = std::uint32_t(k);
        t.dx[m] = dx;
        t.dy[m] = dy;
        t.dist[m] = d2;
        ++m;
      }
    }
    t.normals(m);
    for (std::size_t q = 0; q < m; ++q) {
      const auto& ck = c[t.k[q]];
      grain_contact(o, ck.i, ck.j, t.dx[q], t.dy[q], t.dist[q], ck.coef, excess);
    }
    contacts += std::int64_t(m);
    if constexpr (Bottom != BottomKind::none && Part != Split::lower)
      contacts += bottom_contacts(s, view.bottom, view.bottom_start[begin],
                                  view.bottom_start[end], excess);
    tally.contacts += contacts;
    tally.overlap_excess = excess;
  }

  // What a contact reads and writes, as plain pointers and constants taken once per call:
  // through the GrainState and `this` the compiler must reload every array's address and
  // every constant after each store to `pushed` (a byte store may alias anything).
  struct Operands {
    const double *radius, *vx, *vy, *w;
    double *fx, *fy, *torque;
    std::uint8_t* pushed;
    const Pair* wall;  // each grain's coefficients against the bottom
    typename Law::Params law;
    double limit, mu, mu_wall, gamma_s;
  };
  Operands operands(GrainState& s) const {
    return {s.radius.data(),  s.vx.data(),     s.vy.data(),     s.w.data(),   s.fx.data(),
            s.fy.data(),      s.torque.data(), s.pushed.data(), wall_.data(), law_,
            p_.overlap_limit, p_.mu,           p_.mu_wall,      p_.gamma_s};
  }

  // (nx, ny): the unit normal from j to i, at distance `dist`.
  void grain_contact(const Operands& s, std::uint32_t i, std::uint32_t j, double nx, double ny,
                     double dist, const Pair& coef, double& excess) const {
    const double ri = s.radius[i], rj = s.radius[j];
    const double overlap = (ri + rj) - dist;
    excess = std::max(excess, overlap - s.limit * std::min(ri, rj));
    const double dvx = s.vx[i] - s.vx[j], dvy = s.vy[i] - s.vy[j];
    const double vn = dvx * nx + dvy * ny;
    double fn = Law::normal(s.law, overlap, vn, coef);
    if constexpr (Clip) fn = std::max(fn, 0.0);
    double cx = fn * nx, cy = fn * ny;
    if constexpr (FrictionGrain) {
      // s = z x n; the contact-point velocity includes the spins: docs/model.md#tangential-force.
      double vs = -dvx * ny + dvy * nx;
      if constexpr (Rotation) vs -= ri * s.w[i] + rj * s.w[j];
      const double ft = Law::tangential(vs, fn, s.mu, s.gamma_s);
      cx -= ft * ny;
      cy += ft * nx;
      if constexpr (Rotation) {
        s.torque[i] -= ri * ft;
        s.torque[j] -= rj * ft;
      }
    }
    s.fx[i] += cx;
    s.fy[i] += cy;
    s.fx[j] -= cx;
    s.fy[j] -= cy;
    s.pushed[i] = 1;
    s.pushed[j] = 1;
  }

  // The bottom is at rest in the container frame: candidates come from the list.
  std::int64_t bottom_contacts(GrainState& s, const BottomRecord* b, std::size_t first,
                               std::size_t last, double& excess) const {
    std::int64_t contacts = 0;
    const Operands o = operands(s);
    const double* x = s.x.data();
    const double* y = s.y.data();
    const double* r = s.radius.data();
    if constexpr (Bottom == BottomKind::glued_row) {
      const double rb = p_.bottom_radius;
      Touching& t = touching_;  // as for the grain pairs
      if (t.k.size() < last - first) t.resize(last - first);
      std::size_t m = 0;
      for (std::size_t k = first; k < last; ++k) {
        const std::uint32_t i = b[k].i;
        const double dx = x[i] - b[k].bx, dy = y[i];
        const double reach = r[i] + rb;
        const double d2 = dx * dx + dy * dy;
        if (d2 < reach * reach) {
          t.k[m] = i;
          t.dx[m] = dx;
          t.dy[m] = dy;
          t.dist[m] = d2;
          ++m;
        }
      }
      t.normals(m);
      for (std::size_t q = 0; q < m; ++q) {
        const std::uint32_t i = t.k[q];
        wall_contact(o, i, t.dx[q], t.dy[q], (r[i] + rb) - t.dist[q], std::min(r[i], rb),
                     excess);
      }
      contacts += std::int64_t(m);
    } else {  // flat wall at y = 0
      for (std::size_t k = first; k < last; ++k) {
        const std::uint32_t i = b[k].i;
        if (y[i] < r[i]) {
          ++contacts;
          wall_contact(o, i, 0.0, 1.0, r[i] - y[i], r[i], excess);
        }
      }
    }
    return contacts;
  }

  void wall_contact(const Operands& s, std::size_t i, double nx, double ny, double overlap,
                    double r_small, double& excess) const {
    excess = std::max(excess, overlap - s.limit * r_small);
    const double vn = s.vx[i] * nx + s.vy[i] * ny;
    double fn = Law::normal(s.law, overlap, vn, s.wall[i]);
    if constexpr (Clip) fn = std::max(fn, 0.0);
    double cx = fn * nx, cy = fn * ny;
    if constexpr (FrictionBottom) {
      double vs = -s.vx[i] * ny + s.vy[i] * nx;
      if constexpr (Rotation) vs -= s.radius[i] * s.w[i];
      const double ft = Law::tangential(vs, fn, s.mu_wall, s.gamma_s);
      cx -= ft * ny;
      cy += ft * nx;
      if constexpr (Rotation) s.torque[i] -= s.radius[i] * ft;
    }
    s.fx[i] += cx;
    s.fy[i] += cy;
    s.pushed[i] = 1;
  }

  ForceParams p_;
  typename Law::Params law_;
  Pair strongest_{};
  std::vector<Pair> wall_;  // each grain's against the bottom
  mutable ContactCandidates<Law, Bottom> candidates_;
  // One call's touching pairs (or grain-bottom pairs): record index, separation, distance.
  struct Touching {
    std::vector<std::uint32_t> k;
    std::vector<double> dx, dy, dist;
    void resize(std::size_t n) {
      k.resize(n);
      for (auto* v : {&dx, &dy, &dist}) v->resize(n);
    }
    // The first m: dist from its square, (dx, dy) divided into the unit normal, as the
    // contact did it (d = sqrt(d2), n = (dx, dy) * (1 / d)), vectorised: square root and
    // division are long and share one unit, and so leave the contacts' dependency chains.
    void normals(std::size_t m) {
      double* __restrict x = dx.data();
      double* __restrict y = dy.data();
      double* __restrict d = dist.data();
#pragma omp simd
      for (std::size_t q = 0; q < m; ++q) {
        d[q] = std::sqrt(d[q]);
        const double inv = 1.0 / d[q];
        x[q] *= inv;
        y[q] *= inv;
      }
    }
  };
  mutable Touching touching_;
};

}  // namespace granlab
