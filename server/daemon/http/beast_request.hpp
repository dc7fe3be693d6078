// From a parsed Beast request to the plain HttpRequest, and from a parse error to its
// answer: shared by the socket session (http_server.cpp) and the raw-bytes entry the fuzzer
// and its replay use (raw_request.cpp), so both refuse the same requests the same way.
// Includes Beast: only for those two translation units.
#pragma once

#include <optional>
#include <string>

#include <boost/beast/http.hpp>

#include "http/http_message.hpp"
#include "http/problem_response.hpp"

namespace granlab::daemon {

using BeastRequest = boost::beast::http::request<boost::beast::http::string_body>;

// The answer to a request Beast could not read (never for end of stream or a timeout).
inline HttpResponse parse_failure(boost::beast::error_code ec, std::size_t body_limit) {
  namespace http = boost::beast::http;
  if (ec == http::error::body_limit) return body_too_large(body_limit);
  if (ec == http::error::header_limit)
    return problem(431, "request header fields too large",
                   "the request line and headers exceed 8 KB");
  return malformed_request(ec.message());
}

// Fills `out` from the message; an answer instead when the request must be refused as it is.
inline std::optional<HttpResponse> to_http_request(const BeastRequest& msg, HttpRequest& out) {
  namespace http = boost::beast::http;
  if (msg.count(http::field::transfer_encoding) && !msg.chunked())
    // Its body has no length we could trust (RFC 9112 6.1): refuse, and the caller closes.
    return malformed_request("Transfer-Encoding '" +
                             std::string(msg[http::field::transfer_encoding]) +
                             "' does not end in chunked");
  out.method = std::string(msg.method_string());
  out.target = std::string(msg.target());
  out.content_type = std::string(msg[http::field::content_type]);
  out.authorization = std::string(msg[http::field::authorization]);
  out.body = msg.body();
  out.wait_expired = false;
  return std::nullopt;
}

}  // namespace granlab::daemon
