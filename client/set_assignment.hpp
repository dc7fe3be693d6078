// `--set a.b=value` for scenes: the value as JSON when it parses (1e4, true, "x"), else as a
// string; and setting a dotted field in a scene, creating the objects on the way.
#pragma once

#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace granlab::client {

// Throws InvalidInput naming --set for text without KEY=.
std::pair<std::string, nlohmann::json> parse_assignment(const std::string& assignment);
void set_field(nlohmann::json& scene, const std::string& dotted, const nlohmann::json& value);

}  // namespace granlab::client
