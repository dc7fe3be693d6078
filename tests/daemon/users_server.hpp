// A daemon's store, service and API handler behind a token file of named users (no sockets),
// for the tests of roles and of the audit log:
//   test::UsersServer s(test::token_line("alice", "submit", "tok-a") + ...);
//   s.call("POST", "/v1/jobs", "tok-a", test::long_run_job());
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api_call.hpp"
#include "daemon_test_support.hpp"
#include "http/access_list.hpp"
#include "http/api_handler.hpp"
#include "pool/run_pool.hpp"
#include "scene/sha256.hpp"

namespace granlab::daemon::test {

// One line of the token file: NAME ROLE sha256:HEX of the token.
inline std::string token_line(const std::string& name, const std::string& role,
                              const std::string& token) {
  return name + " " + role + " sha256:" + sha256_hex(token) + "\n";
}

// A run long enough not to end before it is cancelled.
inline nlohmann::json long_run_job() {
  nlohmann::json scene = small_scene(2.0);
  scene["run"]["measured_cycles"] = 1000;
  return {{"kind", "run"}, {"scene", scene}};
}

struct UsersServer {
  TempDatabase tmp;
  std::string token_file = tmp.path() + ".tokens";
  Database db{tmp.path()};
  JobStore jobs{db};
  SeriesStore series{db};
  JobService service{jobs, series, pool_executor(1)};
  std::optional<ApiHandler> api;

  explicit UsersServer(const std::string& tokens) {
    write(tokens);
    api.emplace(service, jobs, series, db,
                ApiInfo{"test", tmp.path(), "", false, AccessList::from_file(token_file)});
  }
  void write(const std::string& text) {
    std::ofstream(token_file) << text;
    namespace fs = std::filesystem;
    fs::permissions(token_file, fs::perms::owner_read | fs::perms::owner_write);
  }
  HttpResponse call(const std::string& method, const std::string& target, const std::string& token,
                    const nlohmann::json& body = nullptr) {
    return api_call(*api, method, target, token, body);
  }
};

}  // namespace granlab::daemon::test
