#include "http/raw_request.hpp"

#include <boost/asio/buffer.hpp>

#include "http/beast_request.hpp"

namespace granlab::daemon {

std::optional<HttpResponse> answer_raw_request(
    std::string_view bytes, const std::function<HttpResponse(const HttpRequest&)>& handler,
    std::size_t body_limit) {
  namespace http = boost::beast::http;
  http::request_parser<http::string_body> parser;
  parser.body_limit(body_limit);
  boost::beast::error_code ec;
  std::size_t used = 0;
  while (used < bytes.size() && !parser.is_done()) {
    const std::size_t n =
        parser.put(boost::asio::buffer(bytes.data() + used, bytes.size() - used), ec);
    if (ec == http::error::need_more) break;
    if (ec) return parse_failure(ec, body_limit);
    if (n == 0) break;
    used += n;
  }
  if (!parser.is_done()) {
    // The peer closed: a body delimited by the end of the connection ends here.
    parser.put_eof(ec);
    if (ec == http::error::partial_message || ec == http::error::need_more) return std::nullopt;
    if (ec) return parse_failure(ec, body_limit);
    if (!parser.is_done()) return std::nullopt;
  }
  HttpRequest request;
  if (auto refused = to_http_request(parser.get(), request)) return refused;
  request.wait_expired = true;
  return handler(request);
}

}  // namespace granlab::daemon
