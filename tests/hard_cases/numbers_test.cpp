// Hard cases, numbers: NaN or infinity in any numeric field of a scene is refused naming that
// field; extreme but legal values give a reasoned refusal or a stable run.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/binary_collision.hpp"
#include "engine_test_support.hpp"
#include "hard_case_support.hpp"

namespace granlab {
namespace {

nlohmann::json paper_scene() {
  return {{"preset", "ristow1997"}, {"drive", {{"amplitude", 0.03}, {"frequency", 2.0}}}};
}

// Every numeric leaf of the fully expanded scene, as (JSON pointer, dotted path).
void numeric_leaves(const nlohmann::json& j, const std::string& pointer, const std::string& path,
                    std::vector<std::pair<std::string, std::string>>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items())
      numeric_leaves(v, pointer + "/" + k, path.empty() ? k : path + "." + k, out);
  } else if (j.is_number()) {
    out.emplace_back(pointer, path);
  }
}

TEST(HardNumbers, NanOrInfinityInAnyFieldRefused) {
  const nlohmann::json full = scene_to_json(parse_scene(paper_scene()));
  std::vector<std::pair<std::string, std::string>> leaves;
  numeric_leaves(full, "", "", leaves);
  ASSERT_GE(leaves.size(), 20u) << "the scene has more numeric fields than that";
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    for (const auto& [pointer, path] : leaves) {
      nlohmann::json j = full;
      j[nlohmann::json::json_pointer(pointer)] = bad;
      try {
        parse_scene(j);
        ADD_FAILURE() << path << " = " << bad << " was accepted";
      } catch (const InvalidInput& e) {
        bool named = false;
        for (const FieldError& f : e.errors()) named = named || f.path == path;
        EXPECT_TRUE(named) << path << " = " << bad << ": " << e.what();
      }
    }
  }
}

// k_n = 10^12 N/m (10^6 x the paper's): t_c = 3 ns, so the one second of settling alone would
// take more steps than run.max_steps allows. Refused up front, with the numbers.
TEST(HardNumbers, Kn1e12RefusedForItsCost) {
  nlohmann::json j = paper_scene();
  j["contact"] = {{"kn", 1e12}};
  const FieldError e = test::refusal_of(j);
  EXPECT_EQ(e.path, "run.max_steps") << e.message();
  EXPECT_NE(e.allowed.find("steps"), std::string::npos) << e.message();
}

// ... and the same springs where a run is affordable (two grains, no gravity): the contact
// is still the law's, at the dt the engine chooses.
TEST(HardNumbers, Kn1e12CollisionFaithfulWhenAffordable) {
  const Scene s = test::free_scene(2, {{"contact", {{"kn", 1e12}}}});
  ASSERT_NO_THROW(check_feasible(s));
  const RunParameters p = derive_run_parameters(s);
  const CollisionMeasurement m =
      measure_collision(s, 0.5 * s.grains.diameter, CollisionPartner::grain, 0.4, 1.0);
  ASSERT_TRUE(m.separated);
  EXPECT_NEAR(m.restitution, 0.75, 0.01 * 0.75);
  const double t_c = pair_contact(s, 0.5 * p.mass_mean).duration;
  EXPECT_NEAR(m.duration, t_c, 0.02 * t_c);
  EXPECT_LT(t_c, 2e-9) << "k_n = 1e12 N/m: a contact of nanoseconds";
}

// A0 = 1 nm at 2 Hz: an acceleration of 1.6e-7 g. The layer stays solid: its kinetic energy
// never rises above the level at which settling declared it at rest.
TEST(HardNumbers, NanometreAmplitudeRunsSolid) {
  test::RecordingSink sink;
  const Scene s = test::small_layer({{"drive", {{"amplitude", 1e-9}}}});
  const RunResult r = test::run_to_end(s, sink);
  const double at_rest =
      s.settle.kinetic_tolerance * r.params.mass_mean * s.gravity.g * s.grains.diameter;
  EXPECT_LT(sink.max_e_kin, at_rest);
  EXPECT_GE(r.e_kin.count, 1) << "a measured cycle";
}

}  // namespace
}  // namespace granlab
