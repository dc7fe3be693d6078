#include "engine/settle_key.hpp"

#include "engine/engine_version.hpp"
#include "scene/scene_json.hpp"
#include "scene/sha256.hpp"

namespace granlab {

std::string settle_key(const Scene& scene) {
  return settle_key(scene, derive_run_parameters(scene));
}

std::string settle_key(const Scene& scene, const RunParameters& p) {
  nlohmann::json j = scene_to_json(scene);
  // drive.kind stays: it selects the compiled kernel (effect_set.hpp) that settling runs.
  j["drive"].erase("amplitude");
  j["drive"].erase("frequency");
  // run.* is read by the drive and the feasibility check only; the accuracy preset's name
  // only names knobs already filled into the other fields.
  j.erase("run");
  j.erase("accuracy");
  // What the engine derives and the kernel, the integrator or the settle loop may read, as
  // the shortest text that reads back to the same bits. Left out: the drive's phase counts
  // and the stability bound (which depends on the run's planned steps: feasibility only).
  j["derived_for_settling"] = {{"mass_mean", p.mass_mean},
                               {"mass_min", p.mass_min},
                               {"radius_max", p.radius_max},
                               {"damping_ratio", p.damping_ratio},
                               {"omega0_mean", p.omega0_mean},
                               {"t_contact", p.t_contact},
                               {"t_contact_bottom", p.t_contact_bottom},
                               {"gamma_n_mean", p.gamma_n_mean},
                               {"impact_speed", p.impact_speed},
                               {"dt", p.dt},
                               {"steps_per_contact", p.steps_per_contact},
                               {"gamma_s", p.gamma_s},
                               {"gamma_s_cap", p.gamma_s_cap},
                               {"bottom_spheres", p.bottom_spheres},
                               {"bottom_spacing", p.bottom_spacing},
                               {"settle_max_steps", p.settle_max_steps}};
  // The spring's derived constants, only with it: every other key stays as it was.
  if (p.spring)
    j["derived_for_settling"]["tangential_spring"] = {
        {"kt_over_kn", p.kt_over_kn},
        {"inertia_factor", p.tangential_inertia_factor},
        {"damping_ratio", p.tangential_damping_ratio},
        {"gamma_t_mean", p.gamma_t_mean},
        {"t_contact_tangential", p.t_contact_tangential}};
  return sha256_hex(j.dump() + "\nengine_version=" + std::to_string(kEngineVersion));
}

}  // namespace granlab
