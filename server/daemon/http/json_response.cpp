#include "http/json_response.hpp"

namespace granlab::daemon {

HttpResponse json_response(int status, const nlohmann::json& body) {
  HttpResponse r;
  r.status = status;
  // Request text echoed in a body may not be valid UTF-8: replaced, never a 500.
  r.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

std::optional<std::int64_t> int_param(const RequestTarget& t, const char* name, std::int64_t lo,
                                      std::int64_t hi, std::int64_t fallback,
                                      std::vector<FieldError>& errors) {
  const auto it = t.query.find(name);
  if (it == t.query.end()) return fallback;
  std::int64_t v = 0;
  const auto& s = it->second;
  if (!parse_integer(s, v) || v < lo || v > hi) {
    errors.push_back({name, "\"" + s + "\"",
                      "an integer from " + std::to_string(lo) + " to " + std::to_string(hi)});
    return std::nullopt;
  }
  return v;
}

}  // namespace granlab::daemon
