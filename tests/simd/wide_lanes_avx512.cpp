// The avx512 copy of the wide passes behind plain functions (wide_lanes.hpp). Compiled with
// GRANLAB_SIMD_TARGET_avx512 (tests/CMakeLists.txt), like the engine's own avx512 copy; nothing
// here runs at start-up, so the test binary starts on any CPU.
#include "engine/simd_kernel_prelude.hpp"
#include "simd/wide_lanes.hpp"

GRANLAB_SIMD_BEGIN
#include "engine/linear_pairs_avx512.hpp"

namespace granlab::lanes_avx512 {

double pair_terms(bool clip, const lanes::Operand* g, const lanes::PairInputs& in, std::size_t real,
                  std::size_t padded, double excess, const lanes::LinearConstants& k,
                  lanes::PairTerms* out) {
  return clip ? avx512::wide::linear_pair_terms<true, false>(g, in, real, padded, excess, k, out)
              : avx512::wide::linear_pair_terms<false, false>(g, in, real, padded, excess, k, out);
}

void add_pair_terms(const lanes::PairTerms* t, const std::uint32_t* i, const std::uint32_t* j,
                    std::size_t m, lanes::SumRecord* sums, std::uint8_t* pushed) {
  avx512::wide::add_pair_terms(t, i, j, m, sums, pushed);
}

double wall_terms(bool clip, const lanes::Operand* g, const std::uint32_t* index,
                  const double* gamma_n, const double* dx, const double* dy, const double* d2,
                  std::size_t real, std::size_t padded, double excess,
                  const lanes::WallConstants& k, lanes::PairTerms* out) {
  return clip ? avx512::wide::linear_wall_terms<true, false>(g, index, gamma_n, dx, dy, d2, real,
                                                             padded, excess, k, out)
              : avx512::wide::linear_wall_terms<false, false>(g, index, gamma_n, dx, dy, d2, real,
                                                              padded, excess, k, out);
}

void add_wall_terms(const lanes::PairTerms* t, const std::uint32_t* index, std::size_t m,
                    lanes::SumRecord* sums, std::uint8_t* pushed) {
  avx512::wide::add_wall_terms(t, index, m, sums, pushed);
}

}  // namespace granlab::lanes_avx512
GRANLAB_SIMD_END
