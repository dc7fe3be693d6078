// What the grain state's layout costs the at-rest contact loop: the contact arithmetic of
// contact_force_kernel.hpp (linear law, friction, rotation; grain pairs only, without its
// `pushed` flags and per-pair coefficient) on a settled layer's touching pairs, once on the
// engine's structure of arrays and once on a 64-byte record per grain holding (x, y), (vx, vy)
// and (w, r) as 2-wide vectors (GCC vector extensions), the sums (fx, fy) and the torque in a
// 32-byte record per grain. The two must give the same bits (checked: granlab_flags builds
// with -ffp-contract=off, so neither loop fuses a multiply into an add); the time per contact
// is the figure. "packed" adds a per-evaluation copy into the records and back: the layout
// only pays if the state itself is kept that way (docs/PERFORMANCE.md, "The dense layer at
// rest").
//   build/bench/contact_loop_layout SETTLED.csv [REPEATS, default 5]
// SETTLED.csv: x,y,radius,vx,vy,w (bench/lammps_data_to_csv.py on the anchor's settled_k1e6.data).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "touching_pairs.hpp"

namespace {

using namespace contact_loop;

using v2 = double __attribute__((vector_size(16)));
using mask2 = std::int64_t __attribute__((vector_size(16)));

struct alignas(64) Grain {
  v2 p, v, wr;  // (x, y), (vx, vy), (w, r)
};
struct alignas(32) Sum {
  v2 f;  // (fx, fy)
  double torque;
};

// The same operations lane by lane: (a, b)·(c, d) as a c + b d, -a d + b c as b c - a d,
// cx - ft ny as cx + ft (-ny): IEEE gives the same bits for each.
double aos(const Grain* g, const std::vector<Touch>& t, Sum* f) {
  double excess = -1.0;
  const mask2 flip_x = {std::int64_t(1) << 63, 0};
  for (const Touch& c : t) {
    const std::uint32_t i = c.i, j = c.j;
    const v2 n = {c.nx, c.ny}, swapped = {c.ny, c.nx};
    const double ri = g[i].wr[1], rj = g[j].wr[1], overlap = (ri + rj) - c.dist;
    excess = std::max(excess, overlap - kLimit * std::min(ri, rj));
    const v2 dv = g[i].v - g[j].v, along = dv * n, across = dv * swapped;
    const double vn = along[0] + along[1], fn = kKn * overlap - kGammaN * vn;
    double vs = across[1] - across[0];
    vs -= ri * g[i].wr[0] + rj * g[j].wr[0];
    const double cap = kMu * std::fabs(fn), ft = std::clamp(-kGammaS * vs, -cap, cap);
    const v2 perp = (v2)((mask2)swapped ^ flip_x);  // (-ny, nx)
    const v2 cc = fn * n + ft * perp;
    f[i].f += cc;
    f[j].f -= cc;
    f[i].torque -= ri * ft;
    f[j].torque -= rj * ft;
  }
  return excess;
}

}  // namespace

int main(int argc, char** argv) {
  Input in;
  if (!read_input(argc, argv, in)) return 2;
  const Layer& l = in.layer;
  const int repeats = in.repeats;
  const std::vector<Touch>& t = in.touching;
  const std::size_t n = l.x.size();
  std::vector<double> fx(n), fy(n), tq(n);
  std::vector<Grain> g(n);
  std::vector<Sum> f(n);
  auto pack = [&] {
    for (std::size_t i = 0; i < n; ++i)
      g[i] = {v2{l.x[i], l.y[i]}, v2{l.vx[i], l.vy[i]}, v2{l.w[i], l.r[i]}};
  };
  auto unpack = [&] {
    for (std::size_t i = 0; i < n; ++i) {
      fx[i] = f[i].f[0];
      fy[i] = f[i].f[1];
      tq[i] = f[i].torque;
    }
  };
  auto zero_arrays = [&] {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    std::fill(tq.begin(), tq.end(), 0.0);
  };
  auto zero_records = [&] { std::fill(f.begin(), f.end(), Sum{}); };

  // The bits first: one evaluation each from zero sums.
  zero_arrays();
  const double e_soa = soa(l, t, fx.data(), fy.data(), tq.data());
  const std::vector<double> want[3] = {fx, fy, tq};
  zero_arrays();
  zero_records();
  pack();
  const double e_aos = aos(g.data(), t, f.data());
  unpack();
  const bool same = e_soa == e_aos && std::memcmp(want[0].data(), fx.data(), n * 8) == 0 &&
                    std::memcmp(want[1].data(), fy.data(), n * 8) == 0 &&
                    std::memcmp(want[2].data(), tq.data(), n * 8) == 0;

  double sink = 0.0;
  // Each variant clears only its own sums (the engine's integrator clears the arrays in passing).
  const double t_soa = ns_per_contact(repeats, t.size(), [&] {
    zero_arrays();
    sink += soa(l, t, fx.data(), fy.data(), tq.data());
  });
  const double t_aos = ns_per_contact(repeats, t.size(), [&] {
    zero_records();
    sink += aos(g.data(), t, f.data());
  });
  const double t_packed = ns_per_contact(repeats, t.size(), [&] {
    zero_records();
    pack();
    sink += aos(g.data(), t, f.data());
    unpack();
  });
  std::printf("%zu grains, %zu touching pairs; the same bits: %s\n", n, t.size(),
              same ? "yes" : "NO");
  std::printf(
      "ns per contact (median of %d): structure of arrays %.3f, records %.3f (%.3f), "
      "records packed and unpacked every evaluation %.3f (%.3f)\n",
      repeats, t_soa, t_aos, t_aos / t_soa, t_packed, t_packed / t_soa);
  return same && sink != 1.0 ? 0 : 1;
}
