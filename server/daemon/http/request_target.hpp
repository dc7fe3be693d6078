// The path segments and query parameters of a request target ("/v1/jobs/3?state=running").
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace granlab::daemon {

struct RequestTarget {
  std::vector<std::string> segments;         // "/v1/jobs/3" -> {"v1", "jobs", "3"}
  std::map<std::string, std::string> query;  // percent-decoded
  std::string path;
};

RequestTarget parse_target(std::string_view target);
std::string percent_decode(std::string_view s);
// Strict: digits only (an optional leading '-'), nothing before or after.
bool parse_integer(std::string_view s, std::int64_t& out);

}  // namespace granlab::daemon
