// Particle frames: which samples take one, and the LAMMPS dump text read back by our own
// reader to the same bits (tests/cli/snapshot_cli_test.py checks the files of a real run).
#include <gtest/gtest.h>

#include <sstream>
#include <tuple>

#include "snapshot/snapshot_files.hpp"

namespace granlab {
namespace {

TEST(Snapshot, FramesAreTakenAtTheFirstSampleAtOrAfterEachPhaseOfEveryNthCycle) {
  SnapshotSpec spec;
  spec.every_cycles = 2;
  spec.phases = {0.0, 0.5};
  // 10 samples a period: dt = 0.01 s, f = 1 Hz, a sample every 10 steps.
  std::vector<std::int64_t> taken;
  std::vector<int> cycles;
  for (std::int64_t step = 0; step <= 500; step += 10) {
    int cycle = -1;
    if (snapshot_due(spec, step, 10, 0.01, 1.0, &cycle)) {
      taken.push_back(step);
      cycles.push_back(cycle);
    }
  }
  EXPECT_EQ(taken, (std::vector<std::int64_t>{0, 50, 200, 250, 400, 450}));
  EXPECT_EQ(cycles, (std::vector<int>{0, 0, 2, 2, 4, 4}));
  // A phase between samples: the next sample after it, once.
  spec.every_cycles = 1;
  spec.phases = {0.33};
  taken.clear();
  for (std::int64_t step = 0; step <= 200; step += 10)
    if (snapshot_due(spec, step, 10, 0.01, 1.0)) taken.push_back(step);
  EXPECT_EQ(taken, (std::vector<std::int64_t>{40, 140}));
}

TEST(Snapshot, APhaseOnASampleIsTakenOnceInEveryCycle) {
  // 0.1 and 0.7 are not exact in binary, and fall on samples here: each target exactly once.
  SnapshotSpec spec;
  spec.phases = {0.1, 0.7};
  for (const auto& [dt, f, k] :
       {std::tuple{0.01, 1.0, 10}, std::tuple{1e-5, 10.0, 100}, std::tuple{4e-6, 50.0, 50}}) {
    const double per_cycle = 1.0 / (dt * f);
    std::vector<int> per(10, 0);
    for (std::int64_t step = 0; step <= std::int64_t(10 * per_cycle); step += k) {
      int cycle = -1;
      if (snapshot_due(spec, step, k, dt, f, &cycle) && cycle < 10) ++per[std::size_t(cycle)];
    }
    for (int c = 0; c < 10; ++c) EXPECT_EQ(per[std::size_t(c)], 2) << dt << " " << f << " " << c;
  }
}

SnapshotFrame example_frame() {
  SnapshotFrame f;
  f.step = 123456;
  f.x = {0.1, 1.0 / 3.0, 2e-3};
  f.y = {5e-4, 6.25e-4, 1.0 / 7.0};
  f.vx = {-0.37676058087176334, 1e-300, 0.0};
  f.vy = {4.1e-5, -2.0 / 3.0, 0.0};
  f.w = {-0.8386913335576078, 0.0, 12.5};
  f.radius = {2.6535506576050126e-4, 2.7e-4, 2.8e-4};
  f.mass = {1.9566392753157045e-07, 2e-7, 2.1e-7};
  f.contacts = {3, 0, 7};
  return f;
}

TEST(Snapshot, TheDumpTextReadsBackToTheSameBits) {
  const SnapshotFrame f = example_frame();
  std::stringstream text;
  snapshot::write_dump(text, f, 0.02016, 0.0011);
  snapshot::write_dump(text, f, 0.02016, 0.0011);
  const auto back = snapshot::read_dump(text);
  ASSERT_EQ(back.size(), 2u);
  for (const auto& b : back) {
    EXPECT_EQ(b.step, f.step);
    EXPECT_EQ(b.x, f.x);
    EXPECT_EQ(b.y, f.y);
    EXPECT_EQ(b.vx, f.vx);
    EXPECT_EQ(b.vy, f.vy);
    EXPECT_EQ(b.w, f.w);
    EXPECT_EQ(b.radius, f.radius);
    EXPECT_EQ(b.mass, f.mass);
    EXPECT_EQ(b.contacts, f.contacts);
  }
}

TEST(Snapshot, AMalformedDumpIsRefusedNamingItsLine) {
  std::stringstream text;
  snapshot::write_dump(text, example_frame(), 0.02016, 0.0011);
  std::string s = text.str();
  s.replace(s.find("0.1 "), 4, "zz ");
  std::stringstream bad(s);
  try {
    snapshot::read_dump(bad);
    FAIL() << "a malformed dump must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 10"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("zz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granlab
