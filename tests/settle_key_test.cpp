// The settle key names what settling reads: scenes that differ only in what the drive reads
// share it, any change settling sees gives another.
#include <gtest/gtest.h>

#include "engine/run_parameters.hpp"
#include "engine/settle_key.hpp"
#include "scene_test_support.hpp"

namespace granlab {
namespace {

using nlohmann::json;

// An explicit steps_per_contact: dt does not depend on the drive (no calibration).
Scene layer(const json& patch, double amplitude = 0.03, double frequency = 2.0) {
  json j = {{"integrator", {{"steps_per_contact", 40}}}, {"contact", {{"kn", 1e4}}}};
  if (!patch.is_null()) j.merge_patch(patch);
  return test::scene_with(j, amplitude, frequency);
}

TEST(SettleKey, TheDriveAndTheRunDoNotChangeIt) {
  const std::string key = settle_key(layer({}));
  EXPECT_EQ(key.size(), 64u);
  EXPECT_EQ(settle_key(layer({}, 0.03, 3.5)), key);  // frequency
  EXPECT_EQ(settle_key(layer({}, 0.01, 2.0)), key);  // amplitude
  EXPECT_EQ(settle_key(layer({{"run", {{"transient_cycles", 7}, {"measured_cycles", 9}}}})), key);
  EXPECT_EQ(settle_key(layer({{"run", {{"samples_per_cycle", 50}, {"stop_when_solid", true}}}})),
            key);
}

TEST(SettleKey, WhatSettlingReadsChangesIt) {
  const std::string key = settle_key(layer({}));
  EXPECT_NE(settle_key(layer({{"seed", 2}})), key);
  EXPECT_NE(settle_key(layer({{"contact", {{"kn", 2e4}}}})), key);
  EXPECT_NE(settle_key(layer({{"integrator", {{"kind", "verlet"}}}})), key);
  EXPECT_NE(settle_key(layer({{"integrator", {{"steps_per_contact", 50}}}})), key);
  EXPECT_NE(settle_key(layer({{"grains", {{"count", 341}}}})), key);
  EXPECT_NE(settle_key(layer({{"settle", {{"kinetic_tolerance", 1e-5}}}})), key);
  EXPECT_NE(settle_key(layer({{"settle", {{"max_time", 3.0}}}})), key);
  EXPECT_NE(settle_key(layer({{"friction", {{"mu", 0.3}}}})), key);
  EXPECT_NE(settle_key(layer({{"bottom", {{"kind", "flat"}}}})), key);
  EXPECT_NE(settle_key(layer({{"gravity", {{"g", 9.0}}}})), key);
  EXPECT_NE(settle_key(layer({{"watchdog", {{"max_overlap", 0.3}}}})), key);
  EXPECT_NE(settle_key(layer({{"drive", {{"kind", "vertical"}}}})), key);  // another kernel
}

// A Hertz contact's duration is taken at the drive's impact speed (2 (A0 w + sqrt(g d))), so
// dt = t_c / steps_per_contact moves with the frequency: each frequency settles its own layer.
TEST(SettleKey, ADtThatDependsOnTheDriveIsPartOfIt) {
  const json hertz = {{"contact", {{"law", "hertz"}, {"youngs_modulus", 1e8}}},
                      {"integrator", {{"steps_per_contact", 80}}}};
  const Scene a = layer(hertz, 0.03, 2.0), b = layer(hertz, 0.03, 3.0);
  ASSERT_NE(derive_run_parameters(a).dt, derive_run_parameters(b).dt);
  EXPECT_NE(settle_key(a), settle_key(b));
  EXPECT_EQ(settle_key(a), settle_key(layer(hertz, 0.03, 2.0)));
}

}  // namespace
}  // namespace granlab
