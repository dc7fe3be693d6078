#include "engine/simd_path.hpp"

#include <cstdlib>
#include <stdexcept>

namespace granlab {

const char* to_string(SimdPath p) {
  switch (p) {
    case SimdPath::scalar:
      return "scalar";
    case SimdPath::avx2:
      return "avx2";
    case SimdPath::avx512:
      return "avx512";
  }
  return "?";
}

std::optional<SimdPath> simd_path_from_name(std::string_view name) {
  for (SimdPath p : {SimdPath::scalar, SimdPath::avx2, SimdPath::avx512})
    if (name == to_string(p)) return p;
  return std::nullopt;
}

const std::vector<SimdPath>& compiled_simd_paths() {
  static const std::vector<SimdPath> paths = {
      SimdPath::scalar,
#ifdef GRANLAB_SIMD_HAVE_avx2
      SimdPath::avx2,
#endif
#ifdef GRANLAB_SIMD_HAVE_avx512
      SimdPath::avx512,
#endif
  };
  return paths;
}

bool cpu_runs(SimdPath p) {
  // GCC's checks read CPUID and, for AVX and AVX-512, that the OS saves the registers (XCR0).
  __builtin_cpu_init();
  switch (p) {
    case SimdPath::scalar:
      return true;
    case SimdPath::avx2:  // the features simd_target.hpp compiles the avx2 copy for
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi") &&
             __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("popcnt");
    case SimdPath::avx512:
      return cpu_runs(SimdPath::avx2) && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512cd");
  }
  return false;
}

namespace {

std::string names(const std::vector<SimdPath>& paths) {
  std::string s;
  for (SimdPath p : paths) s += (s.empty() ? "" : ", ") + std::string(to_string(p));
  return s;
}

SimdPath choose() {
  const auto& compiled = compiled_simd_paths();
  if (const char* asked = std::getenv("GRANLAB_SIMD"); asked && *asked) {
    const auto p = simd_path_from_name(asked);
    bool built = false;
    for (SimdPath c : compiled) built = built || (p && c == *p);
    if (!built)
      throw std::runtime_error("GRANLAB_SIMD is \"" + std::string(asked) +
                               "\"; allowed: the paths this build has (" + names(compiled) + ")");
    if (!cpu_runs(*p))
      throw std::runtime_error("GRANLAB_SIMD is \"" + std::string(asked) +
                               "\", which this CPU cannot run; allowed here: " +
                               std::string(to_string(SimdPath::scalar)) +
                               (cpu_runs(SimdPath::avx2) ? ", avx2" : ""));
    return *p;
  }
  SimdPath best = SimdPath::scalar;
  for (SimdPath p : compiled)
    if (cpu_runs(p)) best = p;
  return best;
}

}  // namespace

SimdPath default_simd_path() {
  static const SimdPath chosen = choose();
  return chosen;
}

std::string simd_path_report() {
  std::vector<SimdPath> runnable;
  for (SimdPath p : compiled_simd_paths())
    if (cpu_runs(p)) runnable.push_back(p);
  return std::string(to_string(default_simd_path())) +
         " (compiled: " + names(compiled_simd_paths()) + "; this CPU runs: " + names(runnable) +
         ")";
}

}  // namespace granlab
