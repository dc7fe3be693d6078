// The state a run ends in (RunControl::on_finished, granlab-sim --save-final) is in the lab
// frame, so a run started from it after a whole number of cycles continues the motion: the
// container again starts at X = 0 with speed A0 w. In the container frame the velocities would
// be off by A0 w (0.31 m/s here) and the layer would be kicked twice.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/engine_run.hpp"
#include "engine_test_support.hpp"

namespace granlab {
namespace {

// 10 Hz and dt = 0.5 us: 200,000 steps a cycle.
constexpr std::int64_t kCycle = 200000, kMore = 3000;

Scene shaken_layer() {
  return test::small_layer({{"drive", {{"amplitude", 5e-3}, {"frequency", 10.0}}},
                            {"integrator", {{"dt", 5e-7}}}});
}

struct Ignore final : SampleSink {
  void on_sample(const Sample&) override {}
};

GrainState run(const Scene& s, std::int64_t steps, const std::vector<GrainInit>* start) {
  GrainState end;
  RunControl ctl;
  ctl.drive_steps = steps;
  ctl.on_finished = [&](const GrainState& st) { end = st; };
  if (start) {
    ctl.initial_state = *start;
    ctl.settle_initial_state = false;
  }
  Ignore sink;
  EXPECT_EQ(run_scene(s, sink, ctl).status, RunStatus::completed);
  return end;
}

TEST(FinalState, InTheLabFrameAWholeCycleContinuesTheRun) {
  const Scene s = shaken_layer();
  const GrainState straight = run(s, kCycle + kMore, nullptr);
  const GrainState cycle = run(s, kCycle, nullptr);
  std::vector<GrainInit> start;
  for (std::size_t i = 0; i < cycle.size(); ++i)
    start.push_back({cycle.x[i], cycle.y[i], cycle.radius[i], cycle.vx[i], cycle.vy[i], cycle.w[i]});
  const GrainState continued = run(s, kMore, &start);

  ASSERT_EQ(continued.size(), straight.size());
  const double length = s.channel.length;
  double dx_max = 0, dv_max = 0, v_max = 0;
  for (std::size_t i = 0; i < straight.size(); ++i) {
    const double dx = std::remainder(continued.x[i] - straight.x[i], length);
    dx_max = std::max({dx_max, std::abs(dx), std::abs(continued.y[i] - straight.y[i])});
    dv_max = std::max({dv_max, std::abs(continued.vx[i] - straight.vx[i]),
                       std::abs(continued.vy[i] - straight.vy[i])});
    v_max = std::max(v_max, std::hypot(straight.vx[i], straight.vy[i]));
  }
  // Round-off apart (the container's phase restarts at t = 0), the same motion: 3,000 steps
  // after the restart the grains are within 10 nm and 1 mm/s of the uninterrupted run.
  EXPECT_LT(dx_max, 1e-8);
  EXPECT_LT(dv_max, 1e-3);
  EXPECT_GT(v_max, 0.05);  // the layer moves: the comparison is not of grains at rest
}

}  // namespace
}  // namespace granlab
