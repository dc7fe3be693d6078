#include "set_assignment.hpp"

#include "scene/field_error.hpp"
#include "scene/json_bounded_parse.hpp"

namespace granlab::client {

std::pair<std::string, nlohmann::json> parse_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InvalidInput({{"--set", "\"" + assignment + "\"", "KEY=VALUE, e.g. contact.kn=1e4"}});
  nlohmann::json value;
  try {
    value = parse_json_bounded(assignment.substr(eq + 1));
  } catch (const JsonTooDeep& e) {  // JSON, but too deep to be taken as a value or a string
    throw InvalidInput({{"--set " + assignment.substr(0, eq), e.found(), JsonTooDeep::allowed()}});
  } catch (const nlohmann::json::exception&) {
    value = assignment.substr(eq + 1);
  }
  return {assignment.substr(0, eq), value};
}

void set_field(nlohmann::json& scene, const std::string& dotted, const nlohmann::json& value) {
  nlohmann::json* node = &scene;
  std::size_t start = 0;
  for (;;) {
    const auto dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (dot == std::string::npos) {
      (*node)[part] = value;
      return;
    }
    node = &(*node)[part];
    if (!node->is_object()) *node = nlohmann::json::object();
    start = dot + 1;
  }
}

}  // namespace granlab::client
