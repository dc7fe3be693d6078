// Errors as RFC 9457 problem details (application/problem+json). Validation problems carry
// every bad field with its path, the value given and what is allowed.
#pragma once

#include <string>
#include <vector>

#include "http/http_message.hpp"
#include "scene/field_error.hpp"

namespace granlab::daemon {

HttpResponse problem(int status, const std::string& title, const std::string& detail);
HttpResponse validation_problem(int status, const std::string& title,
                                const std::vector<FieldError>& errors);

// The answers the HTTP server gives itself, before or instead of the API handler.
HttpResponse body_too_large(std::size_t limit_bytes);
HttpResponse malformed_request(const std::string& reason);  // what the HTTP parser said
HttpResponse handler_failure();
HttpResponse too_many_connections(
    int limit);  // 429 with Retry-After  // the handler threw past its own error handling

}  // namespace granlab::daemon
