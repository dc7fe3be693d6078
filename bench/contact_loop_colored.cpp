// What the order of the at-rest contacts, and 8-wide vectors, would buy the grain pairs'
// contact loop (docs/PERFORMANCE.md, "The dense layer at rest"). Against the kernel's loop in
// its (i, j) order (touching_pairs.hpp, `soa`), on the same touching pairs:
//  - "coloured order": the same scalar loop, the pairs regrouped so that no grain appears
//    twice in a group of 8 (greedy edge colouring): no contact waits for the sums of the one
//    before it (the store-to-load chain through fx[i]).
//  - "AVX-512": each such group in 8-wide vectors, the grains' values gathered, their sums
//    gathered, added and scattered back (conflict-free by construction).
// Both add each grain's terms in another order, so the bits differ from the kernel's: they are
// checked against it to 1e-12 of the largest force. An engine built this way would be a new
// engine version, its error measured; this only says whether it would pay.
//   build/bench/contact_loop_colored SETTLED.csv [REPEATS, default 5]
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

#include "touching_pairs.hpp"

namespace {

using namespace contact_loop;

// Pairs in groups of 8 lanes; a group's unused lanes are masked off (`lanes`).
struct Groups {
  std::vector<Touch> pairs;  // 8 per group, padding included
  std::vector<std::uint8_t> lanes;
  std::size_t colours = 0;
};

Groups colour(const std::vector<Touch>& t, std::size_t grains) {
  std::vector<std::vector<std::size_t>> members;  // pair indices of each colour
  std::vector<std::vector<char>> used;            // grains in each colour
  for (std::size_t k = 0; k < t.size(); ++k) {
    std::size_t c = 0;
    while (c < members.size() && (used[c][t[k].i] || used[c][t[k].j])) ++c;
    if (c == members.size()) {
      members.emplace_back();
      used.emplace_back(grains, 0);
    }
    members[c].push_back(k);
    used[c][t[k].i] = used[c][t[k].j] = 1;
  }
  Groups g;
  g.colours = members.size();
  const Touch pad{0, 0, 0.0, 0.0, 1.0};
  for (const auto& m : members)
    for (std::size_t q = 0; q < m.size(); q += 8) {
      std::uint8_t lanes = 0;
      for (std::size_t l = 0; l < 8; ++l) {
        const bool real = q + l < m.size();
        g.pairs.push_back(real ? t[m[q + l]] : pad);
        if (real) lanes |= std::uint8_t(1u << l);
      }
      g.lanes.push_back(lanes);
    }
  return g;
}

std::vector<Touch> without_padding(const Groups& g) {
  std::vector<Touch> t;
  for (std::size_t q = 0; q < g.pairs.size(); ++q)
    if (g.lanes[q / 8] >> (q % 8) & 1) t.push_back(g.pairs[q]);
  return t;
}

#ifdef __AVX512F__
// GCC 12's own intrinsics headers warn of an uninitialised operand (their
// _mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
// The operations of `soa`, lane by lane, on one group at a time.
double avx512(const Layer& l, const Groups& g, const std::uint32_t* gi, const std::uint32_t* gj,
              const double* gnx, const double* gny, const double* gdist, double* fx, double* fy,
              double* tq) {
  const double *r = l.r.data(), *vx = l.vx.data(), *vy = l.vy.data(), *w = l.w.data();
  const __m512d kn = _mm512_set1_pd(kKn), gamma_n = _mm512_set1_pd(kGammaN),
                mu = _mm512_set1_pd(kMu), minus_gamma_s = _mm512_set1_pd(-kGammaS),
                limit = _mm512_set1_pd(kLimit), zero = _mm512_setzero_pd();
  __m512d excess = _mm512_set1_pd(-1.0);
  for (std::size_t q = 0; q < g.lanes.size(); ++q) {
    const __mmask8 m = g.lanes[q];
    const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(gi + 8 * q));
    const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(gj + 8 * q));
    const __m512d nx = _mm512_loadu_pd(gnx + 8 * q), ny = _mm512_loadu_pd(gny + 8 * q);
    const __m512d ri = _mm512_i32gather_pd(i, r, 8), rj = _mm512_i32gather_pd(j, r, 8);
    const __m512d overlap = _mm512_sub_pd(_mm512_add_pd(ri, rj), _mm512_loadu_pd(gdist + 8 * q));
    const __m512d over = _mm512_sub_pd(overlap, _mm512_mul_pd(limit, _mm512_min_pd(ri, rj)));
    excess = _mm512_mask_max_pd(excess, m, excess, over);
    const __m512d dvx = _mm512_sub_pd(_mm512_i32gather_pd(i, vx, 8), _mm512_i32gather_pd(j, vx, 8));
    const __m512d dvy = _mm512_sub_pd(_mm512_i32gather_pd(i, vy, 8), _mm512_i32gather_pd(j, vy, 8));
    const __m512d vn = _mm512_add_pd(_mm512_mul_pd(dvx, nx), _mm512_mul_pd(dvy, ny));
    const __m512d fn = _mm512_sub_pd(_mm512_mul_pd(kn, overlap), _mm512_mul_pd(gamma_n, vn));
    __m512d vs = _mm512_sub_pd(_mm512_mul_pd(dvy, nx), _mm512_mul_pd(dvx, ny));
    const __m512d spin = _mm512_add_pd(_mm512_mul_pd(ri, _mm512_i32gather_pd(i, w, 8)),
                                       _mm512_mul_pd(rj, _mm512_i32gather_pd(j, w, 8)));
    vs = _mm512_sub_pd(vs, spin);
    const __m512d cap = _mm512_mul_pd(mu, _mm512_abs_pd(fn));
    const __m512d ft = _mm512_min_pd(
        _mm512_max_pd(_mm512_mul_pd(minus_gamma_s, vs), _mm512_sub_pd(zero, cap)), cap);
    const __m512d cx = _mm512_sub_pd(_mm512_mul_pd(fn, nx), _mm512_mul_pd(ft, ny));
    const __m512d cy = _mm512_add_pd(_mm512_mul_pd(fn, ny), _mm512_mul_pd(ft, nx));
    const auto add = [m](double* a, __m256i idx, __m512d v) {
      const __m512d old = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), m, idx, a, 8);
      _mm512_mask_i32scatter_pd(a, m, idx, _mm512_add_pd(old, v), 8);
    };
    add(tq, i, _mm512_sub_pd(zero, _mm512_mul_pd(ri, ft)));
    add(tq, j, _mm512_sub_pd(zero, _mm512_mul_pd(rj, ft)));
    add(fx, i, cx);
    add(fy, i, cy);
    add(fx, j, _mm512_sub_pd(zero, cx));
    add(fy, j, _mm512_sub_pd(zero, cy));
  }
  return _mm512_reduce_max_pd(excess);
}
#endif

struct Sums {
  std::vector<double> fx, fy, tq;
  explicit Sums(std::size_t n) : fx(n), fy(n), tq(n) {}
  void clear() {
    for (auto* v : {&fx, &fy, &tq}) std::fill(v->begin(), v->end(), 0.0);
  }
};

// The largest difference of two evaluations' forces and torques, relative to the largest of
// each in the first.
double relative_difference(const Sums& a, const Sums& b) {
  double worst = 0.0;
  for (auto [x, y] : {std::pair{&a.fx, &b.fx}, {&a.fy, &b.fy}, {&a.tq, &b.tq}}) {
    double scale = 0.0, diff = 0.0;
    for (std::size_t k = 0; k < x->size(); ++k) {
      scale = std::max(scale, std::fabs((*x)[k]));
      diff = std::max(diff, std::fabs((*x)[k] - (*y)[k]));
    }
    worst = std::max(worst, scale > 0.0 ? diff / scale : diff);
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  Input in;
  if (!read_input(argc, argv, in)) return 2;
  const Layer& l = in.layer;
  const int repeats = in.repeats;
  const std::vector<Touch>& t = in.touching;
  const std::size_t n = l.x.size();
  const Groups g = colour(t, n);
  const std::vector<Touch> coloured = without_padding(g);
  constexpr double kTolerance = 1e-12;

  Sums want(n), got(n), scalar(n);
  const double e_want = soa(l, t, want.fx.data(), want.fy.data(), want.tq.data());
  const double e_col = soa(l, coloured, scalar.fx.data(), scalar.fy.data(), scalar.tq.data());
  const double d_col = relative_difference(want, scalar);
  bool ok = e_col == e_want && d_col <= kTolerance;
  std::printf(
      "%zu grains, %zu touching pairs in %zu colours, %zu groups of 8 (%.0f %% of the lanes"
      " used)\n",
      n, t.size(), g.colours, g.lanes.size(),
      100.0 * double(t.size()) / (8.0 * double(g.lanes.size())));
  std::printf("coloured order: largest relative difference %.2e (allowed %.0e)\n", d_col,
              kTolerance);

  double sink = 0.0;
  const double t_ref = ns_per_contact(repeats, t.size(), [&] {
    want.clear();
    sink += soa(l, t, want.fx.data(), want.fy.data(), want.tq.data());
  });
  const double t_col = ns_per_contact(repeats, t.size(), [&] {
    got.clear();
    sink += soa(l, coloured, got.fx.data(), got.fy.data(), got.tq.data());
  });
  std::printf(
      "ns per contact (median of %d): kernel order %.3f, coloured order %.3f (%.2f x the"
      " speed)",
      repeats, t_ref, t_col, t_ref / t_col);
#ifdef __AVX512F__
  std::vector<std::uint32_t> gi, gj;
  std::vector<double> gnx, gny, gdist;
  for (const Touch& c : g.pairs) {
    gi.push_back(c.i);
    gj.push_back(c.j);
    gnx.push_back(c.nx);
    gny.push_back(c.ny);
    gdist.push_back(c.dist);
  }
  const auto vector_pass = [&] {
    return avx512(l, g, gi.data(), gj.data(), gnx.data(), gny.data(), gdist.data(), got.fx.data(),
                  got.fy.data(), got.tq.data());
  };
  got.clear();
  const double e_vec = vector_pass();
  const double d_vec = relative_difference(want, got);
  // Lane by lane the same operations in the same order as the coloured scalar loop.
  const auto bits = [n](const std::vector<double>& a, const std::vector<double>& b) {
    return std::memcmp(a.data(), b.data(), n * sizeof(double)) == 0;
  };
  const bool same = bits(scalar.fx, got.fx) && bits(scalar.fy, got.fy) && bits(scalar.tq, got.tq);
  ok = ok && e_vec == e_want && d_vec <= kTolerance && same;
  const double t_vec = ns_per_contact(repeats, t.size(), [&] {
    got.clear();
    sink += vector_pass();
  });
  std::printf(
      ", AVX-512 %.3f (%.2f x)\nAVX-512: largest relative difference %.2e; the coloured"
      " scalar loop's bits: %s\n",
      t_vec, t_ref / t_vec, d_vec, same ? "yes" : "NO");
#else
  std::printf(
      "\nAVX-512: not built: the compiler targeted no AVX-512F (GRANLAB_NATIVE on a CPU with "
      "it)\n");
#endif
  if (!ok)
    std::fprintf(stderr, "a variant's forces differ from the kernel's beyond %g\n", kTolerance);
  return ok && sink != 1.0 ? 0 : 1;
}
