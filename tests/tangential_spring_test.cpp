// The tangential spring (friction.model "spring", tangential_spring.hpp): oblique impacts
// against Walton's model, static friction against the viscous law's creep, the energy of a
// collision, a spring that ends with its contact, the speed knobs that must not change a bit,
// and the scene fields that choose it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "engine/effect_set.hpp"
#include "engine/engine_run.hpp"
#include "engine/oblique_impact.hpp"
#include "engine/run_parameters.hpp"
#include "engine/simulation.hpp"
#include "engine/spring_parameters.hpp"
#include "engine_test_support.hpp"
#include "scene/field_error.hpp"
#include "scene/scene_canonical.hpp"

namespace granlab {
namespace {

using nlohmann::json;

// The paper's grains, e_n, mu and mu_w with k_n = 10^4 N/m and velocity Verlet at t_c / 50.
Scene impact_scene(const char* bottom, const json& friction, const char* law = "linear") {
  json f = {{"model", "spring"}};
  f.merge_patch(friction);
  return test::free_scene(2, {{"grains", {{"diameter_spread", 0.0}}},
                              {"bottom", {{"kind", bottom}}},
                              {"contact", {{"law", law}, {"kn", 1e4}}},
                              {"friction", f},
                              {"integrator", {{"kind", "verlet"}, {"steps_per_contact", 50}}}});
}

struct Deviation {
  double sticking = 0, sliding = 0, worst = 0;
  double worst_deg = 0;
};

// Over psi = 1..88 degrees: the largest |beta - Walton| well inside each regime (the Coulomb
// line 0.15 above or below beta0) and anywhere; also the rebound spin against Walton's.
Deviation beta_against_walton(const Scene& s, CollisionPartner partner) {
  const RunParameters p = derive_run_parameters(s);
  const double mu = partner == CollisionPartner::grain ? s.friction.mu : s.friction.mu_wall;
  Deviation d;
  for (double deg = 1.0; deg <= 88.0; deg += 1.0) {
    const double psi = deg * M_PI / 180.0;
    const ObliqueImpact m = measure_oblique_impact(s, 0.5 * s.grains.diameter, partner, psi);
    EXPECT_TRUE(m.separated) << deg;
    const double line = -1.0 + mu * (1.0 + s.contact.restitution) * 3.5 / std::tan(psi);
    const double want = walton_beta(p.beta0, mu, s.contact.restitution, psi);
    const double dev = std::fabs(m.beta - want);
    if (line > p.beta0 + 0.15) d.sticking = std::max(d.sticking, dev);
    if (line < p.beta0 - 0.15) d.sliding = std::max(d.sliding, dev);
    if (dev > d.worst) {
      d.worst = dev;
      d.worst_deg = deg;
    }
    // The spin is the impulse's other half: it follows from the measured beta (to the turn of
    // the normal while the grains touch, below 10^-3 rad).
    EXPECT_NEAR(m.spin, walton_spin(m.beta, partner), 4e-3) << deg;
  }
  return d;
}

TEST(ObliqueImpact, BetaFollowsWaltonsModelOnAGrainAndOnTheBottomRow) {
  // (A stronger dashpot, beta0 = 0.2, already slides at the first touch from psi = 3 degrees
  // on: gamma_t v_t > mu gamma_n v_n. Walton's model has no such onset; docs/VALIDATION.md.)
  for (double beta0 : {0.44, 0.7}) {
    for (const char* bottom : {"none", "glued_row"}) {
      const bool grain = std::string(bottom) == "none";
      const Scene s = impact_scene(bottom, {{"beta0", beta0}});
      const Deviation d =
          beta_against_walton(s, grain ? CollisionPartner::grain : CollisionPartner::bottom);
      // Sticking: beta0 but where the normal force passes zero at the contact's end (it turns
      // attractive, unclipped): the cap mu |F_n| is then below the spring's force and the
      // spring is reset, by as much as the step happens to fall near the zero (VALIDATION.md).
      EXPECT_LT(d.sticking, 0.035) << bottom << " beta0 " << beta0;
      EXPECT_LT(d.sliding, 0.012) << bottom << " beta0 " << beta0;
      // At the corner between the regimes Walton's model has a kink the spring rounds off.
      EXPECT_LT(d.worst, 0.08) << bottom << " beta0 " << beta0 << " at " << d.worst_deg;
    }
  }
}

// Without the Coulomb cap in the way (mu = 10, small angles: the cap binds only where F_n
// passes zero) a sticking impact's beta is the beta0 the dashpot was derived for, to the
// resolution of the step.
TEST(ObliqueImpact, ASpringThatNeverSlidesGivesBeta0) {
  for (const char* bottom : {"none", "glued_row"}) {
    const Scene s = impact_scene(bottom, {{"beta0", 0.44}, {"mu", 10.0}, {"mu_wall", 10.0}});
    const auto partner =
        std::string(bottom) == "none" ? CollisionPartner::grain : CollisionPartner::bottom;
    for (double deg : {1.0, 5.0, 10.0}) {
      const ObliqueImpact m =
          measure_oblique_impact(s, 0.5 * s.grains.diameter, partner, deg * M_PI / 180.0);
      EXPECT_NEAR(m.beta, 0.44, 0.006) << bottom << " " << deg;
    }
  }
}

// The viscous law can only slow the contact point: beta <= 0 at every angle.
TEST(ObliqueImpact, TheViscousLawNeverReversesTheContactPoint) {
  Scene s = impact_scene("none", {{"model", "viscous"}});
  for (double deg : {1.0, 5.0, 20.0, 60.0}) {
    const ObliqueImpact m = measure_oblique_impact(s, 0.5 * s.grains.diameter,
                                                   CollisionPartner::grain, deg * M_PI / 180.0);
    EXPECT_LE(m.beta, 1e-9) << deg;
  }
}

// Mindlin's k_t (Hertz): a sticking contact swings through most of a period, so beta0 is
// negative; one the law can reach is reproduced, one it cannot is refused naming the field.
TEST(ObliqueImpact, HertzMindlinReachesItsOwnBeta0AndRefusesGlass) {
  const Scene s = impact_scene("none", {{"beta0", -0.5}, {"mu", 10.0}}, "hertz");
  const ObliqueImpact m = measure_oblique_impact(s, 0.5 * s.grains.diameter,
                                                 CollisionPartner::grain, M_PI / 180.0, 0.1);
  EXPECT_NEAR(m.beta, -0.5, 0.02);  // -0.514 at t_c / 50, -0.5005 at t_c / 400
  try {
    check_feasible(impact_scene("none", {{"beta0", 0.44}}, "hertz"));
    ADD_FAILURE() << "beta0 = 0.44 is out of Mindlin's reach";
  } catch (const InvalidInput& e) {
    ASSERT_FALSE(e.errors().empty());
    EXPECT_EQ(e.errors()[0].path, "friction.beta0");
    EXPECT_NE(e.errors()[0].allowed.find("Mindlin"), std::string::npos);
  }
}

// A grain on a flat wall, tilted by theta (gravity turned, no spin so that it cannot roll):
// below atan mu_w the spring holds it within a micrometre and the viscous law lets it creep
// at m g sin(theta) / gamma_s; above, both slide with g (sin theta - mu_w cos theta).
struct Slide {
  double moved = 0, speed = 0, mass = 0;
};
Slide on_a_tilted_wall(const char* model, double tan_theta, double seconds) {
  const Scene s = test::free_scene(
      1, {{"grains", {{"diameter_spread", 0.0}}},
          {"bottom", {{"kind", "flat"}}},
          {"rotation", {{"enabled", false}}},
          {"contact", {{"kn", 1e4}}},
          {"friction", std::string(model) == "viscous"
                           ? json{{"model", model}, {"mu_wall", 0.13}, {"gamma_s", 0.01}}
                           : json{{"model", model}, {"mu_wall", 0.13}}},
          {"integrator", {{"kind", "verlet"}, {"steps_per_contact", 50}}}});
  const double r = 0.5 * s.grains.diameter, m = s.grains.density * M_PI * 8 * r * r * r / 6;
  const double g = 9.81, theta = std::atan(tan_theta);
  const double rest = r - m * g * std::cos(theta) / s.contact.kn;  // the static overlap
  EffectSet e = effects_for(s);
  e.gravity = true;  // the scene has none: the tilted body force is set below
  Simulation sim(s, e, {{0.01, rest, r, 0, 0, 0}});
  sim.set_body_force({g * std::sin(theta), -g * std::cos(theta), 0, 0, 0});
  sim.restart();
  sim.advance(std::int64_t(0.02 / sim.parameters().dt));  // the normal oscillation dies away
  const double x0 = sim.state().x[0];
  sim.advance(std::int64_t(seconds / sim.parameters().dt));
  return {sim.state().x[0] - x0, sim.state().vx[0], m};
}

TEST(StaticFriction, ASpringHoldsBelowAtanMuTheViscousLawCreepsAndAboveBothSlide) {
  const double g = 9.81, seconds = 0.05;
  const Slide held = on_a_tilted_wall("spring", 0.8 * 0.13, seconds);
  const Slide crept = on_a_tilted_wall("viscous", 0.8 * 0.13, seconds);
  EXPECT_LT(std::fabs(held.moved), 1e-9);  // m g sin / k_t at most: 0.5 nm, and no drift
  EXPECT_LT(std::fabs(held.speed), 1e-6);
  // Creeping at the speed where the dashpot carries the weight's share along the wall.
  const double creep = crept.mass * g * std::sin(std::atan(0.8 * 0.13)) / 0.01;
  EXPECT_NEAR(crept.speed, creep, 0.01 * creep);
  EXPECT_NEAR(crept.moved, creep * seconds, 0.02 * creep * seconds);
  for (const char* model : {"spring", "viscous"}) {
    const double tan_theta = 1.5 * 0.13, theta = std::atan(tan_theta);
    const Slide slid = on_a_tilted_wall(model, tan_theta, seconds);
    const double a = g * (std::sin(theta) - 0.13 * std::cos(theta));
    EXPECT_NEAR(slid.speed, a * (seconds + 0.02), 0.02 * a * (seconds + 0.02)) << model;
  }
}

// Over a collision the spring and its dashpot take energy or store it for the rebound, never
// more: with elastic normal contacts and no tangential dashpot (gamma_t = 0) the energy after
// is at most the energy before, at every angle, to the integrator's error of a head-on
// elastic impact.
TEST(SpringEnergy, ACollisionNeverEndsWithMoreEnergyThanItBegan) {
  for (const char* bottom : {"none", "glued_row"}) {
    for (const json& f : {json{{"gamma_t", 0.0}}, json{{"beta0", 0.44}}}) {
      Scene s = impact_scene(bottom, f);
      s.contact.restitution = 1.0;
      const auto partner =
          std::string(bottom) == "none" ? CollisionPartner::grain : CollisionPartner::bottom;
      for (double deg = 0.5; deg < 89.0; deg += 4.0) {
        const double psi = deg * M_PI / 180.0;
        const ObliqueImpact m = measure_oblique_impact(s, 0.5 * s.grains.diameter, partner, psi);
        // Kinetic energy in the relative motion, per m_eff v0^2 / 2: normal, tangential
        // (the translation's share of the contact point's) and spin.
        const double q = 3.5;
        const double before = 1.0;
        const double vt1 = -m.beta * std::sin(psi), vn1 = m.restitution * std::cos(psi);
        // The contact point's tangential velocity is the translation's minus the spins'; the
        // impulse splits its change 1 : 2.5 between them (q = 3.5).
        const double dv = vt1 - std::sin(psi);
        const double translation = std::sin(psi) + dv / q, spin = dv * (q - 1.0) / q;
        const double after = vn1 * vn1 + translation * translation + spin * spin / (q - 1.0);
        EXPECT_LE(after, before * (1.0 + 2e-3)) << bottom << " " << f.dump() << " " << deg;
      }
    }
  }
}

// A spring lives as long as its contact: the same two grains set up again after they have
// separated collide exactly as the first time, the spring of the first impact forgotten.
TEST(SpringHistory, ASpringEndsWithItsContact) {
  const Scene s = impact_scene("none", {{"beta0", 0.44}});
  const double r = 0.5 * s.grains.diameter, v = 0.1, psi = 0.3;
  const double vn = v * std::cos(psi), vt = v * std::sin(psi);
  const std::vector<GrainInit> start = {{0.03 + 2 * r + 1e-7, 10 * r, r, -0.5 * vn, 0.5 * vt, 0},
                                        {0.03, 10 * r, r, 0.5 * vn, -0.5 * vt, 0}};
  Simulation sim(s, effects_for(s), start);
  auto one_impact = [&] {
    bool began = false;
    for (int k = 0; k < 100000; ++k) {
      sim.advance(1);
      if (sim.contacts() > 0) began = true;
      if (began && sim.contacts() == 0) break;
    }
    EXPECT_TRUE(began);
    return sim.state();
  };
  const GrainState first = one_impact();
  EXPECT_TRUE(sim.contact_history().empty());
  GrainState& g = sim.state();
  for (std::size_t i = 0; i < 2; ++i) {
    g.x[i] = start[i].x;
    g.y[i] = start[i].y;
    g.vx[i] = start[i].vx;
    g.vy[i] = start[i].vy;
    g.w[i] = 0.0;
  }
  sim.restart();
  const GrainState second = one_impact();
  test::expect_same_bits(first, second);
  EXPECT_GT(std::fabs(first.w[0]), 1.0);  // the impact did turn the grains
}

// The speed knobs change no bit with springs either: the skin (when the lists are rebuilt and
// the springs move to new slots), the grain ranges, the near candidates, fused steps.
TEST(SpringDeterminism, SkinRangesNearCandidatesAndFusedStepsChangeNothing) {
  for (const char* patch :
       {R"({"integrator": {"kind": "verlet"}})", R"({"integrator": {"kind": "gear5"}})",
        R"({"bottom": {"kind": "flat"}})",
        R"({"contact": {"law": "hertz"}, "friction": {"beta0": -0.5}})",
        R"({"contact": {"damping": "mean_pair", "clip_normal": true},
            "integrator": {"kind": "verlet", "steps_per_contact": 25}})"}) {
    json p = json::parse(patch);
    json f = {{"model", "spring"}};
    if (p.contains("friction")) f.merge_patch(p["friction"]);
    p["friction"] = f;
    p["run"] = {{"samples_per_cycle", 1000}};
    const Scene s = test::small_layer(p);
    EngineTuning thin, thick, one, off;
    thin.skin_fraction = 0.02;
    thick.skin_fraction = 0.3;
    one.grain_range = 7;
    off.near_candidates = false;
    off.free_flights = false;
    const auto a = test::drive_samples(s);
    ASSERT_GE(a.size(), 5u) << patch;
    EXPECT_TRUE(std::any_of(a.begin(), a.end(), [](const Sample& x) { return x.contacts > 0; }));
    EXPECT_TRUE(test::same_samples(a, test::drive_samples(s, thin))) << patch;
    EXPECT_TRUE(test::same_samples(a, test::drive_samples(s, thick))) << patch;
    EXPECT_TRUE(test::same_samples(a, test::drive_samples(s, one))) << patch;
    EXPECT_TRUE(test::same_samples(a, test::drive_samples(s, off))) << patch;
  }
}

TEST(SpringDeterminism, FusedStepsEqualSingleStepsWithSprings) {
  const Scene s = test::small_layer({{"friction", {{"model", "spring"}}}});
  const std::vector<GrainInit> layer = settled_layer(s);  // touching from the first step
  Simulation fused(s, effects_for(s), layer);
  Simulation single(s, effects_for(s), layer);
  for (auto* sim : {&fused, &single}) {
    sim->set_body_force({0.3, -9.81, 0, 0, 0});  // a slight tilt: the springs take a load
    sim->restart();
  }
  fused.advance(20000);
  for (int k = 0; k < 20000; ++k) single.advance(1);
  test::expect_same_bits(fused.state(), single.state());
  EXPECT_EQ(fused.contact_history(), single.contact_history());
  EXPECT_GT(fused.contact_history().size(), 50u);
}

// The scene: the spring's fields only with it, its defaults filled into the canonical form,
// its dashpot one way, and every viscous scene's text as before.
Scene parsed(const json& friction, const json& more = json::object()) {
  json j = {{"accuracy", "quick"}, {"drive", {{"amplitude", 0.03}, {"frequency", 2.0}}}};
  j.merge_patch(more);
  j["friction"] = friction;
  return parse_scene(j);
}

std::string refused_field(const json& friction, const json& more = json::object()) {
  try {
    const Scene s = parsed(friction, more);
    check_feasible(s);
  } catch (const InvalidInput& e) {
    return e.errors().empty() ? "" : e.errors()[0].path;
  }
  return "accepted";
}

TEST(SpringScene, FieldsDefaultsAndRefusals) {
  const Scene viscous = parsed(json::object());
  EXPECT_EQ(viscous.friction.model, TangentialModel::viscous);
  EXPECT_EQ(canonical_text(viscous).find("model"), std::string::npos);
  EXPECT_EQ(effects_for(viscous).tangential, TangentialModel::viscous);

  const Scene spring = parsed({{"model", "spring"}});
  EXPECT_EQ(spring.friction.kt_over_kn.value(), 2.0 / 7.0);
  EXPECT_EQ(spring.friction.beta0.value(), kGlassBeta0);
  EXPECT_EQ(
      canonical_text(spring),
      canonical_text(parsed({{"model", "spring"}, {"kt_over_kn", 2.0 / 7.0}, {"beta0", 0.44}})));
  EXPECT_EQ(parsed({{"model", "spring"}}, {{"rotation", {{"enabled", false}}}})
                .friction.kt_over_kn.value(),
            1.0);
  EXPECT_EQ(effects_for(spring).tangential, TangentialModel::spring);
  EXPECT_NE(kernel_name(effects_for(spring)).find("+spring(grain,bottom)"), std::string::npos);
  // No friction anywhere: nothing for a spring to do, no spring kernel.
  EXPECT_EQ(effects_for(parsed({{"model", "spring"}, {"mu", 0.0}, {"mu_wall", 0.0}})).tangential,
            TangentialModel::viscous);

  const RunParameters p = derive_run_parameters(spring);
  EXPECT_TRUE(p.spring);
  EXPECT_NEAR(sticking_restitution(spring, p.tangential_damping_ratio), 0.44, 1e-9);
  EXPECT_EQ(p.dt, derive_run_parameters(viscous).dt);  // the default k_t keeps the dt rule

  EXPECT_EQ(refused_field({{"kt_over_kn", 0.3}}), "friction.kt_over_kn");
  EXPECT_EQ(refused_field({{"beta0", 0.3}}), "friction.beta0");
  EXPECT_EQ(refused_field({{"model", "spring"}, {"beta0", 0.3}, {"gamma_t", 0.01}}),
            "friction.gamma_t");
  EXPECT_EQ(refused_field({{"model", "spring"}, {"beta0", 1.0}}), "friction.beta0");
  EXPECT_EQ(refused_field({{"model", "spring"}, {"beta0", 0.0}}), "friction.beta0");
  EXPECT_EQ(
      refused_field({{"model", "spring"}, {"kt_over_kn", 0.5}}, {{"contact", {{"law", "hertz"}}}}),
      "friction.kt_over_kn");
  EXPECT_EQ(refused_field({{"model", "sticky"}}), "friction.model");
  EXPECT_EQ(refused_field({{"model", "spring"}, {"gamma_s", 0.01}}), "friction.gamma_s");
  EXPECT_EQ(canonical_text(spring).find("gamma_s"), std::string::npos);  // the viscous law's
  try {  // out of reach: the range the law can give, with numbers
    check_feasible(parsed({{"model", "spring"}, {"beta0", 1e-6}}));
    ADD_FAILURE() << "beta0 = 1e-6 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors().at(0).path, "friction.beta0");
    EXPECT_NE(e.errors()[0].allowed.find("to 0.99"), std::string::npos) << e.errors()[0].allowed;
  }
  // Hertz without beta0: Mindlin's spring with the normal law's damping ratio, accepted.
  const Scene mindlin = parsed({{"model", "spring"}}, {{"contact", {{"law", "hertz"}}}});
  EXPECT_FALSE(mindlin.friction.beta0.has_value());
  EXPECT_EQ(refused_field({{"model", "spring"}}, {{"contact", {{"law", "hertz"}}}}), "accepted");
  const RunParameters pm = derive_run_parameters(mindlin);
  EXPECT_EQ(pm.tangential_damping_ratio, pm.damping_ratio);
  EXPECT_LT(pm.beta0, 0.0);
  EXPECT_GT(pm.beta0, -1.0);
  // Stability: a stiff spring at the quick preset's dt, a dashpot far beyond its bound.
  EXPECT_EQ(refused_field({{"model", "spring"}, {"kt_over_kn", 100.0}},
                          {{"integrator", {{"kind", "verlet"}, {"dt", 2e-7}}}}),
            "friction.kt_over_kn");
  const json fixed_dt = {{"integrator", {{"kind", "verlet"}, {"steps_per_contact", 25}}}};
  EXPECT_EQ(refused_field({{"model", "spring"}, {"gamma_t", 1e3}}, fixed_dt), "friction.gamma_t");
  EXPECT_EQ(refused_field({{"model", "spring"}, {"gamma_t", 0.01}}, fixed_dt), "accepted");
  EXPECT_EQ(refused_field({{"model", "spring"}}), "accepted");
}

}  // namespace
}  // namespace granlab
