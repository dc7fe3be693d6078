// What 8-wide vectors would buy the at-rest grain pairs if each grain's operands sat in one
// 32-byte record (docs/PERFORMANCE.md, "The dense layer at rest"). In the kernel's order
// (touching_pairs.hpp, `soa`): eight consecutive touching pairs at a time, the records
// (vx, vy, w, r) of their grains loaded whole and transposed in registers (no gathers), the
// contact arithmetic in 8-wide vectors, each pair's terms (F_x, F_y, torque on i, torque on j)
// transposed back into a buffer; then the terms added in order, one 4-wide add per grain of a
// pair, into records (fx, fy, torque) of sums. Every operation is the kernel's, lane by lane,
// and every sum is taken in the kernel's order, so the bits must be the kernel's: checked.
//   "arithmetic": records already packed, sums kept in records (the state's layout changed);
//   "from arrays": per evaluation, the records packed from the engine's arrays, the sums
//   taken from its arrays and put back (the engine's layout kept), all by 4x4 transposes.
//   build/bench/contact_loop_records SETTLED.csv [REPEATS, default 5]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#ifdef __AVX512F__
#include <immintrin.h>
#endif

#include "engine/linear_pairs_avx512.hpp"
#include "touching_pairs.hpp"

#ifndef __AVX512F__
int main() {
  std::printf(
      "contact_loop_records: not built: the compiler targeted no AVX-512F (GRANLAB_NATIVE on a CPU "
      "with it)\n");
  return 0;
}
#else
// GCC 12's own intrinsics headers warn of an uninitialised operand (their _mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace {

using namespace contact_loop;

using granlab::wide::Operand;
using Sum = granlab::wide::SumRecord;
struct alignas(32) Terms {
  double cx, cy, ti, tj;  // force on i (on j: its negation), torque on i, on j
};

// `soa`'s operations on pairs [0, m), m a multiple of 8 (padding pairs excluded by `real`).
double terms(const Operand* g, std::size_t m, std::size_t real, const std::uint32_t* pi,
             const std::uint32_t* pj, const double* pnx, const double* pny, const double* pd,
             Terms* out) {
  const __m512d kn = _mm512_set1_pd(kKn), gamma_n = _mm512_set1_pd(kGammaN);
  const __m512d mu = _mm512_set1_pd(kMu), minus_gamma_s = _mm512_set1_pd(-kGammaS);
  const __m512d limit = _mm512_set1_pd(kLimit);
  const __m512d sign = _mm512_set1_pd(-0.0);
  __m512d excess = _mm512_set1_pd(-1.0);
  for (std::size_t q = 0; q < m; q += 8) {
    const __mmask8 lanes = real - q >= 8 ? __mmask8(0xff) : __mmask8((1u << (real - q)) - 1);
    __m512d vxi, vyi, wi, ri, vxj, vyj, wj, rj;
    granlab::wide::load_eight(g, pi + q, vxi, vyi, wi, ri);
    granlab::wide::load_eight(g, pj + q, vxj, vyj, wj, rj);
    const __m512d nx = _mm512_loadu_pd(pnx + q), ny = _mm512_loadu_pd(pny + q);
    const __m512d overlap = _mm512_sub_pd(_mm512_add_pd(ri, rj), _mm512_loadu_pd(pd + q));
    const __m512d over = _mm512_sub_pd(overlap, _mm512_mul_pd(limit, _mm512_min_pd(ri, rj)));
    excess = _mm512_mask_max_pd(excess, lanes, over, excess);  // std::max: keeps excess on ties
    const __m512d dvx = _mm512_sub_pd(vxi, vxj), dvy = _mm512_sub_pd(vyi, vyj);
    const __m512d vn = _mm512_add_pd(_mm512_mul_pd(dvx, nx), _mm512_mul_pd(dvy, ny));
    const __m512d fn = _mm512_sub_pd(_mm512_mul_pd(kn, overlap), _mm512_mul_pd(gamma_n, vn));
    __m512d vs = _mm512_add_pd(_mm512_mul_pd(_mm512_xor_pd(dvx, sign), ny), _mm512_mul_pd(dvy, nx));
    vs = _mm512_sub_pd(vs, _mm512_add_pd(_mm512_mul_pd(ri, wi), _mm512_mul_pd(rj, wj)));
    // std::clamp(v, -cap, cap) exactly: v < -cap ? -cap : (cap < v ? cap : v).
    const __m512d cap = _mm512_mul_pd(mu, _mm512_abs_pd(fn)), low = _mm512_xor_pd(cap, sign);
    const __m512d v = _mm512_mul_pd(minus_gamma_s, vs);
    __m512d ft = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(cap, v, _CMP_LT_OQ), v, cap);
    ft = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(v, low, _CMP_LT_OQ), ft, low);
    const __m512d cx = _mm512_sub_pd(_mm512_mul_pd(fn, nx), _mm512_mul_pd(ft, ny));
    const __m512d cy = _mm512_add_pd(_mm512_mul_pd(fn, ny), _mm512_mul_pd(ft, nx));
    // Negated by the sign bit: 0 - x would turn -0 into +0, and t -= x is t + (-x) only so.
    const __m512d ti = _mm512_xor_pd(_mm512_mul_pd(ri, ft), sign);
    const __m512d tj = _mm512_xor_pd(_mm512_mul_pd(rj, ft), sign);
    // Back to one (cx, cy, ti, tj) per pair (Terms has PairTerms' layout).
    granlab::wide::store_eight(cx, cy, ti, tj,
                               reinterpret_cast<granlab::wide::PairTerms*>(out + q));
  }
  return _mm512_reduce_max_pd(excess);
}

// The terms in order: s_i += (cx, cy, ti), s_j += (-cx, -cy, tj), x - y being x + (-y) in IEEE.
void add_terms(std::size_t m, const std::uint32_t* pi, const std::uint32_t* pj, const Terms* t,
               Sum* s) {
  const __m256d flip = _mm256_setr_pd(-0.0, -0.0, 0.0, 0.0);
  for (std::size_t q = 0; q < m; ++q) {
    const __m256d v = _mm256_load_pd(&t[q].cx);
    const __m256d on_i = _mm256_blend_pd(v, _mm256_setzero_pd(), 8);
    const __m256d on_j =
        _mm256_blend_pd(_mm256_xor_pd(_mm256_permute_pd(v, 0b0110), flip), _mm256_setzero_pd(), 8);
    double* si = &s[pi[q]].fx;
    double* sj = &s[pj[q]].fx;
    _mm256_store_pd(si, _mm256_add_pd(_mm256_load_pd(si), on_i));
    _mm256_store_pd(sj, _mm256_add_pd(_mm256_load_pd(sj), on_j));
  }
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  Input in;
  if (!read_input(argc, argv, in)) return 2;
  const Layer& l = in.layer;
  const int repeats = in.repeats;
  const std::vector<Touch>& t = in.touching;
  const std::size_t n = l.x.size(), m = t.size(), padded = (m + 7) / 8 * 8;
  // Padding pairs read grains 0 and 1 and are masked out of the excess and never added.
  std::vector<std::uint32_t> pi(padded, 0), pj(padded, 1);
  std::vector<double> pnx(padded, 0.0), pny(padded, 0.0), pd(padded, 1.0);
  for (std::size_t q = 0; q < m; ++q) {
    pi[q] = t[q].i;
    pj[q] = t[q].j;
    pnx[q] = t[q].nx;
    pny[q] = t[q].ny;
    pd[q] = t[q].dist;
  }
  std::vector<Operand> g(n);
  std::vector<Sum> s(n);
  std::vector<Terms> buffer(padded);
  std::vector<double> fx(n), fy(n), tq(n), gx(n), gy(n), gq(n);
  const auto clear = [](std::vector<double>& a, std::vector<double>& b, std::vector<double>& c) {
    for (auto* v : {&a, &b, &c}) std::fill(v->begin(), v->end(), 0.0);
  };
  // From the engine's arrays and back to them, as a kernel call would.
  const auto from_arrays = [&] {
    granlab::wide::pack_operands(l.vx.data(), l.vy.data(), l.w.data(), l.r.data(), 0, n, g.data());
    granlab::wide::pack_sums(gx.data(), gy.data(), gq.data(), 0, n, s.data());
    const double e = terms(g.data(), padded, m, pi.data(), pj.data(), pnx.data(), pny.data(),
                           pd.data(), buffer.data());
    add_terms(m, pi.data(), pj.data(), buffer.data(), s.data());
    granlab::wide::unpack_sums(s.data(), 0, n, gx.data(), gy.data(), gq.data());
    return e;
  };

  const double e_want = soa(l, t, fx.data(), fy.data(), tq.data());
  clear(gx, gy, gq);
  const double e_got = from_arrays();
  const bool ok = e_got == e_want && same_bits(fx, gx) && same_bits(fy, gy) && same_bits(tq, gq);
  std::printf("%zu grains, %zu touching pairs; the kernel's bits: %s\n", n, m, ok ? "yes" : "NO");

  double sink = 0.0;
  const double t_ref = ns_per_contact(repeats, m, [&] {
    clear(fx, fy, tq);
    sink += soa(l, t, fx.data(), fy.data(), tq.data());
  });
  const double t_arith = ns_per_contact(repeats, m, [&] {
    std::fill(s.begin(), s.end(), Sum{});
    sink += terms(g.data(), padded, m, pi.data(), pj.data(), pnx.data(), pny.data(), pd.data(),
                  buffer.data());
    add_terms(m, pi.data(), pj.data(), buffer.data(), s.data());
  });
  const double t_arrays = ns_per_contact(repeats, m, [&] {
    clear(gx, gy, gq);
    sink += from_arrays();
  });
  std::printf(
      "ns per contact (median of %d): kernel loop %.3f; records, arithmetic %.3f (%.2f x "
      "the speed); from and to the arrays %.3f (%.2f x): %.2f us less per evaluation\n",
      repeats, t_ref, t_arith, t_ref / t_arith, t_arrays, t_ref / t_arrays,
      (t_ref - t_arrays) * double(m) * 1e-3);
  return ok && sink != 1.0 ? 0 : 1;
}
#endif
