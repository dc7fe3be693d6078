// libFuzzer entry point for granlabd's HTTP request handling (tests/fuzz/run_fuzz.sh http).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "http_fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  granlab::fuzz::check_http_request(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
