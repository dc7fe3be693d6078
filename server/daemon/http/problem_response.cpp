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

HttpResponse problem(int status, const std::string& title, const std::string& detail) {
  HttpResponse r;
  r.status = status;
  r.content_type = "application/problem+json";
  r.body = nlohmann::json{
      {"type", type_for(status)},
      {"title", title},
      {"status", status},
      {"detail",
       detail}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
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
  HttpResponse r;
  r.status = status;
  r.content_type = "application/problem+json";
  r.body = nlohmann::json{
      {"type", type_for(status)},
      {"title", title},
      {"status", status},
      {"detail", detail},
      {"errors",
       list}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

}  // namespace granlab::daemon
