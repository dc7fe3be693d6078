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
  // JSON prints doubles as the shortest text that reads back to the same bits.
  j["derived_for_settling"] = {{"dt", p.dt}, {"gamma_s", p.gamma_s}};
  return sha256_hex(j.dump() + "\nengine_version=" + std::to_string(kEngineVersion));
}

}  // namespace granlab
