#include "scene_commands.hpp"

#include <iostream>

#include "engine/effect_set.hpp"
#include "engine/engine_json.hpp"
#include "engine/engine_version.hpp"
#include "engine/resolved_scene.hpp"
#include "engine/scene_hash.hpp"
#include "input_text.hpp"
#include "refusal_output.hpp"
#include "scene/field_error.hpp"
#include "scene/scene_canonical.hpp"
#include "scene/scene_json.hpp"

namespace granlab {

namespace {

struct SceneArgs {
  std::string path;
  bool json = false;
};

nlohmann::json derived_json(const ResolvedScene& scene) {
  const RunParameters& p = scene.params;
  nlohmann::json d = {
      {"t_contact_bottom", p.t_contact_bottom}, {"damping_ratio", p.damping_ratio},
      {"gamma_n_mean_pair", p.gamma_n_mean},    {"bottom_spheres", p.bottom_spheres},
      {"drive_steps", p.drive_steps},           {"settle_max_steps", p.settle_max_steps},
      {"sample_interval", p.sample_interval},   {"effects", to_json(scene.effects)}};
  d.update(time_step_json(p));
  if (p.spring) d["tangential_spring"] = spring_json(p);
  return d;
}

int check(const SceneArgs& a) {
  try {
    const ResolvedScene resolved = resolve_scene_text(read_input_text(a.path));
    const Scene& scene = resolved.scene;
    nlohmann::json out = {{"valid", true},
                          {"scene_hash", scene_hash(scene)},
                          {"engine_version", kEngineVersion},
                          {"scene", nlohmann::json::parse(canonical_text(scene))},
                          {"derived", derived_json(resolved)}};
    if (a.json) {
      std::cout << out.dump(2) << "\n";
    } else {
      const auto& d = out["derived"];
      std::cout << "scene ok\n"
                << "  hash      " << out["scene_hash"].get<std::string>() << "\n"
                << "  kernel    " << d["effects"]["kernel"].get<std::string>() << "\n"
                << "  dt        " << d["dt"].get<double>() << " s (stable up to "
                << d["dt_stable"].get<double>() << " s; t_c = " << d["t_contact"].get<double>()
                << " s)\n"
                << "  gamma_s   " << d["gamma_s"]["value"].get<double>() << " N s/m"
                << (d["gamma_s"]["capped"].get<bool>() ? " (the stable cap)" : "") << "\n";
      if (d.contains("tangential_spring")) {
        const auto& t = d["tangential_spring"];
        std::cout << "  spring    k_t/k_n " << t["kt_over_kn"].get<double>() << ", beta0 "
                  << t["beta0"].get<double>() << " (zeta_t " << t["damping_ratio"].get<double>()
                  << ")\n";
      }
      std::cout << "  steps     " << d["drive_steps"].get<long long>() << " driven + up to "
                << d["settle_max_steps"].get<long long>() << " settling\n";
    }
    return 0;
  } catch (const InvalidInput& e) {
    return report_refusal(e, a.json, {{"valid", false}}, "scene refused");
  } catch (const std::exception& e) {
    std::cerr << "granlab: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void add_scene_commands(CLI::App& app, int& exit_code) {
  auto* scene = app.add_subcommand("scene", "work with scene files offline");
  scene->require_subcommand(1);
  auto args = std::make_shared<SceneArgs>();
  auto* chk = scene->add_subcommand(
      "check", "validate a scene; print its hash, kernel, dt and cost (exit 2 if refused)");
  chk->add_option("file", args->path, "scene JSON file, or - for standard input")->required();
  chk->add_flag("--json", args->json, "machine-readable output");
  chk->callback([args, &exit_code] { exit_code = check(*args); });
}

}  // namespace granlab
