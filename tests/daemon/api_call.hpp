// One API request through the handler, as the server would pass it: method, target, an
// optional bearer token and JSON body; long polls answered at once.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "http/api_handler.hpp"

namespace granlab::daemon::test {

inline HttpResponse api_call(ApiHandler& api, const std::string& method, const std::string& target,
                             const std::string& token = "", const nlohmann::json& body = nullptr) {
  HttpRequest r;
  r.method = method;
  r.target = target;
  if (!token.empty()) r.authorization = "Bearer " + token;
  if (!body.is_null()) r.body = body.dump();
  r.wait_expired = true;
  return api.handle(r);
}

}  // namespace granlab::daemon::test
