// Cost per grain-step of the shaken layer at several lengths, measured side by side in one
// process: each size runs in its own thread, but only the thread holding the baton computes,
// and the baton goes round every slice (about 2 s). All sizes therefore share one core and
// the same stretches of the machine's background load, which on this shared machine swings
// a single size's figure by 25-45 % from one minute to the next (docs/PERFORMANCE.md).
//
// Every size runs whole driven cycles from its own settled layer (A0 = 3 cm, f = 2 Hz,
// k_n = 1e4 N/m, velocity Verlet, dt = t_c/50), as bench/grain_scaling.sh does with separate
// processes. The largest size runs --cycles cycles (repeats of the same cycle); the others
// repeat theirs until it is done, and only their complete cycles count. Figures are relative
// to the first factor; each cycle of the largest is also set against the first size's cycles
// that ended while it ran, which gives one ratio per repeat.
// A factor written with a trailing "-" (e.g. 1,100,100-) runs that size with the two-step
// sweep off (EngineTuning::two_step_sweeps), so its gain is measured in the same turns.
//   build/bench/paired_scaling [--cycles N] [--factors 1,10,100[-]] [--no-pin]
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/engine_run.hpp"
#include "scaling_scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using granlab::bench::scaling_scene;

// Round-robin turns between the size threads.
class Baton {
 public:
  explicit Baton(int holders) : holders_(holders) {}
  void wait_for(int me) {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return turn_ == me; });
  }
  void pass_from(int me) {
    {
      std::lock_guard lock(m_);
      turn_ = next_after(me);
    }
    cv_.notify_all();
  }
  // A thread that has finished leaves the round: its turns are skipped from then on.
  void leave(int me) {
    {
      std::lock_guard lock(m_);
      left_.push_back(me);
      turn_ = next_after(me);
    }
    cv_.notify_all();
  }

 private:
  int next_after(int me) const {
    for (int k = 1; k <= holders_; ++k) {
      const int t = (me + k) % holders_;
      if (std::find(left_.begin(), left_.end(), t) == left_.end()) return t;
    }
    return -1;
  }
  int holders_, turn_ = 0;
  std::vector<int> left_;
  std::mutex m_;
  std::condition_variable cv_;
};

struct Cycle {
  double begin = 0, end = 0;  // wall clock, s since the measurement started
  double seconds = 0;         // computing (holding the baton)
  double grain_steps = 0;
};

struct SizeResult {
  int factor = 1;
  std::vector<Cycle> cycles;                // complete ones only
  std::int64_t steps = 0, swept_steps = 0;  // of the complete cycles

  // ns per grain-step over the cycles that ended within [from, to].
  double ns_within(double from, double to) const {
    double sec = 0, gs = 0;
    for (const Cycle& c : cycles)
      if (c.end >= from && c.end <= to) sec += c.seconds, gs += c.grain_steps;
    return gs > 0 ? 1e9 * sec / gs : 0.0;
  }
  double ns() const { return ns_within(0, 1e300); }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace granlab;
  int cycles = 1;
  bool pin = true;
  std::vector<int> factors{1, 10, 100};
  std::vector<bool> single;  // a factor written "100-": that size without two-step sweeps
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--cycles") && a + 1 < argc) {
      cycles = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--factors") && a + 1 < argc) {
      factors.clear();
      for (char* t = std::strtok(argv[++a], ","); t; t = std::strtok(nullptr, ",")) {
        factors.push_back(std::atoi(t));
        single.push_back(t[std::strlen(t) - 1] == '-');
      }
    } else if (!std::strcmp(argv[a], "--no-pin")) {
      pin = false;
    } else {
      std::fprintf(stderr, "usage: %s [--cycles N] [--factors 1,10,100[-]] [--no-pin]\n", argv[0]);
      return 2;
    }
  }
  if (cycles < 1 || factors.empty()) return 2;
  single.resize(factors.size(), false);
  if (pin) {  // every thread on the core this one started on: the sizes share one core
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(sched_getcpu(), &one);
    sched_setaffinity(0, sizeof one, &one);
  }
  const std::int64_t cycle_steps = granlab::bench::scaling_cycle_steps();

  // Settle every layer first, outside the measurement.
  std::vector<Scene> scenes;
  std::vector<std::vector<GrainInit>> settled;
  for (std::size_t k = 0; k < factors.size(); ++k) {
    const int f = factors[k];
    scenes.push_back(scaling_scene(f));
    const auto same = std::find(factors.begin(), factors.begin() + long(k), f);
    if (same != factors.begin() + long(k)) {  // the same size again: the same settled layer
      settled.push_back(settled[std::size_t(same - factors.begin())]);
      continue;
    }
    std::fprintf(stderr, "settling %d grains\n", 342 * f);
    RunControl c;
    c.drive_steps = 1;
    c.on_settled = [&](const GrainState& s) { settled.push_back(grains_of(s)); };
    NullSampleSink sink;
    run_scene(scenes.back(), sink, c);
  }

  const int n = int(factors.size());
  // The largest size (each entry of it) runs `cycles` cycles; the smaller ones repeat theirs
  // until all of those are done.
  const int largest = int(std::max_element(factors.begin(), factors.end()) - factors.begin());
  auto is_long = [&](int k) { return factors[std::size_t(k)] == factors[std::size_t(largest)]; };
  const int longs = int(std::count(factors.begin(), factors.end(), factors[std::size_t(largest)]));
  std::atomic<int> longs_done{0};
  Baton baton(n);
  std::atomic<bool> done{false};
  // The largest size passes the baton at every progress call (16,384 steps, ~2 s at 34,200
  // grains); the others hold it at least as long as its last turn.
  std::atomic<double> last_slice{1.0};
  std::vector<SizeResult> results(n);
  const Clock::time_point t0 = Clock::now();
  auto since_t0 = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  std::vector<std::thread> threads;
  for (int me = 0; me < n; ++me) {
    threads.emplace_back([&, me] {
      SizeResult& r = results[me];
      r.factor = factors[me];
      std::atomic<bool> cancel{false};
      baton.wait_for(me);
      // The turn began at `turn_start`; computing time is booked to the cycle up to `booked`.
      Clock::time_point turn_start = Clock::now(), booked = turn_start;
      double cycle_seconds = 0;
      auto book = [&] {
        const Clock::time_point now = Clock::now();
        cycle_seconds += std::chrono::duration<double>(now - booked).count();
        booked = now;
      };
      RunControl c;
      c.cancel = &cancel;
      c.drive_steps = cycle_steps;
      c.initial_state = settled[me];
      c.settle_initial_state = false;
      c.tuning.two_step_sweeps = !single[me];
      c.on_progress = [&](const Progress&) {
        const double held = std::chrono::duration<double>(Clock::now() - turn_start).count();
        if (!is_long(me) && held < last_slice.load()) return;
        book();
        if (is_long(me)) last_slice.store(held);
        baton.pass_from(me);
        baton.wait_for(me);
        turn_start = booked = Clock::now();
        if (done.load()) cancel.store(true);
      };
      NullSampleSink sink;
      while (is_long(me) ? int(r.cycles.size()) < cycles : !done.load()) {
        cycle_seconds = 0;
        Cycle cy;
        cy.begin = since_t0();
        const RunResult res = run_scene(scenes[me], sink, c);
        book();                                         // the turn goes on into the next cycle
        if (res.status != RunStatus::completed) break;  // cancelled: the partial cycle is dropped
        cy.end = since_t0();
        cy.seconds = cycle_seconds;
        cy.grain_steps = double(res.drive_steps) * double(settled[me].size());
        r.steps += res.drive_steps;
        r.swept_steps += 2 * res.two_step_sweeps;
        r.cycles.push_back(cy);
        if (is_long(me))
          std::fprintf(stderr, "%d grains%s: cycle %zu of %d done\n", 342 * r.factor,
                       single[std::size_t(me)] ? " (single steps)" : "", r.cycles.size(), cycles);
      }
      if (is_long(me) && ++longs_done == longs) done.store(true);
      baton.leave(me);
    });
  }
  for (auto& t : threads) t.join();

  const double base = results[0].ns();
  std::printf(
      "| grains | channel (m) | whole cycles | steps in two-step sweeps | ns per grain-step |"
      " relative to %d |\n",
      342 * factors[0]);
  std::printf("|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < n; ++k) {
    const SizeResult& r = results[std::size_t(k)];
    std::printf("| %d%s | %.4g | %zu | %.1f %% | %.3f | %.3f |\n", 342 * r.factor,
                single[std::size_t(k)] ? " (single steps)" : "", 0.1008 * r.factor, r.cycles.size(),
                r.steps > 0 ? 100.0 * double(r.swept_steps) / double(r.steps) : 0.0, r.ns(),
                r.ns() / base);
  }
  // Each cycle of the largest size against the cycles of the first size that ended during it.
  for (int k = 0; k < n; ++k) {
    if (!is_long(k)) continue;
    std::printf("\ncycle by cycle (%d grains%s against %d grains in the same stretch):",
                342 * factors[std::size_t(k)], single[std::size_t(k)] ? " (single steps)" : "",
                342 * factors[0]);
    for (const Cycle& c : results[std::size_t(k)].cycles) {
      const double small = results[0].ns_within(c.begin, c.end);
      std::printf(" %.3f/%.3f = %.3f;", 1e9 * c.seconds / c.grain_steps, small,
                  small > 0 ? 1e9 * c.seconds / c.grain_steps / small : 0.0);
    }
  }
  std::printf("\n");
  return 0;
}
