// A request and a response as plain values: the API handler works on these, so it is tested
// without sockets, and Beast stays inside the session (http_server.cpp).
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace granlab::daemon {

struct HttpRequest {
  std::string method;  // "GET", "POST", ...
  std::string target;  // path and query, as sent
  std::string content_type;
  std::string authorization;  // the Authorization header, as sent
  std::string body;
  bool wait_expired = false;  // a long poll whose wait is over: answer now, even if empty
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  // Instead of `body`: a file's bytes (a backup, larger than memory should hold). The server
  // opens it, removes its name and streams it; the bytes go with the last handle.
  std::string body_file;
  std::vector<std::pair<std::string, std::string>> headers;
  // A long poll with nothing to say yet: ask again (same request) when woken, and once more
  // at this time with wait_expired set.
  std::optional<std::chrono::steady_clock::time_point> retry_until;
  // With retry_until: registers a wake, called once from any thread when what the poll waits
  // for has changed (at once if it changed since the handler read it); returns what
  // unregisters it. Empty: the poll is asked again at retry_until only.
  using Wake = std::function<void()>;
  using Unsubscribe = std::function<void()>;
  std::function<Unsubscribe(Wake)> subscribe;
};

}  // namespace granlab::daemon
