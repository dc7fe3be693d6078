// Which compiled copy of the force kernels and integrators a Simulation runs (simd_target.hpp):
// the widest one this build has and this CPU can execute, unless GRANLAB_SIMD names another.
// All of them give the scalar loop's bits (tests/determinism_test.cpp); only the speed differs.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace granlab {

enum class SimdPath { scalar, avx2, avx512 };

const char* to_string(SimdPath p);
std::optional<SimdPath> simd_path_from_name(std::string_view name);

// What this binary was compiled with, narrowest first.
const std::vector<SimdPath>& compiled_simd_paths();
// Whether this CPU (and its operating system: the vector registers' state) runs the path.
bool cpu_runs(SimdPath p);
// The path a Simulation takes by default: GRANLAB_SIMD (scalar, avx2 or avx512) when set, else
// the widest compiled path the CPU runs. Decided once per process. Throws std::runtime_error
// naming the value and what is allowed when GRANLAB_SIMD names a path this build lacks or this
// CPU cannot run: an error message, not an illegal instruction.
SimdPath default_simd_path();
// "avx512 (compiled: scalar, avx2, avx512; this CPU runs avx512)", for --version and logs.
std::string simd_path_report();

}  // namespace granlab
