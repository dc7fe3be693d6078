#include "engine/initial_packing.hpp"

#include <algorithm>
#include <cmath>

#include "engine/seeded_random.hpp"

namespace granlab {

double bottom_top(const Scene& s) {
  return s.bottom.kind == BottomKind::glued_row ? 0.5 * s.bottom.diameter : 0.0;
}

std::vector<GrainInit> initial_packing(const Scene& s) {
  SeededRandom rng(s.seed);
  const int n = s.grains.count;
  const int per_layer = (n + s.grains.layers - 1) / s.grains.layers;
  const double d_max = s.grains.diameter + s.grains.diameter_spread;
  const double gap = 0.05 * s.grains.diameter;  // clearance so nothing touches at t = 0
  const double spacing = s.channel.length / per_layer;
  // Neighbours in a row alternate in height when they would otherwise touch.
  const double clear = d_max + gap;
  const double zig = spacing < clear ? std::sqrt(clear * clear - spacing * spacing) : 0.0;
  // An odd row wraps with two low grains side by side; the last one goes a level higher.
  const double pitch = 2.0 * zig + clear;
  double y0 = bottom_top(s) + 0.5 * d_max + gap;

  std::vector<GrainInit> grains;
  grains.reserve(n);
  for (int layer = 0; grains.size() < std::size_t(n); ++layer, y0 += pitch) {
    const int in_row = std::min(per_layer, n - int(grains.size()));
    for (int i = 0; i < in_row; ++i) {
      GrainInit g;
      g.radius = 0.5 * rng.uniform(s.grains.diameter - s.grains.diameter_spread, d_max);
      g.x = std::fmod((i + 0.5 + 0.5 * (layer % 2)) * spacing, s.channel.length);
      int level = i % 2;
      if (per_layer % 2 == 1 && i == per_layer - 1 && zig > 0.0) level = 2;
      g.y = y0 + level * zig;
      grains.push_back(g);
    }
  }
  // Long layers in order of x (a stable sort: the same grains, only their order changes),
  // so that contact partners sit within a grain range or the next (simulation_sweep.cpp).
  if (n >= int(kOrderByXGrains))
    std::stable_sort(grains.begin(), grains.end(),
                     [](const GrainInit& a, const GrainInit& b) { return a.x < b.x; });
  return grains;
}

std::vector<GrainInit> grains_of(const GrainState& s) {
  std::vector<GrainInit> grains(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    grains[i] = {s.x[i], s.y[i], s.radius[i], s.vx[i], s.vy[i], s.w[i]};
  return grains;
}

}  // namespace granlab
