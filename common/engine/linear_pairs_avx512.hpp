// The linear law's grain pairs eight at a time, for ContactForceKernel on CPUs with AVX-512
// (docs/PERFORMANCE.md, "The dense layer at rest"). Each grain's operands (vx, vy, w, r) are
// packed into one 32-byte record, so eight pairs read sixteen records whole and transpose
// them in registers instead of gathering 16 values each; the scalar contact's operations run
// lane by lane (IEEE: the same result in each lane), and each pair's terms are added to the
// sums afterwards by the kernel, in its order. So the bits are the scalar kernel's: checked by
// Determinism.WideContactsChangeNothing (tests/determinism_test.cpp).
#pragma once

#include "engine/simd_target.hpp"

#if GRANLAB_SIMD_WIDE
// GCC 12's own AVX-512 headers warn of the uninitialised operand they pass on purpose
// (_mm512_undefined_pd, GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include <cstddef>
#include <cstdint>

#include "engine/linear_pairs_records.hpp"

namespace granlab {
GRANLAB_SIMD_NAMESPACE_BEGIN
namespace wide {

using lanes::LinearConstants;
using lanes::Operand;
using lanes::PairInputs;
using lanes::PairTerms;
using lanes::SpringLanes;
using lanes::SumRecord;
using lanes::WallConstants;

// -x, as unary minus: the sign bit flipped (an integer xor: _mm512_xor_pd needs AVX-512DQ).
GRANLAB_SIMD_INLINE __m512d negate(__m512d x) {
  return _mm512_castsi512_pd(
      _mm512_xor_si512(_mm512_castpd_si512(x), _mm512_set1_epi64(std::int64_t(1) << 63)));
}

// The records of grains [begin, end), four at a time by 4x4 transposes.
inline void pack_operands(const double* vx, const double* vy, const double* w, const double* r,
                          std::size_t begin, std::size_t end, Operand* out) {
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) {
    const __m256d a = _mm256_loadu_pd(vx + i), b = _mm256_loadu_pd(vy + i);
    const __m256d c = _mm256_loadu_pd(w + i), d = _mm256_loadu_pd(r + i);
    const __m256d ab0 = _mm256_unpacklo_pd(a, b), ab1 = _mm256_unpackhi_pd(a, b);
    const __m256d cd0 = _mm256_unpacklo_pd(c, d), cd1 = _mm256_unpackhi_pd(c, d);
    _mm256_store_pd(&out[i].vx, _mm256_permute2f128_pd(ab0, cd0, 0x20));
    _mm256_store_pd(&out[i + 1].vx, _mm256_permute2f128_pd(ab1, cd1, 0x20));
    _mm256_store_pd(&out[i + 2].vx, _mm256_permute2f128_pd(ab0, cd0, 0x31));
    _mm256_store_pd(&out[i + 3].vx, _mm256_permute2f128_pd(ab1, cd1, 0x31));
  }
  for (; i < end; ++i) out[i] = {vx[i], vy[i], w[i], r[i]};
}

// The sums of grains [begin, end) into records and back.
inline void pack_sums(const double* fx, const double* fy, const double* torque, std::size_t begin,
                      std::size_t end, SumRecord* out) {
  std::size_t i = begin;
  const __m256d zero = _mm256_setzero_pd();
  for (; i + 4 <= end; i += 4) {
    const __m256d a = _mm256_loadu_pd(fx + i), b = _mm256_loadu_pd(fy + i);
    const __m256d c = _mm256_loadu_pd(torque + i);
    const __m256d ab0 = _mm256_unpacklo_pd(a, b), ab1 = _mm256_unpackhi_pd(a, b);
    const __m256d cd0 = _mm256_unpacklo_pd(c, zero), cd1 = _mm256_unpackhi_pd(c, zero);
    _mm256_store_pd(&out[i].fx, _mm256_permute2f128_pd(ab0, cd0, 0x20));
    _mm256_store_pd(&out[i + 1].fx, _mm256_permute2f128_pd(ab1, cd1, 0x20));
    _mm256_store_pd(&out[i + 2].fx, _mm256_permute2f128_pd(ab0, cd0, 0x31));
    _mm256_store_pd(&out[i + 3].fx, _mm256_permute2f128_pd(ab1, cd1, 0x31));
  }
  for (; i < end; ++i) out[i] = {fx[i], fy[i], torque[i], 0.0};
}
inline void unpack_sums(const SumRecord* in, std::size_t begin, std::size_t end, double* fx,
                        double* fy, double* torque) {
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) {
    const __m256d r0 = _mm256_load_pd(&in[i].fx), r1 = _mm256_load_pd(&in[i + 1].fx);
    const __m256d r2 = _mm256_load_pd(&in[i + 2].fx), r3 = _mm256_load_pd(&in[i + 3].fx);
    const __m256d lo02 = _mm256_permute2f128_pd(r0, r2, 0x20);
    const __m256d lo13 = _mm256_permute2f128_pd(r1, r3, 0x20);
    const __m256d hi02 = _mm256_permute2f128_pd(r0, r2, 0x31);
    const __m256d hi13 = _mm256_permute2f128_pd(r1, r3, 0x31);
    _mm256_storeu_pd(fx + i, _mm256_unpacklo_pd(lo02, lo13));
    _mm256_storeu_pd(fy + i, _mm256_unpackhi_pd(lo02, lo13));
    _mm256_storeu_pd(torque + i, _mm256_unpacklo_pd(hi02, hi13));
  }
  for (; i < end; ++i) {
    fx[i] = in[i].fx;
    fy[i] = in[i].fy;
    torque[i] = in[i].torque;
  }
}

// The scalar contact's sums of pairs [0, m), in order, with its own operations: on i
// (fx, fy) += (cx, cy) and torque -= r_i F_t; on j (fx, fy, torque) -= (cx, cy, r_j F_t).
inline void add_pair_terms(const PairTerms* t, const std::uint32_t* pi, const std::uint32_t* pj,
                           std::size_t m, SumRecord* sums, std::uint8_t* pushed) {
  const __m256d zero = _mm256_setzero_pd();
  for (std::size_t q = 0; q < m; ++q) {
    const __m256d v = _mm256_load_pd(&t[q].cx);  // (cx, cy, r_i F_t, r_j F_t)
    const __m256d on_i = _mm256_blend_pd(v, zero, 8);
    const __m256d on_j = _mm256_blend_pd(_mm256_permute_pd(v, 0b0110), zero, 8);  // r_j F_t third
    const std::uint32_t i = pi[q], j = pj[q];
    const __m256d si = _mm256_load_pd(&sums[i].fx);
    _mm256_store_pd(&sums[i].fx,
                    _mm256_blend_pd(_mm256_add_pd(si, on_i), _mm256_sub_pd(si, on_i), 0b0100));
    _mm256_store_pd(&sums[j].fx, _mm256_sub_pd(_mm256_load_pd(&sums[j].fx), on_j));
    pushed[i] = 1;
    pushed[j] = 1;
  }
}

// Eight grains' records as four vectors, lane l from grain index[l].
GRANLAB_SIMD_INLINE void load_eight(const Operand* g, const std::uint32_t* index, __m512d& vx,
                                    __m512d& vy, __m512d& w, __m512d& r) {
  __m512d t[4];
  for (int l = 0; l < 4; ++l)
    t[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(&g[index[l]].vx)),
                              _mm256_load_pd(&g[index[l + 4]].vx), 1);
  const __m512d u0 = _mm512_unpacklo_pd(t[0], t[1]), u1 = _mm512_unpackhi_pd(t[0], t[1]);
  const __m512d u2 = _mm512_unpacklo_pd(t[2], t[3]), u3 = _mm512_unpackhi_pd(t[2], t[3]);
  const __m512i even = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i odd = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  vx = _mm512_permutex2var_pd(u0, even, u2);
  w = _mm512_permutex2var_pd(u0, odd, u2);
  vy = _mm512_permutex2var_pd(u1, even, u3);
  r = _mm512_permutex2var_pd(u1, odd, u3);
}

// Four vectors of eight pairs' terms back to one record per pair.
GRANLAB_SIMD_INLINE void store_eight(__m512d cx, __m512d cy, __m512d ti, __m512d tj,
                                     PairTerms* out) {
  const __m512i even = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i odd = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  const __m512d u0 = _mm512_permutex2var_pd(cx, even, ti), u2 = _mm512_permutex2var_pd(cx, odd, ti);
  const __m512d u1 = _mm512_permutex2var_pd(cy, even, tj), u3 = _mm512_permutex2var_pd(cy, odd, tj);
  const __m512d p[4] = {_mm512_unpacklo_pd(u0, u1), _mm512_unpackhi_pd(u0, u1),
                        _mm512_unpacklo_pd(u2, u3), _mm512_unpackhi_pd(u2, u3)};
  for (int l = 0; l < 4; ++l) {  // p[l] holds pairs l and l + 4
    _mm256_store_pd(&out[l].cx, _mm512_castpd512_pd256(p[l]));
    _mm256_store_pd(&out[l + 4].cx, _mm512_extractf64x4_pd(p[l], 1));
  }
}

// From F_n (clipped if asked: std::max(fn, 0.0) is fn < 0 ? 0 : fn) and the tangential
// velocity vs: F_t = std::clamp(-gamma_s vs, -cap, cap) with cap = mu |F_n| (v < -cap ? -cap :
// (cap < v ? cap : v)), and the force c = F_n n + F_t s: cx = fn nx - ft ny, cy = fn ny + ft nx.
template <bool Clip>
GRANLAB_SIMD_INLINE void contact_force(__m512d fn, __m512d vs, __m512d nx, __m512d ny, __m512d mu,
                                       __m512d gamma_s, __m512d& cx, __m512d& cy, __m512d& ft) {
  const __m512d zero = _mm512_setzero_pd();
  if constexpr (Clip) fn = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(fn, zero, _CMP_LT_OQ), fn, zero);
  const __m512d cap = _mm512_mul_pd(mu, _mm512_abs_pd(fn)), low = negate(cap);
  const __m512d v = _mm512_mul_pd(negate(gamma_s), vs);
  ft = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(cap, v, _CMP_LT_OQ), v, cap);
  ft = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(v, low, _CMP_LT_OQ), ft, low);
  cx = _mm512_sub_pd(_mm512_mul_pd(fn, nx), _mm512_mul_pd(ft, ny));
  cy = _mm512_add_pd(_mm512_mul_pd(fn, ny), _mm512_mul_pd(ft, nx));
}

// F_t of the spring from F_n (clipped if asked) and vs, the slots read and (but for a second
// evaluation at the same step, and the padding lanes) written; then c = F_n n + F_t s.
template <bool Clip>
GRANLAB_SIMD_INLINE void spring_contact_force(__m512d fn, __m512d vs, __m512d nx, __m512d ny,
                                              __m512d mu, __m512d gamma, __m256i slot,
                                              __mmask8 lanes, const SpringLanes& sp, __m512d& cx,
                                              __m512d& cy, __m512d& ft) {
  const __m512d zero = _mm512_setzero_pd();
  if constexpr (Clip) fn = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(fn, zero, _CMP_LT_OQ), fn, zero);
  const __m256i at = _mm256_slli_epi32(slot, 1);  // in doubles: a slot is two
  const __m512d prev = _mm512_mask_i32gather_pd(zero, lanes, at, sp.slots, 8);
  const __m512i stamp = _mm512_mask_i32gather_epi64(
      _mm512_setzero_si512(), lanes, at, reinterpret_cast<const long long*>(sp.slots) + 1, 8);
  const __mmask8 again = _mm512_cmpeq_epi64_mask(stamp, _mm512_set1_epi64(sp.step));
  const __mmask8 goes_on = _mm512_cmpeq_epi64_mask(stamp, _mm512_set1_epi64(sp.step - 1));
  // f = again ? h.force : (goes on ? h.force : 0.0) - kt * (vs * dt)
  const __m512d base = _mm512_mask_blend_pd(goes_on, zero, prev);
  const __m512d step_force =
      _mm512_mul_pd(_mm512_set1_pd(sp.kt), _mm512_mul_pd(vs, _mm512_set1_pd(sp.dt)));
  __m512d f = _mm512_mask_blend_pd(again, _mm512_sub_pd(base, step_force), prev);
  const __m512d damping = _mm512_mul_pd(gamma, vs);
  ft = _mm512_sub_pd(f, damping);
  const __m512d cap = _mm512_mul_pd(mu, _mm512_abs_pd(fn));
  // Sliding (|ft| > cap, false for NaN): ft = copysign(cap, ft), the spring what it leaves.
  const __mmask8 slide = _mm512_cmp_pd_mask(_mm512_abs_pd(ft), cap, _CMP_GT_OQ);
  const __m512i sign = _mm512_set1_epi64(std::int64_t(1) << 63);
  const __m512d capped =
      _mm512_castsi512_pd(_mm512_or_si512(_mm512_and_si512(_mm512_castpd_si512(ft), sign),
                                          _mm512_andnot_si512(sign, _mm512_castpd_si512(cap))));
  ft = _mm512_mask_blend_pd(slide, ft, capped);
  f = _mm512_mask_blend_pd(slide, f, _mm512_add_pd(capped, damping));
  const __mmask8 write = lanes & __mmask8(~again);
  _mm512_mask_i32scatter_pd(sp.slots, write, at, f, 8);
  _mm512_mask_i32scatter_epi64(reinterpret_cast<long long*>(sp.slots) + 1, write, at,
                               _mm512_set1_epi64(sp.step), 8);
  cx = _mm512_sub_pd(_mm512_mul_pd(fn, nx), _mm512_mul_pd(ft, ny));
  cy = _mm512_add_pd(_mm512_mul_pd(fn, ny), _mm512_mul_pd(ft, nx));
}

// The distance and the unit normal of eight separations, as ContactForceKernel::Touching::normals
// takes them: d = sqrt(d2), n = (dx, dy) * (1 / d) (each correctly rounded: the same bits).
GRANLAB_SIMD_INLINE void unit_normal(const double* dx, const double* dy, const double* d2,
                                     __m512d& nx, __m512d& ny, __m512d& d) {
  d = _mm512_sqrt_pd(_mm512_loadu_pd(d2));
  const __m512d inv = _mm512_div_pd(_mm512_set1_pd(1.0), d);
  nx = _mm512_mul_pd(_mm512_loadu_pd(dx), inv);
  ny = _mm512_mul_pd(_mm512_loadu_pd(dy), inv);
}

// The scalar contact (ContactForceKernel::grain_contact with LinearSpringDashpot, friction and
// rotation; Spring: with SpringFriction's spring) for pairs [0, padded); `real` of them count
// towards the overlap excess (and, with a spring, have slots).
template <bool Clip, bool Uniform, bool Spring = false>
double linear_pair_terms(const Operand* g, const PairInputs& in, std::size_t real,
                         std::size_t padded, double excess_in, const LinearConstants& k,
                         PairTerms* out, const SpringLanes* sp = nullptr) {
  const __m512d kn = _mm512_set1_pd(k.kn), limit = _mm512_set1_pd(k.limit);
  const __m512d mu = _mm512_set1_pd(k.mu), gamma_s = _mm512_set1_pd(k.gamma_s);
  __m512d excess = _mm512_set1_pd(excess_in);
  for (std::size_t q = 0; q < padded; q += 8) {
    const __mmask8 lanes = real - q >= 8 ? __mmask8(0xff) : __mmask8((1u << (real - q)) - 1u);
    __m512d vxi, vyi, wi, ri, vxj, vyj, wj, rj;
    load_eight(g, in.i + q, vxi, vyi, wi, ri);
    load_eight(g, in.j + q, vxj, vyj, wj, rj);
    __m512d nx, ny, dist;
    unit_normal(in.dx + q, in.dy + q, in.d2 + q, nx, ny, dist);
    const __m512d overlap = _mm512_sub_pd(_mm512_add_pd(ri, rj), dist);
    const __m512d over = _mm512_sub_pd(overlap, _mm512_mul_pd(limit, _mm512_min_pd(rj, ri)));
    // std::max(excess, over) lane by lane; the lanes' maximum at the end is the scalar chain's
    // but for the sign of a tie between +0 and -0, which only a test of > 0 reads.
    excess = _mm512_mask_max_pd(excess, lanes, over, excess);
    const __m512d dvx = _mm512_sub_pd(vxi, vxj), dvy = _mm512_sub_pd(vyi, vyj);
    const __m512d vn = _mm512_add_pd(_mm512_mul_pd(dvx, nx), _mm512_mul_pd(dvy, ny));
    __m512d fn = _mm512_sub_pd(
        _mm512_mul_pd(kn, overlap),
        _mm512_mul_pd(Uniform ? _mm512_set1_pd(k.gamma_n) : _mm512_loadu_pd(in.gamma_n + q), vn));
    // vs = -dvx ny + dvy nx - (r_i w_i + r_j w_j)
    __m512d vs = _mm512_add_pd(_mm512_mul_pd(negate(dvx), ny), _mm512_mul_pd(dvy, nx));
    vs = _mm512_sub_pd(vs, _mm512_add_pd(_mm512_mul_pd(ri, wi), _mm512_mul_pd(rj, wj)));
    __m512d cx, cy, ft;
    if constexpr (Spring)
      spring_contact_force<Clip>(fn, vs, nx, ny, mu, _mm512_loadu_pd(in.gamma_t + q),
                                 _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in.slot + q)),
                                 lanes, *sp, cx, cy, ft);
    else
      contact_force<Clip>(fn, vs, nx, ny, mu, gamma_s, cx, cy, ft);
    store_eight(cx, cy, _mm512_mul_pd(ri, ft), _mm512_mul_pd(rj, ft), out + q);
  }
  return _mm512_reduce_max_pd(excess);
}

// ContactForceKernel::wall_contact against the glued row (linear law, bottom friction,
// rotation) for contacts [0, padded) of grains index[q]; gamma_n[i] is grain i's coefficient.
// Spring: with the spring, slot[q] each contact's and gamma_t[i] grain i's dashpot.
// Terms: (cx, cy, r F_t, unused).
template <bool Clip, bool Uniform, bool Spring = false>
double linear_wall_terms(const Operand* g, const std::uint32_t* index, const double* gamma_n,
                         const double* pdx, const double* pdy, const double* pd2, std::size_t real,
                         std::size_t padded, double excess_in, const WallConstants& k,
                         PairTerms* out, const std::uint32_t* slot = nullptr,
                         const double* gamma_t = nullptr, const SpringLanes* sp = nullptr) {
  const __m512d kn = _mm512_set1_pd(k.kn), limit = _mm512_set1_pd(k.limit);
  const __m512d mu = _mm512_set1_pd(k.mu_wall), gamma_s = _mm512_set1_pd(k.gamma_s);
  const __m512d rb = _mm512_set1_pd(k.bottom_radius);
  const __m512d zero = _mm512_setzero_pd();
  __m512d excess = _mm512_set1_pd(excess_in);
  for (std::size_t q = 0; q < padded; q += 8) {
    const __mmask8 lanes = real - q >= 8 ? __mmask8(0xff) : __mmask8((1u << (real - q)) - 1u);
    __m512d vx, vy, w, r;
    load_eight(g, index + q, vx, vy, w, r);
    const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(index + q));
    const __m512d coef = Uniform ? _mm512_set1_pd(k.gamma_n) : _mm512_i32gather_pd(idx, gamma_n, 8);
    __m512d nx, ny, dist;
    unit_normal(pdx + q, pdy + q, pd2 + q, nx, ny, dist);
    const __m512d overlap = _mm512_sub_pd(_mm512_add_pd(r, rb), dist);
    const __m512d over = _mm512_sub_pd(overlap, _mm512_mul_pd(limit, _mm512_min_pd(rb, r)));
    excess = _mm512_mask_max_pd(excess, lanes, over, excess);
    const __m512d vn = _mm512_add_pd(_mm512_mul_pd(vx, nx), _mm512_mul_pd(vy, ny));
    const __m512d fn = _mm512_sub_pd(_mm512_mul_pd(kn, overlap), _mm512_mul_pd(coef, vn));
    __m512d vs = _mm512_add_pd(_mm512_mul_pd(negate(vx), ny), _mm512_mul_pd(vy, nx));
    vs = _mm512_sub_pd(vs, _mm512_mul_pd(r, w));
    __m512d cx, cy, ft;
    if constexpr (Spring)
      spring_contact_force<Clip>(fn, vs, nx, ny, mu, _mm512_i32gather_pd(idx, gamma_t, 8),
                                 _mm256_loadu_si256(reinterpret_cast<const __m256i*>(slot + q)),
                                 lanes, *sp, cx, cy, ft);
    else
      contact_force<Clip>(fn, vs, nx, ny, mu, gamma_s, cx, cy, ft);
    store_eight(cx, cy, _mm512_mul_pd(r, ft), zero, out + q);
  }
  return _mm512_reduce_max_pd(excess);
}

// wall_contact's sums, in order, with its operations: (fx, fy) += c, torque -= r F_t.
inline void add_wall_terms(const PairTerms* t, const std::uint32_t* index, std::size_t m,
                           SumRecord* sums, std::uint8_t* pushed) {
  const __m256d zero = _mm256_setzero_pd();
  for (std::size_t q = 0; q < m; ++q) {
    const __m256d v = _mm256_blend_pd(_mm256_load_pd(&t[q].cx), zero, 8);
    const std::uint32_t i = index[q];
    const __m256d si = _mm256_load_pd(&sums[i].fx);
    _mm256_store_pd(&sums[i].fx,
                    _mm256_blend_pd(_mm256_add_pd(si, v), _mm256_sub_pd(si, v), 0b0100));
    pushed[i] = 1;
  }
}

}  // namespace wide
GRANLAB_SIMD_NAMESPACE_END
}  // namespace granlab
#endif
