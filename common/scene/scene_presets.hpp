// Named starting points for scenes. A user scene names one ("preset") and overrides fields.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace granlab {

// The full JSON of a preset; throws InvalidInput naming the allowed presets when unknown.
nlohmann::json preset_json(std::string_view name);
std::vector<std::string> preset_names();

}  // namespace granlab
