// Errors as RFC 9457 problem details (application/problem+json). Validation problems carry
// every bad field with its path, the value given and what is allowed.
#pragma once

#include <exception>
#include <string>
#include <vector>

#include "http/http_message.hpp"
#include "scene/field_error.hpp"

namespace granlab::daemon {

HttpResponse problem(int status, const std::string& title, const std::string& detail);
HttpResponse validation_problem(int status, const std::string& title,
                                const std::vector<FieldError>& errors);
// What a handler's exception answers: 422 naming the fields for invalid input, 500 otherwise.
HttpResponse problem_for_exception(std::exception_ptr e);

// The answers the HTTP server gives itself, before or instead of the API handler.
HttpResponse body_too_large(std::size_t limit_bytes);
HttpResponse malformed_request(const std::string& reason);  // what the HTTP parser said
HttpResponse handler_failure();
HttpResponse too_many_connections(
    int limit);  // 429 with Retry-After  // the handler threw past its own error handling

}  // namespace granlab::daemon
