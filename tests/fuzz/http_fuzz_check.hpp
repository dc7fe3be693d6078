// The HTTP fuzzer's property: any bytes sent to granlabd get, through the server's own
// parsing (answer_raw_request) and the API handler, either no answer (an unfinished request)
// or a well-formed one: never a crash, a sanitizer report or a 500, and every 4xx is a
// problem+json body whose status is the response's. Aborts with the reason when it breaks.
#pragma once

#include <string_view>

namespace granlab::fuzz {

void check_http_request(std::string_view bytes);

}  // namespace granlab::fuzz
