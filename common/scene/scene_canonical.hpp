// The identity of a scene: its canonical JSON text (every field, defaults filled in, keys
// sorted, numbers in one spelling) and a SHA-256 of that text together with the engine
// version. Two scenes with the same hash give the same results, so results can be reused.
#pragma once

#include <string>

#include "scene/scene.hpp"

namespace granlab {

std::string canonical_text(const Scene& scene);  // compact JSON, sorted keys
std::string scene_hash(const Scene& scene);      // 64 hex digits

}  // namespace granlab
