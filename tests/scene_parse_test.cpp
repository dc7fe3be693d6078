// Every class of bad scene gets an error naming the field, the value and what is allowed.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/feasible_scene.hpp"
#include "engine/run_parameters.hpp"
#include "scene/accuracy_presets.hpp"
#include "scene/field_error.hpp"
#include "scene/scene_json.hpp"
#include "scene_test_support.hpp"

namespace granlab {
namespace {

using nlohmann::json;

// The single error a patched scene produces.
FieldError refusal(const json& patch) {
  json j = test::ristow_at(0.03, 2.0);
  if (!patch.is_null()) j.merge_patch(patch);
  try {
    parse_scene(j);
  } catch (const InvalidInput& e) {
    EXPECT_GE(e.errors().size(), 1u);
    return e.errors().front();
  }
  ADD_FAILURE() << "scene was accepted: " << j.dump();
  return {};
}

TEST(SceneParse, PresetGivesSpecValues) {
  const Scene s = test::scene_with({});
  EXPECT_EQ(s.grains.count, 342);
  EXPECT_DOUBLE_EQ(s.grains.diameter, 0.56e-3);
  EXPECT_DOUBLE_EQ(s.grains.diameter_spread, 0.04e-3);
  EXPECT_DOUBLE_EQ(s.grains.density, 2500.0);
  EXPECT_DOUBLE_EQ(s.channel.length, 0.1008);
  EXPECT_EQ(s.bottom.kind, BottomKind::glued_row);
  EXPECT_DOUBLE_EQ(s.bottom.diameter, 0.14e-3);
  EXPECT_DOUBLE_EQ(s.contact.kn, 1e6);
  EXPECT_DOUBLE_EQ(s.contact.restitution, 0.75);
  EXPECT_DOUBLE_EQ(s.friction.mu, 0.10);
  EXPECT_DOUBLE_EQ(s.friction.mu_wall, 0.13);
  EXPECT_FALSE(s.friction.gamma_s.has_value());  // "max"
  EXPECT_DOUBLE_EQ(s.gravity.g, 9.81);
  EXPECT_EQ(s.integrator.kind, IntegratorKind::gear5);
  EXPECT_TRUE(s.integrator.auto_steps);  // dt chosen by measurement (dt_calibration.hpp)
  EXPECT_DOUBLE_EQ(s.drive.amplitude, 0.03);
  EXPECT_DOUBLE_EQ(s.drive.frequency, 2.0);
}

TEST(SceneParse, SpecUsefulNumbers) {
  // docs/model.md#useful-numbers: m = 2.30e-7 kg, t_c = 1.07 us (grain-grain), 1.51 us
  // (grain-bottom), 4.7e7 steps per simulated second at dt = t_c / 50.
  const RunParameters p =
      derive_run_parameters(test::scene_with({{"integrator", {{"steps_per_contact", 50}}}}));
  EXPECT_NEAR(p.mass_mean, 2.30e-7, 0.005e-7);
  EXPECT_NEAR(p.t_contact, 1.07e-6, 0.005e-6);
  EXPECT_NEAR(p.t_contact_bottom, 1.51e-6, 0.005e-6);
  EXPECT_NEAR(1.0 / p.dt, 4.7e7, 0.05e7);
  EXPECT_EQ(p.bottom_spheres, 720);
}

TEST(SceneParse, OverridesMerge) {
  const Scene s = test::scene_with({{"contact", {{"kn", 1e4}}}, {"integrator", {{"dt", 1e-7}}}});
  EXPECT_DOUBLE_EQ(s.contact.kn, 1e4);
  EXPECT_DOUBLE_EQ(s.contact.restitution, 0.75);  // untouched sibling
  EXPECT_FALSE(s.integrator.steps_per_contact.has_value());  // dt replaces the preset's
  EXPECT_DOUBLE_EQ(*s.integrator.dt, 1e-7);
}

TEST(SceneParse, UnknownFieldRefused) {
  const FieldError e = refusal({{"contact", {{"stiffness", 5}}}});
  EXPECT_EQ(e.path, "contact.stiffness");
  EXPECT_NE(e.allowed.find("no such field"), std::string::npos);
  EXPECT_NE(e.allowed.find("kn"), std::string::npos);  // lists the known fields
}

TEST(SceneParse, UnknownTopLevelFieldRefused) {
  EXPECT_EQ(refusal({{"colour", "red"}}).path, "colour");
}

TEST(SceneParse, WrongTypeRefused) {
  const FieldError e = refusal({{"contact", {{"kn", "high"}}}});
  EXPECT_EQ(e.path, "contact.kn");
  EXPECT_EQ(e.value, "\"high\" (a string)");
  EXPECT_NE(e.allowed.find("N/m"), std::string::npos);
}

TEST(SceneParse, OutOfRangeRefused) {
  const FieldError e = refusal({{"drive", {{"frequency", -1.0}}}});
  EXPECT_EQ(e.path, "drive.frequency");
  EXPECT_EQ(e.value, "-1.0");
  EXPECT_NE(e.allowed.find("Hz"), std::string::npos);
  EXPECT_EQ(refusal({{"contact", {{"restitution", 1.5}}}}).path, "contact.restitution");
  EXPECT_EQ(refusal({{"grains", {{"count", 0}}}}).path, "grains.count");
  EXPECT_EQ(refusal({{"friction", {{"mu", -0.1}}}}).path, "friction.mu");
}

TEST(SceneParse, NonIntegerCountRefused) {
  EXPECT_EQ(refusal({{"grains", {{"count", 3.5}}}}).path, "grains.count");
}

TEST(SceneParse, UnknownChoiceRefused) {
  const FieldError e = refusal({{"integrator", {{"kind", "rk4"}}}});
  EXPECT_EQ(e.path, "integrator.kind");
  EXPECT_NE(e.allowed.find("\"gear5\""), std::string::npos);
  EXPECT_NE(e.allowed.find("\"verlet\""), std::string::npos);
}

TEST(SceneParse, UnknownPresetRefused) {
  const FieldError e = refusal({{"preset", "ristow1998"}});
  EXPECT_EQ(e.path, "preset");
  EXPECT_NE(e.allowed.find("ristow1997"), std::string::npos);
}

TEST(SceneParse, MissingDriveRefused) {
  try {
    parse_scene(json{{"preset", "ristow1997"}});
    FAIL() << "accepted a scene without drive amplitude and frequency";
  } catch (const InvalidInput& e) {
    ASSERT_EQ(e.errors().size(), 2u);
    EXPECT_EQ(e.errors()[0].path, "drive.amplitude");
    EXPECT_EQ(e.errors()[0].value, "missing");
    EXPECT_EQ(e.errors()[1].path, "drive.frequency");
  }
}

TEST(SceneParse, GrainsMustFitTheChannel) {
  const FieldError e = refusal({{"grains", {{"count", 400}}}});
  EXPECT_EQ(e.path, "channel.length");
  EXPECT_NE(e.allowed.find("200 grains side by side"), std::string::npos);
}

TEST(SceneParse, ChannelShorterThanThreeGrainsRefused) {
  const FieldError e =
      refusal({{"channel", {{"length", 1.5e-3}}}, {"grains", {{"count", 2}}},
               {"bottom", {{"kind", "flat"}}}});
  EXPECT_EQ(e.path, "channel.length");
  EXPECT_NE(e.allowed.find("three of the largest grains"), std::string::npos);
}

TEST(SceneParse, BottomMustTileTheChannel) {
  EXPECT_EQ(refusal({{"bottom", {{"diameter", 0.1008 / 100.5}}}}).path, "bottom.diameter");
}

TEST(SceneParse, TimeStepAboveStabilityBoundRefused) {
  const FieldError e = refusal({{"integrator", {{"kind", "verlet"}, {"steps_per_contact", 1.5}}}});
  EXPECT_EQ(e.path, "integrator.steps_per_contact");
  EXPECT_NE(e.allowed.find("stability bound"), std::string::npos);
}

TEST(SceneParse, AutoStepsAcceptsOnlyAuto) {
  const FieldError e = refusal({{"integrator", {{"steps_per_contact", "fine"}}}});
  EXPECT_EQ(e.path, "integrator.steps_per_contact");
  EXPECT_NE(e.allowed.find("\"auto\""), std::string::npos);
}

TEST(SceneParse, AutoStepsFollowTheIntegrator) {
  // Velocity Verlet at e_n = 0.75 needs about 50 steps per contact (docs/model.md#time-step).
  const RunParameters v =
      derive_run_parameters(test::scene_with({{"integrator", {{"kind", "verlet"}}}}));
  EXPECT_TRUE(v.dt_calibrated);
  EXPECT_GE(v.steps_per_contact, 20.0);
  EXPECT_LE(v.steps_per_contact, 100.0);
  EXPECT_LE(v.dt, v.dt_stable);
}

TEST(SceneParse, BothTimeStepFormsRefused) {
  const FieldError e = refusal({{"integrator", {{"dt", 1e-8}, {"steps_per_contact", 50}}}});
  EXPECT_EQ(e.path, "integrator.dt");
  EXPECT_NE(e.allowed.find("not both"), std::string::npos);
}

TEST(SceneParse, TooSoftSpringRefused) {
  const FieldError e = refusal({{"contact", {{"kn", 1e-3}}},
                                {"integrator", {{"kind", "verlet"}, {"dt", 1e-4}}},
                                {"run", {{"max_steps", 1e15}}}});
  EXPECT_EQ(e.path, "contact.kn");
  EXPECT_NE(e.allowed.find("stiffer spring"), std::string::npos);
}

TEST(SceneParse, HertzLawTakesGlassByDefault) {
  const Scene s = test::scene_with({{"contact", {{"law", "hertz"}}}});
  EXPECT_EQ(s.contact.law, ContactLawKind::hertz);
  EXPECT_EQ(s.contact.youngs_modulus, 63e9);
  EXPECT_EQ(s.contact.poisson_ratio, 0.23);
}

TEST(SceneParse, UnknownContactLawNamesBoth) {
  const FieldError e = refusal({{"contact", {{"law", "hooke"}}}});
  EXPECT_EQ(e.path, "contact.law");
  EXPECT_EQ(e.value, "\"hooke\"");
  EXPECT_NE(e.allowed.find("\"linear\", \"hertz\""), std::string::npos);
}

TEST(SceneParse, HertzConstantsChecked) {
  auto hertz = [](const json& contact) {
    json c = {{"law", "hertz"}};
    c.update(contact);
    return refusal({{"contact", c}});
  };
  FieldError e = hertz({{"youngs_modulus", -1.0}});
  EXPECT_EQ(e.path, "contact.youngs_modulus");
  EXPECT_NE(e.allowed.find("Pa"), std::string::npos);
  e = hertz({{"poisson_ratio", 0.5}});
  EXPECT_EQ(e.path, "contact.poisson_ratio");
  EXPECT_EQ(e.value, "0.5");
  e = hertz({{"restitution", 0.005}});
  EXPECT_EQ(e.path, "contact.restitution");
  EXPECT_NE(e.allowed.find("hertz"), std::string::npos);
  e = hertz({{"damping", "mean_pair"}});
  EXPECT_EQ(e.path, "contact.damping");
  EXPECT_NE(e.allowed.find("per_pair"), std::string::npos);
  e = hertz({{"youngs_modulus", "soft"}});
  EXPECT_EQ(e.path, "contact.youngs_modulus");
}

TEST(SceneParse, TooSoftHertzMaterialRefused) {
  const FieldError e = refusal({{"contact", {{"law", "hertz"}, {"youngs_modulus", 1e3}}},
                                {"integrator", {{"kind", "verlet"}, {"dt", 1e-4}}},
                                {"run", {{"max_steps", 1e15}}}});
  EXPECT_EQ(e.path, "contact.youngs_modulus");
  EXPECT_NE(e.allowed.find("stiffer material"), std::string::npos);
}

TEST(SceneParse, TooManyStepsRefused) {
  const FieldError e = refusal({{"run", {{"measured_cycles", 100000}}}});
  EXPECT_EQ(e.path, "run.max_steps");
}

TEST(SceneParse, AFrequencyWhosePeriodOverflowsAStepCountIsRefusedNotWrapped) {
  // 1e-300 Hz: 1e300 s per cycle, past int64 steps; the count saturates instead of wrapping
  // to a small or negative one that would pass the max_steps check.
  for (double f : {1e-300, 5e-324}) {
    const FieldError e = refusal({{"drive", {{"frequency", f}}}});
    EXPECT_EQ(e.path, "run.max_steps") << f;
  }
}

TEST(SceneParse, NoBottomWithGravityRefused) {
  EXPECT_EQ(refusal({{"bottom", {{"kind", "none"}}}}).path, "bottom.kind");
}

TEST(SceneParse, DriveWithoutBottomRefused) {
  const FieldError e = refusal({{"bottom", {{"kind", "none"}}}, {"gravity", {{"g", 0.0}}}});
  EXPECT_EQ(e.path, "drive.kind");
}

TEST(SceneParse, AmplitudeWithoutDriveRefused) {
  const FieldError e = refusal({{"drive", {{"kind", "none"}}}});  // amplitude 0.03 still given
  EXPECT_EQ(e.path, "drive.amplitude");
  EXPECT_NE(e.allowed.find("\"none\""), std::string::npos);
}

TEST(SceneParse, MoreSamplesThanStepsRefused) {
  const FieldError e = refusal({{"run", {{"samples_per_cycle", 1000000}}},
                                {"integrator", {{"steps_per_contact", 100}}},
                                {"drive", {{"frequency", 1000.0}}}});
  EXPECT_EQ(e.path, "run.samples_per_cycle");
  EXPECT_NE(e.allowed.find("one sample per step"), std::string::npos);
}

TEST(SceneParse, HugeNumberIsNotFinite) {
  EXPECT_THROW(parse_scene_text(R"({"drive": {"amplitude": 0.03, "frequency": 1e999}})"),
               InvalidInput);
}

TEST(SceneParse, SyntaxErrorReported) {
  try {
    parse_scene_text("{\"drive\": ");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(e.errors()[0].allowed.find("valid JSON"), std::string::npos);
  }
}

// 100,000 levels once overflowed the stack while the refusal was being worded (dump()).
TEST(SceneParse, DeepNestingRefusedNamingTheLimit) {
  const std::pair<std::string, std::string> cases[] = {
      {std::string(100000, '[') + std::string(100000, ']'), "JSON nested 100000 levels deep"},
      {"{\"grains\": " + std::string(100000, '['), "JSON nested 100001 levels deep"}};
  for (const auto& [text, found] : cases) {
    try {
      parse_scene_text(text);
      FAIL();
    } catch (const InvalidInput& e) {
      ASSERT_EQ(e.errors().size(), 1u);
      EXPECT_EQ(e.errors()[0].path, "");
      EXPECT_EQ(e.errors()[0].value.substr(0, found.size()), found);
      EXPECT_EQ(e.errors()[0].allowed, "at most 64 levels of nested arrays and objects");
    }
  }
}

TEST(SceneParse, NotAnObjectRefused) {
  EXPECT_THROW(parse_scene(json::array()), InvalidInput);
  EXPECT_EQ(refusal({{"drive", 3}}).path, "drive");
}

TEST(SceneParse, ManyErrorsReportedTogether) {
  json j = test::ristow_at(-1.0, -2.0);
  try {
    parse_scene(j);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors().size(), 2u);
  }
}

}  // namespace
}  // namespace granlab

namespace granlab {
namespace {

// An accuracy preset sets its knobs over the scene preset; the scene's own fields win.
TEST(SceneParse, AccuracyPresetSetsItsKnobsUnderTheUsersFields) {
  const Scene q = test::scene_with({{"accuracy", "quick"}});
  EXPECT_EQ(q.accuracy, "quick");
  EXPECT_EQ(q.contact.kn, 1e4);
  EXPECT_EQ(q.integrator.kind, IntegratorKind::verlet);
  EXPECT_EQ(q.run.measured_cycles, 3);
  EXPECT_TRUE(q.run.stop_when_solid);
  const Scene own = test::scene_with(
      {{"accuracy", "quick"}, {"contact", {{"kn", 3e4}}}, {"integrator", {{"dt", 1e-6}}}});
  EXPECT_EQ(own.contact.kn, 3e4);
  ASSERT_TRUE(own.integrator.dt.has_value());  // dt replaces the preset's steps_per_contact
  EXPECT_FALSE(own.integrator.auto_steps);
  // The standard preset stops solid runs early too (docs/ACCURACY.md: f_c moved by +0.00 %).
  const Scene standard = test::scene_with({{"accuracy", "standard"}});
  EXPECT_EQ(standard.contact.kn, 1e5);
  EXPECT_EQ(standard.run.measured_cycles, 5);
  EXPECT_TRUE(standard.run.stop_when_solid);
  const Scene paper = test::scene_with({{"accuracy", "paper"}});
  EXPECT_EQ(paper.contact.kn, 1e6);
  EXPECT_EQ(paper.integrator.kind, IntegratorKind::gear5);
  EXPECT_EQ(paper.run.measured_cycles, 10);
  EXPECT_FALSE(paper.run.stop_when_solid);
  EXPECT_EQ(scene_to_json(q)["accuracy"], "quick");
  EXPECT_FALSE(scene_to_json(test::scene_with(nullptr)).contains("accuracy"));
}

// The quick and standard presets run Verlet at t_c/25; a user who picks Gear gets the preset's
// Gear dt (t_c/40: t_c/25 is beyond its stability bound), unless they give a dt of their own.
TEST(SceneParse, AccuracyPresetsDtFollowsTheIntegratorTheUserPicks) {
  const Scene standard = test::scene_with({{"accuracy", "standard"}});
  ASSERT_TRUE(standard.integrator.steps_per_contact.has_value());
  EXPECT_EQ(*standard.integrator.steps_per_contact, 25.0);
  EXPECT_FALSE(standard.integrator.auto_steps);
  const Scene gear =
      test::scene_with({{"accuracy", "standard"}, {"integrator", {{"kind", "gear5"}}}});
  EXPECT_EQ(gear.integrator.kind, IntegratorKind::gear5);
  ASSERT_TRUE(gear.integrator.steps_per_contact.has_value());
  EXPECT_EQ(*gear.integrator.steps_per_contact, 40.0);
  const Scene own = test::scene_with(
      {{"accuracy", "quick"}, {"integrator", {{"kind", "gear5"}, {"steps_per_contact", 60}}}});
  EXPECT_EQ(*own.integrator.steps_per_contact, 60.0);
  const Scene own_dt =
      test::scene_with({{"accuracy", "quick"}, {"integrator", {{"kind", "gear5"}, {"dt", 1e-8}}}});
  EXPECT_FALSE(own_dt.integrator.steps_per_contact.has_value());
  EXPECT_EQ(*own_dt.integrator.dt, 1e-8);
  // The paper preset keeps "auto" whichever integrator.
  EXPECT_TRUE(test::scene_with({{"accuracy", "paper"}}).integrator.auto_steps);
  EXPECT_TRUE(test::scene_with({{"accuracy", "paper"}, {"integrator", {{"kind", "verlet"}}}})
                  .integrator.auto_steps);
  // Both preset dts are stable for the paper's scene at its springs.
  for (const char* kind : {"verlet", "gear5"}) {
    const RunParameters p = derive_run_parameters(test::scene_with(
        {{"accuracy", "standard"}, {"contact", {{"kn", 1e6}}}, {"integrator", {{"kind", kind}}}}));
    EXPECT_LE(p.dt, p.dt_stable) << kind;
  }
}

// A Hertz scene reads no kn: its departure from the paper is the law, not a soft spring.
TEST(SceneParse, ShortcutsNameTheHertzLawNotItsUnusedSpring) {
  auto knobs = [](const Scene& s) {
    std::vector<std::string> out;
    for (const auto& k : shortcuts_of(s)) out.push_back(k["knob"]);
    return out;
  };
  const auto linear = knobs(test::scene_with({{"accuracy", "quick"}}));
  EXPECT_NE(std::find(linear.begin(), linear.end(), "contact.kn"), linear.end());
  const Scene h = test::scene_with({{"accuracy", "quick"}, {"contact", {{"law", "hertz"}}}});
  const auto hertz = knobs(h);
  EXPECT_EQ(std::find(hertz.begin(), hertz.end(), "contact.kn"), hertz.end());
  ASSERT_NE(std::find(hertz.begin(), hertz.end(), "contact.law"), hertz.end());
  for (const auto& k : shortcuts_of(h)) {
    if (k["knob"] == "contact.law") {
      EXPECT_EQ(k["value"], "hertz");
    }
  }
}

// Sequential estimation is a departure from the paper, which measures every cycle.
TEST(SceneParse, ShortcutsNameTheSequentialStop) {
  const Scene s = test::scene_with({{"run", {{"target_sigma", 0.02}}}});
  bool found = false;
  for (const auto& k : shortcuts_of(s))
    if (k["knob"] == "run.target_sigma") {
      found = true;
      EXPECT_EQ(k["value"], 0.02);
      EXPECT_TRUE(k["paper"].is_null());
    }
  EXPECT_TRUE(found);
  for (const auto& k : shortcuts_of(test::scene_with(nullptr)))
    EXPECT_NE(k["knob"], "run.target_sigma");
}

TEST(SceneParse, SnapshotPhasesInOrderAndFramesBounded) {
  const FieldError order = refusal({{"output", {{"snapshots", {{"phases", {0.5, 0.25}}}}}}});
  EXPECT_EQ(order.path, "output.snapshots.phases[1]");
  EXPECT_EQ(order.value, "0.25");
  EXPECT_NE(order.allowed.find("above the phase before it (0.5)"), std::string::npos);
  EXPECT_EQ(refusal({{"output", {{"snapshots", {{"phases", {0.0, 0.0}}}}}}}).path,
            "output.snapshots.phases[1]");
  // 1001 cycles (1 + 1000) every 1 with 10 phases: 10010 frames, over the bound.
  std::vector<double> ten;
  for (int k = 0; k < 10; ++k) ten.push_back(k / 10.0);
  const json many = {
      {"run", {{"transient_cycles", 1}, {"measured_cycles", 1000}, {"max_steps", 1e14}}},
      {"output", {{"snapshots", {{"phases", ten}}}}}};
  const FieldError bound = refusal(many);
  EXPECT_EQ(bound.path, "output.snapshots");
  EXPECT_EQ(bound.value, "10010 frames (1001 cycles, every 1, 10 phases)");
  EXPECT_NE(bound.allowed.find("at most 10000 frames a run"), std::string::npos);
  json fewer = many;
  fewer["output"]["snapshots"]["every_cycles"] = 2;  // 501 cycles of 1001 filmed: 5010 frames
  json j = test::ristow_at(0.03, 2.0);
  j.merge_patch(fewer);
  EXPECT_NO_THROW(parse_scene(j));
  // 5010 frames of 1000 grains: 5.01e6 grain-frames, over the bound on bytes.
  fewer["grains"] = {{"count", 1000}};
  const FieldError bytes = refusal(fewer);
  EXPECT_EQ(bytes.path, "output.snapshots");
  EXPECT_EQ(bytes.value, "5010 frames of 1000 grains");
  EXPECT_NE(bytes.allowed.find("at most 4000000 grains × frames a run"), std::string::npos);
}

TEST(SceneParse, UnknownAccuracyPresetRefused) {
  for (const nlohmann::json& bad : {nlohmann::json("fast"), nlohmann::json(3)}) {
    try {
      test::scene_with({{"accuracy", bad}});
      FAIL() << bad;
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.errors().front().path, "accuracy");
      EXPECT_NE(e.errors().front().allowed.find("\"standard\""), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace granlab
