// One HTTP/1.1 request as raw bytes through the server's own parsing and checks to the
// handler, without a socket: what the fuzzer (tests/fuzz/http_fuzz_target.cpp) and its
// corpus replay drive. Beast-free header.
#pragma once

#include <functional>
#include <optional>
#include <string_view>

#include "http/http_message.hpp"

namespace granlab::daemon {

// The answer the server would send first on a connection that received `bytes`; none when
// the bytes end before a whole request. A long poll is answered as if its wait had expired.
std::optional<HttpResponse> answer_raw_request(
    std::string_view bytes, const std::function<HttpResponse(const HttpRequest&)>& handler,
    std::size_t body_limit = 1 << 20);

}  // namespace granlab::daemon
