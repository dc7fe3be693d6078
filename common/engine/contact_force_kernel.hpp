// The contact force loop, written once and compiled for each effect set (HOOMD-style: the
// contact law is a type parameter, each effect a compile-time switch, so an effect that is
// off leaves no instruction in the loop). Instances are made in force_kernel_bottom_*.cpp
// through force_kernel_instances.hpp, which alone includes this header: only the engine's own
// files, compiled with -fopenmp-simd, see its vectorised loops.
#pragma once

#include "engine/simd_target.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "engine/contact_candidates.hpp"
#include "engine/contact_law_linear.hpp"
#include "engine/force_kernel.hpp"
#include "engine/spring_slots.hpp"
#include "engine/tangential_spring.hpp"
#include "engine/tangential_viscous.hpp"
#include "engine/wide_linear_contacts.hpp"

namespace granlab {
GRANLAB_SIMD_NAMESPACE_BEGIN

template <class Law>
struct IsLinearLaw : std::false_type {};
template <class Damping>
struct IsLinearLaw<LinearSpringDashpot<Damping>> : std::true_type {};
// Every pair's and wall's coefficient is the law's one gamma_n (the damping model says so).
template <class Law>
struct HasOneGammaN : std::false_type {};
template <class Damping>
struct HasOneGammaN<LinearSpringDashpot<Damping>> : std::bool_constant<Damping::kOneGammaN> {};

// Law: the normal law (contact_law_*.hpp); Tangential: the tangential law (tangential_*.hpp).
template <class Law, class Tangential, bool FrictionGrain, bool FrictionBottom, bool Rotation,
          BottomKind Bottom, bool Clip>
class ContactForceKernel final : public ForceKernel {
 public:
  using Pair = typename Law::Pair;
  using TanPair = typename Tangential::Pair;
  using Candidates = ContactCandidates<Law, Tangential, Bottom>;
  using PairRecord = typename Candidates::PairRecord;
  using BottomRecord = typename Candidates::BottomRecord;
  static constexpr bool kSprings = Tangential::kHistory;

 private:
  // The tangential springs, when the law has them: the slots, each grain's dashpot against
  // the bottom, and the step the current call evaluates (ContactTally::step).
  struct WithSprings {
    SpringSlots slots;
    std::vector<typename Tangential::Wall> wall;
    std::int64_t step = 0;
    typename Tangential::Params tan;
    struct Operands {
      SpringSlot *pairs, *bottom;
      const typename Tangential::Wall* wall;
      std::int64_t step;
      typename Tangential::Params tan;
    };
    Operands operands() { return {slots.pairs(), slots.bottom(), wall.data(), step, tan}; }
  };
  struct WithoutSprings {
    struct Operands {};
    Operands operands() const { return {}; }
  };
  using Springs = std::conditional_t<kSprings, WithSprings, WithoutSprings>;

 public:
  ContactForceKernel(const ForceParams& p, const typename Law::Params& law,
                     const typename Tangential::Params& tan)
      : p_(p), law_(law), tan_(tan) {
    if constexpr (kSprings) springs_.tan = tan;
  }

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
      if constexpr (kSprings) {
        springs_.wall.resize(s.size());
        for (std::size_t i = 0; i < s.size(); ++i)
          springs_.wall[i] = Tangential::wall(tan_, s.mass[i]);
      }
    }
  }

  bool has_contact_history() const override { return kSprings; }
  ContactHistory contact_history(std::int64_t step) const override {
    if constexpr (kSprings) return springs_.slots.history(step);
    return {};
  }
  void restore_contact_history(const ContactHistory& h, std::int64_t step,
                               const NeighborList& nl) override {
    if constexpr (kSprings) {
      springs_.slots.restore(h, step, nl);
    } else if (!h.empty()) {
      throw std::invalid_argument("contact history of " + std::to_string(h.size()) +
                                  " springs for a kernel without tangential springs");
    }
  }
  void shift_history_clock(std::int64_t now, std::int64_t by) override {
    if constexpr (kSprings) springs_.slots.shift_clock(now, by);
  }

  double normal_force_bound(double overlap, double v) const override {
    return Law::normal_bound(law_, strongest_, overlap, v);
  }

  void prepare(const GrainState& s, const NeighborList& nl, double ahead) const override {
    candidates_.prepare(s, nl, law_, tan_, p_.bottom_radius, ahead);
  }
  NearCounts near_counts() const override { return candidates_.counts(); }
  void use_wide_contacts(bool on) override { wide_on_ = on; }
  std::int64_t wide_calls() const override { return wide_calls_; }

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
    if constexpr (kSprings) {
      springs_.slots.follow(nl);
      springs_.step = tally.step;
    }
    const auto view = candidates_.view(s, nl, law_, tan_);
    const auto* c = view.pairs;
    const std::size_t first = view.pair_start[begin], last = view.pair_start[end];
    const auto bottom = [&]() -> std::int64_t {
      if constexpr (Bottom != BottomKind::none && Part != Split::lower)
        return bottom_contacts(s, view.bottom, view.bottom_start[begin], view.bottom_start[end],
                               excess);
      return 0;
    };
    bool done = false;
#if GRANLAB_SIMD_WIDE
    if constexpr (kWide && Part == Split::none)
      done = wide_call(s, view, begin, end, contacts, excess, bottom);
#endif
    if (!done) {
      grain_pairs<Part>(s, c, first, last, split, contacts, excess);
      contacts += bottom();
    }
    tally.contacts += contacts;
    tally.overlap_excess = excess;
  }

#if GRANLAB_SIMD_WIDE
  // The linear law with friction and rotation: whole calls eight contacts at a time
  // (wide_linear_contacts.hpp) where the range was dense the last time; a range that was
  // sparse (a fluid layer) takes the scalar loop at once. Either way the call is done: true.
  // The vector passes know two tangential laws: the viscous clamp and the linear law's spring.
  static constexpr bool kWide = IsLinearLaw<Law>::value && FrictionGrain && Rotation &&
                                (std::is_same_v<Tangential, ViscousFriction> ||
                                 std::is_same_v<Tangential, SpringFriction<true>>);
  using Wide = WideLinearContacts<Clip, Bottom == BottomKind::glued_row && FrictionBottom,
                                  HasOneGammaN<Law>::value, kSprings>;

  template <class View, class RestOfBottom>
  bool wide_call(GrainState& s, const View& view, std::size_t begin, std::size_t end,
                 std::int64_t& contacts, double& excess, const RestOfBottom& bottom) const {
    if (dense_.size() <= begin) {
      dense_.resize(s.size() + 1, 1);
      span_.resize(s.size() + 1, 0);
    }
    const std::size_t first = view.pair_start[begin], last = view.pair_start[end];
    if (!wide_on_ || !dense_[begin]) {
      const std::int64_t before = contacts;
      grain_pairs<Split::none>(s, view.pairs, first, last, 0, contacts, excess);
      const std::int64_t from_bottom = bottom();
      contacts += from_bottom;
      // The contacts a wide call counts (pairs and the glued row) against the grains it would
      // pack: as last measured, else the range's own.
      const std::int64_t counted =
          contacts - before - (Wide::kGluedRowFriction ? 0 : from_bottom);
      dense_[begin] =
          Wide::dense(std::size_t(counted), span_[begin] ? span_[begin] : end - begin);
      return true;
    }
    const Operands o = operands(s);
    const auto pair = [&](std::uint32_t i, std::uint32_t j, double nx, double ny, double dist,
                          const Pair& coef, std::uint32_t slot, double gamma_t) {
      TanPair tan{};
      if constexpr (kSprings) tan = {gamma_t, slot};
      (void)slot;
      (void)gamma_t;
      grain_contact(o, i, j, nx, ny, dist, coef, tan, excess);
    };
    const auto wall = [&](std::uint32_t i, double nx, double ny, double dist, std::uint32_t slot) {
      const double rb = p_.bottom_radius;
      wall_contact(o, i, nx, ny, (o.radius[i] + rb) - dist, std::min(o.radius[i], rb), slot,
                   excess);
    };
    const auto other_bottom = [&]() -> std::int64_t {
      if constexpr (Bottom == BottomKind::glued_row && FrictionBottom) return 0;
      return bottom();
    };
    WideConstants k{law_.kn,    p_.overlap_limit, p_.mu,        p_.mu_wall,
                    p_.gamma_s, p_.bottom_radius, wall_.data(), law_.gamma_n};
    if constexpr (kSprings) {
      // A slot is its force then its stamp (spring_slots.hpp): the vector passes address them
      // as pairs of doubles.
      k.pair_springs = reinterpret_cast<double*>(springs_.slots.pairs());
      k.bottom_springs = reinterpret_cast<double*>(springs_.slots.bottom());
      k.wall_gamma_t = springs_.wall.data();
      k.kt = tan_.kt;
      k.dt = tan_.dt;
      k.step = springs_.step;
    }
    const WideCall call = wide_.run(s, view.pairs, first, last, view.bottom,
                                    view.bottom_start[begin], view.bottom_start[end], begin, end, k,
                                    excess, ScalarContacts{pair, wall, other_bottom});
    contacts += call.contacts;
    wide_calls_ += call.vectors;
    dense_[begin] = call.vectors;
    span_[begin] = std::uint32_t(call.span);
    return true;
  }
#endif

  template <Split Part>
  void grain_pairs(GrainState& s, const PairRecord* c, std::size_t first, std::size_t last,
                   std::uint32_t split, std::int64_t& contacts, double& excess) const {
    const double* x = s.x.data();
    const double* y = s.y.data();
    const Operands o = operands(s);
    // The touching pairs first, in order; then their distances and normals (Touching::normals);
    // then the contacts in the same order, so the same sums.
    Touching& t = touching_;
    t.reserve(last - first);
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
      if (d2 < c[k].reach2) t.keep(m, std::uint32_t(k), dx, dy, d2);
    }
    t.normals(m);
    for (std::size_t q = 0; q < m; ++q) {
      const auto& ck = c[t.k[q]];
      grain_contact(o, ck.i, ck.j, t.dx[q], t.dy[q], t.dist[q], ck.coef, ck.tan, excess);
    }
    contacts += std::int64_t(m);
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
    [[no_unique_address]] typename Springs::Operands springs;
  };
  Operands operands(GrainState& s) const {
    return {s.radius.data(),  s.vx.data(),     s.vy.data(),     s.w.data(),   s.fx.data(),
            s.fy.data(),      s.torque.data(), s.pushed.data(), wall_.data(), law_,
            p_.overlap_limit, p_.mu,           p_.mu_wall,      p_.gamma_s,   springs_.operands()};
  }

  // (nx, ny): the unit normal from j to i, at distance `dist`.
  void grain_contact(const Operands& s, std::uint32_t i, std::uint32_t j, double nx, double ny,
                     double dist, const Pair& coef, const TanPair& tan, double& excess) const {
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
      double ft;
      if constexpr (kSprings)
        ft = Tangential::force(s.springs.tan, tan.damp, Law::stiffness(s.law, overlap, coef), vs,
                               fn, s.mu, s.springs.pairs[tan.slot], s.springs.step);
      else
        ft = Tangential::force(vs, fn, s.mu, s.gamma_s);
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
      t.reserve(last - first);
      std::size_t m = 0;
      for (std::size_t k = first; k < last; ++k) {
        const std::uint32_t i = b[k].i;
        const double dx = x[i] - b[k].bx, dy = y[i];
        const double reach = r[i] + rb;
        const double d2 = dx * dx + dy * dy;
        // The record's index when the contact has a spring (its slot), else the grain's.
        if (d2 < reach * reach) t.keep(m, kSprings ? std::uint32_t(k) : i, dx, dy, d2);
      }
      t.normals(m);
      for (std::size_t q = 0; q < m; ++q) {
        std::uint32_t i = t.k[q], slot = 0;
        if constexpr (kSprings) {
          slot = spring_slot(b[i]);
          i = b[i].i;
        }
        wall_contact(o, i, t.dx[q], t.dy[q], (r[i] + rb) - t.dist[q], std::min(r[i], rb), slot,
                     excess);
      }
      contacts += std::int64_t(m);
    } else {  // flat wall at y = 0
      for (std::size_t k = first; k < last; ++k) {
        const std::uint32_t i = b[k].i;
        if (y[i] < r[i]) {
          ++contacts;
          wall_contact(o, i, 0.0, 1.0, r[i] - y[i], r[i], spring_slot(b[k]), excess);
        }
      }
    }
    return contacts;
  }

  static std::uint32_t spring_slot(const BottomRecord& b) {
    if constexpr (kSprings) return b.slot;
    return 0;
  }

  // `slot`: the contact's spring (with a tangential spring only).
  void wall_contact(const Operands& s, std::size_t i, double nx, double ny, double overlap,
                    double r_small, std::uint32_t slot, double& excess) const {
    excess = std::max(excess, overlap - s.limit * r_small);
    const double vn = s.vx[i] * nx + s.vy[i] * ny;
    double fn = Law::normal(s.law, overlap, vn, s.wall[i]);
    if constexpr (Clip) fn = std::max(fn, 0.0);
    double cx = fn * nx, cy = fn * ny;
    if constexpr (FrictionBottom) {
      double vs = -s.vx[i] * ny + s.vy[i] * nx;
      if constexpr (Rotation) vs -= s.radius[i] * s.w[i];
      double ft;
      if constexpr (kSprings)
        ft = Tangential::force(s.springs.tan, s.springs.wall[i],
                               Law::stiffness(s.law, overlap, s.wall[i]), vs, fn, s.mu_wall,
                               s.springs.bottom[slot], s.springs.step);
      else
        ft = Tangential::force(vs, fn, s.mu_wall, s.gamma_s);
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
  typename Tangential::Params tan_;
  Pair strongest_{};
  std::vector<Pair> wall_;  // each grain's against the bottom
  mutable Springs springs_;
  mutable Candidates candidates_;
  // One call's touching pairs (or grain-bottom pairs): record index, separation, distance.
  struct Touching {
    std::vector<std::uint32_t> k;
    std::vector<double> dx, dy, dist;
    void reserve(std::size_t n) {
      if (k.size() >= n) return;
      k.resize(n);
      for (auto* v : {&dx, &dy, &dist}) v->resize(n);
    }
    // Keeps the m-th touching pair: its index (record or grain), separation and d^2.
    void keep(std::size_t& m, std::uint32_t index, double sx, double sy, double d2) {
      k[m] = index;
      dx[m] = sx;
      dy[m] = sy;
      dist[m] = d2;
      ++m;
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
  bool wide_on_ = true;
  mutable std::int64_t wide_calls_ = 0;
#if GRANLAB_SIMD_WIDE
  // By a call's first grain: whether it was dense, and the grains it read (0: not measured).
  mutable std::vector<std::uint8_t> dense_;
  mutable std::vector<std::uint32_t> span_;
  mutable Wide wide_;
#endif
};

GRANLAB_SIMD_NAMESPACE_END
}  // namespace granlab
