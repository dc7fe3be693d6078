#include "daemon_client.hpp"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "scene/json_bounded_parse.hpp"

namespace granlab::client {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;

ServerAddress parse_server_url(const std::string& url, const std::string& source) {
  const std::string prefix = "http://";
  if (url.rfind(prefix, 0) != 0)
    throw std::invalid_argument(source + ": got \"" + url +
                                "\"; allowed: http://HOST[:PORT], e.g. http://127.0.0.1:8765");
  std::string rest = url.substr(prefix.size());
  if (!rest.empty() && rest.back() == '/') rest.pop_back();
  ServerAddress a;
  const auto colon = rest.rfind(':');
  a.host = colon == std::string::npos ? rest : rest.substr(0, colon);
  if (colon != std::string::npos) a.port = rest.substr(colon + 1);
  if (a.host.empty() || a.port.empty() ||
      a.port.find_first_not_of("0123456789") != std::string::npos ||
      rest.find('/') != std::string::npos)
    throw std::invalid_argument(source + ": got \"" + url + "\"; allowed: http://HOST[:PORT]");
  return a;
}

namespace {

nlohmann::json user_config(std::string& path_text) {
  const char* home = std::getenv("HOME");
  if (!home) return nlohmann::json::object();
  const auto path = std::filesystem::path(home) / ".config" / "granlab" / "config.json";
  path_text = path.string();
  std::ifstream in(path);
  if (!in) return nlohmann::json::object();
  nlohmann::json j;
  try {
    j = parse_json_bounded(std::string(std::istreambuf_iterator<char>(in), {}));
  } catch (const JsonTooDeep& e) {
    throw std::invalid_argument(path_text + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path_text + ": not JSON (" + e.what() + ")");
  }
  for (const char* key : {"server", "token_file"})
    if (j.contains(key) && !j[key].is_string())
      throw std::invalid_argument(path_text + ": \"" + key + "\" must be a string");
  return j;
}

std::string read_token(const std::string& path, const std::string& source) {
  std::ifstream in(path);
  std::string token;
  if (!in || !std::getline(in, token) || token.empty())
    throw std::invalid_argument(source + ": cannot read a token from " + path);
  return token;
}

}  // namespace

ServerAddress resolve_server(const std::string& flag, const std::string& token_file) {
  std::string config_path;
  const nlohmann::json config = user_config(config_path);
  ServerAddress a;
  if (!flag.empty())
    a = parse_server_url(flag, "--server");
  else if (const char* env = std::getenv("GRANLAB_SERVER"); env && *env)
    a = parse_server_url(env, "GRANLAB_SERVER");
  else if (config.contains("server"))
    a = parse_server_url(config["server"], config_path + ": server");
  if (!token_file.empty())
    a.token = read_token(token_file, "--token-file");
  else if (const char* f = std::getenv("GRANLAB_TOKEN_FILE"); f && *f)
    a.token = read_token(f, "GRANLAB_TOKEN_FILE");
  else if (const char* t = std::getenv("GRANLAB_TOKEN"); t && *t)
    a.token = t;
  else if (config.contains("token_file"))
    a.token = read_token(config["token_file"], config_path + ": token_file");
  return a;
}

nlohmann::json ApiReply::json() const {
  try {
    return parse_json_bounded(body);
  } catch (const JsonTooDeep& e) {  // a broken or hostile server must not crash the client
    throw std::runtime_error("the server's reply is " + std::string(e.what()));
  }
}

std::string url_encode(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char ch : s) {
    if (std::isalnum(ch) || ch == '-' || ch == '_' || ch == '.' || ch == '~' || ch == ',') {
      out += char(ch);
    } else {
      out += '%';
      out += hex[ch >> 4];
      out += hex[ch & 15];
    }
  }
  return out;
}

DaemonClient::DaemonClient(ServerAddress address, int timeout_seconds)
    : address_(std::move(address)), timeout_seconds_(timeout_seconds) {}

ApiReply DaemonClient::get(const std::string& target) {
  return send("GET", target, "");
}
ApiReply DaemonClient::post(const std::string& target, const nlohmann::json& body) {
  return send("POST", target, body.dump());
}

namespace {

// Connects and sends one request; throws DaemonUnreachable with the address.
void send_request(beast::tcp_stream& stream, asio::io_context& ioc, const ServerAddress& address,
                  const std::string& method, const std::string& target, const std::string& body,
                  int timeout_seconds) {
  beast::error_code ec;
  asio::ip::tcp::resolver resolver(ioc);
  const auto endpoints = resolver.resolve(address.host, address.port, ec);
  if (ec) throw DaemonUnreachable("cannot resolve " + address.url() + ": " + ec.message());
  stream.expires_after(std::chrono::seconds(5));
  stream.connect(endpoints, ec);
  if (ec)
    throw DaemonUnreachable("no granlabd at " + address.url() + " (" + ec.message() +
                            "): start one with `granlabd` (or ./deploy/quickstart.sh), or point "
                            "--server / GRANLAB_SERVER at a running one");
  http::request<http::string_body> req{http::string_to_verb(method), target, 11};
  req.set(http::field::host, address.host);
  req.set(http::field::user_agent, "granlab");
  if (!address.token.empty()) req.set(http::field::authorization, "Bearer " + address.token);
  if (!body.empty()) {
    req.set(http::field::content_type, "application/json");
    req.body() = body;
  }
  req.prepare_payload();
  stream.expires_after(std::chrono::seconds(timeout_seconds));
  http::write(stream, req, ec);
  if (ec)
    throw DaemonUnreachable("granlabd at " + address.url() + " did not take " + method + " " +
                            target + ": " + ec.message());
}

}  // namespace

ApiReply DaemonClient::send(const std::string& method, const std::string& target,
                            const std::string& body) {
  asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  send_request(stream, ioc, address_, method, target, body, timeout_seconds_);
  beast::error_code ec;
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(std::uint64_t(1) << 32);
  http::read(stream, buffer, parser, ec);
  if (ec)
    throw DaemonUnreachable("granlabd at " + address_.url() + " did not answer " + method + " " +
                            target + ": " + ec.message());
  const auto& res = parser.get();
  ApiReply r;
  r.status = int(res.result_int());
  r.content_type = std::string(res[http::field::content_type]);
  r.body = res.body();
  stream.socket().shutdown(asio::ip::tcp::socket::shutdown_both, ec);
  return r;
}

ApiReply DaemonClient::post_to_file(const std::string& target, const std::string& path) {
  asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  send_request(stream, ioc, address_, "POST", target, "", timeout_seconds_);
  beast::error_code ec;
  beast::flat_buffer buffer;
  http::response_parser<http::file_body> parser;
  parser.body_limit(boost::none);  // a database: as large as it is
  parser.get().body().open(path.c_str(), beast::file_mode::write_new, ec);
  if (ec) throw std::runtime_error("cannot create " + path + ": " + ec.message());
  stream.expires_never();  // as long as the copy takes; the server bounds its own side
  http::read(stream, buffer, parser, ec);
  parser.get().body().close();
  if (ec) {
    std::remove(path.c_str());
    throw DaemonUnreachable("granlabd at " + address_.url() + " did not answer POST " + target +
                            ": " + ec.message());
  }
  ApiReply r;
  r.status = int(parser.get().result_int());
  r.content_type = std::string(parser.get()[http::field::content_type]);
  if (!r.ok()) {  // a refusal's problem text went to the file: read back, and no file stays
    std::ifstream in(path);
    r.body.assign(std::istreambuf_iterator<char>(in), {});
    std::remove(path.c_str());
  }
  stream.socket().shutdown(asio::ip::tcp::socket::shutdown_both, ec);
  return r;
}

}  // namespace granlab::client
