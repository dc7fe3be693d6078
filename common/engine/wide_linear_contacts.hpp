// One whole force call of ContactForceKernel for the linear law with friction and rotation,
// eight contacts at a time on AVX-512 (linear_pairs_avx512.hpp). The touching grain pairs are
// found in the candidates' order, as the scalar loop finds them, and the grain-bottom contacts
// likewise; in a dense layer their terms are computed in vectors and added to the sums in that
// order, the pairs' first. The sums are held in per-grain records for the call (packed from
// the state's arrays and put back), so each term is one 4-wide add. Every operation and every
// sum's order are the scalar kernel's: the same bits (tests/determinism_test.cpp,
// WideContactsChangeNothing). Packing costs about a contact's saving per two grains, so a
// sparse call (a shaken, fluid layer) applies the scalar contacts to the same lists instead.
#pragma once

#include "engine/simd_target.hpp"

#if GRANLAB_SIMD_WIDE
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/grain_state.hpp"
#include "engine/linear_pairs_avx512.hpp"

namespace granlab {
GRANLAB_SIMD_NAMESPACE_BEGIN

struct WideConstants {
  double kn, limit, mu, mu_wall, gamma_s, bottom_radius;
  const double* wall_gamma_n;  // each grain's against the bottom
  double gamma_n;              // every pair's and wall's, when UniformGamma
  // With the tangential spring (Spring): the pairs' and the bottom's slots (SpringSlot arrays
  // as doubles), each grain's gamma_t against the bottom, k_t, dt and the step.
  double* pair_springs = nullptr;
  double* bottom_springs = nullptr;
  const double* wall_gamma_t = nullptr;
  double kt = 0, dt = 0;
  std::int64_t step = 0;
};

// What the scalar kernel does with one touching pair (i, j, nx, ny, dist, coef, slot, gamma_t),
// with one grain-bottom contact (i, nx, ny, dist, slot), and with the rest of the bottom (a flat
// one); slot and gamma_t are the spring's (0 without one).
template <class Pair, class Wall, class OtherBottom>
struct ScalarContacts {
  Pair pair;
  Wall wall;
  OtherBottom other_bottom;
};

// What one call did: its contacts, the grains it read past `begin` (hi - begin), and whether
// it took the vectors.
struct WideCall {
  std::int64_t contacts = 0;
  std::size_t span = 0;
  bool vectors = false;
};

// UniformGamma: every pair's and wall's gamma_n is k.gamma_n (the mean_pair model): it is
// neither stored per contact nor gathered. Spring: the tangential spring's law (the records
// carry tan.slot and tan.damp, the bottom records slot).
template <bool Clip, bool GluedRowFriction, bool UniformGamma, bool Spring = false>
class WideLinearContacts {
 public:
  static constexpr bool kGluedRowFriction = GluedRowFriction;

  // Pairs [first, last) of grains [begin, end) (records with i, j, shift, reach2, coef) and
  // their bottom records [b_first, b_last) (i, bx) when GluedRowFriction; scalar.other_bottom
  // otherwise, called on the state's arrays once the pairs' sums are back in them. Returns
  // what it did.
  template <class PairRecord, class BottomRecord, class Pair, class Wall, class OtherBottom>
  WideCall run(GrainState& s, const PairRecord* c, std::size_t first, std::size_t last,
               const BottomRecord* b, std::size_t b_first, std::size_t b_last, std::size_t begin,
               std::size_t end, const WideConstants& k, double& excess,
               const ScalarContacts<Pair, Wall, OtherBottom>& scalar) {
    reserve(last - first + 8, b_last - b_first + 8, s.size());
    const std::size_t m = touching_pairs(s, c, first, last);
    std::size_t mb = 0;
    if constexpr (GluedRowFriction) mb = touching_bottom(s, b, b_first, b_last, k.bottom_radius);
    std::size_t hi = end;  // grains [begin, hi) are read and summed
    for (std::size_t q = 0; q < m; ++q) hi = std::max(hi, std::size_t(j_[q]) + 1);
    WideCall call{std::int64_t(m + mb), hi - begin, dense(m + mb, hi - begin)};
    if (!call.vectors) {
      // Distances and normals as Touching::normals takes them, then the scalar contacts.
      for (std::size_t q = 0; q < m; ++q) {
        const double d = std::sqrt(d2_[q]), inv = 1.0 / d;
        scalar.pair(i_[q], j_[q], dx_[q] * inv, dy_[q] * inv, d,
                    UniformGamma ? k.gamma_n : coef_[q], Spring ? slot_[q] : 0u,
                    Spring ? gamma_t_[q] : 0.0);
      }
      for (std::size_t q = 0; q < mb; ++q) {
        const double d = std::sqrt(bd2_[q]), inv = 1.0 / d;
        scalar.wall(bi_[q], bdx_[q] * inv, bdy_[q] * inv, d, Spring ? bslot_[q] : 0u);
      }
      call.contacts += scalar.other_bottom();
      return call;
    }
    wide::pack_operands(s.vx.data(), s.vy.data(), s.w.data(), s.radius.data(), begin, hi,
                        operands_.data());
    wide::pack_sums(s.fx.data(), s.fy.data(), s.torque.data(), begin, hi, sums_.data());
    if (m > 0) {
      const std::size_t padded = pad_pairs(m);
      const wide::PairInputs in{i_.data(),  j_.data(),  coef_.data(), dx_.data(),
                                dy_.data(), d2_.data(), slot_.data(), gamma_t_.data()};
      const wide::SpringLanes springs{k.pair_springs, k.kt, k.dt, k.step};
      excess = wide::linear_pair_terms<Clip, UniformGamma, Spring>(
          operands_.data(), in, m, padded, excess, {k.kn, k.limit, k.mu, k.gamma_s, k.gamma_n},
          terms_.data(), &springs);
      wide::add_pair_terms(terms_.data(), i_.data(), j_.data(), m, sums_.data(), s.pushed.data());
    }
    if (mb > 0) {
      const std::size_t padded = pad_bottom(mb);
      const wide::SpringLanes springs{k.bottom_springs, k.kt, k.dt, k.step};
      excess = wide::linear_wall_terms<Clip, UniformGamma, Spring>(
          operands_.data(), bi_.data(), k.wall_gamma_n, bdx_.data(), bdy_.data(), bd2_.data(), mb,
          padded, excess, {k.kn, k.limit, k.mu_wall, k.gamma_s, k.bottom_radius, k.gamma_n},
          terms_.data(), bslot_.data(), k.wall_gamma_t, &springs);
      wide::add_wall_terms(terms_.data(), bi_.data(), mb, sums_.data(), s.pushed.data());
    }
    wide::unpack_sums(sums_.data(), begin, hi, s.fx.data(), s.fy.data(), s.torque.data());
    call.contacts += scalar.other_bottom();
    return call;
  }

  // Whether `contacts` among `span` grains pay for packing them: a contact saves about what
  // packing two grains costs (docs/PERFORMANCE.md, "The dense layer at rest").
  static bool dense(std::size_t contacts, std::size_t span) { return 2 * contacts >= span; }

 private:
  void reserve(std::size_t pairs, std::size_t bottom, std::size_t grains) {
    if (i_.size() < pairs) {
      for (auto* v : {&i_, &j_}) v->resize(pairs);
      for (auto* v : {&coef_, &dx_, &dy_, &d2_}) v->resize(pairs);
      if constexpr (Spring) {
        slot_.resize(pairs);
        gamma_t_.resize(pairs);
      }
    }
    if (bi_.size() < bottom) {
      bi_.resize(bottom);
      for (auto* v : {&bdx_, &bdy_, &bd2_}) v->resize(bottom);
      if constexpr (Spring) bslot_.resize(bottom);
    }
    if (terms_.size() < std::max(pairs, bottom)) terms_.resize(std::max(pairs, bottom));
    if (operands_.size() < grains) {
      operands_.resize(grains);
      sums_.resize(grains);
    }
  }

  // The scalar loop's test, in its order (the vector passes take the distances and normals).
  template <class PairRecord>
  std::size_t touching_pairs(const GrainState& s, const PairRecord* c, std::size_t first,
                             std::size_t last) {
    const double* x = s.x.data();
    const double* y = s.y.data();
    std::uint32_t* __restrict pi = i_.data();
    std::uint32_t* __restrict pj = j_.data();
    double* __restrict coef = coef_.data();
    double* __restrict dx = dx_.data();
    double* __restrict dy = dy_.data();
    double* __restrict d2 = d2_.data();
    std::size_t m = 0;
    for (std::size_t k = first; k < last; ++k) {
      const std::uint32_t i = c[k].i, j = c[k].j;
      const double sx = x[i] - x[j] + c[k].shift;
      const double sy = y[i] - y[j];
      const double r2 = sx * sx + sy * sy;
      if (r2 < c[k].reach2) {
        pi[m] = i;
        pj[m] = j;
        if constexpr (!UniformGamma) coef[m] = c[k].coef;
        if constexpr (Spring) {
          slot_[m] = c[k].tan.slot;
          gamma_t_[m] = c[k].tan.damp;
        }
        dx[m] = sx;
        dy[m] = sy;
        d2[m] = r2;
        ++m;
      }
    }
    return m;
  }

  template <class BottomRecord>
  std::size_t touching_bottom(const GrainState& s, const BottomRecord* b, std::size_t first,
                              std::size_t last, double rb) {
    const double* x = s.x.data();
    const double* y = s.y.data();
    const double* r = s.radius.data();
    std::uint32_t* __restrict pi = bi_.data();
    double* __restrict dx = bdx_.data();
    double* __restrict dy = bdy_.data();
    double* __restrict d2 = bd2_.data();
    std::size_t m = 0;
    for (std::size_t k = first; k < last; ++k) {
      const std::uint32_t i = b[k].i;
      const double sx = x[i] - b[k].bx, sy = y[i];
      const double reach = r[i] + rb;
      const double r2 = sx * sx + sy * sy;
      if (r2 < reach * reach) {
        pi[m] = i;
        if constexpr (Spring) bslot_[m] = b[k].slot;
        dx[m] = sx;
        dy[m] = sy;
        d2[m] = r2;
        ++m;
      }
    }
    return m;
  }

  // Padding to a multiple of 8: the last real contact's grains, a finite contact that no sum
  // and no excess takes.
  std::size_t pad_pairs(std::size_t m) {
    const std::size_t padded = (m + 7) / 8 * 8;
    for (std::size_t q = m; q < padded; ++q) {
      i_[q] = i_[m - 1];
      j_[q] = j_[m - 1];
      coef_[q] = 0.0;
      dx_[q] = dy_[q] = 0.0;
      d2_[q] = 1.0;
      if constexpr (Spring) {  // masked off: never read or written
        slot_[q] = 0;
        gamma_t_[q] = 0.0;
      }
    }
    return padded;
  }
  std::size_t pad_bottom(std::size_t m) {
    const std::size_t padded = (m + 7) / 8 * 8;
    for (std::size_t q = m; q < padded; ++q) {
      bi_[q] = bi_[m - 1];
      bdx_[q] = bdy_[q] = 0.0;
      bd2_[q] = 1.0;
      if constexpr (Spring) bslot_[q] = 0;
    }
    return padded;
  }

  std::vector<std::uint32_t> i_, j_, bi_;  // touching pairs; grains touching the bottom
  std::vector<double> coef_, dx_, dy_, d2_, bdx_, bdy_, bd2_;
  std::vector<std::uint32_t> slot_, bslot_;  // the spring's slots of those (Spring)
  std::vector<double> gamma_t_;
  std::vector<wide::Operand> operands_;  // by grain index
  std::vector<wide::SumRecord> sums_;    // by grain index
  std::vector<wide::PairTerms> terms_;
};

GRANLAB_SIMD_NAMESPACE_END
}  // namespace granlab
#endif
