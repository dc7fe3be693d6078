// The tangential restitution beta(psi) and the rebound spin of oblique impacts, measured with
// the spring law, beside Walton's model (e_n, mu, beta0): a grain on a grain and a grain on a
// sphere of the glued bottom row, the paper's grains (0.56 mm, 2500 kg/m^3), e_n, mu, mu_w and
// k_n = 10^4 N/m, velocity Verlet at t_c / 50, 0.1 m/s. One row per angle, CSV on stdout
// (bench/lammps_oblique.py compares it with LAMMPS; the table in docs/VALIDATION.md).
//   build/bench/oblique_impacts [beta0 [law [steps_per_contact]]]   law: linear or hertz
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/feasible_scene.hpp"
#include "engine/oblique_impact.hpp"
#include "engine/run_parameters.hpp"
#include "scene/scene_json.hpp"

int main(int argc, char** argv) {
  using namespace granlab;
  const double beta0 = argc > 1 ? std::atof(argv[1]) : kGlassBeta0;
  const std::string law = argc > 2 ? argv[2] : "linear";
  const double steps = argc > 3 ? std::atof(argv[3]) : 50.0;
  for (const char* bottom : {"none", "glued_row"}) {
    nlohmann::json friction = {{"model", "spring"}, {"beta0", beta0}};
    if (const char* m = std::getenv("MU")) friction["mu"] = friction["mu_wall"] = std::atof(m);
    const Scene s = parse_scene(
        nlohmann::json{{"grains", {{"count", 2}, {"diameter_spread", 0.0}}},
                       {"gravity", {{"g", 0.0}}},
                       {"bottom", {{"kind", bottom}}},
                       {"drive", {{"kind", "none"}, {"frequency", 100.0}}},
                       {"contact", {{"law", law}, {"kn", 1e4}}},
                       {"friction", friction},
                       {"integrator", {{"kind", "verlet"}, {"steps_per_contact", steps}}},
                       {"run", {{"transient_cycles", 0}, {"measured_cycles", 1}}},
                       {"settle", {{"max_time", 0.01}}}});
    const RunParameters p = derive_run_parameters(s);
    const bool grain = std::string(bottom) == "none";
    const auto partner = grain ? CollisionPartner::grain : CollisionPartner::bottom;
    const double mu = grain ? s.friction.mu : s.friction.mu_wall;
    std::printf(
        "# partner %s: beta0 %.4f, zeta_t %.17g, gamma_t(mean pair) %.6g N s/m, dt %.17g s\n",
        grain ? "grain" : "bottom", p.beta0, p.tangential_damping_ratio, p.gamma_t_mean, p.dt);
    std::printf("partner,psi_deg,e_n,beta,beta_walton,spin,spin_walton\n");
    for (double deg = 1.0; deg < 89.5; deg += (deg < 30 ? 1.0 : 2.0)) {
      const double psi = deg * M_PI / 180.0;
      const ObliqueImpact m = measure_oblique_impact(s, 0.5 * s.grains.diameter, partner, psi);
      const double bw = walton_beta(p.beta0, mu, s.contact.restitution, psi);
      std::printf("%s,%.0f,%.5f,%.5f,%.5f,%.5f,%.5f\n", grain ? "grain" : "bottom", deg,
                  m.restitution, m.beta, bw, m.spin, walton_spin(bw, partner));
    }
  }
}
