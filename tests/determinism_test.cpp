// The same canonical scene and seed give bit-identical samples, whatever else runs in the
// process and however the speed knobs are set.
#include <algorithm>
#include <bit>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "engine/effect_set.hpp"
#include "engine/engine_run.hpp"
#include "engine/initial_packing.hpp"
#include "engine/integrator.hpp"
#include "engine/simulation.hpp"
#include "engine_test_support.hpp"

namespace granlab {
namespace {

std::vector<Sample> series(const Scene& scene, EngineTuning tuning = {}) {
  return test::drive_samples(scene, tuning);
}

bool bitwise_equal(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  return test::same_samples(a, b);
}

TEST(Determinism, TwoRunsBitwiseEqual) {
  const Scene s = test::small_layer({{"run", {{"samples_per_cycle", 1000}}}});
  const auto a = series(s), b = series(s);
  ASSERT_GT(a.size(), 10u);
  EXPECT_TRUE(bitwise_equal(a, b));
}

TEST(Determinism, UnaffectedByConcurrentRuns) {
  const Scene s = test::small_layer({{"run", {{"samples_per_cycle", 1000}}}});
  const Scene other = test::small_layer({{"seed", 99}, {"drive", {{"frequency", 3.0}}}});
  const auto alone = series(s);
  std::vector<Sample> together;
  std::thread t([&] { series(other); });
  together = series(s);
  t.join();
  EXPECT_TRUE(bitwise_equal(alone, together));
}

TEST(Determinism, NeighbourSkinChangesNothing) {
  const Scene s = test::small_layer({{"run", {{"samples_per_cycle", 1000}}}});
  const auto a = series(s, {0.02}), b = series(s, {0.3});
  EXPECT_TRUE(bitwise_equal(a, b));
}

// Forces and integration run by ranges of grains (cache locality); the split must not change
// a bit: one grain at a time, an odd split, and one range for the whole layer.
TEST(Determinism, GrainRangeSplitChangesNothing) {
  for (const char* kind : {"verlet", "gear5"}) {
    const Scene s = test::small_layer(
        {{"integrator", {{"kind", kind}}}, {"run", {{"samples_per_cycle", 1000}}}});
    EngineTuning one, odd, whole;
    one.grain_range = 1;
    odd.grain_range = 7;
    whole.grain_range = 1 << 20;
    const auto a = series(s, whole);
    EXPECT_TRUE(bitwise_equal(a, series(s, one))) << kind;
    EXPECT_TRUE(bitwise_equal(a, series(s, odd))) << kind;
  }
}

// advance(n) runs one step's correct() and the next step's predict() as one pass; advancing
// step by step does not. Both must give the same bits, for each integrator.
TEST(Determinism, FusedStepsEqualSingleSteps) {
  for (const char* kind : {"verlet", "gear5"}) {
    const Scene s = test::small_layer({{"integrator", {{"kind", kind}}}});
    Simulation fused(s, effects_for(s), initial_packing(s));
    Simulation single(s, effects_for(s), initial_packing(s));
    for (auto* sim : {&fused, &single}) {
      sim->set_body_force({0.0, -9.81, 0, 0, 0});
      sim->restart();
    }
    fused.advance(20000);
    for (int k = 0; k < 20000; ++k) single.advance(1);
    EXPECT_EQ(0, std::memcmp(fused.state().x.data(), single.state().x.data(),
                             s.grains.count * sizeof(double)))
        << kind;
    EXPECT_EQ(0, std::memcmp(fused.state().vy.data(), single.state().vy.data(),
                             s.grains.count * sizeof(double)))
        << kind;
    EXPECT_EQ(0, std::memcmp(fused.state().w.data(), single.state().w.data(),
                             s.grains.count * sizeof(double)))
        << kind;
  }
}

// Testing only the near candidates and moving grains without contacts in free flight are
// speed knobs: with both off every candidate is tested and every grain's force read, for each
// integrator, law and bottom, the same bits.
TEST(Determinism, NearCandidatesAndFreeFlightsChangeNothing) {
  EngineTuning off;
  off.near_candidates = false;
  off.free_flights = false;
  for (const char* patch :
       {R"({"integrator": {"kind": "verlet"}})", R"({"integrator": {"kind": "gear5"}})",
        R"({"contact": {"law": "hertz"}})", R"({"bottom": {"kind": "flat"}})"}) {
    nlohmann::json p = nlohmann::json::parse(patch);
    p["run"] = {{"samples_per_cycle", 1000}};
    const Scene s = test::small_layer(p);
    const auto a = series(s), b = series(s, off);
    ASSERT_GT(a.size(), 3u) << patch;
    EXPECT_TRUE(std::any_of(a.begin(), a.end(), [](const Sample& x) { return x.contacts > 0; }))
        << patch;
    EXPECT_TRUE(bitwise_equal(a, b)) << patch;
  }
}

// Whole force calls eight contacts at a time (the linear law with friction and rotation, on
// AVX-512: wide_linear_contacts.hpp) are a speed knob, and so is the compiled copy of the
// kernels (simd_path.hpp: scalar, avx2, avx512, each one this CPU runs). For both damping models,
// each bottom, no bottom friction, clipping and Gear; in one force call per step and in calls by
// ranges of 16 grains (pairs reaching past their range), with two-step sweeps too: a hot shaken
// layer and one settling into a pile have the same contacts and overlap excess at every check, and
// the same bits of state, torques and `pushed` flags, as with the scalar loop; with the tangential
// spring too (every case again), and then the same springs.
TEST(Determinism, WideContactsChangeNothing) {
  struct Case {
    const char* patch;
    std::size_t range;
    bool hot, sweeps;
    bool spring = false;
  };
  std::vector<Case> cases;
  for (
      const char* patch :
      {"{}", R"({"contact": {"damping": "mean_pair"}})", R"({"bottom": {"kind": "flat"}})",
       R"({"bottom": {"kind": "none"}, "gravity": {"g": 0.0}, "drive": {"kind": "none", "amplitude": null}})",
       R"({"friction": {"mu_wall": 0.0}})",
       R"({"contact": {"clip_normal": true}, "integrator": {"steps_per_contact": 50}})",
       R"({"integrator": {"kind": "gear5"}})"})
    for (std::size_t range : {std::size_t(256), std::size_t(16)})
      for (bool hot : {true, false})
        if (hot || std::string(patch).find("none") == std::string::npos)  // no bottom: no pile
          cases.push_back({patch, range, hot, false});
  for (const char* patch : {"{}", R"({"contact": {"damping": "mean_pair"}})"})
    for (bool hot : {true, false}) cases.push_back({patch, 12, hot, true});
  for (std::size_t k = 0, n = cases.size(); k < n; ++k) {
    cases.push_back(cases[k]);
    cases.back().spring = true;
  }
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  // Every compiled copy of the kernels this CPU runs (simd_path.hpp) against the scalar copy
  // with the wide passes off.
  std::vector<SimdPath> paths;
  for (SimdPath p : compiled_simd_paths())
    if (cpu_runs(p)) paths.push_back(p);
  for (SimdPath path : paths)
    for (const Case& c : cases) {
      const std::string what = std::string(to_string(path)) + " " + c.patch + " range " +
                               std::to_string(c.range) + (c.hot ? " hot" : " settling") +
                               (c.sweeps ? " sweeps" : "") + (c.spring ? " spring" : "");
      SCOPED_TRACE(what);
      nlohmann::json patch = nlohmann::json::parse(c.patch);
      if (c.spring) patch.merge_patch({{"friction", {{"model", "spring"}}}});
      // Gear's "auto" dt with the springs' dashpot is twice as fine or finer (its damping bound):
      // three times the steps, for at least the same time.
      const bool fine = c.spring && patch.contains("integrator") &&
                        patch["integrator"].value("kind", "") == "gear5";
      const Scene s = test::small_layer(patch);
      EngineTuning on, off;
      on.grain_range = off.grain_range = c.range;
      if (c.sweeps) on.long_layer_grains = off.long_layer_grains = 0;
      off.wide_contacts = false;
      on.simd = path;
      off.simd = SimdPath::scalar;
      Simulation wide(s, effects_for(s), initial_packing(s), on);
      Simulation scalar(s, effects_for(s), initial_packing(s), off);
      for (auto* sim : {&wide, &scalar}) {
        if (c.hot) {
          test::heat_and_shake(*sim, 11);
        } else {
          sim->set_body_force({0.0, -981.0, 0.0, 0.0, 0.0});  // 100 g: a pile in 20,000 steps
          sim->restart();
        }
      }
      std::int64_t seen = 0;
      const std::int64_t steps = (c.hot ? 50 : 500) * (fine ? 3 : 1);
      for (int k = 0; k < 40; ++k) {
        wide.advance(steps);
        scalar.advance(steps);
        ASSERT_EQ(wide.contacts(), scalar.contacts()) << what;
        ASSERT_EQ(bits(wide.take_overlap_excess()), bits(scalar.take_overlap_excess())) << what;
        seen += wide.contacts();
      }
      EXPECT_GT(seen, c.hot ? 20 : 400) << what;
      test::expect_same_bits(wide.state(), scalar.state());
      const std::size_t n = s.grains.count;
      EXPECT_EQ(0, std::memcmp(wide.state().torque.data(), scalar.state().torque.data(),
                               n * sizeof(double)))
          << what;
      EXPECT_EQ(wide.state().pushed, scalar.state().pushed) << what;
      EXPECT_EQ(wide.contact_history(), scalar.contact_history()) << what;
      if (c.spring && !c.hot) {  // a pile holds many springs (a hot gas may hold none)
        EXPECT_GT(wide.contact_history().size(), 50u) << what;
      }
      if (c.sweeps) {
        EXPECT_GT(wide.two_step_sweeps(), 0) << what;
      }
      EXPECT_EQ(scalar.wide_calls(), 0) << what;
      EXPECT_EQ(wide.simd_path(), path);
      if (path == SimdPath::avx512) {
        // A pile is dense: many calls take the vectors (ranges whose pairs reach far read many
        // grains, and some stay scalar).
        const std::int64_t calls = 40 * steps * std::int64_t((n + c.range - 1) / c.range);
        if (!c.hot && !c.sweeps) {
          EXPECT_GT(wide.wide_calls(), calls / 8) << what;
        }
        if (!c.hot && c.sweeps) {
          EXPECT_GT(wide.wide_calls(), 0) << what;  // the sweep's whole-range calls
        }
      } else {
        EXPECT_EQ(wide.wide_calls(), 0) << what;  // no wide passes in this copy: the scalar loop
      }
    }
}

// In a shaken layer the near candidates are taken again many times per list build, and every
// take leaves the contacts as testing all candidates finds them.
TEST(Determinism, NearCandidatesAreTakenWithinEachListBuild) {
  const Scene s = test::small_layer();
  EngineTuning off;
  off.near_candidates = false;
  Simulation near(s, effects_for(s), initial_packing(s)),
      all(s, effects_for(s), initial_packing(s), off);
  for (auto* sim : {&near, &all}) test::heat_and_shake(*sim, 7);
  for (int k = 0; k < 200; ++k) {
    near.advance(50);
    all.advance(50);
    ASSERT_EQ(near.contacts(), all.contacts()) << "after " << 50 * (k + 1) << " steps";
  }
  test::expect_same_bits(near.state(), all.state());
  EXPECT_GT(near.near_counts().takes, 2 * near.list_builds());
  EXPECT_EQ(near.near_counts().steps, 200 * 50 + 2);  // every step, and the two restarts
  EXPECT_EQ(all.near_counts().takes, 0);
}

// Two grains closing head-on from just inside the list's skin: the near candidates are taken
// again as the gap closes, and the contact starts at the same step, with the same bits, as when
// every candidate is tested and every grain kicked. A spin of -0 flies as the kick leaves it.
TEST(Determinism, AHeadOnApproachTouchesAtTheSameStepWithNearCandidates) {
  const Scene s = test::free_scene(2);
  std::vector<GrainInit> g = initial_packing(s);
  const double skin = 0.1 * std::max(g[0].radius, g[1].radius);  // EngineTuning's default
  g[0] = {0.01, 0.005, g[0].radius, 0.05, 0.0, -0.0};
  g[1] = {0.01 + g[0].radius + g[1].radius + 0.9 * skin, 0.005, g[1].radius, -0.05, 0.0, 0.0};
  EngineTuning off;
  off.near_candidates = false;
  off.free_flights = false;
  Simulation near(s, effects_for(s), g), all(s, effects_for(s), g, off);
  std::int64_t first_contact = -1, apart_again = -1;
  for (std::int64_t k = 1; k <= 100000 && apart_again < 0; ++k) {
    near.advance(1);
    all.advance(1);
    ASSERT_EQ(near.contacts(), all.contacts()) << "step " << k;
    if (near.contacts() > 0 && first_contact < 0) first_contact = k;
    if (near.contacts() == 0 && first_contact > 0) apart_again = k;
  }
  ASSERT_GT(first_contact, 100);  // the approach took many steps and several takes
  ASSERT_GT(apart_again, first_contact);
  test::expect_same_bits(near.state(), all.state());
  EXPECT_GT(near.near_counts().takes, 3 * near.list_builds());
}

TEST(Determinism, SeedChangesTheLayer) {
  const auto a = series(test::small_layer({{"seed", 1}}));
  const auto b = series(test::small_layer({{"seed", 2}}));
  EXPECT_FALSE(bitwise_equal(a, b));
}

}  // namespace
}  // namespace granlab

namespace granlab {
namespace {

// Long layers (>= kCleanStoreGrains) store zero forces only where non-zero and read forces,
// spins and masses only of grains the kernel flagged; the result must be the plain loop's, bit
// for bit. Most grains idle; some are flagged with a zero force (a contact at zero overlap).
TEST(Determinism, CleanStoresEqualPlainStores) {
  const std::size_t n = kCleanStoreGrains + 17;
  GrainState s;
  s.resize(n);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = u(rng);
    s.y[i] = u(rng);
    s.vx[i] = u(rng);
    s.vy[i] = u(rng);
    s.w[i] = u(rng);
    s.inv_mass[i] = 1.0 + u(rng) * 0.5;
    s.inv_inertia[i] = 2.0 + u(rng);
    if (i % 37 < 3) {  // in contact: runs of three, so whole runs of 8 idle grains remain
      s.fx[i] = u(rng);
      s.fy[i] = i % 2 == 0 ? 0.0 : u(rng);
      s.torque[i] = u(rng);
      s.pushed[i] = 1;
    }
    if (i % 101 == 0) s.pushed[i] = 1;  // touched, but no force
  }
  EffectSet e;                            // rotation, gravity and drive on
  e.integrator = IntegratorKind::verlet;  // Gear keeps plain stores at every size
  GrainState a = s, b = s;
  auto clean = make_integrator(e, 1e-6, n, true);
  auto plain = make_integrator(e, 1e-6, n, false, false);
  TravelParts ma{}, mb{};
  clean->correct_and_predict_grains(a, {0.1, -9.81}, 0, n, ma);
  for (std::size_t i = 0; i < n; ++i)
    plain->correct_and_predict_grains(b, {0.1, -9.81}, i, i + 1, mb);
  for (auto field : {&GrainState::x, &GrainState::y, &GrainState::vx, &GrainState::vy,
                     &GrainState::w, &GrainState::fx, &GrainState::fy, &GrainState::torque})
    EXPECT_EQ(0, std::memcmp((a.*field).data(), (b.*field).data(), n * sizeof(double)));
  EXPECT_EQ(clean->travel(ma), plain->travel(mb));
  EXPECT_EQ(std::count(a.pushed.begin(), a.pushed.end(), 1), 0);  // ready for the next step
}

// The whole engine on a long layer: dropped onto the glued row and shaken, with the
// long-layer passes (kernel flags, two-step sweeps) and the near candidates and free flights,
// and with every pass plain, the same bits.
TEST(Determinism, LongLayerPassesEqualPlainPasses) {
  const Scene s = test::small_layer({{"grains", {{"count", 4200}}},
                                     {"channel", {{"length", 0.02016 * 70}}},
                                     {"integrator", {{"kind", "verlet"}}}});
  NearCounts near;
  std::int64_t sweeps = 0;
  auto run = [&](std::size_t long_from) {
    EngineTuning t;
    t.long_layer_grains = long_from;
    t.near_candidates = t.free_flights =
        long_from < std::size_t(s.grains.count);  // the plain run: every pass plain
    Simulation sim(s, effects_for(s), initial_packing(s), t);
    test::heat_and_shake(sim, 5);  // collisions within the run's 0.6 ms
    sim.advance(1500);
    sim.advance(1500);  // two calls: the flags survive the step that ends a call
    if (t.near_candidates) {
      near = sim.near_counts();
      sweeps = sim.two_step_sweeps();
    }
    return sim.state();
  };
  const GrainState sparse = run(4096), plain = run(1u << 30);
  std::int64_t moving = 0;
  test::expect_same_bits(sparse, plain);
  EXPECT_GT(sweeps, 500);              // most of the 3,000 steps were swept two at a time
  EXPECT_GT(near.sweeps, sweeps / 2);  // and most sweeps tested the near candidates only
  EXPECT_GT(near.takes, 10);
  for (double w : sparse.w) moving += w != 0.0;
  EXPECT_GT(moving, 1000);  // contacts with friction happened: the flagged path ran
}

}  // namespace
}  // namespace granlab
