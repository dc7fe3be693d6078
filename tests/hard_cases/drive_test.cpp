// Hard cases, drive: ten times above onset (eps = 10, f = 11 x 1.4 Hz at A0 = 3 cm), the
// collisional gas. Grains fly many diameters high and cross the periodic seam at speed; the
// neighbour search must still see every contact, and no grain may pass through the bottom.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/effect_set.hpp"
#include "engine_test_support.hpp"
#include "hard_case_support.hpp"

namespace granlab {
namespace {

bool listed(const NeighborList& list, std::uint32_t i, std::uint32_t j) {
  const auto first = list.pair_j.begin() + list.pair_start[i];
  const auto last = list.pair_j.begin() + list.pair_start[i + 1];
  return std::binary_search(first, last, j);
}

TEST(HardDrive, GasRegimeTenTimesAboveOnset) {
  const double amplitude = 0.03, frequency = 11 * 1.4;
  const Scene s = test::small_layer({{"drive", {{"frequency", frequency}}}});
  Simulation sim(s, effects_for(s), test::settled_layer(s));
  test::start_horizontal_drive(sim, amplitude, frequency);
  const double L = s.channel.length, d = s.grains.diameter, dt = sim.parameters().dt;
  const double rb = 0.5 * s.bottom.diameter, spacing = sim.parameters().bottom_spacing;
  const std::size_t n = sim.state().size();
  std::vector<double> travel(n, 0.0);
  double highest = 0, lowest = 1e9;
  long contacts_seen = 0, missed = 0;
  const std::int64_t every = 100;
  while (sim.time() < 3.0 / frequency) {
    sim.advance(every);
    const GrainState& g = sim.state();
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(std::isfinite(g.x[i]) && std::isfinite(g.y[i])) << "grain " << i;
      travel[i] += std::fabs(g.vx[i]) * dt * double(every);
      highest = std::max(highest, g.y[i]);
      const double r = g.radius[i];
      const double pocket = std::sqrt((r + rb) * (r + rb) - 0.25 * spacing * spacing);
      lowest = std::min(lowest, g.y[i] / (pocket - s.watchdog.max_overlap * rb));
      // Every touching pair, found by brute force over the nearest image, is in the list.
      for (std::size_t j = i + 1; j < n; ++j) {
        double dx = g.x[i] - g.x[j];
        dx -= L * std::round(dx / L);
        const double reach = r + g.radius[j];
        if (dx * dx + (g.y[i] - g.y[j]) * (g.y[i] - g.y[j]) >= reach * reach) continue;
        ++contacts_seen;
        if (!listed(sim.neighbors(), std::uint32_t(i), std::uint32_t(j))) ++missed;
      }
    }
  }
  std::printf("[ figures  ] eps = 10: highest centre %.1f d, lowest / pocket %.3f, %ld contacts "
              "checked, longest travel %.1f L\n", highest / d, lowest, contacts_seen,
              *std::max_element(travel.begin(), travel.end()) / L);
  EXPECT_GT(highest, 20 * d) << "the gas regime throws grains high";
  EXPECT_GT(lowest, 1.0) << "a grain passed into the bottom row";
  EXPECT_GT(contacts_seen, 100);
  EXPECT_EQ(missed, 0) << "contacts missing from the neighbour list";
  // Relative to the container, grains cross the channel (and its seam) several times.
  EXPECT_GT(*std::max_element(travel.begin(), travel.end()), 3 * L);
}

}  // namespace
}  // namespace granlab
