#include "scene/scene_canonical.hpp"

#include "engine/engine_version.hpp"
#include "scene/scene_json.hpp"
#include "scene/sha256.hpp"

namespace granlab {

// nlohmann's objects are std::maps (sorted keys) and it prints doubles as the shortest text
// that reads back to the same value, so dump() is canonical. The preset's name is not part of
// it: a scene spelled out in full is the same scene as the preset it equals.
std::string canonical_text(const Scene& scene) { return scene_to_json(scene).dump(); }

std::string scene_hash(const Scene& scene) {
  return sha256_hex(canonical_text(scene) + "\nengine_version=" + std::to_string(kEngineVersion));
}

}  // namespace granlab
