// Talking to granlabd: where it is (--server > GRANLAB_SERVER > ~/.config/granlab/config.json
// > http://127.0.0.1:8765) and one HTTP/1.1 request at a time. Beast stays in the .cpp.
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace granlab::client {

struct ServerAddress {
  std::string host = "127.0.0.1";
  std::string port = "8765";
  std::string token;  // sent as "Authorization: Bearer <token>" when not empty
  std::string url() const { return "http://" + host + ":" + port; }
};

// Throws std::invalid_argument naming the source when the address is not http://HOST[:PORT].
// The token, likewise: --token-file > GRANLAB_TOKEN_FILE > GRANLAB_TOKEN > "token_file" in
// the config file (a file is preferred: a token in the environment shows in `ps e`).
ServerAddress resolve_server(const std::string& flag, const std::string& token_file = "");
ServerAddress parse_server_url(const std::string& url, const std::string& source);

struct ApiReply {
  int status = 0;
  std::string content_type;
  std::string body;
  nlohmann::json json() const;  // the body parsed (throws on a non-JSON or too deep body)
  bool ok() const { return status >= 200 && status < 300; }
};

// No daemon answers at the address: one clear line, and how to start one.
class DaemonUnreachable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The server answered, but not with success (a command that cannot show the refusal in its
// own words throws this; 401/403 map to the "auth refused" exit code).
class ServerRefused : public std::runtime_error {
 public:
  ServerRefused(int status, const std::string& what) : std::runtime_error(what), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

// Percent-encodes a query value (CLI input goes into URLs).
std::string url_encode(const std::string& s);

class DaemonClient {
 public:
  explicit DaemonClient(ServerAddress address, int timeout_seconds = 90);
  ApiReply get(const std::string& target);
  ApiReply post(const std::string& target, const nlohmann::json& body);
  // POST without a body, the reply's body streamed into `path` (created: it must not exist).
  // A refusal's body is returned in the reply instead, and no file is left.
  ApiReply post_to_file(const std::string& target, const std::string& path);
  const ServerAddress& address() const { return address_; }

 private:
  ApiReply send(const std::string& method, const std::string& target, const std::string& body);
  ServerAddress address_;
  int timeout_seconds_;
};

}  // namespace granlab::client
