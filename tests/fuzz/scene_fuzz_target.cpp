// libFuzzer entry point (clang -fsanitize=fuzzer,address,undefined; tests/fuzz/run_fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene_fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  granlab::fuzz::check_scene_text(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
