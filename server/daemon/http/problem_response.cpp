#include "http/problem_response.hpp"

#include <nlohmann/json.hpp>

namespace granlab::daemon {

namespace {
std::string type_for(int status) {
  switch (status) {
    case 400:
      return "https://granlab.invalid/problems/bad-request";
    case 401:
      return "https://granlab.invalid/problems/unauthorized";
    case 404:
      return "https://granlab.invalid/problems/not-found";
    case 405:
      return "https://granlab.invalid/problems/method-not-allowed";
    case 409:
      return "https://granlab.invalid/problems/conflict";
    case 413:
      return "https://granlab.invalid/problems/body-too-large";
    case 415:
      return "https://granlab.invalid/problems/unsupported-media-type";
    case 422:
      return "https://granlab.invalid/problems/invalid-input";
    case 503:
      return "https://granlab.invalid/problems/unavailable";
    default:
      return "about:blank";
  }
}
}  // namespace

// One body builder for both kinds: the RFC 9457 members, plus `errors` when there are any.
// Invalid UTF-8 echoed from a request is replaced, never a 500.
static HttpResponse problem_body(int status, const std::string& title, const std::string& detail,
                                 const nlohmann::json* errors) {
  nlohmann::json body = {
      {"type", type_for(status)}, {"title", title}, {"status", status}, {"detail", detail}};
  if (errors) body["errors"] = *errors;
  HttpResponse r;
  r.status = status;
  r.content_type = "application/problem+json";
  r.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

HttpResponse problem(int status, const std::string& title, const std::string& detail) {
  return problem_body(status, title, detail, nullptr);
}

HttpResponse problem_for_exception(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const InvalidInput& ex) {
    return validation_problem(422, "invalid input", ex.errors());
  } catch (const std::exception& ex) {
    return problem(500, "internal error", ex.what());
  }
}

HttpResponse validation_problem(int status, const std::string& title,
                                const std::vector<FieldError>& errors) {
  nlohmann::json list = nlohmann::json::array();
  std::string detail;
  for (const auto& e : errors) {
    list.push_back(
        {{"path", e.path}, {"value", e.value}, {"allowed", e.allowed}, {"message", e.message()}});
    detail += (detail.empty() ? "" : "; ") + e.message();
  }
  return problem_body(status, title, detail, &list);
}

HttpResponse body_too_large(std::size_t limit_bytes) {
  return problem(413, "body too large",
                 "the request body exceeds " + std::to_string(limit_bytes) + " bytes");
}

HttpResponse malformed_request(const std::string& reason) {
  return problem(400, "malformed request", reason);
}

HttpResponse handler_failure() {
  // The reason is in the log only: it may name internals a client has no use for.
  return problem(500, "internal error", "the request could not be handled; see granlabd's log");
}

HttpResponse too_many_connections(int limit) {
  HttpResponse r = problem(429, "too many connections",
                           "granlabd serves " + std::to_string(limit) +
                               " connections at once (max_connections); try again shortly");
  r.headers.emplace_back("Retry-After", "1");
  return r;
}

}  // namespace granlab::daemon
