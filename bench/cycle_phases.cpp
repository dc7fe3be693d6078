// Where in the drive cycle a layer's time goes: one whole cycle of the scaling scene
// (bench/scaling_scene.hpp) from its settled layer, timed in stretches of 1/bins of the cycle,
// with the candidate pairs, bottom candidates and contacts per grain of each stretch (read at
// the end of every 1,024 steps). Two sizes compared stretch by stretch tell whether a larger
// layer costs more because its physics differs (more pairs or contacts per grain) or because
// the same work runs slower (docs/PERFORMANCE.md, 2026-12-18).
//   build/bench/cycle_phases [--factor F] [--bins B] [--single-steps] [--plain-passes]
// --single-steps turns the two-step sweep off, --plain-passes the long-layer passes too.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "engine/effect_set.hpp"
#include "engine/engine_run.hpp"
#include "engine/initial_packing.hpp"
#include "engine/simulation.hpp"
#include "scaling_scene.hpp"

namespace {

struct Stretch {
  double steps = 0, seconds = 0;
  double pairs = 0, bottom = 0, contacts = 0;  // per grain, summed over steps
};

}  // namespace

int main(int argc, char** argv) {
  using namespace granlab;
  int factor = 100, bins = 32;
  EngineTuning tuning;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--factor") && a + 1 < argc) {
      factor = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--bins") && a + 1 < argc) {
      bins = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--single-steps")) {
      tuning.two_step_sweeps = false;
    } else if (!std::strcmp(argv[a], "--plain-passes")) {
      tuning.two_step_sweeps = false;
      tuning.long_layer_grains = std::size_t(1) << 40;
    } else {
      std::fprintf(stderr, "usage: %s [--factor F] [--bins B] [--single-steps] [--plain-passes]\n",
                   argv[0]);
      return 2;
    }
  }
  if (factor < 1 || bins < 1 || bins > 1024) {
    std::fprintf(stderr, "--factor must be >= 1 and --bins in 1..1024 (got %d, %d)\n", factor,
                 bins);
    return 2;
  }
  const Scene scene = bench::scaling_scene(factor);
  Simulation sim(scene, effects_for(scene), settled_layer(scene), tuning);
  start_drive(sim);
  const std::int64_t cycle = bench::scaling_cycle_steps(), chunk = 1024;
  const double n = double(sim.state().size());
  std::vector<Stretch> st(static_cast<std::size_t>(bins));
  while (sim.step() < cycle) {
    const std::int64_t stretch_steps = std::min(chunk, cycle - sim.step());
    Stretch& s = st[std::size_t(sim.step() * bins / cycle)];
    const auto t0 = std::chrono::steady_clock::now();
    sim.advance(stretch_steps);
    s.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.steps += double(stretch_steps);
    s.pairs += double(sim.neighbors().pair_count()) / n * double(stretch_steps);
    s.bottom += double(sim.neighbors().bottom_pair_count()) / n * double(stretch_steps);
    s.contacts += double(sim.contacts()) / n * double(stretch_steps);
  }

  std::printf("%d grains, one cycle (%lld steps), %d stretches\n", int(n), (long long)cycle, bins);
  std::printf(
      "| stretch | pairs / grain | bottom / grain | contacts / grain | ns per grain-step |\n");
  std::printf("|---:|---:|---:|---:|---:|\n");
  Stretch all;
  for (int b = 0; b < bins; ++b) {
    const Stretch& s = st[std::size_t(b)];
    std::printf("| %d | %.4f | %.4f | %.4f | %.3f |\n", b, s.pairs / s.steps, s.bottom / s.steps,
                s.contacts / s.steps, 1e9 * s.seconds / (s.steps * n));
    all.steps += s.steps, all.seconds += s.seconds, all.pairs += s.pairs;
    all.bottom += s.bottom, all.contacts += s.contacts;
  }
  std::printf("| cycle | %.4f | %.4f | %.4f | %.3f |\n", all.pairs / all.steps,
              all.bottom / all.steps, all.contacts / all.steps,
              1e9 * all.seconds / (all.steps * n));
  std::printf("list builds %lld, two-step sweeps %lld (%.1f %% of the steps)\n",
              (long long)sim.neighbors().builds(), (long long)sim.two_step_sweeps(),
              200.0 * double(sim.two_step_sweeps()) / double(cycle));
  return 0;
}
