// linear_pairs_avx512.hpp's passes, as the engine's avx512 copy compiles them
// (tests/simd/wide_lanes.hpp), lane by lane against the scalar contact's operations
// (ContactForceKernel::grain_contact and ::wall_contact with the linear law's own functions, in
// their order), bit for bit: forces, torques and overlap excess, on values chosen to reach each
// branch (the Coulomb cap on either side and at a cap of +0, F_n < 0 with and without clipping,
// +0 and -0, infinities, NaN of either sign: a NaN where the scalar has one) and on 1 to 13
// contacts (the masked tail). On a CPU without AVX-512 there is nothing to check (skipped).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "engine/contact_law_linear.hpp"
#include "engine/linear_pairs_records.hpp"
#include "engine/simd_path.hpp"
#include "engine/tangential_viscous.hpp"
#include "simd/wide_lanes.hpp"

namespace granlab {
namespace {

namespace wide = lanes;  // the records; the passes are lanes_avx512's
namespace pass = lanes_avx512;

using Law = LinearSpringDashpot<PerPairDamping>;

struct Layer {
  std::vector<wide::Operand> g;
  std::vector<std::uint32_t> i, j;
  std::vector<double> gamma, dx, dy, d2;
};

// Random operands and contacts, then special values in some of them.
Layer make_layer(std::mt19937_64& rng, std::size_t contacts) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double special[] = {0.0, -0.0, nan, -nan, inf, -inf, 1e-300, -1e-300};
  Layer l;
  const std::size_t n = 12;
  for (std::size_t k = 0; k < n; ++k)
    l.g.push_back({u(rng), u(rng), 50.0 * u(rng), 0.5 + 0.01 * u(rng)});
  for (std::size_t q = 0; q < contacts; ++q) {
    const std::uint32_t a = std::uint32_t(rng() % n),
                        b = std::uint32_t((a + 1 + rng() % (n - 1)) % n);
    const double dist = (l.g[a].r + l.g[b].r) * (1.0 + 0.02 * u(rng));  // overlaps and gaps
    const double angle = 3.14159 * u(rng);
    l.i.push_back(a);
    l.j.push_back(b);
    l.gamma.push_back(std::abs(u(rng)));
    l.dx.push_back(dist * std::cos(angle));
    l.dy.push_back(dist * std::sin(angle));
    l.d2.push_back(l.dx.back() * l.dx.back() + l.dy.back() * l.dy.back());
  }
  // Special values: a grain's velocity or spin; a contact at exactly r_i + r_j = 1 with no
  // damping (F_n = +0, so a cap of +0); a zero separation.
  for (int s = 0; s < 3; ++s) {
    auto& o = l.g[rng() % n];
    double* field[] = {&o.vx, &o.vy, &o.w};
    *field[rng() % 3] = special[rng() % 8];
  }
  if (contacts > 2) {
    l.g[l.i[1]].r = l.g[l.j[1]].r = 0.5;
    l.dx[1] = 1.0, l.dy[1] = 0.0, l.d2[1] = 1.0;
    l.gamma[1] = 0.0;
  }
  return l;
}

// The sums in records as the kernel keeps them, from arbitrary starting values (signed zeros).
std::vector<wide::SumRecord> start_sums(std::mt19937_64& rng, std::size_t n) {
  std::vector<wide::SumRecord> s(n);
  for (auto& r : s) {
    const int c = int(rng() % 3);
    const double v = c == 0 ? 0.0 : c == 1 ? -0.0 : double(rng() % 1000) * 1e-3;
    r = {v, -v, v, 0.0};
  }
  return s;
}

// The same bits, but for a NaN: where two NaNs meet in an addition or a product, which one's
// sign the result keeps is the compiler's choice of operand order (the first source's, on
// x86), and that differs between the baseline reference here and the passes. A NaN stops a run
// at once (the watchdog), so only "a NaN where the scalar loop has one" matters.
bool same_bits(const std::vector<wide::SumRecord>& a, const std::vector<wide::SumRecord>& b) {
  for (std::size_t k = 0; k < a.size(); ++k)
    for (double wide::SumRecord::*f :
         {&wide::SumRecord::fx, &wide::SumRecord::fy, &wide::SumRecord::torque}) {
      if (std::isnan(a[k].*f) && std::isnan(b[k].*f)) continue;
      if (std::bit_cast<std::uint64_t>(a[k].*f) != std::bit_cast<std::uint64_t>(b[k].*f))
        return false;
    }
  return true;
}

template <bool Clip>
void check_pairs(unsigned seed) {
  std::mt19937_64 rng(seed);
  const wide::LinearConstants k{1e4, 0.2, 0.5, 0.3, 0.0};
  const LinearContactParams law{k.kn, 0.0, 0.0};
  for (std::size_t m = 1; m <= 13; ++m) {
    Layer l = make_layer(rng, m);
    const std::size_t padded = (m + 7) / 8 * 8;
    for (std::size_t q = m; q < padded; ++q) {  // the kernel's padding
      l.i.push_back(l.i[m - 1]), l.j.push_back(l.j[m - 1]), l.gamma.push_back(0.0);
      l.dx.push_back(0.0), l.dy.push_back(0.0), l.d2.push_back(1.0);
    }
    auto want = start_sums(rng, l.g.size());
    auto got = want;
    double excess_want = -1.0;
    for (std::size_t q = 0; q < m; ++q) {  // grain_contact, with Touching::normals first
      const wide::Operand &a = l.g[l.i[q]], &b = l.g[l.j[q]];
      const double d = std::sqrt(l.d2[q]), inv = 1.0 / d;
      const double nx = l.dx[q] * inv, ny = l.dy[q] * inv;
      const double overlap = (a.r + b.r) - d;
      excess_want = std::max(excess_want, overlap - k.limit * std::min(a.r, b.r));
      const double dvx = a.vx - b.vx, dvy = a.vy - b.vy;
      const double vn = dvx * nx + dvy * ny;
      double fn = Law::normal(law, overlap, vn, l.gamma[q]);
      if constexpr (Clip) fn = std::max(fn, 0.0);
      double cx = fn * nx, cy = fn * ny;
      double vs = -dvx * ny + dvy * nx;
      vs -= a.r * a.w + b.r * b.w;
      const double ft = ViscousFriction::force(vs, fn, k.mu, k.gamma_s);
      cx -= ft * ny;
      cy += ft * nx;
      want[l.i[q]].torque -= a.r * ft;
      want[l.j[q]].torque -= b.r * ft;
      want[l.i[q]].fx += cx;
      want[l.i[q]].fy += cy;
      want[l.j[q]].fx -= cx;
      want[l.j[q]].fy -= cy;
    }
    std::vector<wide::PairTerms> terms(padded);
    std::vector<std::uint8_t> pushed(l.g.size(), 0);
    const wide::PairInputs in{l.i.data(),  l.j.data(),  l.gamma.data(),
                              l.dx.data(), l.dy.data(), l.d2.data()};
    const double excess_got =
        pass::pair_terms(Clip, l.g.data(), in, m, padded, -1.0, k, terms.data());
    pass::add_pair_terms(terms.data(), l.i.data(), l.j.data(), m, got.data(), pushed.data());
    EXPECT_TRUE(same_bits(want, got)) << "seed " << seed << ", " << m << " contacts";
    // The excess: the same value; a NaN excess is ignored by both (std::max keeps the first).
    EXPECT_EQ(excess_want, excess_got) << "seed " << seed << ", " << m << " contacts";
    for (std::size_t q = 0; q < m; ++q) EXPECT_EQ(pushed[l.i[q]] + pushed[l.j[q]], 2);
  }
}

TEST(WideContactLanes, PairsMatchTheScalarContactBitForBit) {
  if (!cpu_runs(SimdPath::avx512)) GTEST_SKIP() << "this CPU has no AVX-512: no wide path to check";
  for (unsigned seed = 1; seed <= 40; ++seed) {
    check_pairs<false>(seed);
    check_pairs<true>(seed);
  }
}

template <bool Clip>
void check_walls(unsigned seed) {
  std::mt19937_64 rng(seed);
  const wide::WallConstants k{1e4, 0.2, 0.4, 0.3, 0.45, 0.0};
  const LinearContactParams law{k.kn, 0.0, 0.0};
  for (std::size_t m = 1; m <= 13; ++m) {
    Layer l = make_layer(rng, m);
    const std::size_t padded = (m + 7) / 8 * 8;
    for (std::size_t q = m; q < padded; ++q)
      l.i.push_back(l.i[m - 1]), l.dx.push_back(0.0), l.dy.push_back(0.0), l.d2.push_back(1.0);
    std::vector<double> wall_gamma(l.g.size());
    for (auto& w : wall_gamma) w = double(rng() % 100) * 1e-2;
    auto want = start_sums(rng, l.g.size());
    auto got = want;
    double excess_want = -1.0;
    for (std::size_t q = 0; q < m; ++q) {  // bottom_contacts' glued row, then wall_contact
      const std::uint32_t i = l.i[q];
      const wide::Operand& a = l.g[i];
      const double d = std::sqrt(l.d2[q]), inv = 1.0 / d;
      const double nx = l.dx[q] * inv, ny = l.dy[q] * inv;
      const double overlap = (a.r + k.bottom_radius) - d;
      excess_want = std::max(excess_want, overlap - k.limit * std::min(a.r, k.bottom_radius));
      const double vn = a.vx * nx + a.vy * ny;
      double fn = Law::normal(law, overlap, vn, wall_gamma[i]);
      if constexpr (Clip) fn = std::max(fn, 0.0);
      double cx = fn * nx, cy = fn * ny;
      double vs = -a.vx * ny + a.vy * nx;
      vs -= a.r * a.w;
      const double ft = ViscousFriction::force(vs, fn, k.mu_wall, k.gamma_s);
      cx -= ft * ny;
      cy += ft * nx;
      want[i].torque -= a.r * ft;
      want[i].fx += cx;
      want[i].fy += cy;
    }
    std::vector<wide::PairTerms> terms(padded);
    std::vector<std::uint8_t> pushed(l.g.size(), 0);
    const double excess_got =
        pass::wall_terms(Clip, l.g.data(), l.i.data(), wall_gamma.data(), l.dx.data(), l.dy.data(),
                         l.d2.data(), m, padded, -1.0, k, terms.data());
    pass::add_wall_terms(terms.data(), l.i.data(), m, got.data(), pushed.data());
    EXPECT_TRUE(same_bits(want, got)) << "seed " << seed << ", " << m << " contacts";
    EXPECT_EQ(excess_want, excess_got) << "seed " << seed << ", " << m << " contacts";
  }
}

TEST(WideContactLanes, WallsMatchTheScalarContactBitForBit) {
  if (!cpu_runs(SimdPath::avx512)) GTEST_SKIP() << "this CPU has no AVX-512: no wide path to check";
  for (unsigned seed = 1; seed <= 40; ++seed) {
    check_walls<false>(seed);
    check_walls<true>(seed);
  }
}

}  // namespace
}  // namespace granlab
