// What every JSON endpoint builds its answer with: the body, and a bounded integer query
// parameter whose refusal names the parameter, the value and the range.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "http/http_message.hpp"
#include "http/request_target.hpp"
#include "scene/field_error.hpp"

namespace granlab::daemon {

HttpResponse json_response(int status, const nlohmann::json& body);

// A query parameter as an integer in [lo, hi]; `fallback` when absent; none (and an error)
// when it is not such an integer.
std::optional<std::int64_t> int_param(const RequestTarget& t, const char* name, std::int64_t lo,
                                      std::int64_t hi, std::int64_t fallback,
                                      std::vector<FieldError>& errors);

}  // namespace granlab::daemon
