// `granlab presets [--json]`: the accuracy presets, their knob values and what the accuracy
// study measured for each. Offline: the figures are compiled into the client, as into the
// daemon (GET /v1/presets gives the same document).
#include <iostream>
#include <memory>

#include "scene/accuracy_presets.hpp"
#include "scene_commands.hpp"

namespace granlab {

namespace {

// "contact.kn = 10000, integrator.kind = verlet, ...": the patch flattened to dotted keys.
void flatten(const nlohmann::json& j, const std::string& prefix, std::string& out) {
  for (const auto& [key, value] : j.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      flatten(value, path, out);
    } else {
      out += (out.empty() ? "" : ", ") + path + " = " + value.dump();
    }
  }
}

}  // namespace

void add_presets_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "presets",
      "the accuracy presets (quick, standard, stiff, paper): knobs, measured error and cost");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "machine-readable output (as GET /v1/presets)");
  cmd->callback([json] {
    if (*json) {
      nlohmann::json list = nlohmann::json::array();
      for (const AccuracyPreset& p : accuracy_presets()) list.push_back(to_json(p));
      std::cout << nlohmann::json{{"presets", list}, {"study", "docs/ACCURACY.md"}}.dump(2)
                << "\n";
      return;
    }
    for (const AccuracyPreset& p : accuracy_presets()) {
      std::string knobs;
      flatten(p.scene_patch, "", knobs);
      std::cout << p.name << ": " << p.description << "\n  knobs: " << knobs
                << "\n  f_c search tolerance: " << 100 * p.fc_tolerance << " %\n  measured: "
                << accuracy_summary_line(p) << "\n\n";
    }
    std::cout << "Use one with \"accuracy\": \"NAME\" in a scene, or --accuracy NAME; fields the "
                 "scene sets itself win. How the figures were measured: docs/ACCURACY.md.\n";
  });
}

}  // namespace granlab
