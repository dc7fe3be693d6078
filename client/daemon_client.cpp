#include "daemon_client.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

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
  if (a.host.empty() || a.port.empty() || a.port.find_first_not_of("0123456789") != std::string::npos ||
      rest.find('/') != std::string::npos)
    throw std::invalid_argument(source + ": got \"" + url + "\"; allowed: http://HOST[:PORT]");
  return a;
}

ServerAddress resolve_server(const std::string& flag) {
  if (!flag.empty()) return parse_server_url(flag, "--server");
  if (const char* env = std::getenv("GRANLAB_SERVER"); env && *env)
    return parse_server_url(env, "GRANLAB_SERVER");
  if (const char* home = std::getenv("HOME")) {
    const auto path = std::filesystem::path(home) / ".config" / "granlab" / "config.json";
    std::ifstream in(path);
    if (in) {
      nlohmann::json j;
      try {
        in >> j;
      } catch (const nlohmann::json::exception& e) {
        throw std::invalid_argument(path.string() + ": not JSON (" + e.what() + ")");
      }
      if (j.contains("server")) {
        if (!j["server"].is_string())
          throw std::invalid_argument(path.string() + ": \"server\" must be a string");
        return parse_server_url(j["server"], path.string() + ": server");
      }
    }
  }
  return {};
}

nlohmann::json ApiReply::json() const { return nlohmann::json::parse(body); }

DaemonClient::DaemonClient(ServerAddress address, int timeout_seconds)
    : address_(std::move(address)), timeout_seconds_(timeout_seconds) {}

ApiReply DaemonClient::get(const std::string& target) { return send("GET", target, ""); }
ApiReply DaemonClient::post(const std::string& target, const nlohmann::json& body) {
  return send("POST", target, body.dump());
}

ApiReply DaemonClient::send(const std::string& method, const std::string& target,
                            const std::string& body) {
  asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  beast::error_code ec;
  asio::ip::tcp::resolver resolver(ioc);
  const auto endpoints = resolver.resolve(address_.host, address_.port, ec);
  if (ec)
    throw DaemonUnreachable("cannot resolve " + address_.url() + ": " + ec.message());
  stream.expires_after(std::chrono::seconds(5));
  stream.connect(endpoints, ec);
  if (ec)
    throw DaemonUnreachable("no granlabd at " + address_.url() + " (" + ec.message() +
                            "): start one with `granlabd` (or ./deploy/quickstart.sh), or point "
                            "--server / GRANLAB_SERVER at a running one");
  http::request<http::string_body> req{http::string_to_verb(method), target, 11};
  req.set(http::field::host, address_.host);
  req.set(http::field::user_agent, "granlab");
  if (!body.empty()) {
    req.set(http::field::content_type, "application/json");
    req.body() = body;
  }
  req.prepare_payload();
  stream.expires_after(std::chrono::seconds(timeout_seconds_));
  http::write(stream, req, ec);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(std::uint64_t(1) << 32);
  if (!ec) http::read(stream, buffer, parser, ec);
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

}  // namespace granlab::client
