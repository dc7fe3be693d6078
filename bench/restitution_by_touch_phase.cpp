// How a dt resolves a contact, by where in a step the contact starts: for the paper's layer,
// each integrator and steps per contact time, the restitution and contact time of head-on
// collisions (smallest and mean grain, against a grain and against the bottom) measured at
// eight touch phases, as the mean and the worst deviation from the closed form. "auto" holds
// the worst phase to 1 % of e_n; grains in a layer touch at random phases, so the mean is what
// the layer feels (docs/ACCURACY.md#presets: why the quick and standard presets run t_c/25).
//   build/bench/restitution_by_touch_phase [k_n N/m, default 1e6]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/binary_collision.hpp"
#include "engine/run_parameters.hpp"
#include "scene/scene_json.hpp"

namespace {

using namespace granlab;

struct PhaseStats {
  double e_mean = 0, e_worst = 0, t_worst = 0;
};

PhaseStats over_phases(const Scene& s, double r, CollisionPartner partner) {
  const double v = calibration_speed(s);
  const PairContact want = expected_collision(s, r, partner, v);
  PhaseStats st;
  constexpr int kPhases = 8;
  for (int k = 0; k < kPhases; ++k) {
    const auto m = measure_collision(s, r, partner, double(k) / kPhases, v);
    const double de = m.restitution / want.restitution - 1.0;
    const double dt = m.duration / want.duration - 1.0;
    st.e_mean += de / kPhases;
    if (std::fabs(de) > std::fabs(st.e_worst)) st.e_worst = de;
    if (std::fabs(dt) > std::fabs(st.t_worst)) st.t_worst = dt;
  }
  return st;
}

}  // namespace

int main(int argc, char** argv) {
  const double kn = argc > 1 ? std::atof(argv[1]) : 1e6;
  std::printf(
      "k_n = %g N/m, e_n = 0.75; over 8 touch phases: mean and worst e_n error, worst "
      "t_c error\n\n",
      kn);
  std::printf(
      "| integrator | steps per t_c | stable | partner | d (mm) | e_n mean | e_n worst "
      "| t_c worst |\n|---|---:|---|---|---:|---:|---:|---:|\n");
  for (const char* kind : {"verlet", "gear5"}) {
    for (double steps : {20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 80.0}) {
      const nlohmann::json j = {{"preset", "ristow1997"},
                                {"contact", {{"kn", kn}}},
                                {"integrator", {{"kind", kind}, {"steps_per_contact", steps}}},
                                {"drive", {{"amplitude", 0.03}, {"frequency", 1.5}}}};
      const Scene s = parse_scene_fields(j);
      const RunParameters p = derive_run_parameters(s);
      const char* stable = p.dt <= p.dt_stable ? "yes" : "no";
      for (auto partner : {CollisionPartner::grain, CollisionPartner::bottom}) {
        for (double d : {s.grains.diameter - s.grains.diameter_spread, s.grains.diameter}) {
          const PhaseStats st = over_phases(s, 0.5 * d, partner);
          std::printf("| %s | %.0f | %s | %s | %.2f | %+.2f %% | %+.2f %% | %+.2f %% |\n", kind,
                      steps, stable, partner == CollisionPartner::grain ? "grain" : "bottom",
                      d * 1e3, 100 * st.e_mean, 100 * st.e_worst, 100 * st.t_worst);
        }
      }
    }
  }
}
